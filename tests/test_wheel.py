"""The wheel ships grammar, rules and catalogs, and works installed, away from the source tree."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(*args, cwd=None, timeout=600) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    run = subprocess.run([str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert run.returncode == 0, f"{args}\n{run.stdout}\n{run.stderr}"
    return run


@pytest.mark.slow
def test_wheel_installs_and_checks_a_catalog_hand(tmp_path):
    dist, venv, elsewhere = tmp_path / "dist", tmp_path / "venv", tmp_path / "elsewhere"
    elsewhere.mkdir()
    _run(sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", dist, ROOT)
    (wheel,) = dist.glob("dexgroup-*.whl")

    # The data folders are inside the package, every file of them.
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {
        f"dexgroup/{p.relative_to(ROOT).as_posix()}"
        for folder in ("grammar", "rules", "catalogs")
        for p in (ROOT / folder).rglob("*")
        if p.suffix in (".lark", ".json", ".rules", ".toml", ".hand", ".py") and "__pycache__" not in p.parts
    }
    assert {"dexgroup/grammar/hand.lark", "dexgroup/grammar/hand.lark.json", "dexgroup/rules/__init__.py", "dexgroup/catalogs/contacts.toml",
            "dexgroup/catalogs/joints.toml", "dexgroup/catalogs/hands/2F-2RR.hand"} <= shipped
    assert shipped <= names

    _run(sys.executable, "-m", "venv", venv)
    python, dexgroup = venv / "bin" / "python", venv / "bin" / "dexgroup"
    _run(python, "-m", "pip", "install", "-q", wheel)

    # Find the hand through the installed package, from a folder outside the source tree.
    where = _run(
        python, "-c",
        "from importlib import resources; import dexgroup;"
        " print(resources.files('dexgroup.catalogs.hands') / '2F-2RR.hand'); print(dexgroup.__file__)",
        cwd=elsewhere,
    ).stdout.split()
    hand, package = map(Path, where)
    for path in (hand, package):
        assert path.is_file() and venv in path.parents and ROOT not in path.parents

    out = _run(dexgroup, "check", hand, cwd=elsewhere).stdout
    assert out.startswith('hand "2F-2RR"') and "2 fingers, ok" in out
    assert "L = 6, J = 6, F = 10, λ = 1, M = 4" in out  # the paper's values, as in test_mobility
    data = json.loads(_run(dexgroup, "check", hand, "--format", "json", cwd=elsewhere).stdout)
    assert data["mobility"] == {"L": 6, "J": 6, "F": 10, "loops": 1, "M": 4}
