"""The LaTeX derivation: a document that compiles without overfull boxes (read from pdflatex's
log), in the paper's typography, and that prints every name as written (read back with
pdftotext). CI installs pdflatex and pdftotext (.ci/run)."""

import re
import shutil
import unicodedata
import subprocess
from pathlib import Path

import pytest

from dexgroup import api
from dexgroup.api import analyze
from dexgroup.present.printers import LatexPrinter
from dexgroup.present import printers
from dexgroup.present.proof import latex
from dexgroup.algebra.latex import tex_name
from dexgroup.language.expressions import parse_term
from support import CATALOG, PAPER_HANDS, catalog_hand

needs_pdflatex = pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed (.ci/run installs it)")
needs_pdftotext = pytest.mark.skipif(shutil.which("pdftotext") is None, reason="pdftotext is not installed (.ci/run installs it)")


def compile_tex(tex: str, where: Path) -> str:
    """Compile with pdflatex, twice (the cross-references and citations); return the second log.
    Fails the test on an error or an undefined reference."""
    (where / "d.tex").write_text(tex, encoding="utf-8")
    for _ in range(2):
        r = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "d.tex"],
                           cwd=where, capture_output=True, timeout=120)
        assert r.returncode == 0, r.stdout[-2000:].decode("utf-8", "replace")
    assert (where / "d.pdf").stat().st_size > 1000
    log = (where / "d.log").read_text(encoding="utf-8", errors="replace")
    assert "undefined" not in log and "Missing character" not in log, log[-2000:]
    return log


