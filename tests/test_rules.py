"""A numeric property test for every rule of the shipped tables (ENGINE.md §3).

Each rule is a theorem: for every geometry meeting its side conditions, both
sides agree near the grasp. The test instantiates the rule's variables with
random numbers that meet the conditions (the special positions exactly, the
generic ones with a margin), and compares the two sides with the certificate's
`compare_at`: same generic dimension, same tangent space at the identity, and
sampled elements of each side found in the other (only lhs in rhs, and
dim lhs ≤ dim rhs, for a `within` rule).

The tests are parametrised by `default_rules()`, so a rule added to `rules/`
gets its test without a line here; a rule whose variables or conditions the
instantiator does not know makes its test fail, not skip. The negative controls
at the end move the geometry into a position a rule's conditions exclude and
check that the comparison then fails: the test can tell a wrong rule.
"""

from __future__ import annotations

import re
import zlib
from dataclasses import dataclass, field

import numpy as np
import pytest

from dexgroup.certificate import Comparison, compare_at
from dexgroup.resources import data_dir
from dexgroup.ruleset import CONDITIONS, Rule, _variables, default_rules, parse_rules
from dexgroup.derive import instantiate
from dexgroup.terms import Cross, Dir, Pitch, Pt, Term, parse_term
from dexgroup.witness import Valuation

RULES = default_rules()
BY_ID = {r.id: r for r in RULES}
MARGIN = 0.2  # generic conditions hold with at least this much room (unit-scale geometry)
EXACT = 1e-9  # special positions hold to this
ATTEMPTS = 50  # draws before the instantiator gives up
VALUATIONS = 2  # random geometries per rule
SAMPLES = 1  # sampled elements per side and geometry (least squares over every factor: the cost)

# A term variable `_X` stands for any term: it gets one of these, with fresh names.
TERM_TEMPLATES = ("S(Q{s})", "C(Q{s}, q{s})", "R(Q{s}, q{s})·T(r{s})", "G(q{s})")


SELF = {"point": Pt, "direction": Dir, "pitch": Pitch}  # a variable bound to itself


class Uninstantiable(Exception):
    """The instantiator does not know a variable kind or a condition, or cannot meet the conditions."""


# -- directions named in conditions: `u`, `line(A, B)`, `cross(u, v)` --------------

_LINE = re.compile(r"line\(\s*(\w+)\s*,\s*(\w+)\s*\)$")
_CROSS = re.compile(r"cross\(\s*(\w+)\s*,\s*(\w+)\s*\)$")
_NAME = re.compile(r"\w+$")


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def direction(arg: str, val: Valuation) -> np.ndarray:
    if m := _LINE.match(arg):
        return _unit(val.points[m[2]] - val.points[m[1]])
    if m := _CROSS.match(arg):
        return _unit(np.cross(val.directions[m[1]], val.directions[m[2]]))
    if _NAME.match(arg) and arg in val.directions:
        return val.directions[arg]
    raise Uninstantiable(f"cannot read the direction '{arg}'")


def _sine(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(np.cross(a, b)))


def _normal(val: Valuation, n: str) -> np.ndarray:
    t1, t2 = val.tangents[n]
    return np.cross(t1, t2)


def _projected_area(u, a, b, c) -> float:
    """Twice the area of the triangle of the axes through a, b, c along u, seen along u."""
    return abs(float(np.dot(np.cross(b - a, c - a), u)))


def _cosine(a: np.ndarray, b: np.ndarray) -> float:
    return abs(float(np.dot(a, b)))


# Conditions on two directions: the measure, and whether it must vanish (a special
# position, exactly) or stay clear of zero (generic, by MARGIN).
PAIRS = {"parallel": (_sine, True), "perpendicular": (_cosine, True),
         "nonparallel": (_sine, False), "nonperpendicular": (_cosine, False)}


def holds(name: str, args: tuple[str, ...], val: Valuation) -> bool:
    """Does the condition hold at the valuation (generic ones with MARGIN to spare)?"""
    P = val.points
    if name in PAIRS:
        measure, special = PAIRS[name]
        m = measure(direction(args[0], val), direction(args[1], val))
        return m < EXACT if special else m > MARGIN
    if name == "distinct":
        return all(np.linalg.norm(P[a] - P[b]) > MARGIN for i, a in enumerate(args) for b in args[i + 1 :])
    if name == "noncollinear":
        u, a, b, c = direction(args[0], val), P[args[1]], P[args[2]], P[args[3]]
        return _projected_area(u, a, b, c) > MARGIN
    if name == "noncoplanar":
        return abs(float(np.linalg.det(np.array([direction(a, val) for a in args])))) > MARGIN
    if name == "off-axis":
        a, b, u = P[args[0]], P[args[1]], direction(args[2], val)
        return _sine(a - b, u) > MARGIN
    if name == "transversal":
        return _cosine(direction(args[0], val), _normal(val, args[1])) > MARGIN
    if name == "ordered":
        return True  # about names: variables bind to points named by the rule's own names
    raise Uninstantiable(f"the property test does not know the condition '{name}'")


