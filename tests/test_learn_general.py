"""A learned rule holds where its source hand's geometry is generic, and only there.

The learner (dexgroup.naming.learn) generalises an identified instance to a rule and the property check
tries it at random geometry meeting its conditions. Those conditions once said only the source's
perpendicularities and a few generic facts, so a hand with another special relation among the
rule's names matched the rule, where it may be false, and was printed `proved`. Now a learned rule
states its source's special relations and adds `general(…)`: no other incidence among its names.

The case here: hand X has a spherical joint A1, a prismatic joint along z and a hard contact C1
(S(A1)·T(z)·S(C1), which fills D near the grasp for z not ⊥ line(A1, C1): rules/generation.rules,
gen-D-STS) beside a hinge finger R(A2, y)·S(C2). With the gen-D rules left out, the derivation
ends in the unreduced intersection, the certificate identifies R(A2, y)·S(C2), and the learner
proposes `R(N1, d1)·S(N2) ∩ S(N3)·T(d2)·S(N4) = R(N1, d1)·S(N2)`. Hand Y adds
`perpendicular z line(A1, C1)`. There S(A1)·T(z)·S(C1) = {g : |g(C1) − A1| ≥ |A1C1|}
(g = a·t·b fixes |g(C1) − A1| = |C1 + s·z − A1| = (|A1C1|² + s²)^½), so a small rotation about
(A2, y) that brings C1 nearer to A1 lies in the rule's right side but not in its left side: the
equality is false at Y, near the grasp, however near (the property check's own comparison, drawn
with that relation, says so too). The certificate of an analysis cannot see it: both sides have
dimension 4. The rule's old conditions let it rewrite Y to a false `proved`; `general` does not.
"""

from __future__ import annotations

import numpy as np
import pytest

import dexgroup
from dexgroup.api import analyze
from dexgroup.certificate.steps import certify_derivation
from dexgroup.rulebook.conditions import Context
from dexgroup.certificate.conditions import incidences
from dexgroup.derivation.matching import conditions_hold, hand_context
from dexgroup.certificate.rulecheck import check_rule, compare_rule, sound
from dexgroup.rulebook.ruleset import Condition
from dexgroup.rulebook.files import default_rules, parse_rules
from dexgroup.algebra.terms import Dir, LineDir, Pt
from dexgroup.certificate.witness import make_witness


def hand(relation: str = "", names=("A1", "C1", "A2", "C2", "z", "y"), extra: str = "") -> dexgroup.Hand:
    return dexgroup.loads(hand_text(relation, names, extra))


def hand_text(relation: str = "", names=("A1", "C1", "A2", "C2", "z", "y"), extra: str = "") -> str:
    a1, c1, a2, c2, u, v = names
    return f'''hand "STS" {{
    finger 1 {{
        spherical {a1}
        prismatic along {u}
        contact {c1} point-with-friction
    }}
    finger 2 {{
        revolute {a2} along {v}
        contact {c2} point-with-friction
    }}
    {relation}
    {extra}
}}
'''


X = hand()
Y = hand("perpendicular z line(A1, C1)")
# As before rules/ had gen-D-TSS, gen-D-STS, gen-D-SST: the first finger stays S(A1)·T(z)·S(C1).
BASE = tuple(r for r in default_rules() if not r.id.startswith("gen-D-"))
# What the learner wrote for X before `general`: the perpendicularity, distinct points, points off the axis.
OLD = '''rule learned-old "learned from hand STS with the old conditions" {
    family intersection
    match  R(N1, d1) · S(N2) ∩ S(N3) · T(d2) · S(N4)
    gives  R(N1, d1) · S(N2)
    when   perpendicular(d1, d2), distinct(N1, N2), distinct(N1, N3), distinct(N1, N4), distinct(N2, N3), distinct(N2, N4), distinct(N3, N4), off-axis(N2, N1, d1), off-axis(N3, N1, d1), off-axis(N4, N1, d1)
    cite   "the learner's conditions before general(…)"
}
'''


@pytest.fixture(scope="module")
def learned():
    a = analyze(X, rules=BASE)
    assert a.derivation.status == "unresolved" and a.status == "identified"
    assert str(a.identification.name) == "{R(A2, y)}·{S(C2)}"
    s = a.identification.suggestion
    assert s is not None and s.holds, s
    return s


def test_the_learned_rule_states_the_special_relation_and_general_position(learned):
    (rule,) = parse_rules(learned.text, "learned.rules")
    assert str(rule.lhs) == "{R(N1, d1)}·{S(N2)} ∩ {S(N3)}·{T(d2)}·{S(N4)}"
    # y ⊥ z is the hand's one special relation among the names; the rest is general position.
    assert [str(c) for c in rule.conditions] == ["perpendicular(d1, d2)", "general(N1, N2, N3, N4, d1, d2)"]


