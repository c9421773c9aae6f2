"""`analyze --format latex --figures`: the staged graphs as TikZ, in one .tex that compiles alone."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest

from dexgroup.api import analyze
from dexgroup.cli import main
from dexgroup.derivation.engine import derive
from dexgroup.derivation.stages import stages
from dexgroup.present.tikz import PREAMBLE, figures
from support import CATALOG, HANDS_DIR, catalog_hand

needs_tex = pytest.mark.skipif(shutil.which("pdflatex") is None or shutil.which("kpsewhich") is None
                               or subprocess.run(["kpsewhich", "tikz.sty"], capture_output=True).returncode != 0,
                               reason="pdflatex with TikZ is not installed (.ci/run installs it)")


def _compile(tex: str, tmp_path) -> str:
    (tmp_path / "d.tex").write_text(tex, encoding="utf-8")
    r = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", "d.tex"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stdout[-2000:]
    assert (tmp_path / "d.pdf").read_bytes()[:5] == b"%PDF-"
    return (tmp_path / "d.log").read_text(errors="replace")


@needs_tex
@pytest.mark.parametrize("name", ["2F-2RR", "3F-2UR1RR", "4F-4RRR"])
def test_latex_with_figures_compiles(capsys, tmp_path, name):
    """The document the CLI prints compiles on its own: no other file, a picture per stage."""
    main(["analyze", str(HANDS_DIR / f"{name}.hand"), "--format", "latex", "--figures", "--no-certificate"])
    tex = capsys.readouterr().out
    hand = catalog_hand(name)
    assert tex.count(r"\begin{tikzpicture}") == len(stages(hand, derive(hand)))
    assert not re.search(r"\\(input|include|includegraphics)\b", tex)
    _compile(tex, tmp_path)
    assert not [p.name for p in tmp_path.iterdir() if p.name[:2] != "d."]  # nothing else was read or made


@needs_tex
@pytest.mark.parametrize("name", CATALOG)
def test_figures_fit_the_page(tmp_path, name):
    """The figures alone add no overfull box on any catalog hand: wide pictures are scaled
    to the line, long subgroups break between factors."""
    hand = catalog_hand(name)
    body = figures(hand, derive(hand))
    log = _compile("\n".join([r"\documentclass{article}", r"\usepackage{amsmath,amssymb}", *PREAMBLE,
                              r"\begin{document}", body, r"\end{document}", ""]), tmp_path)
    assert "Overfull" not in log


def test_figures_carry_the_stages():
    """Every reduced edge's subgroup is listed under its stage, named as the derivation names it."""
    a = analyze(catalog_hand("2F-2RR"), certificate=False)
    tex = a.latex(figures=True)
    assert tex.index(r"\usepackage{tikz}") < tex.index(r"\begin{document}")
    for caption in ("(a) as written", "(b) after serial reduction",
                    r"(c) after parallel reduction $\mathcal{P}_{\text{1}} = \mathcal{S}_{\text{1}} \cap \mathcal{S}_{\text{2}}$"):
        assert caption in tex
    assert r"\item $\mathcal{P}_{\text{1}} = \{\mathbf{G}(y)\} \cdot \{\mathbf{R}(C_{1}, \mathrm{line}(C_{1}, C_{2}))\}$" in tex
    assert a.latex() == a.latex(figures=False) and "tikz" not in a.latex()
