"""The install: a plain `pip install .` ships every code subpackage of engine/ (the wheel's
package list is written out in pyproject.toml, so a new subpackage must be added there), and
the core works without the extras' libraries (simulated: a fresh interpreter that cannot import
them)."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


def test_every_subpackage_of_engine_is_in_the_wheel_s_package_list():
    config = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]
    listed = set(config["packages"])
    found = {"dexgroup" + "".join(f".{part}" for part in p.parent.relative_to(REPO / "engine").parts)
             for p in (REPO / "engine").rglob("__init__.py") if "__pycache__" not in p.parts}
    assert found <= listed, f"pyproject.toml's packages leave out {sorted(found - listed)}"


# A library "not installed": a finder ahead of every other that says there is no such module,
# as Python does for one that is absent.
ABSENT = """
import sys
class _Absent:
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in {blocked!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
sys.meta_path.insert(0, _Absent())
"""


def run_without(blocked: set[str], code: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """`code` in a fresh interpreter where the `blocked` top-level packages cannot be imported."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    return subprocess.run([sys.executable, "-c", ABSENT.format(blocked=sorted(blocked)) + code], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=300)


def test_the_blocker_blocks():
    done = run_without({"json"}, "import json")
    assert done.returncode == 1 and "ModuleNotFoundError: No module named 'json'" in done.stderr


@pytest.mark.slow  # fresh interpreters, each importing dexgroup and numpy
def test_the_certificate_s_local_analysis_needs_no_scipy():
    done = run_without({"scipy"}, """
import numpy as np
from dexgroup.certificate.higher_order import _stress
lam, least = _stress(np.array([np.diag([1.0, -1.0]), np.diag([-0.5, 1.0])]))  # the simplex's search
assert least > 0.05, least
from dexgroup.cli import main
main(["analyze", "4F-4RRR-level"])
""")
    assert done.returncode == 0, done.stderr
    assert "at the grasp: a branch point: 2 branches of dimension 2, 2" in done.stdout
    assert "scipy" not in done.stderr


def _cli(argv: list[str]) -> str:
    return f"from dexgroup.cli import main\nmain({argv!r})\n"


@pytest.mark.slow  # fresh interpreters, each importing dexgroup and numpy
def test_pip_install_without_extras_analyses_and_imports_urdf(tmp_path):
    urdf = REPO / "tests" / "models" / "real" / "robel_dclaw.urdf"
    done = run_without({"mujoco", "matplotlib", "scipy"}, _cli(["analyze", "2F-2RR"]), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "displacement set of the object: {G(y)}·{R(C1, line(C1,C2))} (dim 4; proved; near the grasp)" in done.stdout
    done = run_without({"mujoco", "matplotlib", "scipy"}, _cli(["import", str(urdf), "-o", "d.hand"]), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "d.hand").exists()


@pytest.mark.slow  # fresh interpreters, each importing dexgroup and numpy
def test_an_mjcf_model_without_mujoco_says_which_extra_to_install(tmp_path):
    model = REPO / "tests" / "models" / "tendon_2f.xml"
    for argv in (["import", str(model)], ["draw", str(model), "-o", "t.svg"], ["report", str(model), "-o", "t.html"]):
        done = run_without({"mujoco"}, _cli(argv), cwd=tmp_path)
        assert done.returncode == 2, (argv, done.stdout, done.stderr)
        assert done.stderr.strip() == (f"{model}: error[missing-extra]: reading MJCF needs mujoco, which is not "
                                       "installed: pip install 'dexgroup[mjcf]'"), argv
        assert "Traceback" not in done.stderr


@pytest.mark.slow  # fresh interpreters, each importing dexgroup and numpy
def test_drawing_without_matplotlib_says_which_extra_to_install(tmp_path):
    for argv, out in ((["draw", "2F-2RR", "-o", "h.svg"], "h.svg"),
                      (["schemes", "3F-2UR1RR", "--size", "all", "--plot", "s.svg"], "s.svg")):
        done = run_without({"matplotlib"}, _cli(argv), cwd=tmp_path)
        assert done.returncode == 2, (argv, done.stdout, done.stderr)
        assert "needs matplotlib, which is not installed: pip install 'dexgroup[draw]'" in done.stderr, argv
        assert "Traceback" not in done.stderr and not (tmp_path / out).exists()
    done = run_without({"matplotlib"}, """
import dexgroup
from dexgroup.errors import DexgroupError
try:
    dexgroup.analyze(dexgroup.load("2F-2RR")).draw().figure()
except DexgroupError as err:
    print(err.label, err.message)
""")
    assert done.stdout.startswith("missing-extra ") and "pip install 'dexgroup[draw]'" in done.stdout, done.stderr
