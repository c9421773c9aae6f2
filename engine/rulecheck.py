"""The numeric property check of a rule (ENGINE.md §3): a rule is trusted once it holds.

A rule is a theorem: for every geometry meeting its side conditions, both sides
agree near the identity. The check instantiates the rule's variables with
random numbers that meet the conditions (the special positions exactly, the
generic ones with a margin), and compares the two sides with the certificate's
`compare_at`: same generic dimension, same tangent space at the identity, and
sampled elements of each side found in the other (for a `within` rule, only
left in right, and no larger dimension).

A rule whose variables or conditions the instantiator does not know cannot be
checked, and is not trusted: the verdict says so rather than passing it. The
check is seeded by the rule's id, so a rule gets the same verdict every run.
"""

from __future__ import annotations

import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import lie
from .algebra.terms import Cross, Dir, LineDir, Pitch, Pt, Sub, Term
from .certificate import Comparison, compare_at
from .conditions import CONDITIONS, EXACT
from .errors import DexgroupError, Note
from .language.expressions import parse_term
from .numeric import NumericLimit, tangent_at_identity
from .ruleset import Condition, Rule, _variables
from .witness import Valuation

ATTEMPTS = 50  # draws before the instantiator gives up
VALUATIONS = 2  # random geometries per rule
SAMPLES = 1  # sampled elements per side and geometry (least squares over every factor: the cost)

# A term variable `_X` stands for any term: it gets one of these, with fresh names;
# one named by a `subgroup` condition gets one of the subgroups.
TERM_TEMPLATES = ("S(Q{s})", "C(Q{s}, q{s})", "R(Q{s}, q{s})·T(r{s})", "G(q{s})")
SUBGROUP_TEMPLATES = ("S(Q{s})", "C(Q{s}, q{s})", "G(q{s})", "R(Q{s}, q{s})", "T(q{s})")

SELF = {"point": Pt, "direction": Dir, "pitch": Pitch}  # a variable bound to itself


class Uninstantiable(Exception):
    """The instantiator does not know a variable kind or a condition, or cannot meet the conditions.
    `condition` names the condition at fault, when one is."""

    def __init__(self, message: str, condition: str | None = None):
        super().__init__(message)
        self.condition = condition


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _sine(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(np.cross(a, b)))


def holds(condition: Condition, val: Valuation, rule=None) -> bool:
    """Does the condition hold at the valuation (generic ones with MARGIN to spare)? Its
    measure is the one registered with it (engine/conditions.py); one about the whole rule
    (`general`) also reads `rule`, the instance whose condition it is."""
    spec = CONDITIONS.get(condition.name)
    if spec is None or spec.measure is None:
        raise Uninstantiable(f"the property test does not know the condition '{condition.name}'", condition.name)
    if spec.whole:
        if rule is None:
            raise Uninstantiable(f"the condition {condition} is measured against its rule", condition.name)
        return bool(spec.measure(val, *condition.args, condition=condition, rule=rule))
    return bool(spec.measure(val, *condition.args))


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
    conditions: list[Condition] = field(default_factory=list)  # on the geometry
    terms: dict[str, Term] = field(default_factory=dict)  # term variable -> the term it stands for


def instance(rule: Rule, rng, conditions=None) -> Instance:
    """The rule's sides with each term variable `_X` bound to a random small term, every
    other variable to itself (derive.instantiate, as the engine binds a match).

    `conditions` replace the rule's own; those about terms (`subgroup(_H)`) are met
    here, by the choice of template, and leave the list."""
    from .derive import instantiate  # the engine's own substitution

    conditions = list(rule.conditions if conditions is None else conditions)
    kinds = _variables(rule.rhs, _variables(rule.lhs, {}))
    wants_subgroup = set()
    about_terms = [c for c in conditions if c.name in CONDITIONS and CONDITIONS[c.name].about_terms]
    for c in about_terms:
        for a in c.args:
            if kinds.get(getattr(a, "name", None)) != "term":
                raise Uninstantiable(f"condition {c} must name a term variable", c.name)
            wants_subgroup.add(a.name)
    binding, fresh, terms = {}, {}, {}
    for name, kind in kinds.items():
        if kind == "term":
            pool = SUBGROUP_TEMPLATES if name in wants_subgroup else TERM_TEMPLATES
            template = pool[rng.integers(len(pool))]
            binding[name] = terms[name] = parse_term(template.format(s=name))
            _variables(binding[name], fresh)
        elif kind in SELF:
            binding[name] = SELF[kind](name)
        else:
            raise Uninstantiable(f"variable '{name}' of unknown kind '{kind}'")
    kinds = {n: k for n, k in kinds.items() if k != "term"} | fresh
    geometric = [c for c in conditions if c not in about_terms]
    return Instance(instantiate(rule.lhs, binding), instantiate(rule.rhs, binding), kinds, geometric, terms)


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


