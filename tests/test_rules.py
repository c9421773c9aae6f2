"""A numeric property test for every rule of the shipped tables (docs: Mathematics, rules are theorems).

Each rule is a theorem: for every geometry meeting its side conditions, both
sides agree near the grasp. The engine's property check (`dexgroup.certificate.rulecheck`,
also behind `dexgroup check-rules` and `analyze --rules`) instantiates the
rule's variables with random numbers that meet the conditions (the special
positions exactly, the generic ones with a margin), and compares the two sides
with the certificate's `compare_at`: same generic dimension, same tangent space
at the identity, and sampled elements of each side found in the other (only lhs
in rhs, and dim lhs ≤ dim rhs, for a `within` rule).

The tests are parametrised by `default_rules()`, so a rule added to `rules/`
gets its test without a line here; a rule whose variables or conditions the
instantiator does not know makes its test fail, not skip. The negative controls
at the end move the geometry into a position a rule's conditions exclude and
check that the comparison then fails: the test can tell a wrong rule.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from dexgroup.certificate import rulecheck
from dexgroup.resources import data_dir
from dexgroup.certificate.rulecheck import compare_rule, sound
from dexgroup.certificate.conditions import holds
from dexgroup.rulebook.conditions import CONDITIONS, ConditionKind
from dexgroup.rulebook.files import default_rules, parse_rules

RULES = default_rules()
BY_ID = {r.id: r for r in RULES}


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def check_rule(rule) -> None:
    """The engine's property check (dexgroup.certificate.rulecheck), as a test: a rule that cannot be
    checked fails, it does not skip."""
    result = rulecheck.check_rule(rule)
    if result.verdict == "cannot-check":
        pytest.fail(f"rule {rule.id} ({rule.path}:{rule.line}) has no property test: {result.evidence}")
    assert result.holds, f"{rule} fails: {result.evidence}"


@pytest.mark.parametrize("rule", [pytest.param(r, id=r.id) for r in RULES])
def test_rule_holds_numerically(rule):
    check_rule(rule)


def test_every_rule_in_the_rule_files_has_its_test():
    """Every `rule` header of rules/*.rules is one parametrised case above."""
    headers = [m[1] for f in sorted(data_dir("rules").glob("*.rules"))
               for m in re.finditer(r"^\s*rule\s+(\S+)", f.read_text(encoding="utf-8"), re.M)]
    assert headers and sorted(headers) == sorted(BY_ID)


# -- the test can fail ---------------------------------------------------------------


def _on_axis(point, base, u):
    """Put `point` on the axis through `base` along `u`."""

    def move(val):
        val.points[point] = val.points[base] + 0.8 * val.directions[u]

    return move


def _on_plane(point, a, b, u):
    """Put `point` on the plane of the axes through `a` and `b` along `u`."""

    def move(val):
        P = val.points
        P[point] = P[a] + 0.6 * (P[b] - P[a]) + 0.5 * val.directions[u]

    return move


def _along(v, *us):
    """Make direction `v` a combination of `us` (parallel to the one, in the plane of two)."""

    def move(val):
        val.directions[v] = _unit(sum(c * val.directions[u] for c, u in zip((0.6, 0.8), us)))

    return move


def _tangent(u, n):
    """Make direction `u` tangent at the contact `n`."""

    def move(val):
        val.directions[u] = val.tangents[n][0]

    return move


def _tilted(v, u):
    """Make direction `v` neither parallel nor perpendicular to `u`."""

    def move(val):
        w = val.directions[u]
        val.directions[v] = _unit(w + _unit(np.cross(w, val.directions[v] + w)))

    return move


def _perpendicular(v, u):
    """Make direction `v` perpendicular to `u`."""

    def move(val):
        w, d = val.directions[u], val.directions[v]
        val.directions[v] = _unit(d - np.dot(d, w) * w)

    return move


def _normal_to_line(u, a, b):
    """Make direction `u` perpendicular to line(a, b)."""

    def move(val):
        d, w = _unit(val.points[b] - val.points[a]), val.directions[u]
        val.directions[u] = _unit(w - np.dot(w, d) * d)

    return move


def _across(point, base, u, v):
    """Put `point` off the axis through `base` along `u`, with line(base, point) ⊥ v (v ⊥ u)."""

    def move(val):
        w, d = val.directions[u], val.directions[v]
        val.points[point] = val.points[base] + 0.7 * w + 0.9 * _unit(np.cross(w, d))

    return move


# (rule, the condition given up, how the geometry is moved where it fails)
NEGATIVE = [
    pytest.param("gen-G-3R", "noncollinear", _on_plane("C", "A", "B", "u"), id="gen-G-3R:C-on-the-plane-of-A,B"),
    pytest.param("gen-S-3R", "noncoplanar", _along("w", "u", "v"), id="gen-S-3R:w-in-the-plane-of-u,v"),
    pytest.param("gen-S-RS2", "transversal", _tangent("u", "N"), id="gen-S-RS2:u-tangent-at-N"),
    pytest.param("int-GS-GS", "nonparallel", _on_axis("B", "A", "u"), id="int-GS-GS:line(A,B)-parallel-u"),
    pytest.param("int-GR-GS", "noncollinear", _on_plane("C", "A", "B", "u"), id="int-GR-GS:C-on-the-plane-of-A,B",
                 marks=pytest.mark.slow),
    pytest.param("gen-D-RRRS", "spanning", _on_axis("A", "N", "u"), id="gen-D-RRRS:an-axis-through-N"),
    pytest.param("gen-D-CRS", "spanning-c", _on_axis("B", "N", "v"), id="gen-D-CRS:the-rotation-through-N"),
    *[pytest.param(r, "nonperpendicular", _normal_to_line("u", "A", "B"), id=f"{r}:u-normal-to-line(A,B)")
      for r in ("gen-D-TSS", "gen-D-STS", "gen-D-SST")],
    *[pytest.param(r, "nonperpendicular", _across("B", "A", "u", "v"), id=f"{r}:line(A,B)-normal-to-v")
      for r in ("gen-G-TRR", "gen-G-RTR", "gen-G-RRT")],
]
# The two-subgroup facts of the lattice have their special positions checked one by one in
# tests/test_lattice_pairs.py.


@pytest.mark.parametrize("rule_id, violated, move", NEGATIVE)
def test_rule_fails_where_its_conditions_do_not_hold(rule_id, violated, move):
    rule = BY_ID[rule_id]
    kept = [c for c in rule.conditions if c.name != violated]
    dropped = [c for c in rule.conditions if c.name == violated]
    assert dropped, f"{rule_id} has no condition {violated}"
    for val, cmp in compare_rule(rule, kept, move):
        assert not any(holds(c, val) for c in dropped)
        assert not sound(rule, cmp), f"{rule} still holds where {violated} fails: {cmp}"


# Rules that are not in rules/: `within` rules, a false rule that only sampled
# elements expose, and rules the instantiator cannot handle, whose tests must
# fail rather than pass or skip.
def _rule(match, result, when="", relation="gives"):
    text = f'rule t "t" {{\n family absorption\n match {match}\n {relation} {result}\n'
    text += f" when {when}\n" if when else ""
    return parse_rules(text + ' cite "test"\n}\n', "<test>")[0]


@pytest.mark.parametrize("relation, match, result, when, holds_", [
    pytest.param("within", "R(A, u) · R(B, u)", "G(u)", "", True, id="two-parallel-rotations-within-G"),
    pytest.param("within", "T(u) · R(N, v)", "C(N, v)", "parallel(u, v)", True, id="equal-counts-as-within"),
    pytest.param("within", "R(A, u) · R(B, v)", "G(u)", "nonparallel(u, v)", False, id="a-rotation-not-along-u"),
    pytest.param("within", "R(N, u) · R(N, v) · R(N, w)", "R(N, u) · R(N, v)", "noncoplanar(u, v, w)", False,
                 id="a-larger-set"),
    # Same dimension and tangent space, but a different set: only sampled elements tell.
    pytest.param("gives", "R(A, u) · R(B, u)", "R(B, u) · R(A, u)", "off-axis(B, A, u)", False,
                 id="parallel-rotations-do-not-commute"),
    pytest.param("gives", "S(A) · T(u)", "T(u) · S(A)", "", False, id="a-translation-does-not-commute-with-S"),
])
def test_rules_outside_the_tables(relation, match, result, when, holds_):
    rule = _rule(match, result, when, relation)
    comparisons = [cmp for _, cmp in compare_rule(rule)]
    assert all(sound(rule, cmp) for cmp in comparisons) is holds_
    if relation == "gives" and not holds_:
        assert all(c.lhs_dim == c.rhs_dim and c.same_tangent for c in comparisons)


@pytest.mark.parametrize("match, result, when, new", [
    pytest.param("R(A, u) · R(B, u)", "R(A, u)", "coaxial(A, B, u)", "coaxial", id="a-condition-the-test-does-not-know"),
    pytest.param("T(u) · T(v)", "P(cross(u, v))", "parallel(u, v), nonparallel(u, v)", None, id="conditions-never-met"),
    pytest.param("R(A, u) · R(B, u) ∩ R(C, v) · R(D, v)", "I", "perpendicular(line(A, B), line(C, D))", None,
                 id="a-position-the-test-cannot-place"),
])
def test_a_rule_the_instantiator_cannot_handle_fails(monkeypatch, match, result, when, new):
    if new:  # registered for the engine (a decision) but with no numeric measure
        monkeypatch.setitem(CONDITIONS, new, ConditionKind(new, ("point", "point", "direction"),
                                                           lambda ctx, *a: (True, None), "test"))
    rule = _rule(match, result, when)
    with pytest.raises(pytest.fail.Exception, match="has no property test"):
        check_rule(rule)


# -- the common factor (rules/common-factor.rules) ------------------------------------
# (H·A) ∩ (H·B) = H·((H·A) ∩ B) for a subgroup H is a theorem (rule cf-H, tested above
# like every rule). The paper's eq. (7) form H·(A ∩ B) is not: it can be too small.


def _cf(rid, match, result, when=""):
    text = f'rule {rid} "t" {{\n family common-factor\n match {match}\n gives {result}\n'
    text += f" when {when}\n" if when else ""
    return parse_rules(text + ' cite "test"\n}\n', "<test>")[0]


def test_the_papers_common_factor_form_is_not_a_theorem():
    """With term variables, as the rule would be written: the seeded check draws
    H = S(Q), A = G(q), B = R(Q', q')·T(r) first, where (H·A) ∩ (H·B) is 4-dimensional
    and H·(A ∩ B) only 3-dimensional."""
    result = rulecheck.check_rule(_cf("paper-eq7", "_H · _A ∩ _H · _B", "_H · (_A ∩ _B)", "subgroup(_H)"))
    assert result.verdict == "fails"
    assert "the left side has dimension 4, the right side 3" in result.evidence


@pytest.mark.parametrize("result, holds_", [
    pytest.param("P(v) · (R(A, v) ∩ R(B, v))", False, id="paper-form-too-small", marks=pytest.mark.slow),
    pytest.param("P(v) · (P(v) · R(A, v) ∩ R(B, v))", True, id="common-factor-form"),
    pytest.param("G(v)", True, id="the-set-itself"),
])
def test_common_factor_at_two_parallel_rotations(result, holds_):
    """P(v)·R(A, v) = P(v)·R(B, v) = G(v), so their intersection is G(v) (dim 3); but
    R(A, v) ∩ R(B, v) = {I} for distinct parallel axes, and the paper's form gives P(v)."""
    rule = _cf("cf-PR", "P(v) · R(A, v) ∩ P(v) · R(B, v)", result, "off-axis(B, A, v)")
    comparisons = [cmp for _, cmp in compare_rule(rule)]
    assert all(sound(rule, c) for c in comparisons) is holds_
    assert all(c.lhs_dim == 3 and c.rhs_dim == (3 if holds_ else 2) for c in comparisons)


def test_the_papers_form_happens_to_hold_for_2f_2rr():
    """At eq. (7)'s own instance both forms give G(u)·R(A, line(A, B)) (docs: Mathematics, common factor)."""
    rule = _cf("paper-eq7-2F", "G(u) · S(A) ∩ G(u) · S(B)", "G(u) · (S(A) ∩ S(B))",
               "distinct(A, B), nonparallel(line(A, B), u)")
    assert rulecheck.check_rule(rule).holds


def test_a_subgroup_condition_draws_a_subgroup():
    rule = BY_ID["cf-H"]
    for t in rulecheck.trials(rule):
        assert t.instance.terms["_H"].is_subgroup
        assert t.comparison.equal