def test_check_rules_passes_it(learned, tmp_path, capsys):
    from dexgroup.cli import main

    path = tmp_path / "learned.rules"
    path.write_text(learned.text, encoding="utf-8")
    try:
        main(["check-rules", str(path)])
        code = 0
    except SystemExit as exc:
        code = exc.code
    assert code == 0
    assert "1 rule: 1 holds, 0 fail" in capsys.readouterr().out


def test_it_proves_its_source_and_a_fresh_generic_hand(learned):
    rules = BASE + tuple(parse_rules(learned.text, "learned.rules"))
    fresh = hand("perpendicular w v", names=("P", "Q", "R", "S", "w", "v"))  # same structure, other names
    for h, result in ((X, "{R(A2, y)}·{S(C2)}"), (fresh, "{R(R, v)}·{S(S)}")):
        a = analyze(h, rules=rules)
        (step,) = [s for s in a.derivation.steps if s.rule == learned.rule_id]
        assert any("general position" in str(x) for x in step.assumptions)  # recorded, not hidden
        assert (str(a.result), a.dim, a.status, a.agrees) == (result, 4, "proved", True)
        assert set(certify_derivation(a.derivation).values()) == {"holds"}


def test_the_equality_is_false_at_Y():
    """At Y's witness: R(A2, y) turned by θ (of the sign that brings C1 nearer to A1) is in the
    rule's right side R(A2, y)·S(C2) and moves C1 inside the sphere of radius |A1C1| about A1,
    so it is not in S(A1)·T(z)·S(C1), nor in the intersection: for θ as small as one likes."""
    w = make_witness(Y, 0)
    A1, C1, A2 = w.point("A1"), w.point("C1"), w.point("A2")
    y, z = w.direction(Dir("y")), w.direction(Dir("z"))
    assert abs(np.dot(z, C1 - A1)) < 1e-9  # Y's relation
    slope = 2 * np.dot(C1 - A1, np.cross(y, C1 - A2))  # d|g(C1) − A1|²/dθ at θ = 0
    assert abs(slope) > 1e-2  # generic at the witness: the first order decides
    for theta in (1e-2, 1e-3, 1e-4):
        g_c1 = _rotate(-np.sign(slope) * theta * y, A2, C1)
        assert np.dot(g_c1 - A1, g_c1 - A1) - np.dot(C1 - A1, C1 - A1) < -0.5 * abs(slope) * theta
    # What that rests on, sampled: every a·t·b (a about A1, t along z, b fixing C1) keeps C1 at
    # least |A1C1| from A1, since |a(C1 + s·z) − A1| = |C1 + s·z − A1|.
    rng = np.random.default_rng(1)
    for _ in range(100):
        g_c1 = _rotate(rng.normal(size=3), A1, C1 + rng.normal() * z)
        assert np.linalg.norm(g_c1 - A1) >= np.linalg.norm(C1 - A1) - 1e-12


def test_the_property_check_refutes_the_rule_at_geometry_like_Y(learned):
    """The same by the property check's own comparison: drawn with d2 ⊥ line(N3, N4) as well,
    the left side's tangent space at the identity is not the right side's, at every geometry
    (S(N3)·T(d2)·S(N4) has five twists there: d2 adds nothing to s(N3) + s(N4)), and a
    sampled element of the right side is not in the left side at some geometry (membership is
    sampled: an element that moves N4 away from N3 is in both sides, so a geometry whose few
    samples all do that cannot tell)."""
    (rule,) = parse_rules(learned.text, "learned.rules")
    like_y = [rule.conditions[0], Condition("perpendicular", (LineDir("N3", "N4"), Dir("d2")))]
    comparisons = [cmp for _, cmp in compare_rule(rule, like_y)]
    assert all(not cmp.same_tangent and not sound(rule, cmp) for cmp in comparisons)
    assert any(not cmp.rhs_in_lhs for cmp in comparisons)


def _unit(v):
    return v / np.linalg.norm(v)


def _rotate(w, centre, p):
    """p turned by the rotation exp([w]) about `centre` (Rodrigues)."""
    t = np.linalg.norm(w)
    k = w / t
    r = p - centre
    return centre + r * np.cos(t) + np.cross(k, r) * np.sin(t) + k * np.dot(k, r) * (1 - np.cos(t))


def test_with_the_old_conditions_the_rule_proves_Y_falsely():
    """The hazard: the rule's old conditions hold at Y, so the engine rewrote Y's intersection to
    R(A2, y)·S(C2) and said `proved`, which test_the_equality_is_false_at_Y refutes."""
    (old,) = parse_rules(OLD, "old.rules")
    assert check_rule(old).holds  # random geometry never has z ⊥ line(N3, N4)
    a = analyze(Y, rules=BASE + (old,), certificate=False)
    assert (str(a.result), a.status) == ("{R(A2, y)}·{S(C2)}", "proved")


