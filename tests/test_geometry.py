"""The geometry knowledge base (engine/geometry.py): what the relations imply."""

from __future__ import annotations

import pytest

import dexgroup
from dexgroup.errors import Note
from dexgroup.algebra.geometry import Contradiction, Geometry
from dexgroup.hand.model import DirectionName, Line
from dexgroup.language.validate import geometry
from support import catalog_hand


def d(text: str):
    """`u1` or `line(P,Q)` as a Direction."""
    if text.startswith("line("):
        p, q = text[5:-1].split(",")
        return Line(p=p.strip(), q=q.strip())
    return DirectionName(name=text)


def base(*facts: str) -> Geometry:
    """A knowledge base from facts written `a ∥ b` or `a ⊥ b`, each its own reason."""
    g = Geometry.palm()
    for fact in facts:
        a, op, b = fact.split()
        why = frozenset({Note(fact)})
        (g.add_parallel if op == "∥" else g.add_perpendicular)(d(a), d(b), why)
    return g


def names(classes) -> list[list[str]]:
    return [[str(t) for t in c] for c in classes]


def test_palm_frame():
    g = Geometry.palm()
    assert names(g.classes()) == [["x"], ["y"], ["z"]]
    assert all(g.perpendicular(d(a), d(b)) for a, b in [("x", "y"), ("y", "z"), ("z", "x")])
    assert not g.parallel(d("x"), d("y"))


def test_parallel_classes():
    # u ∥ v, v ∥ w, p ∥ q: two classes besides the palm's; u ∥ w by transitivity.
    g = base("u ∥ v", "p ∥ q", "v ∥ w")
    assert names(g.classes()) == [["x"], ["y"], ["z"], ["u", "v", "w"], ["p", "q"]]
    assert g.parallel(d("w"), d("u"))
    assert not g.parallel(d("u"), d("p"))
    assert g.explain_parallel(d("u").key, d("w").key) == {Note("u ∥ v"), Note("v ∥ w")}


@pytest.mark.parametrize(
    "facts, a, b",
    [
        # u ⊥ v, v ∥ w ⇒ u ⊥ w
        pytest.param(["u ⊥ v", "v ∥ w"], "u", "w", id="one-side"),
        # the parallel may come first
        pytest.param(["v ∥ w", "u ⊥ v"], "w", "u", id="parallel-first"),
        # u ∥ p, u ⊥ v, v ∥ w ⇒ p ⊥ w: through parallels on both sides
        pytest.param(["u ∥ p", "u ⊥ v", "v ∥ w"], "p", "w", id="both-sides"),
        # u ∥ y ⇒ u ⊥ x and u ⊥ z (the palm frame)
        pytest.param(["u ∥ y"], "u", "z", id="through-the-palm"),
    ],
)
def test_perpendicularity_through_parallels(facts, a, b):
    g = base(*facts)
    assert g.perpendicular(d(a), d(b)) and g.perpendicular(d(b), d(a))


def test_perpendicularity_is_not_invented():
    g = base("u ⊥ v", "w ∥ p")
    assert not g.perpendicular(d("u"), d("w"))
    assert not g.perpendicular(d("u"), d("u"))


@pytest.mark.parametrize(
    "facts, a, b",
    [
        # u ⊥ x, u ⊥ y ⇒ u ∥ x × y ∥ z
        pytest.param(["u ⊥ x", "u ⊥ y"], "u", "z", id="u-parallel-z"),
        # the same through a parallel: w ∥ u, w ⊥ y
        pytest.param(["u ⊥ x", "w ⊥ y", "u ∥ w"], "u", "z", id="through-a-parallel"),
        # beyond the palm: a ⊥ b, and c, e both ⊥ a and ⊥ b ⇒ c ∥ e (∥ a × b)
        pytest.param(["a ⊥ b", "c ⊥ a", "c ⊥ b", "e ⊥ a", "e ⊥ b"], "c", "e", id="common-perpendiculars"),
    ],
)
def test_common_perpendiculars_are_parallel(facts, a, b):
    assert base(*facts).parallel(d(a), d(b))


@pytest.mark.parametrize(
    "facts, a, b",
    [
        # u ⊥ x alone leaves u anywhere in the y–z plane.
        pytest.param(["u ⊥ x"], "u", "z", id="one-perpendicular"),
        # c, e ⊥ a and ⊥ b, but a and b might be parallel: nothing follows.
        pytest.param(["c ⊥ a", "c ⊥ b", "e ⊥ a", "e ⊥ b"], "c", "e", id="no-perpendicular-pair"),
    ],
)
def test_no_parallel_without_reason(facts, a, b):
    assert not base(*facts).parallel(d(a), d(b))


def test_collinear_points():
    # line(P,Q) ∥ line(Q,R): P, Q, R are collinear, so line(P,R) is parallel to both.
    g = base("line(P,R) ⊥ z", "line(P,Q) ∥ line(Q,R)")
    assert g.parallel(d("line(P,R)"), d("line(Q,P)"))
    # and so inherits line(P,R)'s perpendicularity
    assert g.perpendicular(d("line(P,Q)"), d("z"))


