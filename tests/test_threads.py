"""The numeric work is single-threaded whatever the user's BLAS settings, and restores them."""

import scipy.linalg  # noqa: F401  (loaded first, so that the user's limit below covers its BLAS too)
import threadpoolctl

from dexgroup.certificate import certify as certificate
from dexgroup.actuation import schemes
from support import catalog_hand


def _blas_threads() -> set[int]:
    return {lib["num_threads"] for lib in threadpoolctl.threadpool_info() if lib["user_api"] == "blas"}


def test_certificate_and_survey_run_on_one_thread_and_restore_the_users_setting(monkeypatch):
    seen = []
    real_seed, real_programme = certificate.certify_seed, schemes._programme

    def seed(*a, **kw):
        seen.append(_blas_threads())
        return real_seed(*a, **kw)

    def programme(*a, **kw):
        seen.append(_blas_threads())
        return real_programme(*a, **kw)

    monkeypatch.setattr(certificate, "certify_seed", seed)
    monkeypatch.setattr(schemes, "_programme", programme)
    h = catalog_hand("2F-2RR")
    with threadpoolctl.threadpool_limits(limits=2, user_api="blas"):  # a user's environment with threads
        assert _blas_threads() == {2}
        certificate.certify(h)
        schemes.survey(h, 2)
        assert _blas_threads() == {2}
    assert len(seen) == 4 and all(s == {1} for s in seen)


def test_analyze_limits_the_blas_it_loads_itself():
    """`analyze` loads numpy only where it computes (not for --no-certificate); the certificate's
    work is still on one thread when numpy is first imported inside the analysis, in a fresh
    interpreter whose BLAS would otherwise take every core."""
    import json
    import os
    import subprocess
    import sys

    child = """
import json, sys
import threadpoolctl
import dexgroup
seen = []
def progress(stage):  # called as each numeric stage begins (the derivation's is not one)
    if not stage.endswith("deriving"):
        seen.append(sorted({lib["num_threads"] for lib in threadpoolctl.threadpool_info() if lib["user_api"] == "blas"}))
hand = dexgroup.load("2F-2P-gripper")  # no line measured: numpy first loads for the certificate
assert "numpy" not in sys.modules
print(json.dumps([dexgroup.analyze(hand, progress=progress).status, seen]))
"""
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    run = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, env=env, timeout=120)
    assert run.returncode == 0, run.stderr
    status, seen = json.loads(run.stdout)
    assert status == "proved" and seen and all(s == [1] for s in seen), seen
