"""The rule engine on the catalog hands.

Expected results come from the reasoning of the docs' Mathematics page (point invariants:
G(u)·S(N) = {g : u·(g(N) − N) = 0}), checked by the certificate here too.
"""

import os
import re
from pathlib import Path

import pytest

from dexgroup.api import analyze
from dexgroup.certificate.steps import certify_derivation
from dexgroup.derivation.engine import derive
from dexgroup.rulebook.files import default_rules
from dexgroup.algebra.terms import Meet
from dexgroup.language.expressions import parse_term

from support import CATALOG, catalog_hand

GOLDEN = Path(__file__).parent / "golden"
PSEUDO_RULES = {"contact", "serial", "relations", "unreduced"}
_ANALYSES = {}


def _analysis(name: str):
    """The analysis of a catalog hand, with its certificate, made once for the tests here that
    read it (none changes it): the proved results, the final dimension, the golden text."""
    name = name.removesuffix(".hand")
    if name not in _ANALYSES:
        _ANALYSES[name] = analyze(catalog_hand(name))
    return _ANALYSES[name]


@pytest.mark.parametrize(
    "name, expected, dim",
    [
        # y·(g(C1) − C1) = 0 = y·(g(C2) − C2): G(y) keeps both levels, and the rotation about
        # the line C1C2 fixes both points; 3 + 1 = 4.
        pytest.param("2F-2RR", "{G(y)}·{R(C1, line(C1,C2))}", 4, id="2F-2RR"),
        # Fingers 1 and 2 generate D; the thumb keeps x·(g(C3) − C3) = 0: G(x)·S(C3),
        # where R(C3, x) ⊂ G(x) leaves two rotations of S(C3) to write: 3 + 2 = 5.
        pytest.param("3F-2UR1RR", "{G(x)}·{S2(C3)}", 5, id="3F-2UR1RR"),
        # Three points kept at their z-levels: the planar gliding G(z).
        pytest.param("3F-3RR-planar", "{G(z)}", 3, id="planar"),
        # Both contacts may only slide along x, which is line(C1, C2): slide and spin about it.
        pytest.param("2F-2P-gripper", "{C(C1, x)}", 2, id="gripper"),
    ],
)
def test_proved_results(name, expected, dim):
    a = _analysis(name)
    assert a.status == "proved"
    assert a.result == parse_term(expected)
    assert a.dim == dim == a.certificate.finite_dim


def test_general_4f_is_left_unreduced_not_guessed():
    """No rule reduces G(u1)·R(C1, line(C1,C3)) ∩ G(u2)·R(C2, line(C2,C4)); the engine keeps it,
    with the certificate's dimension, and never prints the paper's eq. (20)."""
    a = _analysis("4F-4RRR")
    assert a.derivation.status == "unresolved" and isinstance(a.result, Meet)
    assert a.dim == 2 and a.dims[a.derivation.steps[-1].number][1].startswith("numeric")
    assert a.result != parse_term("{T(z)}·{R(C1, line(C1,C2))}")
    # the identification search names nothing (the set is no subgroup: its rotation axis drifts)
    assert a.status == "unnamed" and a.to_json()["displacement"]["status"] == "unnamed"


def test_contacts_at_one_level_give_the_papers_p1_star():
    """With line(C1, C3) ∥ u2 the two-finger intersection is G(u1)·R(C1, u2) (eq. (21))."""
    d = derive(catalog_hand("4F-4RRR-level"))
    assert parse_term("{G(u1)}·{R(C1, u2)}") in [s.rhs for s in d.steps]


@pytest.mark.parametrize("name", CATALOG)
def test_every_step_is_justified(name):
    d = derive(catalog_hand(name))
    ids = {r.id for r in default_rules()} | set(d.facts)  # the rule files' and the lattice's
    for s in d.steps:
        assert s.rule in ids | PSEUDO_RULES, s
        assert all(p < s.number for p in s.premises)


@pytest.mark.parametrize("name", CATALOG)
def test_final_dimension_agrees_with_the_certificate(name):
    a = _analysis(name)
    assert a.dim == a.certificate.finite_dim, a.text()


# Each step's two sides at the witness: seconds to minutes per hand (the quick loop skips those).
QUICK_STEPS = {"2F-1CR1HR.hand", "2F-2P-gripper.hand", "2F-2RR.hand", "3F-2RRR1RR-soft.hand"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=() if n in QUICK_STEPS else pytest.mark.slow) for n in CATALOG])
def test_no_step_fails_its_certificate(name):
    verdicts = certify_derivation(derive(catalog_hand(name)))
    assert set(verdicts.values()) == {"holds"}, verdicts


@pytest.mark.parametrize("name", ["2F-2RR", "3F-2UR1RR", "4F-4RRR", "3F-3RR-planar"])
def test_result_does_not_depend_on_the_order_of_fingers(name):
    h = catalog_hand(name)
    flipped = h.model_copy(update={"fingers": tuple(reversed(h.fingers))})
    rotated = h.model_copy(update={"fingers": h.fingers[1:] + h.fingers[:1]})
    assert derive(flipped).result == derive(h).result == derive(rotated).result


def test_derivation_is_deterministic():
    h = catalog_hand("3F-2UR1RR")
    assert derive(h).steps == derive(h).steps


