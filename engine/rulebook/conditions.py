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

`general(…)`, the condition of a learned rule, is decided numerically, at the hand's
witness: the knowledge base cannot say that no incidence holds. The derivation does
not decide it itself; the caller gives the decision in the `Context` (`general`), as
the analysis does with the certificate's. Without one the condition fails.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from ..algebra.geometry import Geometry
from ..algebra.terms import Cross, Dir, LineDir, Phrase, Sub
from ..hand.model import DirectionName, Line

KINDS = ("point", "direction", "pitch", "term", "name")  # name: a point or direction variable

Decision = tuple[bool, "Phrase | None"]  # (holds, the genericity assumption it needs or None)
# Where the hand's names are in general position, but for what a rule's other conditions force:
# (hand, the condition's arguments, the condition, the rule) -> Decision.
GeneralPosition = Callable[..., Decision]
# Has the rule been shown to hold where a binding puts several special positions at once?
# (rule, rulebook.positions.Position, …) -> bool.
Positions = Callable[..., bool]


@dataclass(frozen=True)
class Context:
    """What decisions may ask: the hand's knowledge base (closed when built, never
    changed by a question), the contacts' declared normals, and, for `general`, the hand
    and the decision of general position the caller provides; `positions`, the caller's
    check of a rule at several special positions at once (rulebook.positions)."""

    geometry: Geometry
    normals: dict  # contact point -> declared normal direction name, if any
    hand: object = field(default=None, compare=False)
    general: GeneralPosition | None = field(default=None, compare=False)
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


def _general(ctx, *args, condition, rule):
    """Where the hand's names are in general position but for what the rule's other conditions
    force: asked of the caller's decision (the certificate's, at the hand's witness). Fails
    without one, or without a hand."""
    if ctx is None or ctx.hand is None or ctx.general is None:
        return False, None
    return ctx.general(ctx.hand, args, condition, rule)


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
         "other conditions force (the condition of a learned rule; decided at the hand's witness)",
         repeat=True, whole=True)
register("nonzero", ("pitch",), _nonzero,
         "(p): the pitch p is not zero (a pitch variable never matches 0; this records it for a named pitch)")