def test_lines_without_a_shared_point_stay_apart():
    g = base("line(P,S) ⊥ z", "line(P,Q) ∥ line(R,S)")
    assert not g.parallel(d("line(P,S)"), d("line(P,Q)"))


@pytest.mark.parametrize(
    "facts, representative",
    [
        # a palm direction wins even when declared after the others
        pytest.param(["u ∥ v", "v ∥ y"], {"u": "y", "v": "y", "y": "y"}, id="palm"),
        # else the name that sorts first, whatever the order of declaration, so that a
        # derivation does not depend on the order of the fingers
        pytest.param(["v ∥ u", "u ∥ w"], {"u": "u", "v": "u", "w": "u"}, id="first-named"),
        # in natural order: u2 before u10
        pytest.param(["u10 ∥ u2"], {"u10": "u2", "u2": "u2"}, id="natural-order"),
        # a named direction before a derived one, even one declared first
        pytest.param(["line(P,Q) ∥ u"], {"line(P,Q)": "u"}, id="named-over-line"),
        # a class of lines only: its first line
        pytest.param(["line(P,Q) ∥ line(R,S)"], {"line(R,S)": "line(P, Q)"}, id="only-lines"),
        # a direction the base has never seen is its own representative
        pytest.param([], {"q": "q"}, id="unknown"),
    ],
)
def test_representative(facts, representative):
    g = base(*facts)
    assert {k: str(g.representative(d(k))) for k in representative} == representative


@pytest.mark.parametrize(
    "facts, reasons",
    [
        pytest.param(["u ∥ v", "u ⊥ v"], {"u ∥ v", "u ⊥ v"}, id="direct"),
        pytest.param(["u ∥ v", "v ∥ w", "w ⊥ u"], {"u ∥ v", "v ∥ w", "w ⊥ u"}, id="through-parallels"),
        # u ∥ z by the closure (u ⊥ x, w ⊥ y, u ∥ w), then u ⊥ z: every fact is a reason.
        pytest.param(["u ⊥ x", "w ⊥ y", "u ∥ w", "u ⊥ z"], {"u ⊥ x", "w ⊥ y", "u ∥ w", "u ⊥ z"},
                     id="through-the-closure"),
        pytest.param(["u ∥ x", "u ∥ y"], {"u ∥ x", "u ∥ y"}, id="palm"),
    ],
)
def test_contradictions_name_their_reasons(facts, reasons):
    with pytest.raises(Contradiction) as info:
        base(*facts)
    assert reasons <= {n.message for n in info.value.reasons}


@pytest.mark.parametrize(
    "name, parallel, perpendicular, unrelated",
    [
        # 3F-2UR1RR: u3 ∥ v3 ∥ x, so u3 ⊥ y and ⊥ z; u1 ⊥ z and u1 ∥ v1, so v1 ⊥ z.
        pytest.param("3F-2UR1RR", [("u3", "x"), ("v3", "x"), ("u1", "v1")], [("u3", "z"), ("v1", "z")],
                     [("u1", "u2"), ("u1", "x")], id="3F-2UR1RR"),
        # 4F-4RRR: u1 ∥ w3, u2 ∥ v4 and u1 ⊥ u2 carry over to their classes.
        pytest.param("4F-4RRR", [("u1", "w3"), ("u2", "v4")], [("w3", "v4"), ("w1", "z")],
                     [("u1", "x")], id="4F-4RRR"),
        # D'Claw: the flexion axes b, d are parallel and perpendicular to the abduction axis a,
        # but not to the palm normal z (that holds only in the home pose).
        pytest.param("3F-3RRR-dclaw", [("b2", "d2")], [("a2", "z"), ("d2", "a2")], [("b2", "z"), ("a1", "a2")],
                     id="dclaw"),
        # the planar hand: every joint axis is parallel to z
        pytest.param("3F-3RR-planar", [("u1", "z"), ("v3", "u2")], [("v2", "x")], [], id="planar"),
    ],
)
def test_catalog_geometry(name, parallel, perpendicular, unrelated):
    g = geometry(catalog_hand(name))
    assert all(g.parallel(d(a), d(b)) for a, b in parallel)
    assert all(g.perpendicular(d(a), d(b)) for a, b in perpendicular)
    assert not any(g.parallel(d(a), d(b)) or g.perpendicular(d(a), d(b)) for a, b in unrelated)


def test_hand_geometry_uses_the_relations_of_the_file():
    hand = dexgroup.parse_text(
        'hand "h" { finger 1 { revolute A1 along u  revolute B1 along w  contact C1 pcwf }'
        " perpendicular u x  perpendicular w y  parallel u w }"
    )
    g = geometry(hand)
    assert g.parallel(d("u"), d("z")) and str(g.representative(d("w"))) == "z"
