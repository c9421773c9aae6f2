"""Naming a set that no rule reduces: identified, unnamed, unresolved, the first-order picture.

Expected values come from reasoning, which the tests then check against the certificate:
- with the proximal axes of the planar three-finger hand held, each finger is R(B, z)·S(C),
  and three such chains about distinct parallel axes leave the object no motion: {I};
- two fingers with enough joints each reach every displacement: {D};
- T(z)·R(A1, y)·S(C1) lies in G(y)·S(C1) (z ⊥ y) and has its dimension 5, so it equals it
  near the identity, and G(y)·S(C4) ∩ G(y)·S(C1) is G(y)·R(C1, line(C1,C4)) (rule int-GS-GS);
- the paper's eq. (20) hand: its set is 2-dimensional and not a subgroup (docs: Mathematics, not a subgroup).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import dexgroup
from dexgroup.certificate import lie
from dexgroup.api import analyze
from dexgroup.certificate.compare import compare
from dexgroup.certificate.certify import object_term
from dexgroup.naming.picture import algebra, first_order_picture
from dexgroup.language.expressions import parse_term
from dexgroup.certificate.witness import make_witness

from support import catalog_hand

# T(z)·R(A1, y)·S(C1) against G(y)·S(C4): no rule reduces it (yet); the set is G(y)·R(C1, line(C1,C4)).
LIFTED = """hand "lifted" {
    finger 1 { prismatic E1 along z  revolute A1 along y  contact C1 point-with-friction }
    finger 4 { revolute A4 along y  revolute B4 along v4  revolute D4 along w4  contact C4 point-with-friction }
    parallel y v4 w4
}
"""

# Two fingers that each reach every displacement (a cylindrical base, then flexion and a hard contact;
# a helical base, a planar finger and a hard contact).
EVERYWHERE = """hand "everywhere" {
    finger 2 { cylindrical E2 along z  revolute A2 along x  revolute B2 along v2  contact C2 soft-finger }
    finger 3 { helical E3 along z pitch 0.01  revolute A3 along u3  revolute B3 along v3  revolute D3 along w3  contact C3 point-with-friction }
    parallel x v2
    parallel u3 v3 w3
}
"""


def test_dimension_zero_is_the_identity():
    a = analyze(catalog_hand("3F-3RR-planar"))
    proximal = next(x for x in a.actuation if x.name == "proximal")
    assert proximal.dim == 0 and proximal.status == "identified" and str(proximal.identification.name) == "{I}"
    u = next(x for x in a.to_json()["actuation"] if x["name"] == "proximal")["uncontrollable"]
    assert u["status"] == "identified" and u["named"] == "{I}"
    assert "identified as {I} by the certificate" in a.text()


def test_dimension_six_is_d():
    from dexgroup.rulebook.files import default_rules

    # Without the cylindrical joint written out (ins-C-RT, ins-C-TR), no rule reduces finger 2.
    rules = tuple(r for r in default_rules() if r.id not in ("ins-C-RT", "ins-C-TR"))
    a = analyze(dexgroup.parse_text(EVERYWHERE, "everywhere.hand"), rules=rules)
    assert a.derivation.status == "unresolved"
    assert a.status == "identified" and str(a.identification.name) == "{D}"
    assert a.certificate.finite_dim == 6
    assert "not a proof" in a.identification.reason


def _without_the_lifted_rule():
    """The shipped rules but those that prove the lifted finger (gen-GS-TRS in one step;
    gen-G-TRR after inserting R(C1, y)): as before rules/ had them."""
    from dexgroup.rulebook.files import default_rules

    return tuple(r for r in default_rules() if r.id not in ("gen-GS-TRS", "gen-G-TRR"))


@pytest.mark.slow
def test_a_lifted_finger_is_identified_and_the_name_survives_a_finer_check():
    hand = dexgroup.parse_text(LIFTED, "lifted.hand")
    a = analyze(hand, rules=_without_the_lifted_rule())  # as before rules/ had gen-GS-TRS
    assert a.derivation.status == "unresolved"
    assert a.status == "identified"
    name = a.identification.name
    assert name == parse_term("{G(y)}·{R(C1, line(C1,C4))}") or name == parse_term("{G(y)}·{R(C4, line(C1,C4))}")
    # A finer finite check, at other seeds and with more samples, agrees.
    assert compare(object_term(hand), name, hand, seeds=(5, 6), samples=6).verdict == "holds"
    # And a wrong name with the same dimension is refuted (its tangent space differs).
    assert compare(object_term(hand), parse_term("{G(y)}·{R(C1, y)}"), hand, seeds=(0,), samples=2).verdict == "fails"
    j = a.to_json()
    assert j["displacement"]["status"] == "identified" and j["identification"]["name"] == str(name)
    text = a.text()
    assert "identified: " in text and "numeric evidence, not a proof" in text
    assert "translation along" in text  # the first-order picture is printed
    # The learned rule: property-checked, in the rule language; with it the rules prove the set.
    sug = a.identification.suggestion
    assert sug is not None and sug.holds and "suggested rule" in text and "not proved" in sug.text
    from dexgroup.rulebook.files import parse_rules

    learned = parse_rules(sug.text, "learned.rules")
    b = analyze(hand, rules=_without_the_lifted_rule() + tuple(learned), certificate=False)
    assert b.status == "proved" and b.result == name


def test_the_shipped_rule_proves_the_lifted_finger():
    a = analyze(dexgroup.parse_text(LIFTED, "lifted.hand"), certificate=False)
    assert a.status == "proved" and "gen-GS-TRS" in [s.rule for s in a.derivation.steps]
    assert a.result == parse_term("{G(y)}·{R(C1, line(C1,C4))}")


def test_suggestions_are_appended_never_overwritten(tmp_path):
    from dexgroup.naming.learn import Suggestion, write_suggestions

    path = tmp_path / "mine.rules"
    path.write_text("# my own rules\n", encoding="utf-8")
    good = Suggestion("learned-abc", 'rule learned-abc "x" {\n    match  T(u) ∩ T(u)\n    gives  T(u)\n}\n', "holds", "ok")
    bad = Suggestion("learned-def", 'rule learned-def "y" {}\n', "fails", "no")
    assert write_suggestions(path, [good, bad]) == ["learned-abc"]
    assert write_suggestions(path, [good]) == []  # already there: not written again
    text = path.read_text(encoding="utf-8")
    assert text.startswith("# my own rules\n") and text.count("rule learned-abc") == 1 and "learned-def" not in text


def test_eq_20_is_unnamed_and_its_rotation_axis_drifts():
    a = analyze(catalog_hand("4F-4RRR"))
    ident = a.identification
    assert a.status == "unnamed" and ident.name is None
    assert "up to 3 factors" in ident.reason and ident.searched
    assert ident.drift is not None and "not a subgroup" in ident.drift
    # The picture at the grasp: the translation along z, and one rotation about an unnamed axis.
    kinds = sorted("T" if s.pitch is None else "R" for s in ident.picture)
    assert kinds == ["R", "T"] and any(s.name == "translation along z" for s in ident.picture)
    rot = next(s for s in ident.picture if s.pitch is not None)
    assert abs(rot.pitch) < 1e-9
    # Moved back from a finite motion, the rotation is about another axis.
    moved = next(s for s in ident.moved if s.pitch is not None and abs(s.pitch) < 1e-6)
    p, d = np.array(rot.point), np.array(rot.direction)
    q, e = np.array(moved.point), np.array(moved.direction)
    assert np.linalg.norm(np.cross(d, e)) > 1e-4 or np.linalg.norm(np.cross(q - p, d)) > 1e-4
    assert "drifts to" in a.text()


def test_a_branch_point_stays_unresolved():
    a = analyze(catalog_hand("4F-4RRR-level"))
    assert a.status == "unresolved" and "branch point" in a.identification.reason
    assert len(a.identification.picture) == 3  # the tangent space at the grasp, still shown


def test_the_picture_names_the_line_through_two_contacts():
    hand = catalog_hand("2F-2RR")
    w = make_witness(hand, 0)
    T = algebra(parse_term("{R(C1, line(C1,C2))}"), w)
    (screw,) = first_order_picture(T, hand, w)
    assert screw.name == "rotation about the line through C1 and C2" and screw.pitch == pytest.approx(0)
    T = algebra(parse_term("{G(y)}"), w)
    names = [s.describe() for s in first_order_picture(T, hand, w)]
    assert len(names) == 3 and sum(n.startswith("rotation about the axis through") for n in names) >= 1
    assert lie.rank(np.column_stack([s.twist for s in first_order_picture(T, hand, w)])) == 3


def _pitch(xi):
    return float(xi[:3] @ xi[3:] / (xi[:3] @ xi[:3]))


def test_principal_screws_belong_to_the_system_not_to_its_basis():
    """The same 2- and 3-systems given by other bases have the same principal screws (up to
    sign): the picture does not depend on how an SVD happened to orient a basis."""
    from dexgroup.naming.picture import principal_screws

    rng = np.random.default_rng(5)
    for k in (2, 3):
        B = lie.span(rng.normal(size=(6, k)))
        S = principal_screws(B)
        S2 = principal_screws(B @ np.linalg.qr(rng.normal(size=(k, k)))[0] * 3.0)
        assert np.allclose(np.abs(np.sum(S * S2, axis=0)), 1.0, atol=1e-9)
        assert lie.same_space(S, B)
        pitches = [_pitch(x) for x in S.T]
        assert pitches == sorted(pitches)
        # stationary pitch: the pitch form ω·v and the metric ω·ω are both diagonal in them
        W, V = S[:3], S[3:]
        off = ~np.eye(k, dtype=bool)
        assert np.allclose((W.T @ V + V.T @ W)[off], 0, atol=1e-9) and np.allclose((W.T @ W)[off], 0, atol=1e-9)


def test_the_pictures_screws_are_a_basis_of_the_tangent_space_and_read_back():
    """What the golden files print in coordinates, as properties: each screw of the soft hand's
    picture (at the grasp and moved back) lies in its tangent space, together they span it,
    and the printed pitch, point and direction give back the twist."""
    from dexgroup.certificate.certify import object_tangent

    a = analyze(catalog_hand("3F-2RRR1RR-soft"))
    ident = a.identification
    assert a.status == "unnamed" and ident.moved
    T = object_tangent(a.hand, make_witness(a.hand, 0), frozenset())
    for screws, space in ((ident.picture, T), (ident.moved, None)):
        X = np.column_stack([s.twist for s in screws])
        assert lie.rank(X) == len(screws) == T.shape[1]
        if space is not None:
            assert lie.same_space(X, space)
        for s in screws:
            d, xi = np.array(s.direction), np.array(s.twist)
            assert s.pitch is not None and s.pitch == pytest.approx(_pitch(xi))
            rebuilt = lie.screw_twist(np.array(s.point), d, s.pitch)
            assert np.allclose(rebuilt / np.linalg.norm(rebuilt), xi * np.sign(xi @ rebuilt) / np.linalg.norm(xi))
    # the text prints these numbers (the golden files mask them): pitch, point, direction
    text = a.text()
    for s in ident.picture + ident.moved:
        assert f"  {s.describe()}\n" in text
        printed = [float(x) for x in re.findall(r"-?\d+\.\d+", s.describe())]
        assert printed == pytest.approx([s.pitch, *s.point, *s.direction], rel=1e-3, abs=1e-3)
    # the moved picture is another 2-system: the set's tangent space turns along it
    assert not lie.same_space(np.column_stack([s.twist for s in ident.moved]), T)
    angle = float(ident.drift.split("turns by ")[1].split(" rad")[0])
    assert angle > 1e-3


# Finger 1 has six twists at the identity (two of a cylindrical joint, two revolutes, two of the
# soft contact). With B1 at a distance eps from A1, its two revolutes about x differ by the
# translation (B1 - A1) × x only, so the least singular value of its twists is of order eps,
# but they stay independent: the finger reaches a neighbourhood of the identity, smaller than
# the sampling scale, and near the identity the hand's set is finger 2's.
NEARLY_SINGULAR = """hand "nearly singular" {
    finger 1 { cylindrical E1 along z  revolute A1 along x  revolute B1 along x  contact C1 soft-finger }
    finger 2 { revolute A2 along x  revolute B2 along x  revolute D2 along x  contact C2 soft-finger }
    perpendicular x z
}
"""


def test_a_nearly_singular_finger_does_not_refute_the_set_near_the_identity(monkeypatch):
    """The identification's two-way membership compares germs at the identity (as the rule
    property check does): finger 2's set passes at witnesses where finger 1 is nearly singular,
    where sampled elements at the sampling scale are not in finger 1's set."""
    import dataclasses

    import dexgroup.naming.identify as identify_module
    from dexgroup.derivation.hand_terms import finger_term
    from dexgroup.certificate.chains import chain

    hand = dexgroup.parse_text(NEARLY_SINGULAR)
    first, second = hand.fingers

    def nearly_singular(h, seed=0, attempts=100):
        w = make_witness(h, seed)
        d = np.random.default_rng(seed).normal(size=3)
        points = {**w.points, "B1": w.points["A1"] + 0.01 * d / np.linalg.norm(d)}
        return dataclasses.replace(w, points=points, derived={})

    for seed in identify_module.SEEDS:
        twists = chain(finger_term(first, finite=True), nearly_singular(hand, seed))
        assert lie.rank(twists.T) == 6 and np.linalg.svd(twists, compute_uv=False)[-1] < 1e-2
    monkeypatch.setattr(identify_module, "make_witness", nearly_singular)
    verdict, detail = identify_module._membership(finger_term(second, finite=True), hand, frozenset())
    assert verdict == "holds", detail


