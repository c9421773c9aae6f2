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
