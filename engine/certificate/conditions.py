"""Side conditions of rules at numbers: each condition's measure, random geometry that meets a
rule's conditions, and general position.

- The **measure** of a condition (registered under its name in `dexgroup.rulebook.conditions`)
  says whether it holds at a random geometry (a `Valuation`): the special positions exactly,
  the generic ones with `MARGIN` to spare. A condition about terms (`subgroup`) has none: the
  instantiator meets it by its choice of term.
- The **instantiator** binds a rule's variables to random numbers meeting its conditions (the
  special positions by construction, then drawing until every measure holds): the property
  check of a rule (rulecheck.py) compares the rule's two sides there.
- **General position**, the condition of a learned rule (dexgroup.naming.learn): `general(names)`
  holds where no incidence among the named points and directions holds except those the rule's
  other conditions force (that hold at every geometry meeting them). A rule learned from one
  hand was property-checked at random geometry meeting its conditions, so it is trusted only
  where the geometry is that generic. `general_position` decides it at the hand's witness, a
  random solution of its relations: an incidence zero there holds for the hand (declared,
  implied, or an accident of the draw), and then the condition fails. The derivation decides
  `general` from the relations alone and records it as an assumption of its step; the analysis's
  guard checks each recorded one here, and a step whose assumption fails is refuted.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from itertools import combinations

import numpy as np

from ..algebra.terms import Cross, Dir, LineDir, Meet, Phrase, Pitch, Product, Pt, Sub, Term, note_names
from ..derivation.matching import instantiate
from ..errors import DexgroupError
from ..language.expressions import parse_term
from ..rulebook.conditions import CONDITIONS
from ..rulebook.ruleset import Condition, Rule, _variables
from .witness import Valuation, make_witness

MARGIN = 0.2  # generic conditions hold with at least this much room (unit-scale geometry)


EXACT = 1e-9  # special positions hold to this
ATTEMPTS = 50  # draws before the instantiator gives up


# -- numeric measures ----------------------------------------------------------------


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def vector(d, val):
    """The unit vector of a direction argument (`u`, `line(A, B)`, `cross(u, v)`) at a valuation."""
    return val.direction(d)


def _sine(a, b) -> float:
    return float(np.linalg.norm(np.cross(a, b)))


def _cosine(a, b) -> float:
    return abs(float(np.dot(a, b)))


def _normal(val, n):
    t1, t2 = val.tangents[n.name]
    return np.cross(t1, t2)


def _det(rows) -> float:
    return abs(float(np.linalg.det(np.array(rows))))


def _moments(val, n, *rest, translation=False):
    N = val.points[n.name]
    axes = [(val.points[rest[i].name], vector(rest[i + 1], val)) for i in range(0, len(rest), 2)]
    rows = [np.cross(a - N, u) for a, u in axes]
    if translation:
        rows.append(axes[0][1])  # the translation of C(A, u)
    return _det(rows) > MARGIN


# -- general position: the condition of a learned rule -----------------------------------

GENERAL_TOL = 1e-7  # an incidence below this at a hand's witness holds there (witnesses solve to ~1e-10)


GENERAL_MARGIN = 1e-5  # in the property check, an incidence the conditions do not force is at least this …


# … and the coarse ones (two points, two of the named directions) MARGIN, as `distinct`, `nonparallel` …
FORCED_DRAWS = 2  # an incidence the other conditions force is zero at each of this many random geometries


FORCED_GAP = 1e-6  # … and a draw with one between EXACT and this is drawn again: it would tell nothing


@lru_cache(maxsize=32)
def _layout(n_dirs: int, n_tangents: int, n_points: int):
    """Where the incidences of `incidences` stand. The directions Δ, in order: the named ones,
    the tangent axes, line(P, Q) for every two points, cross(u, v) for every two named ones.
    Returns the point pairs, the direction pairs, the coplanar triples and which incidences are
    coarse (between two points, or two named directions)."""
    g = n_dirs + n_tangents  # the axes' directions
    lines = list(combinations(range(n_points), 2))
    line = {pq: g + k for k, pq in enumerate(lines)}
    n = g + len(lines) + n_dirs * (n_dirs - 1) // 2
    pairs = np.triu_indices(n, 1)
    triples = list(combinations(range(g), 3))  # three directions in a plane
    triples += [(a, b, k) for a, b in combinations(range(g), 2) for k in line.values()]  # two axes in a plane
    for p in range(n_points):
        at = [line[(min(p, q), max(p, q))] for q in range(n_points) if q != p]
        triples += [(a, k, m) for a in range(g) for k, m in combinations(at, 2)]  # a plane of three points ∥ u
        triples += list(combinations(at, 3))  # four points in a plane
    coarse = np.concatenate([np.ones(len(lines), bool), (pairs[1] < n_dirs), (pairs[1] < n_dirs),
                             np.zeros(len(triples), bool)])
    return np.array(lines, dtype=int).reshape(-1, 2), pairs, np.array(triples, dtype=int).reshape(-1, 3), coarse


def incidences(points, dirs, tangents=()):
    """The incidence measures of points and directions, each ≥ 0 and zero where the incidence
    holds: two points coincide (distance, over the larger of 1 and the points' distance from the
    origin); among the directions Δ (those given, the `tangents` axes, line(P, Q) for every two
    points, cross(u, v) for every two given directions) two parallel (sine) or perpendicular
    (cosine); and, as determinants, three of the given directions and tangents in a plane, two of
    them and a line(P, Q) in a plane (two axes that meet or are parallel), one of them and the
    plane of three points, four points in a plane. With the pairs these cover a point on an axis
    (line(P, Q) ∥ u), three collinear points and the relations of the cross products. A degenerate
    direction (line(P, P), cross(u, u)) is zero: every incidence with it holds."""

    def unit(v):
        n = float(np.linalg.norm(v))
        return v / n if n > EXACT else np.zeros(3)

    P = np.array(points, dtype=float).reshape(-1, 3)
    given = [unit(np.asarray(d, dtype=float)) for d in dirs]
    lines, (k, m), triples, _ = _layout(len(given), len(tangents), len(P))
    D = np.array([*given, *(unit(np.asarray(t, dtype=float)) for t in tangents),
                  *(unit(P[q] - P[p]) for p, q in lines),
                  *(unit(np.cross(u, v)) for u, v in combinations(given, 2))]).reshape(-1, 3)
    G = D @ D.T
    size = np.einsum("ij,ij->i", D, D)  # 1, or 0 for a degenerate direction
    scale = max(1.0, float(np.max(np.linalg.norm(P, axis=1)))) if len(P) else 1.0
    return np.concatenate([
        np.linalg.norm(P[lines[:, 1]] - P[lines[:, 0]], axis=1) / scale,
        np.sqrt(np.clip(size[k] * size[m] - G[k, m] ** 2, 0.0, None)),
        np.abs(G[k, m]),
        np.abs(np.einsum("ij,ij->i", np.cross(D[triples[:, 0]], D[triples[:, 1]]), D[triples[:, 2]])),
    ])


def _s2_points(rule) -> frozenset:
    """The points of the S2(N) factors of a rule (or instance): their tangent axes are geometry too."""
    out = set()

    def walk(t):
        if isinstance(t, (Product, Meet)):
            for x in (t.factors if isinstance(t, Product) else t.parts):
                walk(x)
        elif isinstance(t, Sub) and t.kind == "S2":
            out.add(t.args[0].name)

    walk(rule.lhs)
    walk(rule.rhs)
    return frozenset(out)


def _measures(geo, args, stated, s2: frozenset):
    """The incidences of the arguments at a witness or valuation; `stated` are the condition's
    own arguments (the rule's variables), which say which points are those of an S2 factor."""
    tangents = [t for a, v in zip(args, stated) if isinstance(v, Pt) and v.name in s2 for t in geo.tangents[a.name]]
    return incidences([geo.point(a) for a in args if isinstance(a, Pt)],
                      [geo.direction(a) for a in args if not isinstance(a, Pt)], tangents)


def _others(rule, this) -> tuple:
    """The rule's other conditions about the geometry: those the property check meets by drawing."""
    return tuple(c for c in rule.conditions if c != this and c.name in CONDITIONS
                 and c.name in MEASURES
                 and not CONDITIONS[c.name].about_terms and not CONDITIONS[c.name].whole)


@lru_cache(maxsize=64)
def _forced(this, others: tuple, s2: frozenset) -> tuple:
    """For each incidence of `this` (a `general` condition over the rule's variables): does it
    hold at every geometry meeting `others`? Yes where it is zero at FORCED_DRAWS random ones,
    drawn as the property check draws them (seeded by the conditions: the same answer every run).
    Raises rulecheck.Uninstantiable where no geometry meets `others`."""
    kinds: dict[str, str] = {}
    for c in (this, *others):
        for a in c.args:
            note_names(a, kinds)
    inst = Instance(None, None, kinds, list(others))  # no sides: only the geometry is drawn
    rng = np.random.default_rng(zlib.crc32(f"{this}; {', '.join(map(str, others))}".encode()))
    forced: np.ndarray | None = None
    for _ in range(FORCED_DRAWS):
        for _ in range(ATTEMPTS):  # a draw with an incidence near zero but not zero tells nothing
            x = _measures(valuation(inst, rng), this.args, this.args, s2)
            if not ((x > EXACT) & (x < FORCED_GAP)).any():
                break
        else:
            raise Uninstantiable(f"no random geometry meeting the other conditions put {this} clear of its "
                                 f"incidences in {ATTEMPTS} draws", this.name)
        forced = (x <= EXACT) if forced is None else forced & (x <= EXACT)
    assert forced is not None  # FORCED_DRAWS ≥ 1
    return tuple(bool(z) for z in forced)


def general_position(hand, args, condition, rule, seed: int = 0):
    """`general(args)` for the hand (the check of a `rulebook.conditions.GeneralAssumption`), at
    its witness of `seed`: every incidence the rule does not force is clear of zero there. Fails where
    that cannot be decided: the hand has no witness, or an incidence is zero at it."""
    s2 = _s2_points(rule)
    try:
        forced = np.array(_forced(condition, _others(rule, condition), s2), dtype=bool)  # () for no incidence
        x = _measures(make_witness(hand, seed), args, condition.args, s2)
    except (DexgroupError, Uninstantiable, KeyError):
        return False, None
    if (x[~forced] <= GENERAL_TOL).any():
        return False, None
    return True, Phrase(*_listed(args), " in general position (at the witness, no incidence among them "
                        "that the rule does not state)")


def _general_measure(val, *args, condition, rule) -> bool:
    s2 = _s2_points(rule)
    free = ~np.array(_forced(condition, _others(rule, condition), s2), dtype=bool)
    x = _measures(val, args, condition.args, s2)
    n_points = sum(isinstance(a, Pt) for a in args)
    coarse = _layout(len(args) - n_points, 2 * sum(a.name in s2 for a in condition.args if isinstance(a, Pt)),
                     n_points)[3]
    return bool((x[free] > np.where(coarse, MARGIN, GENERAL_MARGIN)[free]).all())


def _listed(xs) -> list:
    """The pieces of "x1, x2, x3" for a Phrase."""
    out: list = []
    for k, x in enumerate(xs):
        out += [", "] * (k > 0) + [x]
    return out


# -- the measures, by condition --------------------------------------------------------------

MEASURES: dict[str, Callable[..., bool]] = {
    "parallel": lambda val, u, v: _sine(vector(u, val), vector(v, val)) < EXACT,
    "perpendicular": lambda val, u, v: _cosine(vector(u, val), vector(v, val)) < EXACT,
    "nonparallel": lambda val, u, v: _sine(vector(u, val), vector(v, val)) > MARGIN,
    "nonperpendicular": lambda val, u, v: _cosine(vector(u, val), vector(v, val)) > MARGIN,
    "distinct": lambda val, *pts: all(np.linalg.norm(val.points[a.name] - val.points[b.name]) > MARGIN
                                      for i, a in enumerate(pts) for b in pts[i + 1 :]),
    "noncollinear": lambda val, u, a, b, c: abs(float(np.dot(np.cross(val.points[b.name] - val.points[a.name],
                                                                      val.points[c.name] - val.points[a.name]),
                                                             vector(u, val)))) > MARGIN,
    "noncoplanar": lambda val, u, v, w: _det([vector(u, val), vector(v, val), vector(w, val)]) > MARGIN,
    "off-axis": lambda val, a, b, u: _sine(val.points[a.name] - val.points[b.name], vector(u, val)) > MARGIN,
    "transversal": lambda val, u, n: _cosine(vector(u, val), _normal(val, n)) > MARGIN,
    "ordered": lambda val, a, b: True,  # about names: the check binds variables to the rule's own names
    "spanning": _moments,
    "spanning-c": lambda val, *a: _moments(val, *a, translation=True),
    "general": _general_measure,
    "nonzero": lambda val, p: abs(val.pitches[p.value]) > MARGIN,
}
assert set(MEASURES) <= set(CONDITIONS), set(MEASURES) - set(CONDITIONS)


def holds(condition: Condition, val: Valuation, rule=None) -> bool:
    """Does the condition hold at the valuation (generic ones with MARGIN to spare)? Its
    measure is the one registered under its name (MEASURES); one about the whole rule
    (`general`) also reads `rule`, the instance whose condition it is."""
    spec, measure = CONDITIONS.get(condition.name), MEASURES.get(condition.name)
    if spec is None or measure is None:
        raise Uninstantiable(f"the property test does not know the condition '{condition.name}'", condition.name)
    if spec.whole:
        if rule is None:
            raise Uninstantiable(f"the condition {condition} is measured against its rule", condition.name)
        return bool(measure(val, *condition.args, condition=condition, rule=rule))
    return bool(measure(val, *condition.args))


# -- instantiation -----------------------------------------------------------------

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
    """A rule's two sides with term variables replaced, and what their names mean (no sides where
    only its geometry is drawn)."""

    lhs: Term | None
    rhs: Term | None
    kinds: dict[str, str]  # variable -> point, direction, pitch
    conditions: list[Condition] = field(default_factory=list)  # on the geometry
    terms: dict[str, Term] = field(default_factory=dict)  # term variable -> the term it stands for


def instance(rule: Rule, rng, conditions=None) -> Instance:
    """The rule's sides with each term variable `_X` bound to a random small term, every
    other variable to itself (derive.instantiate, as the engine binds a match).

    `conditions` replace the rule's own; those about terms (`subgroup(_H)`) are met
    here, by the choice of template, and leave the list."""
    conditions = list(rule.conditions if conditions is None else conditions)
    kinds = _variables(rule.rhs, _variables(rule.lhs, {}))
    wants_subgroup = set()
    about_terms = [c for c in conditions if c.name in CONDITIONS and CONDITIONS[c.name].about_terms]
    for c in about_terms:
        for a in c.args:
            if kinds.get(getattr(a, "name", "")) != "term":
                raise Uninstantiable(f"condition {c} must name a term variable", c.name)
            wants_subgroup.add(a.name)
    binding: dict = {}
    fresh: dict[str, str] = {}
    terms: dict[str, Term] = {}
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