def test_no_name_where_a_frictionless_normal_is_parallel_to_a_free_revolute_of_its_finger():
    """Finger 3's fingertip slides about a circle in its frictionless contact's tangent plane while
    the object stays put: there the first-order model is singular, and whether the object moves is
    an inequality of the geometry, which three generic seeds can all miss (issue 21, item 8). Where
    every joint is actuated none turns, and {I} is named."""
    from pathlib import Path

    src = Path(catalog_hand("3F-3RR-planar").path).read_text(encoding="utf-8")
    a = analyze(dexgroup.parse_text(src.replace("contact C3 point-with-friction",
                                                "contact C3 point-without-friction normal z"), "f.hand"))
    proximal = next(x for x in a.actuation if x.name == "proximal")
    for x in (a, proximal):
        assert x.status == "unresolved" and x.identification.name is None
        assert "depends on the geometry" in x.identification.reason and "C3's normal z" in x.identification.reason
    assert "free axis A3:u3 of finger 3" in a.identification.reason
    assert "free axis B3:v3" in proximal.identification.reason  # A3 is actuated there
    every = next(x for x in a.actuation if x.name is None)
    assert every.status == "identified" and str(every.identification.name) == "{I}"
    assert "depends on the geometry" in a.text() and a.to_json()["displacement"]["status"] == "unresolved"