# -- instantiation -----------------------------------------------------------------


class RuleValuation(Valuation):
    """A Valuation that reads `cross(u, v)` of parallel u, v (a negative control puts them
    there) as some direction perpendicular to u, where the plain one would give NaN."""

    def direction(self, d):
        if isinstance(d, Cross):
            u, v = self.directions[d.u], self.directions[d.v]
            if _sine(u, v) < EXACT:
                return _unit(np.cross(u, np.eye(3)[np.argmin(np.abs(u))]))
        return super().direction(d)


@dataclass
class Instance:
    """A rule's two sides with term variables replaced, and what their names mean."""

    lhs: Term
    rhs: Term
    kinds: dict[str, str]  # variable -> point, direction, pitch
    conditions: list[tuple[str, tuple[str, ...]]] = field(default_factory=list)


def instance(rule: Rule, rng) -> Instance:
    """The rule's sides with each term variable `_X` bound to a random small term, every
    other variable to itself (derive.instantiate, as the engine binds a match)."""
    kinds = _variables(rule.rhs, _variables(rule.lhs, {}))
    binding, fresh = {}, {}
    for name, kind in kinds.items():
        if kind == "term":
            template = TERM_TEMPLATES[rng.integers(len(TERM_TEMPLATES))]
            binding[name] = parse_term(template.format(s=name))
            _variables(binding[name], fresh)
        elif kind in SELF:
            binding[name] = SELF[kind](name)
        else:
            raise Uninstantiable(f"variable '{name}' of unknown kind '{kind}'")
    kinds = {n: k for n, k in kinds.items() if k != "term"} | fresh
    conditions = [(c.name, c.args) for c in rule.conditions]
    return Instance(instantiate(rule.lhs, binding), instantiate(rule.rhs, binding), kinds, conditions)


class _Classes:
    """Parallel classes of direction names (union-find)."""

    def __init__(self, names):
        self.parent = {n: n for n in names}

    def find(self, n):
        while self.parent[n] != n:
            n = self.parent[n]
        return n

    def union(self, a, b):
        self.parent[self.find(b)] = self.find(a)


def _is_name(arg: str, kinds: dict, kind: str) -> bool:
    return kinds.get(arg) == kind


def _draw(inst: Instance, rng) -> Valuation:
    """One random valuation that meets the special positions by construction."""
    kinds = inst.kinds
    dirs = sorted(n for n, k in kinds.items() if k == "direction")
    points = sorted(n for n, k in kinds.items() if k == "point")
    classes = _Classes(dirs)
    perps: list[tuple[str, str]] = []  # between direction names
    placed: list[tuple[str, str, str, str]] = []  # (B, A, relation, u): B placed from A along / across u
    for name, args in inst.conditions:
        if name not in ("parallel", "perpendicular"):
            continue
        a, b = args
        if _is_name(a, kinds, "direction") and _is_name(b, kinds, "direction"):
            if name == "parallel":
                classes.union(a, b)
            else:
                perps.append((a, b))
            continue
        line, other = (a, b) if _LINE.match(a) else (b, a)
        m = _LINE.match(line)
        if m and _is_name(other, kinds, "direction"):
            placed.append((m[2], m[1], name, other))
            continue
        raise Uninstantiable(f"cannot place {name}({a}, {b})")

    # Directions: one random unit vector a class, orthogonal to the earlier classes it must be ⟂ to.
    vectors: dict[str, np.ndarray] = {}
    for d in dirs:
        root = classes.find(d)
        if root in vectors:
            continue
        against = [vectors[classes.find(o)] for a, b in perps for s, o in ((a, b), (b, a))
                   if classes.find(s) == root and classes.find(o) in vectors]
        v = rng.normal(size=3)
        if against:
            U, sv, _ = np.linalg.svd(np.array(against).T, full_matrices=False)
            Q = U[:, sv > EXACT]  # the span of what v must be perpendicular to
            v = v - Q @ (Q.T @ v)
        vectors[root] = _unit(v)
    directions = {d: vectors[classes.find(d)] for d in dirs}

    pts = {p: rng.normal(size=3) for p in points}
    for b, a, relation, u in placed:
        w = directions[u]
        step = w if relation == "parallel" else _unit(np.cross(w, rng.normal(size=3)))
        pts[b] = pts[a] + rng.choice([-1, 1]) * rng.uniform(0.5, 1.5) * step
    tangents = {}
    for p in points:  # two orthonormal tangent axes at each point, about a random normal
        n = _unit(rng.normal(size=3))
        t1 = _unit(np.cross(n, rng.normal(size=3)))
        tangents[p] = (t1, np.cross(n, t1))
    pitches = {n: float(rng.choice([-1, 1]) * rng.uniform(0.2, 1.0)) for n, k in kinds.items() if k == "pitch"}
    return RuleValuation(points=pts, directions=directions, tangents=tangents, pitches=pitches)


