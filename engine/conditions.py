"""Side conditions of rules: each registered once, here, with everything that uses it.

A registration gives a condition's name, the kinds of its arguments, its
symbolic decision and its numeric measure:

- the **decision** answers the condition from the hand's knowledge base: it
  follows from the declared relations (no assumption), or fails because they
  contradict it, or holds generically and returns the genericity assumption
  the step that uses it records;
- the **measure** says whether it holds at a random geometry (a `Valuation`),
  the special positions exactly, the generic ones with `MARGIN` to spare; the
  property check of a rule (engine/rulecheck.py) draws geometry until every
  measure holds.

The rule loader checks every `when` against these registrations (name, number
and kinds of arguments), so a rule names only conditions the engine and the
property check both know. To add a condition, add one `register(...)` call
below; nothing else in the engine changes.

Argument kinds: `point`, `direction` (a direction variable, `line(A, B)` or
`cross(u, v)`), `pitch` (a pitch variable), `term` (a term variable `_X`) and
`name` (a point or direction variable).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from itertools import combinations
from typing import Callable

from .algebra.geometry import Geometry
from .algebra.terms import Cross, Dir, LineDir, Meet, Phrase, Pitch, Product, Pt, Sub, Var, note_names
from .hand.model import DirectionName, Line

MARGIN = 0.2  # generic conditions hold with at least this much room (unit-scale geometry)
EXACT = 1e-9  # special positions hold to this

KINDS = ("point", "direction", "pitch", "term", "name")  # name: a point or direction variable


@dataclass(frozen=True)
class Context:
    """What decisions may ask: the hand's knowledge base (closed when built, never
    changed by a question), and the contacts' declared normals."""

    geometry: Geometry
    normals: dict  # contact point -> declared normal direction name, if any
    hand: object = field(default=None, compare=False)  # for a decision at the hand's witness (`general`)

    @staticmethod
    def _model(d):
        return DirectionName(name=d.name) if isinstance(d, Dir) else Line(p=d.p, q=d.q)

    def parallel(self, a, b) -> bool:
        if a == b:
            return True
        if isinstance(a, Cross) or isinstance(b, Cross):
            if isinstance(a, Cross) and isinstance(b, Cross):
                return {a.u, a.v} == {b.u, b.v}
            c, d = (a, b) if isinstance(a, Cross) else (b, a)
            return self.perpendicular(d, Dir(c.u)) and self.perpendicular(d, Dir(c.v))
        return self.geometry.parallel(self._model(a), self._model(b))

    def perpendicular(self, a, b) -> bool:
        if isinstance(a, Cross) or isinstance(b, Cross):
            if isinstance(a, Cross) and isinstance(b, Cross):
                return False
            c, d = (a, b) if isinstance(a, Cross) else (b, a)
            return self.parallel(d, Dir(c.u)) or self.parallel(d, Dir(c.v))
        return self.geometry.perpendicular(self._model(a), self._model(b))

    def directions(self):
        """Every direction the knowledge base knows, as terms, in declaration order."""
        for d in self.geometry.directions():
            yield Dir(d.name) if isinstance(d, DirectionName) else LineDir(d.p, d.q)


Decision = tuple[bool, "str | None"]  # (holds, the genericity assumption it needs or None)


@dataclass(frozen=True)
class ConditionKind:
    """A registered condition: see the module's docstring."""

    name: str
    kinds: tuple[str, ...]  # one per argument; with `repeat`, the last kind repeats
    decide: Callable[..., Decision]  # (ctx, *args) -> (holds, assumption)
    measure: Callable[..., bool] | None  # (valuation, *args) -> holds there; None: the check cannot meet it
    help: str
    repeat: bool = False  # any number of arguments ≥ len(kinds) (`distinct(A, B, C)`)
    about_terms: bool = False  # about the term a variable stands for: the check meets it by its choice of term
    whole: bool = False  # about the whole rule: decide and measure also get it, as `rule=` (its sides, conditions)

    def arity(self) -> str:
        n = len(self.kinds)
        return f"{('one', 'two', 'three')[n - 1] if n <= 3 else n} or more" if self.repeat else str(n)

    def kind_of(self, i: int) -> str:
        return self.kinds[min(i, len(self.kinds) - 1)]

    def accepts(self, n: int) -> bool:
        return n >= len(self.kinds) if self.repeat else n == len(self.kinds)


CONDITIONS: dict[str, ConditionKind] = {}


def register(name: str, kinds: tuple[str, ...], decide, measure, help: str, **kw) -> ConditionKind:
    assert all(k in KINDS for k in kinds), kinds
    CONDITIONS[name] = spec = ConditionKind(name, kinds, decide, measure, help, **kw)
    return spec


