"""The LaTeX derivation is a document that compiles (CI installs pdflatex)."""

import shutil
import subprocess

import pytest

from dexgroup.analysis import analyze
from support import catalog_hand


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed (.ci/run installs it)")
@pytest.mark.parametrize("name", ["2F-2RR", "3F-2UR1RR", "4F-4RRR-level"])
def test_latex_compiles(name, tmp_path):
    (tmp_path / "d.tex").write_text(analyze(catalog_hand(name)).latex(), encoding="utf-8")
    r = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "d.tex"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout[-2000:]
    assert (tmp_path / "d.pdf").stat().st_size > 1000