def printed(where: Path) -> str:
    r = subprocess.run(["pdftotext", "-layout", "d.pdf", "-"], cwd=where, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout


@needs_pdflatex
@pytest.mark.parametrize("certificate", [False, True])
@pytest.mark.parametrize("name", CATALOG)
def test_catalog_compiles_without_overfull_boxes(name, certificate, tmp_path):
    """The document `analyze --format latex` writes (with the certificate's lines: slow)."""
    log = compile_tex(analyze(catalog_hand(name), certificate=certificate).latex(), tmp_path)
    assert "Overfull" not in log, re.findall(r"Overfull.*", log)


def test_long_products_break_over_lines():
    """A product longer than a line is cut between factors, the operator leading the next row."""
    t = parse_term("·".join(f"{{R(A{k}, u{k})}}" for k in range(1, 9)))
    rows = LatexPrinter().rows("&= ", LatexPrinter().pieces(t), 50)
    assert len(rows) >= 2 and all(r.startswith(r"&\quad {} \cdot") for r in rows[1:])
    assert "".join(rows).count(r"\mathbf{R}") == 8


def test_typography():
    a = analyze(catalog_hand("2F-2RR"), certificate=False)
    tex = a.latex()
    eqs = tex[tex.index(r"\begin{align}"):tex.index(r"\end{align}")]
    # names with digits subscripted; directions bold, the line through two points a hat; subgroups bold
    assert r"\{\mathbf{R}(A_{1}, \boldsymbol{u_{1}})\}" in eqs
    assert r"\{\mathbf{G}(\boldsymbol{y})\} \cdot \{\mathbf{R}(C_{1}, \widehat{C_{1}C_{2}})\}" in eqs
    assert "A1" not in eqs and "line" not in eqs
    # a product inside an intersection in parentheses
    assert r"(\{\mathbf{G}(\boldsymbol{y})\} \cdot \{\mathbf{S}(C_{1})\}) \cap (" in eqs
    # finger labels upright
    assert r"\mathcal{S}_{\text{1}} &=" in eqs and r"\mathcal{P}_{\text{1}} &=" in eqs
    # every step the proof's justifications cite, the contact steps included, is tagged and labelled
    items = re.findall(r"\\item\[\\eqref\{eq:(\d+)\}\]", tex)
    assert items == [str(s.number) for s in a.derivation.steps]
    assert re.findall(r"\\tag\{(\d+)\}\\label\{eq:\d+\}", eqs) == items
    assert r"&\text{contact } C_{1} \colon \{\mathbf{S}(C_{1})\} \tag{1}" in eqs
    # a step cites the lemma it applies; the names in its assumptions in math too; JSON keeps their text
    just = tex[tex.index(r"\item[\eqref{eq:11}]"):].split("\n")[0]
    assert (r"by Lemma~\ref{lem:int-GS-GS} (the paper's eq. (7)~\cite{rojas2016}) applied to \eqref{eq:6}, "
            r"\eqref{eq:10}") in just
    assert r"$C_{1}$ $\neq$ $C_{2}$; $\widehat{C_{1}C_{2}}$ $\nparallel$ $\boldsymbol{y}$" in just
    assert a.to_json()["steps"][10]["assumptions"] == ["C1 ≠ C2", "line(C1,C2) ∦ y"]
    # the result in the theorem, near the grasp (gen-G-3R is local)
    thm = tex[tex.index(r"\begin{theorem}"):tex.index(r"\end{theorem}")]
    assert r"\{\mathbf{G}(\boldsymbol{y})\} \cdot \{\mathbf{R}(C_{1}, \widehat{C_{1}C_{2}})\}" in thm
    assert "near the grasp" in thm


def test_names_in_math():
    assert tex_name("u1") == "u_{1}" and tex_name("C12") == "C_{12}" and tex_name("y") == "y"
    assert tex_name("palm2") == r"\mathit{palm}_{2}" and tex_name("a_b") == r"\mathit{a\_b}"
    assert tex_name("ω1") == r"\omega_{1}"


NASTY = r"a$b^c_d%e&f#g~h{i}j\k<l>m|n'o`p--q"


@needs_pdflatex
@needs_pdftotext
def test_every_name_prints_as_written(tmp_path):
    """A hand name with TeX's special characters compiles and prints literally."""
    src = (Path(catalog_hand("2F-2RR").path).read_text(encoding="utf-8")
           .replace('hand "2F-2RR"', 'hand "' + NASTY + '"'))
    (tmp_path / "h.hand").write_text(src, encoding="utf-8")
    hand = api.load(str(tmp_path / "h.hand"))
    assert hand.name == NASTY
    compile_tex(latex(analyze(hand, certificate=False)), tmp_path)
    assert NASTY in printed(tmp_path)


@needs_pdflatex
def test_document_takes_extra_preamble_and_body(tmp_path):
    """The place another module (figures) adds its packages and blocks."""
    a = analyze(catalog_hand("2F-2RR"), certificate=False)
    tex = latex(a, preamble=[r"\usepackage{graphicx}"], body=[r"\paragraph{Extra.} \rotatebox{90}{turned}"])
    assert tex.index(r"\usepackage{graphicx}") < tex.index(r"\begin{document}") < tex.index(r"\paragraph{Extra.}")
    assert tex.index(r"\paragraph{Extra.}") < tex.index(r"\end{document}")
    compile_tex(tex, tmp_path)


@needs_pdflatex
def test_outer_bound_compiles(tmp_path):
    from test_coupling import coupled

    log = compile_tex(analyze(coupled("couple B1 = 1 * A1"), certificate=False).latex(), tmp_path)
    assert "Overfull" not in log


@needs_pdflatex
@needs_pdftotext
def test_unicode_names_compile_and_print(tmp_path):
    """Names in any script's letters: Greek in math, accented Latin letters by their accents."""
    src = (Path(catalog_hand("2F-2RR").path).read_text(encoding="utf-8")
           .replace('hand "2F-2RR"', 'hand "Hand ω-Á"').replace("A1", "Á1").replace("u1", "ω1"))
    (tmp_path / "h.hand").write_text(src, encoding="utf-8")
    tex = latex(analyze(api.load(str(tmp_path / "h.hand")), certificate=False))
    assert r"\mathbf{R}(\textit{\'{A}}_{1}, \boldsymbol{\omega_{1}})" in tex
    assert "Overfull" not in compile_tex(tex, tmp_path)
    out = unicodedata.normalize("NFC", printed(tmp_path))
    assert "Hand ω-Á" in out and "{R(Á1 , ω1 )}" in out


@needs_pdflatex
@needs_pdftotext
@pytest.mark.slow  # two pdflatex runs a hand, with the certificate
@pytest.mark.parametrize("name", [*PAPER_HANDS, "allegro_hand_right.urdf"])
def test_the_proof_document_of_the_paper_s_hands(name, tmp_path):
    """A proof appendix: a Lemma per rule used, with its proof and citations, the Theorem with its
    proof step by step, the certificate apart from it, the references; compiled twice, no overfull
    box, no path of the machine (an imported hand's long names included)."""
    if name.endswith(".urdf"):
        from dexgroup.models.importer import import_model

        hand = import_model(Path(__file__).parent / "models" / "real" / name).hand
    else:
        hand = catalog_hand(name)
    a = analyze(hand)
    log = compile_tex(a.latex(), tmp_path)
    assert "Overfull" not in log, re.findall(r"Overfull.*", log)
    out = unicodedata.normalize("NFC", printed(tmp_path))
    used = list(printers.rules_used(a))
    assert used and all(f"Lemma {k}" in out for k in range(1, len(used) + 1))
    assert all(r.id in out for r in used)
    assert out.count("Proof.") == 1 + sum(bool(r.proof) for r in used)  # the lemmas' and the theorem's
    assert "Theorem 1." in out and "by Lemma" in out
    assert out.index("Theorem 1.") < out.index("Numeric certificate") < out.index("References")
    assert "(numeric)" not in out[:out.index("Numeric certificate")]  # the evidence stays in its section
    assert "Hervé" in out and "Rojas" in out
    if name == "2F-2RR.hand":  # the paper's equation numbers beside the steps
        assert re.search(r"by Lemma 3 \(the paper.s eq. \(7\) \[2\]\)", out.replace("\n", " ")), out
    for machine in ("/tmp", "/work", "/home", str(Path.cwd()), str(tmp_path)):
        assert machine not in out.replace("\n", "")


def test_a_rule_without_a_proof_is_marked_verified_numerically_only():
    from dexgroup.present.proof import lemma
    from dexgroup.rulebook.files import parse_rules

    text = ('rule my-T "a translation in T3" {\n    family absorption\n    match  T3 · T(u)\n    gives  T3\n'
            '    cite   herve1978 "§2"\n}\n')
    [r] = parse_rules(text, "mine.rules")
    tex = lemma(r)
    assert r"\emph{Verified numerically only}, not proved" in tex and r"\begin{proof}" not in tex
    assert r"\cite[\S{}2]{herve1978}" in tex and "near the identity (as germs)" in tex  # local, the default
    [r] = parse_rules(text.replace('"§2"', '"§2"\n    scope  global\n    proof  "`T3` is a group."'), "mine.rules")
    tex = lemma(r)
    assert r"\begin{proof}" in tex and r"$\mathbf{T}_3$ is a group." in tex and "as sets" in tex
