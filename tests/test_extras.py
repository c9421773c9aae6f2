"""The install: a plain `pip install .` ships every code subpackage of engine/ (the wheel's
package list is written out in pyproject.toml, so a new subpackage must be added there)."""

from __future__ import annotations

import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def test_every_subpackage_of_engine_is_in_the_wheel_s_package_list():
    config = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]
    listed = set(config["packages"])
    found = {"dexgroup" + "".join(f".{part}" for part in p.parent.relative_to(REPO / "engine").parts)
             for p in (REPO / "engine").rglob("__init__.py") if "__pycache__" not in p.parts}
    assert found <= listed, f"pyproject.toml's packages leave out {sorted(found - listed)}"