def _draw(inst: Instance, rng) -> Valuation:
    """One random valuation that meets the special positions by construction."""
    kinds = inst.kinds
    dirs = sorted(n for n, k in kinds.items() if k == "direction")
    points = sorted(n for n, k in kinds.items() if k == "point")
    classes = _Classes(dirs)
    perps: list[tuple[str, str]] = []  # between direction names
    placed: list[tuple[str, str, str, str]] = []  # (B, A, relation, u): B placed from A along / across u
    for c in inst.conditions:
        if c.name not in ("parallel", "perpendicular"):
            continue
        a, b = c.args
        if isinstance(a, Dir) and isinstance(b, Dir):
            if c.name == "parallel":
                classes.union(a.name, b.name)
            else:
                perps.append((a.name, b.name))
            continue
        line, other = (a, b) if isinstance(a, LineDir) else (b, a)
        if isinstance(line, LineDir) and isinstance(other, Dir):
            placed.append((line.q, line.p, c.name, other.name))
            continue
        raise Uninstantiable(f"cannot place {c}", c.name)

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
    # A pitch variable matches every pitch but 0 (terms.Sub): draw both signs, over two decades.
    pitches = {n: float(rng.choice([-1, 1]) * 10 ** rng.uniform(-1, 1)) for n, k in kinds.items() if k == "pitch"}
    return RuleValuation(points=pts, directions=directions, tangents=tangents, pitches=pitches)


def _holds(c: Condition, val: Valuation, inst: Instance) -> bool:
    try:
        return holds(c, val, inst)
    except KeyError as exc:  # a name the valuation has no value for
        raise Uninstantiable(f"condition {c} names {exc}, which the instance does not bind", c.name) from None


def valuation(inst: Instance, rng, transform=None) -> Valuation:
    """A random valuation meeting every condition of the instance (after `transform`, if given)."""
    for _ in range(ATTEMPTS):
        val = _draw(inst, rng)
        if transform is not None:
            transform(val)
        if all(_holds(c, val, inst) for c in inst.conditions):
            return val
    wanted = ", ".join(map(str, inst.conditions))
    raise Uninstantiable(f"no random geometry met {wanted} in {ATTEMPTS} draws", "")


def seed_of(rule: Rule) -> int:
    return zlib.crc32(rule.id.encode())


@dataclass
class Trial:
    """One random geometry of a check: the instance, its valuation and the comparison there."""

    instance: Instance
    valuation: Valuation
    comparison: Comparison


def _samples(inst: Instance) -> int:
    """Sampled elements per side. None where a side is D: a set whose tangent space at the
    identity is all six directions contains a neighbourhood of the identity (inverse function
    theorem), so equal dimensions and tangent spaces already decide, and every element lies
    in D; sampling would only cost the least squares over the most parameters."""
    return 0 if Sub("D") in (inst.lhs, inst.rhs) else SAMPLES


def trials(rule: Rule, conditions=None, transform=None) -> list[Trial]:
    """The rule's two sides compared at VALUATIONS random geometries.

    A rule with term variables draws its terms again for each geometry, so that
    its check covers more than one shape of term. `conditions` replace the
    rule's own and `transform` moves each drawn
    geometry before the conditions are checked: the negative controls."""
    seed = seed_of(rule)
    rng = np.random.default_rng(seed)
    out = []
    for k in range(VALUATIONS):
        inst = instance(rule, rng, conditions)
        val = valuation(inst, rng, transform)
        out.append(Trial(inst, val, compare_at(inst.lhs, inst.rhs, [val], [seed + k], samples=_samples(inst))))
    return out


def compare_rule(rule: Rule, conditions=None, transform=None) -> list[tuple[Valuation, Comparison]]:
    """(valuation, comparison) for each geometry of `trials`."""
    return [(t.valuation, t.comparison) for t in trials(rule, conditions, transform)]


def sound(rule: Rule, cmp: Comparison) -> bool:
    """`=`: same dimension, same tangent space, samples of each side in the other;
    `⊆`: samples of the left side in the right one, and no larger dimension."""
    if rule.relation == "=":
        return cmp.equal
    return cmp.lhs_in_rhs and cmp.lhs_dim <= cmp.rhs_dim


# -- verdicts ------------------------------------------------------------------------


@dataclass
class RuleCheck:
    """The verdict on one rule: 'holds', 'fails' or 'cannot-check', with the evidence."""

    rule: Rule
    verdict: str
    evidence: str
    seconds: float
    condition: str | None = None  # for cannot-check: the condition the instantiator does not know
    trials: list[Trial] = field(default_factory=list)

    @property
    def holds(self) -> bool:
        return self.verdict == "holds"

    def to_json(self) -> dict:
        return {"id": self.rule.id, "file": self.rule.path, "line": self.rule.line, "verdict": self.verdict,
                "evidence": self.evidence, "seconds": round(self.seconds, 3)}