def test_general_keeps_the_learned_rule_off_Y(learned):
    rules = BASE + tuple(parse_rules(learned.text, "learned.rules"))
    a = analyze(Y, rules=rules)
    assert learned.rule_id not in {s.rule for s in a.derivation.steps}
    assert a.derivation.status == "unresolved" and a.status != "proved"
    assert a.ok  # nothing false was said


# -- the decision of `general` at a hand's witness ---------------------------------------------

RULE = '''rule g "general position of two hinge fingers" {
    family intersection
    match  R(A, u) · S(B) ∩ R(C, v) · S(E)
    gives  I
    when   %s
    cite   "test"
}
'''
TWO = '''hand "two" {
    finger 1 { revolute A1 along u1  revolute K1 along k1  contact C1 point-with-friction }
    finger 2 { revolute A2 along u2  contact C2 point-with-friction }
    %s
}
'''
BINDING = {"A": Pt("A1"), "B": Pt("C1"), "C": Pt("A2"), "E": Pt("C2"), "u": Dir("u1"), "v": Dir("u2")}


@pytest.mark.parametrize("relations, stated, holds", [
    ("", "", True),
    ("perpendicular u1 u2", "", False),  # a special relation the rule does not state …
    ("perpendicular u1 u2", "perpendicular(u, v), ", True),  # … and one it does
    ("parallel u1 u2", "", False),
    ("parallel u1 u2", "parallel(u, v), ", True),
    ("parallel line(A1, C1) u1", "", False),  # the contact on the first axis
    ("parallel line(A1, A2) line(A1, C2)", "", False),  # three points on one line
    # the two axes meet at K1, a point the rule does not name: coplanar axes
    ("parallel line(A1, K1) u1\n    parallel line(A2, K1) u2", "", False),
    # four points in a plane normal to k1, which the rule does not name either
    ("perpendicular k1 line(A1, C1)\n    perpendicular k1 line(A1, A2)\n    perpendicular k1 line(A1, C2)", "", False),
    ("perpendicular line(C1, C2) u2", "", False),  # a line between two of the points normal to an axis
])
def test_general_fails_at_any_incidence_the_rule_does_not_state(relations, stated, holds):
    (rule,) = parse_rules(RULE % (stated + "general(A, B, C, E, u, v)"), "<test>")
    got = conditions_hold(rule, BINDING, hand_context(dexgroup.loads(TWO % relations)))
    assert (got is not None) == holds


SOFT = '''rule s "general position with a soft contact" {
    family intersection
    match  R(A, u) · S2(B) ∩ R(C, v) · S(E)
    gives  I
    when   general(A, B, C, E, u, v)
    cite   "test"
}
'''


@pytest.mark.parametrize("contact, relation, holds", [
    ("soft-finger normal n1", "", True),
    ("soft-finger normal n1", "parallel n1 u1", False),  # the first axis normal to the contact …
    ("soft-finger along t1", "parallel t1 u2", False),  # … or a tangent axis along the other
])
def test_general_sees_the_tangent_axes_of_a_soft_contact(contact, relation, holds):
    """S2(N) is two rotations about tangent axes at N: they are geometry the rule names too."""
    ctx = hand_context(dexgroup.loads(TWO.replace("C1 point-with-friction", f"C1 {contact}") % relation))
    (soft,) = parse_rules(SOFT, "<test>")
    assert (conditions_hold(soft, BINDING, ctx) is not None) == holds
    (hard,) = parse_rules(RULE % "general(A, B, C, E, u, v)", "<test>")  # S(B): no axes at B to be special
    assert conditions_hold(hard, BINDING, ctx) is not None


def test_general_is_decided_from_the_relations_without_a_hand():
    """The derivation decides `general` itself, from the knowledge base, and records it."""
    (rule,) = parse_rules(RULE % "general(A, B, C, E, u, v)", "<test>")
    ctx = hand_context(dexgroup.loads(TWO % ""))
    (got,) = conditions_hold(rule, BINDING, Context(ctx.geometry, ctx.normals))
    assert got == "A1, C1, A2, C2, u1, u2 in general position (no relation of the hand among them)"
    assert (got.args, got.condition, got.rule) == (tuple(BINDING[v] for v in "ABCEuv"), rule.conditions[0], rule)


PAIR = '''hand "pair" {
    finger 1 { revolute A1 along u1  contact C1 point-with-friction }
    finger 2 { revolute A2 along u2  contact C2 point-with-friction }
    %s
}
'''


