"""Intersection rules of three parts or more: learned, property-checked, and used.

3F-3RR-planar with its proximal axes A1, A2, A3 locked leaves three fingers R(Bi, z)·S(Ci),
each 4-dimensional (codimension 2): no pair reduces, and the three meet in {I} near the grasp
at generic geometry (their tangent spaces meet in 0). The certificate identifies {I};
`dexgroup.naming.learn` proposes the three-part rule, the property check passes it, and with it the
engine proves the line, each step certified. A false three-part rule fails its check.
"""

from __future__ import annotations

import pytest

import dexgroup
from dexgroup.certificate.steps import certify_derivation
from dexgroup.resources import data_dir
from dexgroup.certificate.rulecheck import check_rule
from dexgroup.rulebook.files import load_rules, parse_rules
from support import HANDS_DIR

PROXIMAL = ["A1", "A2", "A3"]  # the file's `actuate proximal: A1 A2 A3`


@pytest.fixture(scope="module")
def planar():
    return dexgroup.load(HANDS_DIR / "3F-3RR-planar.hand")


@pytest.fixture(scope="module")
def learned(planar, tmp_path_factory):
    a = dexgroup.analyze(planar, actuate=PROXIMAL)
    assert a.status == "identified" and str(a.identification.name) == "{I}"
    assert len(a.result.parts) == 3  # no pair reduces
    s = a.identification.suggestion
    assert s is not None and s.holds, s
    path = tmp_path_factory.mktemp("learned") / "learned.rules"
    path.write_text(s.text, encoding="utf-8")
    return path


def test_the_learner_proposes_a_three_part_rule(learned):
    (rule,) = load_rules([learned])
    assert len(rule.lhs.parts) == 3 and str(rule.rhs) == "{I}"
    assert check_rule(rule).holds  # checked again, from the file


def test_the_engine_proves_the_line_with_it(planar, learned):
    rules = load_rules([learned, *sorted(data_dir("rules").glob("*.rules"))])
    a = dexgroup.analyze(planar, actuate=PROXIMAL, rules=rules)
    (step,) = [s for s in a.derivation.steps if s.rule.startswith("learned-")]
    assert len(step.premises) == 3 and len(step.lhs.parts) == 3
    assert (str(a.result), a.dim, a.status, a.agrees) == ("{I}", 0, "proved", True)
    assert set(certify_derivation(a.derivation).values()) == {"holds"}
    whole = dexgroup.analyze(planar, rules=rules)  # the file's actuate line, proved now
    (line,) = [x for x in whole.actuation if x.name == "proximal"]
    assert (line.status, line.ok) == ("proved", True)


def test_a_three_part_rule_is_not_put_against_a_pair():
    """Two of the three fingers: the pair R(B1, z)·S(C1) ∩ R(B2, z)·S(C2) stays unreduced
    (it is 2-dimensional, not {I}); a three-part rule in the table neither crashes the pair
    matching nor applies."""
    rule = parse_rules('''rule three "t" {
    family intersection
    match  R(A, u) · S(B) ∩ R(C, u) · S(E) ∩ R(F, u) · S(G)
    gives  I
    cite   "test"
}
''', "<test>")
    hand = dexgroup.loads('''hand "two" {
    finger 1 {
        revolute B1 along z
        contact C1 point-with-friction
    }
    finger 2 {
        revolute B2 along z
        contact C2 point-with-friction
    }
}
''')
    rules = load_rules() + tuple(rule)
    a = dexgroup.analyze(hand, rules=rules, certificate=False)
    assert a.derivation.status == "unresolved" and "three" not in {s.rule for s in a.derivation.steps}


def test_a_false_three_part_rule_fails_its_check():
    (rule,) = parse_rules('''rule wrong-three "three fingers leave a rotation (false)" {
    family intersection
    match  R(A, u) · S(B) ∩ R(C, u) · S(E) ∩ R(F, u) · S(G)
    gives  R(A, u)
    when   distinct(A, B, C, E, F, G), off-axis(B, A, u), off-axis(E, C, u), off-axis(G, F, u)
    cite   "a deliberately wrong rule"
}
''', "<test>")
    assert check_rule(rule).verdict == "fails"


@pytest.mark.slow
def test_suggest_rules_writes_the_actuate_lines_rule_and_analyze_rules_uses_it(tmp_path, capsys):
    """The CLI loop: `--suggest-rules` appends the proximal line's three-part rule (made on
    demand: nothing else prints an actuate line's rule), `--rules` checks it and proves the line."""
    from dexgroup.cli import main

    def exit_code(*args) -> int:
        try:
            main([str(a) for a in args])
        except SystemExit as exc:
            return exc.code
        return 0

    mine = tmp_path / "mine.rules"
    assert exit_code("analyze", HANDS_DIR / "3F-3RR-planar.hand", "--suggest-rules", mine) == 0
    assert "appended learned-" in capsys.readouterr().err
    (rule,) = load_rules([mine])
    assert len(rule.lhs.parts) == 3
    assert exit_code("analyze", HANDS_DIR / "3F-3RR-planar.hand", "--rules", mine) == 0
    out = capsys.readouterr().out
    assert "actuate proximal: A1:u1 A2:u2 A3:u3: controls the object\n" in out
