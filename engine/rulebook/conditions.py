"""Side conditions of rules: each registered once, here, with its symbolic decision.

A registration gives a condition's name, the kinds of its arguments and its
**decision**, which answers the condition from the hand's knowledge base: it
follows from the declared relations (no assumption), or fails because they
contradict it, or holds generically and returns the genericity assumption the
step that uses it records. Its numeric **measure** (does it hold at a random
geometry, the special positions exactly, the generic ones with a margin) is
registered under the same name by the certificate (dexgroup.certificate.conditions),
which the derivation never imports; the property check of a rule draws geometry
until every measure holds.

The rule loader checks every `when` against these registrations (name, number
and kinds of arguments), so a rule names only conditions the engine knows, and
the property check refuses one it cannot measure. To add a condition, add one
`register(...)` call below and its measure there; nothing else in the engine changes.

Argument kinds: `point`, `direction` (a direction variable, `line(A, B)` or
`cross(u, v)`), `pitch` (a pitch variable), `term` (a term variable `_X`) and
`name` (a point or direction variable).

`general(…)`, the condition of a learned rule, is decided from the knowledge base like
the others: it fails where the hand's relations state or imply an incidence among its
arguments that the rule's own conditions do not force, and otherwise holds as a recorded
assumption (`GeneralAssumption`). That no incidence holds is more than the relations can
say: the certificate checks each recorded one at the hand's witness (the analysis's guard).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from ..algebra.geometry import Geometry
from ..algebra.terms import Cross, Dir, LineDir, Phrase, Pt, Sub
from ..hand.model import DirectionName, Line

KINDS = ("point", "direction", "pitch", "term", "name")  # name: a point or direction variable

Decision = tuple[bool, "Phrase | None"]  # (holds, the genericity assumption it needs or None)
# Has the rule been shown to hold where a binding puts several special positions at once?
# (rule, rulebook.positions.Position, …) -> bool.
Positions = Callable[..., bool]


@dataclass(frozen=True)
class Context:
    """What decisions may ask: the hand's knowledge base (closed when built, never
    changed by a question), the contacts' declared normals, the hand (for `general`: its
    contacts' lines), and `positions`, the caller's check of a rule at several special
    positions at once (rulebook.positions)."""

    geometry: Geometry
    normals: dict  # contact point -> declared normal direction name, if any
    hand: object = field(default=None, compare=False)
    positions: Positions | None = field(default=None, compare=False)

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


@dataclass(frozen=True)
class ConditionKind:
    """A registered condition: see the module's docstring."""

    name: str
    kinds: tuple[str, ...]  # one per argument; with `repeat`, the last kind repeats
    decide: Callable[..., Decision]  # (ctx, *args) -> (holds, assumption)
    help: str
    repeat: bool = False  # any number of arguments ≥ len(kinds) (`distinct(A, B, C)`)
    about_terms: bool = False  # about the term a variable stands for: the check meets it by its choice of term
    whole: bool = False  # about the whole rule: decide (and measure) also get it, as `rule=` (its sides, conditions)

    def arity(self) -> str:
        n = len(self.kinds)
        return f"{('one', 'two', 'three')[n - 1] if n <= 3 else n} or more" if self.repeat else str(n)

    def kind_of(self, i: int) -> str:
        return self.kinds[min(i, len(self.kinds) - 1)]

    def accepts(self, n: int) -> bool:
        return n >= len(self.kinds) if self.repeat else n == len(self.kinds)


CONDITIONS: dict[str, ConditionKind] = {}


def register(name: str, kinds: tuple[str, ...], decide, help: str, **kw) -> ConditionKind:
    assert all(k in KINDS for k in kinds), kinds
    CONDITIONS[name] = spec = ConditionKind(name, kinds, decide, help, **kw)
    return spec


def decide(name: str, args: list, ctx: Context) -> Decision:
    """(holds, the genericity assumption it needs or None), for arguments bound to the hand's names."""
    return CONDITIONS[name].decide(ctx, *args)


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
    """u is not tangent at the contact N: not ⊥ its declared normal, or, where the hand declares
    none, not tangent to the touching surfaces there (said in the names the hand has)."""
    normal = ctx.normals.get(n.name)
    if normal is not None and ctx.perpendicular(u, Dir(normal)):
        return False, None
    if normal is not None:
        return True, None if ctx.parallel(u, Dir(normal)) else Phrase(u, " not ⊥ ", Dir(normal), ", the normal at ", n)
    return True, Phrase(u, " is not tangent to the touching surfaces at ", n)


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


class GeneralAssumption(Phrase):
    """The assumption a `general(…)` condition records: its text, and what the certificate
    needs to check it at the hand's witness (the hand's names, the condition, the rule)."""

    args: tuple
    condition: object
    rule: object


def _general(ctx, *args, condition, rule):
    """The hand's names in general position but for what the rule's other conditions force:
    fails where the relations state or imply an incidence among them the rule does not force
    (two points the same, two of their directions and lines parallel or perpendicular, three
    in one plane, two of their axes through a point of the hand); else assumed, and recorded."""
    if _special(ctx, args, condition, rule):
        return False, None
    out = GeneralAssumption(*_listed(args), " in general position (no relation of the hand among them)")
    out.args, out.condition, out.rule = args, condition, rule
    return True, out