def _evidence(rule: Rule, trial: Trial, k: int) -> str:
    """What the numbers say at a geometry where the rule does not hold."""
    inst, val, cmp = trial.instance, trial.valuation, trial.comparison
    tl, tr = tangent_at_identity(inst.lhs, val), tangent_at_identity(inst.rhs, val)
    common = lie.intersect(tl, tr).shape[1] if tl.shape[1] and tr.shape[1] else 0
    out = [f"at random geometry {k + 1} of {VALUATIONS} meeting its conditions"]
    if inst.terms:
        out[0] += " (" + ", ".join(f"{n} = {t}" for n, t in sorted(inst.terms.items())) + ")"
    out.append(f"the left side has dimension {cmp.lhs_dim}, the right side {cmp.rhs_dim}")
    if cmp.same_tangent:
        out.append(f"their tangent spaces at the identity agree ({tl.shape[1]}-dimensional)")
    else:
        out.append(f"their tangent spaces at the identity differ: {tl.shape[1]} and {tr.shape[1]} dimensions, "
                   f"{common} in common")
    if not cmp.lhs_in_rhs:
        out.append("a sampled element of the left side is not in the right side")
    if rule.relation == "=" and not cmp.rhs_in_lhs:
        out.append("a sampled element of the right side is not in the left side")
    return "; ".join(out)


def check_rule(rule: Rule) -> RuleCheck:
    """Property-check one rule: seeded by its id, VALUATIONS geometries."""
    start = time.perf_counter()
    try:
        done = trials(rule)
    except Uninstantiable as exc:
        return RuleCheck(rule, "cannot-check", str(exc), time.perf_counter() - start, exc.condition)
    except (NumericLimit, np.linalg.LinAlgError) as exc:
        return RuleCheck(rule, "cannot-check", f"the numbers cannot decide: {exc}", time.perf_counter() - start)
    for k, t in enumerate(done):
        if not sound(rule, t.comparison):
            return RuleCheck(rule, "fails", _evidence(rule, t, k), time.perf_counter() - start, trials=done)
    c = done[0].comparison
    how = f"dimension {c.lhs_dim}" + (f" ⊆ {c.rhs_dim}" if rule.relation == "⊆" and c.rhs_dim != c.lhs_dim else "")
    return RuleCheck(rule, "holds", f"{how}, at {VALUATIONS} random geometries", time.perf_counter() - start,
                     trials=done)


def refusal(check: RuleCheck, text: str | None = None) -> DexgroupError:
    """A located error for a rule that does not hold or cannot be checked: it points at the
    rule's id on its line, with a note at the clause concerned."""
    rule = check.rule
    if text is None and rule.path and Path(rule.path).is_file():
        text = Path(rule.path).read_text(encoding="utf-8")
    notes = []
    if check.verdict == "fails":
        result = "gives" if rule.relation == "=" else "within"
        message = f"rule {rule.id} does not hold, so it is not used: {check.evidence}"
        notes.append(Note(f"the rule claims {rule.lhs} {rule.relation} {rule.rhs}"
                          + (f" when {', '.join(map(str, rule.conditions))}" if rule.conditions else ""),
                          rule.span(result)))
        label = "rule-fails"
    else:
        message = f"rule {rule.id} cannot be checked numerically, so it is not used: {check.evidence}"
        named = [c for c in rule.conditions if check.condition and c.name == check.condition]
        if named:
            notes.append(Note(f"the property check does not know how to meet {named[0]}", named[0].span))
        elif check.condition == "" and rule.conditions:
            notes.append(Note("no geometry met these conditions", rule.span("when")))
        label = "rule-unchecked"
    return DexgroupError(message, path=rule.path or "<rules>", span=rule.span("rule"), text=text, label=label,
                         notes=notes)


def trusted_rules(paths) -> tuple[Rule, ...]:
    """The shipped tables and the rules of `paths`, once every rule of `paths` holds.

    The shipped rules are checked by the test-suite; a user's rules are checked
    here, every run (nothing is cached), and the first that does not hold is a
    located error."""
    from .resources import data_dir
    from .ruleset import load_rules

    paths = [Path(p) for p in paths]
    rules = load_rules(sorted(data_dir("rules").glob("*.rules")) + paths)
    mine = {str(p) for p in paths}
    for r in rules:
        if r.path in mine:
            check = check_rule(r)
            if not check.holds:
                raise refusal(check)
    return rules
