"""Printers by dispatch: one per format, the same content in each, the rules used, statuses."""

from dataclasses import dataclass

import pytest

from dexgroup.api import analyze
from dexgroup.present.printers import STATUS, LatexPrinter, MarkdownPrinter, TextPrinter, UnicodePrinter, rules_used
from dexgroup.algebra.terms import Code
from dexgroup.algebra.terms import Dir, LineDir, Phrase, Product, Sub
from dexgroup.language.expressions import parse_term
from dexgroup.present.proof import ProofPrinter
from dexgroup.rulebook.bibliography import refs_of
from support import CATALOG, catalog_hand


@pytest.fixture(scope="module")
def analyses():
    return {name: analyze(catalog_hand(name), certificate=False) for name in CATALOG}


FORMATS = {
    "text": (UnicodePrinter(), lambda a: a.text()),
    "ascii": (TextPrinter(), lambda a: a.text(ascii=True)),
    "markdown": (MarkdownPrinter(), lambda a: a.markdown()),
    "latex": (ProofPrinter(), lambda a: a.latex()),
}


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("name", CATALOG)
def test_every_format_prints_the_same_content(analyses, name, fmt):
    """Each step, the result, every step-5 line and every rule used (id, title, citation)."""
    a = analyses[name]
    printer, show = FORMATS[fmt]
    out = show(a)
    for s in a.derivation.steps:
        assert f"({s.number})" in out
    if fmt == "latex":  # the theorem displays the result over rows, broken between factors
        assert all(tex in out for tex, _ in printer.pieces(a.result))
    else:
        assert printer.term(a.result) in out
    actuate = {"text": "\nactuate ", "ascii": "\nactuate ", "markdown": "\n- actuate ", "latex": "\n\\item actuate "}[fmt]
    assert out.count(actuate) == len(a.actuation) == len(a.hand.actuations)
    for x in a.actuation:
        if x.dim:
            assert printer.term(x.result) in out
        for axis in x.actuated:
            assert printer.doprint(Code(axis)) in out
    for r in rules_used(a):
        if fmt == "latex":  # a lemma: its id and title, its citations as \cite
            assert printer.doprint(Code(r.id)) in out and (not hasattr(r, "lhs") or printer.doprint(r.name) in out)
            assert all(rf"{{{k}}}" in out for k, _ in refs_of(r) if k), r.id
            continue
        for piece in (Code(r.id), r.name, r.cite):
            assert printer.doprint(piece) in out, (r.id, piece)


def test_rules_used_footer():
    a = analyze(catalog_hand("2F-2RR"), certificate=False)
    assert [r.id for r in rules_used(a)] == ["ins-R-S", "gen-G-3R", "int-GS-GS"]
    footer = a.text().split("\nrules used:\n")[1].split("\n")
    assert [line.split()[0] for line in footer] == ["ins-R-S", "gen-G-3R", "int-GS-GS"]
    gen = rules_used(a)[1]
    assert footer[1] == f"  gen-G-3R   {gen.name} — {gen.cite}"
    assert a.to_json()["rules_used"][1] == {
        "id": "gen-G-3R", "title": gen.name, "cite": gen.cite, "scope": "local",
        "statement": "{R(A, u)}·{R(B, u)}·{R(C, u)} = {G(u)} (near the identity) if noncollinear(u, A, B, C)",
        "refs": [{"key": "herve1978", "locator": ""}, {"key": "rojas2016", "locator": "eq. (5)"},
                 {"key": "lee2013", "locator": ""}]}
    # a local rule makes the result local: equal near the grasp, which every format says
    assert a.to_json()["displacement"]["scope"] == "local" and "proved; near the grasp)" in a.text()
    # its actuate line is proved by global facts alone (S(C1) ∩ S(C2)): a set, not a germ
    assert a.to_json()["actuation"][0]["uncontrollable"]["scope"] == "global"
    assert "uncontrolled (dim 1, proved)\n" in a.text()
    # only rules of the rule set: the serial, relations and contact steps are not listed
    assert {s.rule for s in a.derivation.steps} - {r.id for r in rules_used(a)} == {"contact", "serial", "relations"}


def test_ascii_is_ascii(analyses):
    for a in analyses.values():
        out = a.text(ascii=True)
        assert all(ord(ch) < 128 for ch in out), [ch for ch in out if ord(ch) >= 128]