def valuation(inst: Instance, rng, transform=None) -> Valuation:
    """A random valuation meeting every condition of the instance (after `transform`, if given)."""
    for _ in range(ATTEMPTS):
        val = _draw(inst, rng)
        if transform is not None:
            transform(val)
        if all(holds(name, args, val) for name, args in inst.conditions):
            return val
    raise Uninstantiable(f"no random geometry met {inst.conditions} in {ATTEMPTS} draws")


def seed_of(rule: Rule) -> int:
    return zlib.crc32(rule.id.encode())


def compare_rule(rule: Rule, conditions=None, transform=None) -> list[tuple[Valuation, Comparison]]:
    """The rule's two sides compared at VALUATIONS random geometries, one Comparison each.

    `conditions` replace the rule's own (as (name, args) pairs) and `transform` moves
    each drawn geometry before the conditions are checked: the negative controls."""
    seed = seed_of(rule)
    rng = np.random.default_rng(seed)
    inst = instance(rule, rng)
    if conditions is not None:
        inst.conditions = list(conditions)
    out = []
    for k in range(VALUATIONS):
        val = valuation(inst, rng, transform)
        out.append((val, compare_at(inst.lhs, inst.rhs, [val], [seed + k], samples=SAMPLES)))
    return out


def sound(rule: Rule, cmp: Comparison) -> bool:
    """`=`: same dimension, same tangent space, samples of each side in the other;
    `⊆`: samples of the left side in the right one, and no larger dimension."""
    if rule.relation == "=":
        return cmp.equal
    return cmp.lhs_in_rhs and cmp.lhs_dim <= cmp.rhs_dim


def check_rule(rule: Rule) -> None:
    try:
        comparisons = compare_rule(rule)
    except Uninstantiable as exc:
        pytest.fail(f"rule {rule.id} ({rule.path}:{rule.line}) has no property test: {exc}")
    for _, cmp in comparisons:
        assert sound(rule, cmp), f"{rule} fails at seed {cmp.seeds}: {cmp}"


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


# (rule, the condition given up, how the geometry is moved where it fails)
NEGATIVE = [
    pytest.param("gen-G-3R", "noncollinear", _on_plane("C", "A", "B", "u"), id="gen-G-3R:C-on-the-plane-of-A,B"),
    pytest.param("gen-S-3R", "noncoplanar", _along("w", "u", "v"), id="gen-S-3R:w-in-the-plane-of-u,v"),
    pytest.param("gen-S-RS2", "transversal", _tangent("u", "N"), id="gen-S-RS2:u-tangent-at-N"),
    pytest.param("gen-P-TT", "nonparallel", _along("v", "u"), id="gen-P-TT:u-parallel-v"),
    pytest.param("int-G-G", "nonparallel", _along("v", "u"), id="int-G-G:u-parallel-v"),
    pytest.param("int-GS-GS", "nonparallel", _on_axis("B", "A", "u"), id="int-GS-GS:line(A,B)-parallel-u"),
    pytest.param("int-GR-GS", "noncollinear", _on_plane("C", "A", "B", "u"), id="int-GR-GS:C-on-the-plane-of-A,B"),
    pytest.param("hv-R-S-off", "off-axis", _on_axis("B", "A", "u"), id="hv-R-S-off:B-on-the-axis"),
    pytest.param("hv-R-S-on", "parallel", None, id="hv-R-S-on:B-off-the-axis"),
    pytest.param("hv-C-C-par", "off-axis", _on_axis("B", "A", "u"), id="hv-C-C-par:B-on-the-axis"),
    pytest.param("hv-C-X", "nonparallel", _along("v", "u"), id="hv-C-X:u-parallel-v"),
    pytest.param("hv-T-G-perp", "perpendicular", _tilted("v", "u"), id="hv-T-G-perp:v-not-perpendicular"),
    pytest.param("hv-C-Y-perp", "perpendicular", _tilted("v", "u"), id="hv-C-Y-perp:v-not-perpendicular"),
    pytest.param("hv-T-G", "nonperpendicular", _perpendicular("v", "u"), id="hv-T-G:u-perpendicular-v"),
    pytest.param("hv-C-G", "nonperpendicular", _perpendicular("v", "u"), id="hv-C-G:u-perpendicular-v"),
    pytest.param("abs-T-G", "perpendicular", _tilted("v", "u"), id="abs-T-G:v-not-perpendicular"),
]


@pytest.mark.parametrize("rule_id, violated, move", NEGATIVE)
def test_rule_fails_where_its_conditions_do_not_hold(rule_id, violated, move):
    rule = BY_ID[rule_id]
    kept = [(c.name, c.args) for c in rule.conditions if c.name != violated]
    dropped = [(c.name, c.args) for c in rule.conditions if c.name == violated]
    assert dropped, f"{rule_id} has no condition {violated}"
    for val, cmp in compare_rule(rule, kept, move):
        assert not any(holds(name, args, val) for name, args in dropped)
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
    if new:
        monkeypatch.setitem(CONDITIONS, new, 3)
    rule = _rule(match, result, when)
    with pytest.raises(pytest.fail.Exception, match="has no property test"):
        check_rule(rule)
