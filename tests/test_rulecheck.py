"""A user's rules are checked numerically before they are trusted (`dexgroup check-rules`,
`analyze --rules`): holds, fails with the numbers, or cannot be checked; located errors."""

import json
import subprocess
import sys

import pytest

import dexgroup
from dexgroup.errors import DexgroupError
from dexgroup.certificate.rulecheck import check_rule, refusal, trusted_rules

from support import HANDS_DIR, caret_columns

# A true rule that the engine takes for 2F-2RR: it sorts before gen-G-3R, which says the same.
TRUE = """# my rules
rule aaa-G-3R "three parallel rotations generate a planar gliding" {
    family generation
    match  R(A, u) · R(B, u) · R(C, u)
    gives  G(u)
    when   noncollinear(u, A, B, C)
    cite   "Hervé (1978)"
}
"""

# Two parallel rotations do not generate G(u): dimension 2, not 3.
FALSE = """# my rules
rule my-G2 "two parallel rotations (false)" {
    family generation
    match  R(A, u) · R(B, u)
    gives  G(u)
    when   off-axis(B, A, u)
    cite   "wishful thinking"
}
"""

# R(A, u) ∩ S(B) is R(A, u) only when B is on the axis; `distinct` is the wrong side condition.
WRONG_CONDITION = """rule my-RS "a rotation about an axis through B lies in S(B)" {
    family intersection
    match  R(A, u) ∩ S(B)
    gives  R(A, u)
    when   distinct(A, B)
    cite   "x"
}
"""

CANNOT = """rule my-place "a position the instantiator cannot place" {
    family absorption
    match  R(A, u) · R(B, u) · R(C, v)
    gives  R(A, u)
    when   ordered(A, B), perpendicular(line(A, B), line(B, C))
    cite   "x"
}
"""


def run(*args):
    return subprocess.run([sys.executable, "-m", "dexgroup.cli", *map(str, args)], capture_output=True, text=True)


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_check_rules_passes_a_true_rule(tmp_path):
    path = write(tmp_path, "mine.rules", TRUE)
    r = run("check-rules", path)
    assert r.returncode == 0, r.stderr
    assert f"{path}:2: aaa-G-3R  holds" in r.stdout and "1 rule: 1 holds, 0 fail" in r.stdout


@pytest.mark.parametrize("text, rule_id, evidence", [
    pytest.param(FALSE, "my-G2", "the left side has dimension 2, the right side 3", id="false-result",
                 marks=pytest.mark.slow),
    pytest.param(WRONG_CONDITION, "my-RS", "the left side has dimension 0, the right side 1", id="wrong-condition"),
])
def test_check_rules_refuses_a_false_rule_where_it_stands(tmp_path, text, rule_id, evidence):
    path = write(tmp_path, "mine.rules", text)
    before = path.read_bytes(), path.stat().st_mtime_ns
    r = run("check-rules", path)
    assert r.returncode == 1 and "Traceback" not in r.stderr  # a rule that fails is a claim that fails
    assert "FAILS" in r.stdout and evidence in r.stdout
    line = text.split("\n").index(next(x for x in text.split("\n") if x.startswith(f"rule {rule_id}"))) + 1
    assert f"{path}:{line}:6: error[rule-fails]: rule {rule_id} does not hold" in r.stderr
    assert evidence in r.stderr and "tangent spaces at the identity differ" in r.stderr
    # The excerpt is the rule's own line with the caret under its id, then the claim.
    excerpts = caret_columns(r.stderr)
    assert excerpts[0] == (text.split("\n")[line - 1], 6)
    assert excerpts[1][0].strip().startswith("gives")
    assert (path.read_bytes(), path.stat().st_mtime_ns) == before


# True near the identity, claimed as an identity of sets: three rotations about parallel axes reach
# a bounded part of G(u) only, and T(u)·S(A) ∩ T(u)·S(B) has a second component away from it.
GLOBAL_3R = TRUE.replace("    cite", "    scope  global\n    cite")
GLOBAL_TS = """rule my-TS "two points that may only move along u" {
    family intersection
    match  T(u) · S(A) ∩ T(u) · S(B)
    gives  T(u) · R(A, line(A, B))
    when   distinct(A, B), ordered(A, B), nonperpendicular(u, line(A, B))
    scope  global
    cite   herve1978
}
"""