def test_a_proposal_that_does_not_read_is_dropped_with_a_note(monkeypatch):
    """The learner never breaks an analysis (issue 21, item 7): a proposed rule whose result names
    a point its pattern does not is refused by the rule language, and dropped with a note."""
    from dexgroup.naming import learn

    real = learn.propose

    def broken(lhs, name, hand, source):
        text = real(lhs, name, hand, source)
        return text.replace("gives  ", "gives  S(N99) · ") if text else text

    monkeypatch.setattr(learn, "propose", broken)
    a = analyze(dexgroup.parse_text(LIFTED, "lifted.hand"), rules=_without_the_lifted_rule())
    sug = a.identification.suggestion
    assert a.status == "identified" and sug.verdict == "dropped" and not sug.holds
    assert "'N99' appears in the result but not in `match`" in sug.evidence
    assert "the rule that would prove it was dropped: the proposal does not read as a rule" in a.text()


def test_a_learned_rule_is_not_about_the_pitch_it_was_learned_at():
    """A pitch becomes a pitch variable, with `nonzero` (issue 21, item 7): the rule learned from
    H(E1, z, 0.3) matches the same intersection at pitch 0.7, its conditions holding there."""
    from dexgroup.derivation.matching import conditions_hold, hand_context, match_whole
    from dexgroup.naming.learn import propose
    from dexgroup.rulebook.files import parse_rules

    src = """hand "screw" {
    finger 1 { helical E1 along z pitch 0.3  revolute A1 along y  contact C1 point-with-friction }
    finger 4 { revolute A4 along y  revolute B4 along v4  revolute D4 along w4  contact C4 point-with-friction }
    parallel y v4 w4
}
"""
    meet = "{G(y)}·{S(C4)} ∩ {H(E1, z, %s)}·{R(A1, y)}·{S(C1)}"
    text = propose(parse_term(meet % 0.3), parse_term("{H(E1, z, 0.3)}·{R(A1, y)}"), dexgroup.parse_text(src, "s.hand"),
                   "hand screw")
    assert "0.3" not in text and "H(N2, d2, p1)" in text and "nonzero(p1)" in text
    [rule] = parse_rules(text, "learned.rules")
    hand = dexgroup.parse_text(src.replace("0.3", "0.7"), "s.hand")
    ctx = hand_context(hand)
    b: dict | None = {}
    for pat, part in zip(rule.lhs.parts, parse_term(meet % 0.7).parts):  # both in canonical order
        b = match_whole(pat, part, b, ctx) if b is not None else None
    assert b is not None and str(b["p1"]) == "0.7"
    # `general` holds from the relations (none among its names), as an assumption the certificate checks
    assert conditions_hold(rule, b, ctx) is not None