def decide(name: str, args: list, ctx: Context) -> Decision:
    """(holds, the genericity assumption it needs or None), for arguments bound to the hand's names."""
    return CONDITIONS[name].decide(ctx, *args)


# -- numeric measures ----------------------------------------------------------------


def _np():
    import numpy as np  # here: deciding a condition for a derivation needs no numerics

    return np


def _unit(v):
    return v / _np().linalg.norm(v)


def vector(d, val):
    """The unit vector of a direction argument (`u`, `line(A, B)`, `cross(u, v)`) at a valuation."""
    return val.direction(d)


def _sine(a, b) -> float:
    return float(_np().linalg.norm(_np().cross(a, b)))


def _cosine(a, b) -> float:
    return abs(float(_np().dot(a, b)))


def _normal(val, n):
    t1, t2 = val.tangents[n.name]
    return _np().cross(t1, t2)


def _det(rows) -> float:
    np = _np()
    return abs(float(np.linalg.det(np.array(rows))))


# -- decisions ---------------------------------------------------------------------------
# An assumption is a Phrase: its text, with the hand's names kept as terms for the printers.


def _listed(xs) -> list:
    """The pieces of "x1, x2, x3" for a Phrase."""
    out: list = []
    for k, x in enumerate(xs):
        out += [", "] * (k > 0) + [x]
    return out


def _nonparallel(ctx, u, v):
    if ctx.parallel(u, v):
        return False, None
    return True, None if ctx.perpendicular(u, v) else Phrase(u, " ∦ ", v)


def _nonperpendicular(ctx, u, v):
    if ctx.perpendicular(u, v):
        return False, None
    return True, None if ctx.parallel(u, v) else Phrase(u, " not ⊥ ", v)


def _distinct(ctx, *pts):
    names = [a.name for a in pts]
    if len(set(names)) < len(names):
        return False, None
    return True, Phrase(*_listed(pts), " distinct") if len(pts) > 2 else Phrase(pts[0], " ≠ ", pts[1])


def _off_axis(ctx, a, b, u):
    if a.name == b.name or ctx.parallel(LineDir(a.name, b.name), u):
        return False, None
    return True, Phrase(a, " is not on the axis (", b, ", ", u, ")")


def _noncollinear(ctx, u, *pts):
    names = [p.name for p in pts]
    if len(set(names)) < 3:
        return False, None
    for i in range(3):
        for j in range(i + 1, 3):
            if ctx.parallel(LineDir(names[i], names[j]), u):
                return False, None
    if ctx.parallel(LineDir(names[0], names[1]), LineDir(names[0], names[2])):
        return False, None
    return True, Phrase("the axes along ", u, " through ", *_listed(pts), " are not coplanar")


def _noncoplanar(ctx, *ds):
    for i in range(3):
        for j in range(i + 1, 3):
            if ctx.parallel(ds[i], ds[j]):
                return False, None
    for probe in ctx.directions():
        if all(ctx.perpendicular(probe, d) for d in ds):
            return False, None
    return True, Phrase(*_listed(ds), " are not coplanar")


def _transversal(ctx, u, n):
    normal = ctx.normals.get(n.name)
    if normal is not None and ctx.perpendicular(u, Dir(normal)):
        return False, None
    return True, Phrase(u, " is not tangent to the contact at ", n)


def _nonzero(ctx, p):
    if isinstance(p.value, str):  # a symbolic pitch: generic, so nonzero, and said so
        return True, Phrase(p, " ≠ 0")
    return p.value != 0, None


def _on_axis(ctx: Context, p, a, u) -> bool:
    """Is the point p on the axis through a along u, by the relations?"""
    return p.name == a.name or ctx.parallel(LineDir(p.name, a.name), u)


def _coplanar_axes(ctx: Context, u, *pts) -> bool:
    """Are the axes along u through these points in one plane, by the relations?"""
    names = [p.name for p in pts]
    if len(set(names)) < len(names):
        return True
    if any(ctx.parallel(LineDir(a, b), u) for i, a in enumerate(names) for b in names[i + 1 :]):
        return True
    return ctx.parallel(LineDir(names[0], names[1]), LineDir(names[0], names[2]))


def _spanning(ctx, n, *rest):
    """The moments about N of three axes span the translations. It fails where the
    relations put an axis through N, make all three axes parallel, or make two
    moments parallel (parallel axes in one plane with N); otherwise it holds generically."""
    axes = [(rest[i], rest[i + 1]) for i in range(0, len(rest), 2)]
    if any(_on_axis(ctx, n, a, u) for a, u in axes):
        return False, None
    if ctx.parallel(axes[0][1], axes[1][1]) and ctx.parallel(axes[0][1], axes[2][1]):
        return False, None  # all moments perpendicular to the common direction
    for i, (a, u) in enumerate(axes):
        for b, v in axes[i + 1 :]:
            if ctx.parallel(u, v) and _coplanar_axes(ctx, u, a, b, n):
                return False, None  # parallel moments
    pairs = _listed([Phrase("(", a, ", ", u, ")") for a, u in axes])
    return True, Phrase("the axes ", *pairs, " have independent moments about ", n)