@pytest.mark.parametrize("text, rule_id, side", [
    pytest.param(GLOBAL_3R, "aaa-G-3R", "an element of the right side far from the identity", id="bounded-reach"),
    pytest.param(GLOBAL_TS, "my-TS", "an element of the left side far from the identity", id="second-component"),
])
def test_a_local_rule_claimed_global_fails_far_from_the_identity(tmp_path, text, rule_id, side):
    path = write(tmp_path, "mine.rules", text)
    r = run("check-rules", path)
    assert r.returncode == 1 and "FAILS: it claims `scope global`" in r.stdout and side in r.stdout
    assert "state `scope local`" in r.stdout
    assert f"error[rule-fails]: rule {rule_id} does not hold as an identity of sets" in r.stderr
    scope_line = text.split("\n").index("    scope  global") + 1
    assert f"{path}:{scope_line}:12: note: the rule claims the two sides are equal as sets" in r.stderr
    # Stated local, each holds.
    write(tmp_path, "local.rules", text.replace("scope  global", "scope  local"))
    assert run("check-rules", tmp_path / "local.rules").returncode == 0


def test_check_rules_says_what_it_cannot_check(tmp_path):
    path = write(tmp_path, "mine.rules", TRUE + "\n" + CANNOT)
    r = run("check-rules", "--format", "json", path)
    assert r.returncode == 1
    data = json.loads(r.stdout)
    assert [(x["id"], x["verdict"]) for x in data["rules"]] == [("aaa-G-3R", "holds"), ("my-place", "cannot-check")]
    [err] = data["errors"]
    assert err["error"] == "rule-unchecked" and err["line"] == 10 and err["column"] == 6
    assert "cannot place perpendicular(line(A, B), line(B, C))" in err["message"]
    # The note points at the condition the instantiator does not know how to meet.
    assert err["notes"][0]["line"] == 14 and err["notes"][0]["column"] == 27


def test_analyze_uses_a_true_rule(tmp_path):
    path = write(tmp_path, "mine.rules", TRUE)
    r = run("analyze", HANDS_DIR / "2F-2RR.hand", "--rules", path, "--no-certificate")
    assert r.returncode == 0, r.stderr
    assert "[aaa-G-3R; from (5)" in r.stdout and "{G(y)}·{R(C1, line(C1,C2))}" in r.stdout


@pytest.mark.parametrize("text", [pytest.param(FALSE, id="false", marks=pytest.mark.slow),
                                  pytest.param(WRONG_CONDITION, id="condition"),
                                  pytest.param(CANNOT, id="cannot-check")])
def test_analyze_refuses_a_rule_that_does_not_hold(tmp_path, text):
    path = write(tmp_path, "mine.rules", text)
    before = path.read_bytes()
    r = run("analyze", HANDS_DIR / "2F-2RR.hand", "--rules", path, "--no-certificate")
    assert r.returncode == 2 and r.stdout == "" and "Traceback" not in r.stderr
    assert f"{path}:" in r.stderr and ("error[rule-fails]" in r.stderr or "error[rule-unchecked]" in r.stderr)
    assert caret_columns(r.stderr)[0][1] == 6  # under the rule's id
    assert path.read_bytes() == before


def test_the_shipped_rules_are_not_checked_again(monkeypatch, tmp_path):
    """analyze --rules checks only the user's file; the test-suite checks rules/."""
    import dexgroup.certificate.rulecheck as rc

    seen = []
    monkeypatch.setattr(rc, "check_rule", lambda r: seen.append(r.id) or rc.RuleCheck(r, "holds", "", 0.0))
    rules = trusted_rules([write(tmp_path, "mine.rules", TRUE)])
    assert seen == ["aaa-G-3R"] and len(rules) > 20


def test_the_check_is_seeded():
    [rule] = load_rules_text(FALSE)
    a, b = check_rule(rule), check_rule(rule)
    assert (a.verdict, a.evidence) == (b.verdict, b.evidence) == ("fails", a.evidence)


def test_refusal_is_a_located_error():
    [rule] = load_rules_text(FALSE, "mine.rules")
    err = refusal(check_rule(rule), FALSE)
    assert isinstance(err, DexgroupError) and (err.path, err.span.line, err.span.column) == ("mine.rules", 2, 6)
    assert err.notes[0].span.line == 5 and "R(B, u)}" in err.notes[0].message


def load_rules_text(text, path="<test>"):
    from dexgroup.rulebook.files import parse_rules

    return parse_rules(text, path)