# A screw finger and a bare fingertip: the object turns about C2 while C1 stays on the helix through
# it about the line through W along z. Near the grasp the helix crosses the sphere about C2 through
# C1 at C1 only, so the object fixes C1 and C2: the set is R(C1, line(C1,C2)). No shipped rule says so.
SCREW = """hand "screw" {
    finger 1 { helical W along z pitch %s  contact C1 point-with-friction }
    finger 2 { contact C2 point-with-friction }
}
"""


@pytest.mark.slow
def test_a_rule_learned_at_pitch_0_3_proves_the_hand_at_pitch_0_7():
    """Issue 21, done-when 3, end to end: the shipped table leaves the pitch-0.3 hand identified;
    the rule learned from it has a pitch variable, and with it the pitch-0.7 hand is proved, its
    learned step certified at the witness and the certificate agreeing with the derived set."""
    from dexgroup.rulebook.files import default_rules, parse_rules

    a = analyze(dexgroup.parse_text(SCREW % "0.3", "screw.hand"))
    assert a.derivation.status == "unresolved" and a.status == "identified"
    line = parse_term("{R(C1, line(C1,C2))}")
    assert a.identification.name == line
    sug = a.identification.suggestion
    assert sug is not None and sug.holds
    assert "0.3" not in sug.text and "H(N1, d1, p1)" in sug.text and "nonzero(p1)" in sug.text
    learned = parse_rules(sug.text, "learned.rules")

    hand = dexgroup.parse_text(SCREW % "0.7", "screw.hand")
    assert analyze(hand, certificate=False).derivation.status == "unresolved"  # the shipped table alone
    b = analyze(hand, rules=tuple(default_rules()) + tuple(learned))
    assert b.status == "proved" and b.ok and b.result == line and b.dim == 1
    last = b.derivation.steps[-1]
    assert last.rule == sug.rule_id
    assert b.certificate.finite_dim == 1 and b.agrees
    assert b.step_certificates[last.number] == "holds"  # a learned rule's step is certified by default
    assert b.membership[0] == "holds"
    assert b.scope == "local"  # a learned rule says nothing far from the grasp