def test_step5_outcomes_are_terms(analyses):
    a = analyses["2F-2RR.hand"]
    (x,) = a.actuation
    assert x.result == parse_term("{R(C1, line(C1,C2))}") and (x.dim, x.status) == (1, "proved")
    for a in analyses.values():
        for x, j in zip(a.actuation, a.to_json(ascii=True)["actuation"]):
            assert isinstance(x.result, (Sub, Product)) or x.dim == 0
            assert j["uncontrollable"]["expression"] == TextPrinter().doprint(x.result)
            assert j["uncontrollable"]["expression"].isascii()


@dataclass(frozen=True)
class Widget:
    """A term class no printer knows."""

    name: str


class Upright(Dir):
    pass


def test_dispatch_by_class():
    t = Product((Sub("G", (Dir("y"),)), Widget("w1")))
    with pytest.raises(TypeError, match="cannot print a Widget"):
        UnicodePrinter().doprint(t)

    class WithWidget(UnicodePrinter):
        def _print_Widget(self, w):
            return f"<{self.name(w.name)}>"

    class LatexWithWidget(LatexPrinter):
        def _print_Widget(self, w):
            return rf"\langle {self.name(w.name)} \rangle"

    assert WithWidget().doprint(t) == "{G(y)}·<w1>"
    assert LatexWithWidget().doprint(t) == r"\{\mathbf{G}(y)\} \cdot \langle w_{1} \rangle"
    # a subclass prints as its base class until a printer says otherwise
    assert UnicodePrinter().doprint(Sub("T", (Upright("u2"),))) == "{T(u2)}"
    assert LatexPrinter().doprint(Phrase("along ", Dir("u2"), ": ", Code("a_b"))) == r"along $u_{2}$: \texttt{a{\char95}\allowbreak{}b}"


def test_phrases_are_text_with_terms_inside():
    """An assumption about terms reads as text, and each printer writes its terms."""
    p = Phrase(LineDir("C2", "C1"), " ∦ ", Dir("y"))
    assert p == "line(C1,C2) ∦ y" and "; ".join([p, "C1 ≠ C2"]) == "line(C1,C2) ∦ y; C1 ≠ C2"
    assert LatexPrinter().doprint(p) == r"$\mathrm{line}(C_{1}, C_{2})$ $\nparallel$ $y$"
    assert TextPrinter().doprint(p) == "line(C1,C2) not|| y"
    assert MarkdownPrinter().doprint(p) == "`line(C1,C2)` ∦ `y`"


def test_statuses_by_table(monkeypatch):
    a = analyze(catalog_hand("2F-2RR"), certificate=False)
    monkeypatch.setattr(a.derivation, "status", "surmised")  # a status no one has defined
    assert "(dim 4; surmised; near the grasp)" in a.text()  # a status without an entry prints as its name
    monkeypatch.setitem(STATUS, "surmised", "surmised by a search")
    for out in (a.text(), a.markdown(), a.latex()):
        assert "surmised by a search" in out


def test_unresolved_says_where():
    a = analyze(catalog_hand("3F-2RRR1RR-soft"), certificate=False)
    assert a.status == "unresolved" and "unresolved: no rule reduces the last intersection" in a.text()


def test_outer_bound_in_every_format():
    """Coupled joints: the serial step and the result are ⊆, in ASCII as <=, in LaTeX as \\subseteq."""
    from test_coupling import coupled

    a = analyze(coupled("couple B1 = 1 * A1"), certificate=False)
    assert "  (3) S1 ⊆ {R(A1, u1)}" in a.text()
    ascii = a.text(ascii=True)
    assert ascii.isascii() and "  (3) S1 <= {R(A1, u1)}" in ascii and "object <= {G(y)}" in ascii
    assert "| (3) | S1 | ⊆ `{R(A1, u1)}" in a.markdown()
    assert r"\mathcal{S}_{\text{1}} &\subseteq \{\mathbf{R}(A_{1}, \boldsymbol{u_{1}})\}" in a.latex()


def test_contact_derivations_end_with_their_rules():
    from dexgroup.hand.catalog import load_contacts
    from dexgroup.certificate.contacts import contact
    from dexgroup.present.contacts import text, to_json

    cited = 0
    for name in load_contacts():
        d = contact(name)
        used = [s.rule for s in d.steps if s.rule in {r.id for r in d.rules} | set(d.facts)]
        cited += bool(used)
        out = text(d).split("\n")
        if not used:
            assert "rules used:" not in out[-1]
            continue
        start = out.index("  rules used:")
        assert [line.split()[0] for line in out[start + 1:]] == list(dict.fromkeys(used))
        assert [r["id"] for r in to_json(d)["rules_used"]] == list(dict.fromkeys(used))
        assert text(d, ascii=True).isascii()
    assert cited >= len(load_contacts()) // 2