# Learned from hand 244 of benchmarks/random_hands.py (seed 2026). The first finger's
# C·R·R·S2 has six independent twists at the identity at every geometry meeting the
# conditions (2000 drawn: least singular value 6e-6 and up), so it contains a neighbourhood
# of the identity and the intersection is the second finger's set near it: the rule is true.
# Its twists are often nearly dependent (least singular value under 1e-2 in 13% of the
# draws), and there sampled elements of the right side at the sampling scale were not found
# in C·R·R·S2, though smaller ones are, to 1e-15: the check refuted the true rule at some
# ids (the id seeds it) and not at others. Ids "probe-0", "probe-5", "probe-12" and the
# rule's own were among the refuted ones.
LEARNED_244 = """rule {id} "learned from hand random-2026-244" {{
    family intersection
    match  C(N1, d1) · R(N2, d2) · R(N3, d2) · S2(N4) ∩ G(d2) · R(N5, line(N5, N6))
    gives  G(d2) · R(N5, line(N5, N6))
    when   perpendicular(d1, d2), general(N1, N2, N3, N4, N5, N6, d1, d2)
    cite   "proposed by dexgroup; property-checked, not proved"
}}
"""


@pytest.mark.parametrize("rule_id", ["learned-511232", "probe-0", "probe-1", "probe-5", "probe-12"])
def test_a_true_rule_with_a_nearly_singular_part_holds_at_every_seed(rule_id):
    from dexgroup.rulebook.files import parse_rules

    (rule,) = parse_rules(LEARNED_244.format(id=rule_id), "<learned>")
    check = check_rule(rule)
    assert check.verdict == "holds", check.evidence


def test_a_part_with_every_twist_at_the_identity_leaves_the_germ():
    """certificate.germ drops C·R·R·S2 (rank 6 at the identity) from the intersection, and
    keeps what constrains: G(d2) · R(N5, line(N5, N6)) (rank 4), or the whole of an
    intersection none of whose parts is a neighbourhood."""
    import numpy as np

    from dexgroup.certificate.compare import germ
    from dexgroup.certificate.conditions import instance, valuation
    from dexgroup.rulebook.files import parse_rules

    (rule,) = parse_rules(LEARNED_244.format(id="probe-0"), "<learned>")
    rng = np.random.default_rng(0)
    inst = instance(rule, rng)
    val = valuation(inst, rng)
    assert germ(inst.lhs, val) == inst.rhs
    assert germ(inst.rhs, val) == inst.rhs
    (other,) = parse_rules(WRONG_CONDITION, "<x>")
    inst = instance(other, rng)
    assert germ(inst.lhs, valuation(inst, rng)) == inst.lhs


# Special positions (rulebook.positions): a rule true only off one fails check-rules there, and
# analyze --rules refuses it. C(N, u)·P(v) is X(u) unless u ⊥ v, where T(u) ⊂ P(v): R(N, u)·P(v),
# dim 3. Three revolutes and a spherical joint span D unless, for one, N is on the axis (A, u).
CP = """rule my-CP "a cylinder and a plane of translations" {
    family generation
    match  C(N, u) · P(v)
    gives  X(u)
    cite   herve1978
}
"""
RRRS = """rule my-RRRS "three revolutes and a spherical joint" {
    family generation
    match  R(A, u) · R(B, v) · R(E, w) · S(N)
    gives  D
    when   distinct(A, B, E, N)
    cite   herve1978
}
"""
# A finger whose two prismatic joints span the plane ⊥ y, which holds x: C(A1, x)·P(y) at x ⊥ y.
CP_HAND = """hand "cp" {
    finger 1 {
        cylindrical A1 along x
        prismatic J2 along w
        prismatic J3 along v
        contact C1 point-with-friction
    }
    finger 2 {
        revolute A2 along y
        revolute B2 along z
        contact C2 point-with-friction
    }
    perpendicular w y
    perpendicular v y
}
"""


@pytest.mark.parametrize("text, rule_id, where, fix", [
    pytest.param(CP, "my-CP", "u ⊥ v", "nonperpendicular(u, v)", id="perpendicular"),
    pytest.param(RRRS, "my-RRRS", "N on the axis (A, u)", "off-axis(N, A, u)", id="on-axis", marks=pytest.mark.slow),
])
def test_a_rule_true_only_off_a_special_position_fails_there(tmp_path, text, rule_id, where, fix):
    """(The guarded RRRS excludes N on each of its three axes.)"""
    path = write(tmp_path, "mine.rules", text)
    r = run("check-rules", path)
    assert r.returncode == 1 and f"FAILS: at {where} (a random geometry meeting its conditions there)" in r.stdout
    assert "the left side has dimension" in r.stdout  # the numbers
    assert f"error[rule-fails]: rule {rule_id} does not hold at a special position" in r.stderr
    assert f"the rule's conditions do not exclude {where}" in r.stderr and f"`{fix}` would" in r.stderr
    # With the position excluded, the rule holds, and says it was tried at the others.
    guarded = text.replace("    cite", f"    when   {fix}\n    cite") if "when" not in text else \
        text.replace("when   ", f"when   {fix}, off-axis(N, B, v), off-axis(N, E, w), ")
    write(tmp_path, "fixed.rules", guarded)
    r = run("check-rules", tmp_path / "fixed.rules")
    assert r.returncode == 0, r.stdout
    assert "special position" in r.stdout