def _spanning_c(ctx, n, a, u, b, v):
    """C(A, u), R(B, v) and S(N) span: the translation u, and the moments of (A, u), (B, v)."""
    if _on_axis(ctx, n, a, u) or _on_axis(ctx, n, b, v):
        return False, None
    if ctx.parallel(u, v) and _coplanar_axes(ctx, u, a, b, n):
        return False, None
    return True, Phrase("C(", a, ", ", u, "), R(", b, ", ", v, ") and S(", n, ") span every direction")


def _moments(val, n, *rest, translation=False):
    np = _np()
    N = val.points[n.name]
    axes = [(val.points[rest[i].name], vector(rest[i + 1], val)) for i in range(0, len(rest), 2)]
    rows = [np.cross(a - N, u) for a, u in axes]
    if translation:
        rows.append(axes[0][1])  # the translation of C(A, u)
    return _det(rows) > MARGIN


# -- general position: the condition of a learned rule -----------------------------------
# A rule learned from one hand (engine/learn.py) was property-checked at random geometry meeting
# its conditions, so it is trusted only where the geometry is that generic: `general(names)` holds
# where no incidence among the named points and directions holds except those the rule's other
# conditions force (that hold at every geometry meeting them). Decided at the hand's witness, a
# random solution of its relations: an incidence zero there holds for the hand (declared, implied,
# or an accident of the draw), and then the condition fails.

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
    np = _np()
    g = n_dirs + n_tangents  # the axes' directions
    lines = list(combinations(range(n_points), 2))
    line = {pq: g + k for k, pq in enumerate(lines)}
    n = g + len(lines) + n_dirs * (n_dirs - 1) // 2
    pairs = np.triu_indices(n, 1)
    triples = list(combinations(range(g), 3))  # three directions in a plane
    triples += [(a, b, k) for a, b in combinations(range(g), 2) for k in line.values()]  # two axes in a plane
    for p in range(n_points):
        at = [line[tuple(sorted((p, q)))] for q in range(n_points) if q != p]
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
    np = _np()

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
                 and CONDITIONS[c.name].measure is not None
                 and not CONDITIONS[c.name].about_terms and not CONDITIONS[c.name].whole)


@lru_cache(maxsize=64)
def _forced(this, others: tuple, s2: frozenset) -> tuple:
    """For each incidence of `this` (a `general` condition over the rule's variables): does it
    hold at every geometry meeting `others`? Yes where it is zero at FORCED_DRAWS random ones,
    drawn as the property check draws them (seeded by the conditions: the same answer every run).
    Raises rulecheck.Uninstantiable where no geometry meets `others`."""
    import zlib

    from .rulecheck import ATTEMPTS, Instance, Uninstantiable, valuation

    np = _np()
    kinds = {}
    for c in (this, *others):
        for a in c.args:
            note_names(a, kinds)
    inst = Instance(None, None, kinds, list(others))
    rng = np.random.default_rng(zlib.crc32(f"{this}; {', '.join(map(str, others))}".encode()))
    forced = None
    for _ in range(FORCED_DRAWS):
        for _ in range(ATTEMPTS):  # a draw with an incidence near zero but not zero tells nothing
            x = _measures(valuation(inst, rng), this.args, this.args, s2)
            if not ((x > EXACT) & (x < FORCED_GAP)).any():
                break
        else:
            raise Uninstantiable(f"no random geometry meeting the other conditions put {this} clear of its "
                                 f"incidences in {ATTEMPTS} draws", this.name)
        forced = (x <= EXACT) if forced is None else forced & (x <= EXACT)
    return tuple(bool(z) for z in forced)


def _general(ctx, *args, condition, rule):
    """Decided at the hand's witness (seed 0): every incidence the rule does not force is clear of
    zero there. Fails where the knowledge base cannot decide that an incidence fails: the hand has
    no witness, or an incidence is zero at it."""
    from .errors import DexgroupError
    from .rulecheck import Uninstantiable
    from .witness import make_witness

    np = _np()
    if ctx is None or ctx.hand is None:
        return False, None
    s2 = _s2_points(rule)
    try:
        forced = np.array(_forced(condition, _others(rule, condition), s2))
        x = _measures(make_witness(ctx.hand, 0), args, condition.args, s2)
    except (DexgroupError, Uninstantiable, KeyError):
        return False, None
    if (x[~forced] <= GENERAL_TOL).any():
        return False, None
    return True, Phrase(*_listed(args), " in general position (at the witness, no incidence among them "
                        "that the rule does not state)")


