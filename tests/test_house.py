"""The shape of engine/ that the architecture promises: a few modules at its top, the rest in
subpackages, and no module a newcomer has to read for more than 500 lines."""

from __future__ import annotations

from pathlib import Path

ENGINE = Path(__file__).resolve().parents[1] / "engine"


def test_no_module_of_the_engine_is_over_500_lines():
    long = {str(p.relative_to(ENGINE)): n for p in ENGINE.rglob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > 500}
    assert long == {}, f"split these modules: {long}"


def test_at_most_six_modules_at_the_top_and_the_rest_in_subpackages():
    top = sorted(p.name for p in ENGINE.glob("*.py") if p.name != "__init__.py")
    packages = [p for p in ENGINE.iterdir() if (p / "__init__.py").exists()]
    assert len(top) <= 6, top
    assert len(packages) >= 6