@pytest.mark.slow
def test_analyze_never_proves_with_a_rule_false_at_a_special_position(tmp_path):
    from dexgroup.rulebook.files import default_rules, load_rules
    from dexgroup.rulebook.ruleset import RuleSet

    hand = write(tmp_path, "cp.hand", CP_HAND)
    path = write(tmp_path, "mine.rules", CP)
    # Unchecked, the engine would use it at x ⊥ y: the false step the issue found.
    table = RuleSet(tuple(load_rules([path])) + default_rules().rules)
    a = dexgroup.analyze(dexgroup.load(str(hand)), rules=table, certificate=False)
    assert "my-CP" in {s.rule for s in a.derivation.steps}
    r = run("analyze", hand, "--rules", path)
    assert r.returncode == 2 and r.stdout == "" and "does not hold at a special position" in r.stderr
    # Excluding u ⊥ v, it holds, is not used at x ⊥ y, and the analysis is proved without it.
    write(tmp_path, "fixed.rules", CP.replace("    cite", "    when   nonperpendicular(u, v)\n    cite"))
    r = run("analyze", hand, "--rules", tmp_path / "fixed.rules", "--format", "json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert "my-CP" not in {x["id"] for x in data["rules_used"]}


def test_a_binding_at_two_special_positions_at_once_needs_the_check_there():
    from dexgroup.certificate.rulecheck import shown_at
    from dexgroup.rulebook.files import parse_rules
    from dexgroup.rulebook.positions import Position

    [r] = parse_rules(RRRS.replace("when   distinct(A, B, E, N)", "when   distinct(A, B, E, N), off-axis(N, A, u), "
                                   "off-axis(N, B, v), off-axis(N, E, w)"), "x.rules")
    # Each single parallel pair still spans D; all three parallel do not (dim 5).
    assert shown_at(r, Position("parallel", ("u", "v")))
    assert not shown_at(r, Position("parallel", ("u", "v")), Position("parallel", ("v", "w")))


@pytest.mark.slow  # every step certified at the witness
def test_steps_by_a_user_s_rule_are_certified_by_default(tmp_path):
    hand = dexgroup.load(HANDS_DIR / "2F-2RR.hand")
    a = dexgroup.analyze(hand, rules=trusted_rules([write(tmp_path, "mine.rules", TRUE)]))
    assert "aaa-G-3R" in {s.rule for s in a.derivation.steps}
    assert a.step_certificates and set(a.step_certificates.values()) == {"holds"} and a.ok
    assert not dexgroup.analyze(hand).step_certificates  # the shipped rules' steps: only on demand


THREE_R_FIX_A = '''rule my-3R "three parallel rotations fix a point" {
    family generation
    match  R(A, u) · R(B, u) · R(C, u)
    gives  S(A)
    cite   "mine"
}
'''


@pytest.mark.slow
def test_check_rules_overlaps_finds_two_rules_that_rewrite_one_word_to_different_sets(tmp_path, capsys):
    """`check-rules --overlaps` (issue 21, item 5): the user's rule and gen-G-3R both rewrite
    R(A, u)·R(B, u)·R(C, u), to S(A) and to G(u), and the two results differ at random geometry:
    exit 1, naming both rules; in JSON each overlap with its word, results and verdict."""
    from dexgroup.cli import main

    path = tmp_path / "mine.rules"
    path.write_text(THREE_R_FIX_A, encoding="utf-8")
    with pytest.raises(SystemExit) as exc:
        main(["check-rules", "--overlaps", str(path)])
    assert exc.value.code == 1
    out = capsys.readouterr().out
    assert ("overlap: gen-G-3R and my-3R overlap at {R(A, u)}·{R(B, u)}·{R(C, u)}: gen-G-3R first gives {G(u)}, "
            "my-3R first gives {S(A)}; NOT EQUAL at random geometry") in out
    with pytest.raises(SystemExit):
        main(["check-rules", "--overlaps", "--format", "json", str(path)])
    data = json.loads(capsys.readouterr().out)
    whole = [o for o in data["overlaps"] if o["word"] == "{R(A, u)}·{R(B, u)}·{R(C, u)}"]
    assert whole == [{"rules": ["gen-G-3R", "my-3R"], "word": "{R(A, u)}·{R(B, u)}·{R(C, u)}", "relations": [],
                      "results": ["{G(u)}", "{S(A)}"], "verdict": "fails"}]


@pytest.mark.slow
def test_the_shipped_tables_overlaps_never_disagree():
    """Every critical pair of the shipped tables rewrites to sets equal at random geometry. Not
    every pair rejoins by the rules: gen-G-3R then gen-S-3R on R(A, u)·R(B, u)·R(C, u)·R(C, v)·R(C, w)
    leaves G(u)·R(C, v)·R(C, w), which no rule makes G(u)·S(C) (the table is not complete)."""
    from dexgroup.certificate.overlaps import table_overlaps
    from dexgroup.rulebook.files import default_rules

    rules = default_rules()
    pairs = table_overlaps(rules, rules)
    assert pairs and not [str(o) for o in pairs if o.verdict == "fails"]
    assert any(o.rejoins for o in pairs)
    lacking = {(o.first.id, o.second.id, str(o.word)) for o in pairs if o.verdict == "holds"}
    assert ("gen-G-3R", "gen-S-3R", "{R(A, u)}·{R(B, u)}·{R(C, u)}·{R(C, v)}·{R(C, w)}") in lacking


def test_simplify_applies_a_user_s_rule_at_several_special_positions_where_it_is_shown_there():
    """`simplify` (as `analyze`) checks a user's rule where a binding puts it at several special
    positions at once, and applies it where it holds there: with u ∥ v and u ⊥ w (so v ⊥ w too) the
    three rotations' moments about N still span every translation, and the result is D. Without
    the check the rule was skipped there and the product left unreduced."""
    from dexgroup.rulebook.files import parse_rules

    guarded = RRRS.replace("when   distinct(A, B, E, N)", "when   distinct(A, B, E, N), off-axis(N, A, u), "
                           "off-axis(N, B, v), off-axis(N, E, w)")
    mine = tuple(parse_rules(guarded, "mine.rules"))  # the table is this rule alone
    s = dexgroup.simplify("R(A, u)·R(B, v)·R(E, w)·S(N)", given=["parallel u v", "perpendicular u w"], rules=mine)
    assert str(s.result) == "{D}" and "my-RRRS" in {x.rule for x in s.derivation.steps}
    assert s.certificate is not None and s.certificate.verdict == "holds"
    # where it does not hold (u ∥ v ∥ w: the moments span a plane only), it is not applied
    s = dexgroup.simplify("R(A, u)·R(B, v)·R(E, w)·S(N)", given=["parallel u v w"], rules=mine)
    assert "my-RRRS" not in {x.rule for x in s.derivation.steps}


def test_schemes_applies_a_user_s_rule_at_several_special_positions_where_it_is_shown_there():
    """Step 5's engine (`schemes`) checks a user's rule at a binding on several special positions
    as `analyze` does: finger 1 is R(A1, u)·R(B1, v)·R(E1, w)·S(C1) with u ∥ v and u ⊥ w, which the
    rule (gen-D-RRRS left out) makes D, so with A2 actuated the object keeps S(C2), proved. The
    engine skipped the rule there before, and left the scheme unresolved."""
    from dexgroup.actuation.schemes import survey
    from dexgroup.rulebook.files import default_rules, parse_rules

    guarded = RRRS.replace("when   distinct(A, B, E, N)", "when   distinct(A, B, E, N), off-axis(N, A, u), "
                           "off-axis(N, B, v), off-axis(N, E, w)")
    mine = tuple(parse_rules(guarded, "mine.rules")) + tuple(r for r in default_rules() if r.id != "gen-D-RRRS")
    hand = dexgroup.parse_text("""hand "three" {
    finger 1 { revolute A1 along u  revolute B1 along v  revolute E1 along w  contact C1 point-with-friction }
    finger 2 { revolute A2 along y  contact C2 point-with-friction }
    parallel u v
    perpendicular u w
}
""", "three.hand")
    [held] = [c for c in survey(hand, 1, mine).classes if c.per_finger == ((frozenset(),), (frozenset({"A2:y"}),))]
    assert (str(held.outcome.term), held.outcome.status) == ("{S(C2)}", "proved")