def _general_measure(val, *args, condition, rule) -> bool:
    np = _np()
    s2 = _s2_points(rule)
    free = ~np.array(_forced(condition, _others(rule, condition), s2))
    x = _measures(val, args, condition.args, s2)
    n_points = sum(isinstance(a, Pt) for a in args)
    coarse = _layout(len(args) - n_points, 2 * sum(a.name in s2 for a in condition.args if isinstance(a, Pt)),
                     n_points)[3]
    return bool((x[free] > np.where(coarse, MARGIN, GENERAL_MARGIN)[free]).all())


# -- the registrations ---------------------------------------------------------------------

D, P = "direction", "point"

register("parallel", (D, D), lambda ctx, u, v: (ctx.parallel(u, v), None),
         lambda val, u, v: _sine(vector(u, val), vector(v, val)) < EXACT,
         "u ∥ v, known from the relations")
register("perpendicular", (D, D), lambda ctx, u, v: (ctx.perpendicular(u, v), None),
         lambda val, u, v: _cosine(vector(u, val), vector(v, val)) < EXACT,
         "u ⊥ v, known from the relations")
register("nonparallel", (D, D), _nonparallel,
         lambda val, u, v: _sine(vector(u, val), vector(v, val)) > MARGIN,
         "u ∦ v: known, or assumed generic")
register("nonperpendicular", (D, D), _nonperpendicular,
         lambda val, u, v: _cosine(vector(u, val), vector(v, val)) > MARGIN,
         "u not ⊥ v: known, or assumed generic")
register("distinct", (P, P), _distinct,
         lambda val, *pts: all(_np().linalg.norm(val.points[a.name] - val.points[b.name]) > MARGIN
                               for i, a in enumerate(pts) for b in pts[i + 1 :]),
         "points with different names, assumed distinct", repeat=True)
register("noncollinear", (D, P, P, P), _noncollinear,
         lambda val, u, a, b, c: abs(float(_np().dot(_np().cross(val.points[b.name] - val.points[a.name],
                                                                 val.points[c.name] - val.points[a.name]),
                                                     vector(u, val)))) > MARGIN,
         "(u, A, B, C): the axes through A, B, C along u are not coplanar")
register("noncoplanar", (D, D, D), _noncoplanar,
         lambda val, u, v, w: _det([vector(u, val), vector(v, val), vector(w, val)]) > MARGIN,
         "three directions not in one plane")
register("off-axis", (P, P, D), _off_axis,
         lambda val, a, b, u: _sine(val.points[a.name] - val.points[b.name], vector(u, val)) > MARGIN,
         "(A, B, u): A is not on the line through B along u")
register("transversal", (D, P), _transversal,
         lambda val, u, n: _cosine(vector(u, val), _normal(val, n)) > MARGIN,
         "(u, N): u is not tangent at the contact N (for S2(N))")
register("ordered", (P, P), lambda ctx, a, b: (str(a) < str(b), None),
         lambda val, a, b: True,  # about names: the check binds variables to the rule's own names
         "(A, B): A's name sorts before B's; makes a canonical choice")
register("subgroup", ("term",), lambda ctx, t: (isinstance(t, Sub) and t.is_subgroup, None), None,
         "(_H): the term bound to _H is one of Hervé's subgroups, not S2 nor a product", about_terms=True)
register("spanning", (P, P, D, P, D, P, D), _spanning, _moments,
         "(N, A, u, B, v, E, w): the rotations about (A, u), (B, v), (E, w) have independent moments "
         "about N, so with S(N) their twists span all six directions")
register("spanning-c", (P, P, D, P, D), _spanning_c, lambda val, *a: _moments(val, *a, translation=True),
         "(N, A, u, B, v): C(A, u), R(B, v) and S(N) span all six (u, (A−N)×u, (B−N)×v independent)")
register("general", ("name",), _general, _general_measure,
         "(N1, …, d1, …): the named points and directions are in general position but for what the rule's "
         "other conditions force (the condition of a learned rule; decided at the hand's witness)",
         repeat=True, whole=True)
register("nonzero", ("pitch",), _nonzero, lambda val, p: abs(val.pitches[p.value]) > MARGIN,
         "(p): the pitch p is not zero (a pitch variable never matches 0; this records it for a named pitch)")


def argument_kind(a) -> str:
    """The kind of a parsed condition argument."""
    if isinstance(a, Pt):
        return "point"
    if isinstance(a, (Dir, LineDir, Cross)):
        return "direction"
    if isinstance(a, Pitch):
        return "pitch"
    if isinstance(a, Var):
        return "term"
    raise TypeError(a)