def _forced(condition, rule):
    """The rule's own parallel and perpendicular conditions, closed: (class of a variable
    direction's text, pairs of classes stated perpendicular)."""
    cls: dict[str, str] = {}

    def find(x: str) -> str:
        while cls.get(x, x) != x:
            x = cls[x]
        return x

    stated = [c for c in rule.conditions if c is not condition and c.name in ("parallel", "perpendicular")]
    for c in stated:
        if c.name == "parallel":
            cls[find(str(c.args[0]))] = find(str(c.args[1]))
    perp = {frozenset((find(str(c.args[0])), find(str(c.args[1])))) for c in stated if c.name == "perpendicular"}
    return find, perp


def _s2_points(t, out: set) -> set:
    """The points of the S2(N) factors of a rule's side: their contacts' normal and line are geometry too."""
    for x in getattr(t, "factors", ()) or getattr(t, "parts", ()):
        _s2_points(x, out)
    if isinstance(t, Sub) and t.kind == "S2":
        out.add(t.args[0].name)
    return out


def _contact_lines(ctx, p) -> list:
    """The declared normal and line of the contact at p, as directions."""
    fingers = getattr(ctx.hand, "fingers", None)
    if fingers is None:
        return [Dir(ctx.normals[p])] if p in ctx.normals else []
    return [Dir(n.name) for f in fingers if f.contact.name == p for n in (f.contact.normal, f.contact.along) if n]


def _special(ctx, args, condition, rule) -> bool:
    """Do the relations state or imply an incidence among `general`'s arguments that the rule's
    own conditions do not force?"""
    pts = [(a, v) for a, v in zip(args, condition.args) if isinstance(a, Pt)]
    names = [a.name for a, _ in pts]
    if len(set(names)) < len(names):
        return True
    # The directions and the lines between the points, each with the rule's writing of it.
    dirs = [(a, str(v)) for a, v in zip(args, condition.args) if not isinstance(a, Pt)]
    ds = dirs + [(LineDir(a.name, b.name), str(LineDir(v.name, w.name)))
                 for i, (a, v) in enumerate(pts) for b, w in pts[i + 1 :]]
    s2 = _s2_points(rule.lhs, set())
    contact = [(d, None) for a, v in pts if v.name in s2 for d in _contact_lines(ctx, a.name)]  # the rule names none
    find, perp = _forced(condition, rule)
    every = ds + contact
    for i, (x, vx) in enumerate(every):
        for y, vy in every[i + 1 :]:
            if vx is None and vy is None:
                continue  # a contact's normal and line: perpendicular by the contact
            stated = vx is not None and vy is not None
            if ctx.parallel(x, y) and not (stated and find(vx) == find(vy)):
                return True
            if ctx.perpendicular(x, y) and not (stated and frozenset((find(vx), find(vy))) in perp):
                return True
    if any(sum(ctx.perpendicular(probe, x) for x, _ in ds) >= 3 for probe in ctx.directions()):
        return True  # three of them in one plane
    through: dict[str, set] = {}  # a point of the hand's relations, not an argument -> the axes through it
    for line in ctx.directions():
        if isinstance(line, LineDir):
            for p, k in ((line.p, line.q), (line.q, line.p)):
                if p in names and k not in names:
                    through.setdefault(k, set()).update((p, str(d)) for d, _ in dirs if ctx.parallel(line, d))
    return any(len(axes) > 1 for axes in through.values())


# -- the registrations ---------------------------------------------------------------------

D, P = "direction", "point"

register("parallel", (D, D), lambda ctx, u, v: (ctx.parallel(u, v), None), "u ∥ v, known from the relations")
register("perpendicular", (D, D), lambda ctx, u, v: (ctx.perpendicular(u, v), None),
         "u ⊥ v, known from the relations")
register("nonparallel", (D, D), _nonparallel, "u ∦ v: known, or assumed generic")
register("nonperpendicular", (D, D), _nonperpendicular, "u not ⊥ v: known, or assumed generic")
register("distinct", (P, P), _distinct, "points with different names, assumed distinct", repeat=True)
register("noncollinear", (D, P, P, P), _noncollinear,
         "(u, A, B, C): the axes through A, B, C along u are not coplanar")
register("noncoplanar", (D, D, D), _noncoplanar, "three directions not in one plane")
register("off-axis", (P, P, D), _off_axis, "(A, B, u): A is not on the line through B along u")
register("transversal", (D, P), _transversal, "(u, N): u is not tangent at the contact N (for S2(N))")
register("ordered", (P, P), lambda ctx, a, b: (str(a) < str(b), None),
         "(A, B): A's name sorts before B's; makes a canonical choice")
register("subgroup", ("term",), lambda ctx, t: (isinstance(t, Sub) and t.is_subgroup, None),
         "(_H): the term bound to _H is one of Hervé's subgroups, not S2 nor a product", about_terms=True)
register("spanning", (P, P, D, P, D, P, D), _spanning,
         "(N, A, u, B, v, E, w): the rotations about (A, u), (B, v), (E, w) have independent moments "
         "about N, so with S(N) their twists span all six directions")
register("spanning-c", (P, P, D, P, D), _spanning_c,
         "(N, A, u, B, v): C(A, u), R(B, v) and S(N) span all six (u, (A−N)×u, (B−N)×v independent)")
register("general", ("name",), _general,
         "(N1, …, d1, …): the named points and directions are in general position but for what the rule's "
         "other conditions force (the condition of a learned rule; assumed, and checked at the hand's witness)",
         repeat=True, whole=True)
register("nonzero", ("pitch",), _nonzero,
         "(p): the pitch p is not zero (a pitch variable never matches 0; this records it for a named pitch)")