@pytest.mark.parametrize("relation, applied", [("", True), ("parallel u1 u2", False)])
def test_a_user_rule_with_general_is_not_applied_where_the_relations_make_its_axes_parallel(relation, applied):
    from dexgroup.derivation.engine import Engine

    (rule,) = parse_rules(RULE % "general(A, B, C, E, u, v)", "<test>")
    d = Engine(dexgroup.loads(PAIR % relation), default_rules() + (rule,)).derive()
    assert (rule.id in {s.rule for s in d.steps}) == applied


CHILD = '''
import json, sys
import dexgroup
from dexgroup.derivation.engine import Engine
from dexgroup.rulebook.files import default_rules, parse_rules
hand = dexgroup.loads(sys.argv[1])
rules = tuple(r for r in default_rules() if not r.id.startswith("gen-D-")) + tuple(parse_rules(sys.argv[2], "l.rules"))
d = Engine(hand, rules).derive()
print(json.dumps([[s.rule, str(s.lhs), str(s.rhs), list(s.assumptions)] for s in d.steps]))
print(json.dumps(sorted(m for m in sys.modules if m.startswith("dexgroup.certificate"))))
'''


def test_the_derivation_with_a_learned_rule_needs_no_certificate(learned):
    """The rules-only derivation does not depend on the numerics that check it: the same steps,
    in a fresh interpreter that never imports the certificate."""
    import json
    import subprocess
    import sys

    from dexgroup.derivation.engine import Engine

    text = hand_text()
    run = subprocess.run([sys.executable, "-c", CHILD, text, learned.text], capture_output=True, text=True,
                         timeout=120, check=True)
    steps, modules = map(json.loads, run.stdout.splitlines())
    # (the verdicts, plain enums the package's types use, are all it holds of the certificate)
    assert set(modules) <= {"dexgroup.certificate", "dexgroup.certificate.verdicts"}, modules
    d = Engine(dexgroup.loads(text), BASE + tuple(parse_rules(learned.text, "l.rules"))).derive()
    assert steps == [[s.rule, str(s.lhs), str(s.rhs), list(s.assumptions)] for s in d.steps]
    assert learned.rule_id in {s[0] for s in steps}


@pytest.mark.parametrize("at", ["every", "one"])
def test_the_certificate_refutes_a_general_position_the_witness_breaks(learned, monkeypatch, at):
    """No relation of X puts z ⊥ line(A1, C1), so the derivation assumes general position; a
    witness that puts C1 there (a coincidence no .hand can state), at every seed of the
    certificate or at one of them, makes the guard refute the step."""
    import dataclasses

    from dexgroup.certificate import conditions
    from dexgroup.present.printers import status_phrase

    rules = BASE + tuple(parse_rules(learned.text, "learned.rules"))
    assert analyze(X, rules=rules).status == "proved"
    real = conditions.make_witness

    def special(h, seed):
        w = real(h, seed)
        if at == "one" and seed == 0:
            return w
        z = w.direction(Dir("z"))
        a1 = w.point(Pt("A1"))
        off = w.point(Pt("C1")) - a1
        return dataclasses.replace(w, points={**w.points, "C1": a1 + off - np.dot(off, z) * z})

    monkeypatch.setattr(conditions, "make_witness", special)
    a = analyze(X, rules=rules)
    (step,) = [s for s in a.derivation.steps if s.rule == learned.rule_id]
    assert (a.status, a.contradicted_at, a.step_certificates[step.number]) == ("contradicted", step.number, "fails")
    assert a.failed_assumptions[step.number] in step.assumptions
    assert status_phrase(a).endswith(f"'s assumption: {a.failed_assumptions[step.number]}")
    assert "general position" in status_phrase(a) and not a.ok


def test_incidences_are_zero_exactly_where_they_hold():
    rng = np.random.default_rng(0)
    P, u, v = rng.normal(size=(3, 3)), _unit(rng.normal(size=3)), _unit(rng.normal(size=3))

    def zeros(points, dirs):
        x = incidences(points, dirs)
        assert not ((x > 1e-12) & (x < 1e-3)).any()  # zero, or clearly not
        return int((x <= 1e-12).sum())

    always = zeros(P, [u, v])  # cross(u, v) ⊥ u and ⊥ v, at any geometry
    assert always == 2
    Q = P.copy()
    Q[2] = Q[0] + 0.7 * (Q[1] - Q[0])  # three collinear points
    assert zeros(Q, [u, v]) > always
    Q = P.copy()
    Q[1] = Q[0] + 0.5 * u  # a point on the axis (P0, u)
    assert zeros(Q, [u, v]) > always
    w = _unit(u + 0.8 * _unit(P[1] - P[0]))  # the axes (P0, u) and (P1, w) meet
    assert zeros(P, [u, w]) > always