def test_identification_refutes_a_candidate_on_a_definite_counterexample():
    """R(B1, y)·R(A1, x) has the tangent space and dimension of the set R(A1, x)·R(B1, y) of a
    finger with a rigid contact, but not its finite motions: every solve for the hand's sampled
    motion settles away from it, a definite counterexample, so the candidate fails (issue 21,
    item 3), where a miss was only ever inconclusive before; the set's own name passes."""
    from dexgroup.naming import identify as identify_module

    hand = dexgroup.parse_text("""hand "two-axes" {
    finger 1 { revolute A1 along x  revolute B1 along y  contact C1 planar-with-friction }
}
""", "two-axes.hand")
    verdict, detail = identify_module._membership(parse_term("{R(B1, y)}·{R(A1, x)}"), hand, frozenset())
    assert verdict == "fails" and "settled away" in detail, detail
    assert identify_module._membership(parse_term("{R(A1, x)}·{R(B1, y)}"), hand, frozenset())[0] == "holds"


@pytest.mark.slow
def test_a_rule_learned_from_an_intersection_of_three_parts_proves_it_at_another_pitch():
    """Issue 21, item 7: the learner writes an intersection of three parts as one rule, and the
    engine applies it to three finger constraints at once: the screw finger and two hinged
    fingertips leave the object no motion ({I}), identified at pitch 0.3 and proved at 0.7."""
    from dexgroup.rulebook.files import default_rules, parse_rules

    src = """hand "screw3" {
    finger 1 { helical W along z pitch %s  contact C1 point-with-friction }
    finger 2 { revolute A2 along x  contact C2 point-with-friction }
    finger 3 { revolute A3 along y  contact C3 point-with-friction }
}
"""
    a = analyze(dexgroup.parse_text(src % "0.3", "screw3.hand"))
    assert a.status == "identified" and a.identification.name == parse_term("{I}")
    sug = a.identification.suggestion
    assert sug is not None and sug.holds and "0.3" not in sug.text
    [rule] = parse_rules(sug.text, "learned.rules")
    assert len(rule.lhs.parts) == 3
    b = analyze(dexgroup.parse_text(src % "0.7", "screw3.hand"), rules=tuple(default_rules()) + (rule,))
    last = b.derivation.steps[-1]
    assert b.status == "proved" and b.ok and str(b.result) == "{I}" and last.rule == rule.id
    assert len(last.lhs.parts) == 3 and b.step_certificates[last.number] == "holds"


def test_a_graph_hand_s_bare_fingertip_is_no_premise():
    """The screw as a joint between the palm and a body that finger 1 starts from, finger 2 a bare
    fingertip on the palm: the unreduced intersection is from (3), the screw finger's step, alone
    (it printed `from (3), (None)`); the set is identified as the serial screw hand's is."""
    hand = dexgroup.parse_text("""hand "screw-wrist" {
    body base
    helical W along z pitch 0.3 from palm to base
    finger 1 from base { contact C1 point-with-friction }
    finger 2 { contact C2 point-with-friction }
}
""", "screw-wrist.hand")
    a = analyze(hand)
    last = a.derivation.steps[-1]
    assert last.rule == "unreduced" and None not in last.premises and last.premises
    assert "(None)" not in a.text()
    assert a.status == "identified" and a.identification.name == parse_term("{R(C1, line(C1,C2))}")