# What the witness decides, which a change of the witness (or of how it is solved) moves: the
# coordinates, pitches and directions of a line that says "at the witness", and the drift's
# finite motion (its size, the seed where it is smallest, the angle). The golden comparison
# masks them; test_identify checks them as properties (the picture's screws lie in the tangent
# space, span it and read back their twists; the moved picture is another space; the drift's
# angle is far above its tolerance).
AT_THE_WITNESS = (
    (re.compile(r"-?\d+\.\d+(?=[^\n]*at the witness)"), "#"),
    (re.compile(r"size \d+\.\d+, seed \d+"), "size #, seed #"),
    (re.compile(r"turns by \S+ rad"), "turns by # rad"),
)


def masked(text: str) -> str:
    for pattern, placeholder in AT_THE_WITNESS:
        text = pattern.sub(placeholder, text)
    return text


def test_the_golden_mask_hides_the_witness_numbers_only():
    line = ("screw of pitch 0.5308 about the axis through (1.043, -0.525, -0.167) along (0.104, 0.482, -0.870) "
            "at the witness\n{H(A2, z, 0.004)} (dim 2)\nnot a subgroup: at a finite motion of the hand (size 0.03, "
            "seed 1), its tangent space moved back to the identity turns by 0.066 rad from the tangent space")
    assert masked(line) == ("screw of pitch # about the axis through (#, #, #) along (#, #, #) at the witness\n"
                            "{H(A2, z, 0.004)} (dim 2)\nnot a subgroup: at a finite motion of the hand (size #, seed #), "
                            "its tangent space moved back to the identity turns by # rad from the tangent space")
    assert masked(line.replace("screw of pitch", "rotation of pitch")) != masked(line)
    assert masked(line.replace("0.004", "0.005")) != masked(line)
    assert masked(line.replace("(dim 2)", "(dim 3)")) != masked(line)


@pytest.mark.parametrize("name", CATALOG)
def test_golden_text(name):
    """The text derivation of each catalog hand, reviewed against the certificate, but for the
    numbers the witness decides (`AT_THE_WITNESS`): the files keep them, for the reader, and
    the comparison masks them. DEXGROUP_UPDATE_GOLDEN=1 rewrites the files; review the diff
    before committing."""
    text = _analysis(name).text().replace(str(Path(catalog_hand(name).path).parent) + "/", "") + "\n"
    path = GOLDEN / (Path(name).stem + ".txt")
    if os.environ.get("DEXGROUP_UPDATE_GOLDEN"):
        path.write_text(text, encoding="utf-8")
    assert masked(path.read_text(encoding="utf-8")) == masked(text)


def test_outputs():
    a = _analysis("2F-2RR")
    j = a.to_json()
    assert j["displacement"] == {"expression": "{G(y)}·{R(C1, line(C1,C2))}", "dim": 4, "status": "proved",
                                 "scope": "local"}
    assert j["mobility"]["M"] == 4 and j["mobility"]["object"] == 4
    assert [s["rule"] for s in j["steps"]][-1] == "int-GS-GS"
    assert "| (11) | P1 |" in a._repr_markdown_()
    assert "{G(y)}*{R(C1, line(C1,C2))}" in a.text(ascii=True)
    assert all(ord(ch) < 128 for ch in a.text(ascii=True))
    tex = a.latex()
    assert tex.startswith(r"\documentclass") and r"\mathbf{G}(\boldsymbol{y})" in tex and tex.rstrip().endswith(r"\end{document}")


def test_a_rewrite_inside_a_product_is_certified_by_its_window():
    """Step certificates compare a product rewrite's window (the factors the rule replaced),
    which holds the same statement; `local()` gives it only where the step's rhs is exactly
    its lhs with the window replaced."""
    from dataclasses import replace

    d = derive(catalog_hand("2F-2RR"))
    rewrites = [s for s in d.steps if s.window is not None]
    assert rewrites and all(s.local() == (s.window, s.replaced) for s in rewrites)
    assert all(s.local() is None for s in d.steps if s.label.startswith("P") and s.window is None)
    s = rewrites[0]
    assert replace(s, rhs=s.lhs).local() is None  # a result that is not the replacement


@pytest.mark.parametrize("name", CATALOG)
def test_derived_dim_is_the_analysis_dim(name):
    """`schemes` prints the object's dimension by `derived_dim`, which skips the other steps'
    dimensions and the `actuate` lines: it must be the analysis's own figure."""
    from dexgroup.analysis.pipeline import derived_dim

    hand = catalog_hand(name)
    assert derived_dim(hand) == analyze(hand, certificate=False).dim


@pytest.mark.parametrize("name", CATALOG)
def test_a_line_takes_the_dimension_of_a_line_the_derivation_equates_it_with(name):
    """Without the certificate, a line whose dimension the symbols do not give takes that of a line
    of its class (`as (k)`, which the derivation states equal to it); the numbers, which measure
    every such line at the witness, give each the same dimension."""
    from dexgroup.certificate.dims import numeric_dim
    from dexgroup.derivation.dims import step_dims
    from dexgroup.derivation.engine import Engine

    hand = catalog_hand(name)
    engine = Engine(hand, default_rules())
    d = engine.derive(frozenset())
    measure = lambda t: numeric_dim(t, hand, engine)
    symbolic, measured = (step_dims(d, engine, measure, evidence=e) for e in (False, True))
    assert {n: dim for n, (dim, _) in symbolic.items()} == {n: dim for n, (dim, _) in measured.items()}
    for n, (_, how) in symbolic.items():
        if how.startswith("as "):
            twin = int(how[4:-1])
            assert measured[n][1].startswith("numeric") and not symbolic[twin][1].startswith(("as ", "numeric"))
    if name == "2F-2RR.hand":  # the finger's three lines before gen-G-3R, as (6): dim G(y)·S(C1) = 3 + 3 − 1
        assert [symbolic[n] for n in (3, 4, 5)] == [(5, "as (6)")] * 3
