"""Hervé's twelve kinds of displacement subgroups and their Lie algebras, symbolically.

Every connected subgroup K of the displacements is one of twelve kinds (Hervé 1978), and its
Lie algebra 𝔨 of twists (ω, v) has the same three parts for each kind:

- its rotations W: none, the multiples of one direction w, or all of them;
- its translations T (the twists (0, t) in 𝔨): 0, the line ⟨w⟩, the plane w⊥, or all;
- how a rotation carries its translation, c(ω) = N × ω + p ω modulo T: an anchor N (a point
  on the axis, or the fixed point of S(N)) where T does not hold w⊥, and a pitch p where T
  does not hold w (R, S and G have pitch 0).

A `Shape` holds these parts for an instance. Inclusion, intersection and the subgroup two
instances generate are then linear algebra on the parts, decided by an `Oracle` that says
which directions are parallel or perpendicular, which points lie on which axis and which
pitches are equal. `dexgroup.algebra.lattice` runs this on *templates* of two kinds, one
relative position at a time, and keeps the answers as its table; nothing here reads a hand.

The algebra is exact: two connected subgroups with the same Lie algebra are equal; A ⊆ B
iff 𝔞 ⊆ 𝔟; the identity component of A ∩ B has the algebra 𝔞 ∩ 𝔟; the subgroup A and B
generate has the smallest subalgebra holding 𝔞 + 𝔟; and the product set A·B, an orbit of
A × B acting by (a, b)·g = a g b⁻¹, has dimension dim A + dim B − dim(A ∩ B).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from .terms import Cross, Dir, LineDir, Pitch, Pt, Sub

ZERO_PITCH = Pitch(0.0)


@dataclass(frozen=True)
class Kind:
    """One of Hervé's twelve kinds: its name, arguments (p point, d direction, h pitch),
    dimension, what it is, and its Lie algebra written out."""

    name: str
    args: str
    dim: int
    title: str
    algebra: str


# In the order of the table of Hervé's subgroups in the docs (Mathematics).
KINDS: dict[str, Kind] = {k.name: k for k in (
    Kind("I", "", 0, "the identity", "0"),
    Kind("T", "d", 1, "translations along u", "t(u) = ⟨(0, u)⟩"),
    Kind("R", "pd", 1, "rotations about the axis through N along u", "r(N, u) = ⟨(u, N × u)⟩"),
    Kind("H", "pdh", 1, "screw motions of pitch p about the axis through N along u",
         "h(N, u, p) = ⟨(u, N × u + p u)⟩"),
    Kind("P", "d", 2, "translations perpendicular to u (the paper's name)", "p(u) = {(0, t) : t ⊥ u}"),
    Kind("C", "pd", 2, "cylindrical motions about the axis through N along u", "c(N, u) = r(N, u) + t(u)"),
    Kind("T3", "", 3, "all translations", "t3 = {(0, t)}"),
    Kind("G", "d", 3, "planar glidings normal to u", "g(u) = {(λ u, t) : t ⊥ u}"),
    Kind("Y", "dh", 3, "pseudo-planar motions of pitch p normal to u", "y(u, p) = {(λ u, t + λ p u) : t ⊥ u}"),
    Kind("S", "p", 3, "rotations about the point N", "s(N) = {(ω, N × ω)}"),
    Kind("X", "d", 4, "Schönflies motions along u", "x(u) = {(λ u, t)}"),
    Kind("D", "", 6, "all displacements", "d = all twists"),
)}
ORDER = tuple(KINDS)


# -- spaces of translations ------------------------------------------------------------

@dataclass(frozen=True)
class Space:
    """A space of translations: dim 0, a line along d (dim 1), a plane normal to d (dim 2),
    or all of them (dim 3)."""

    dim: int
    d: object = None

    def __str__(self) -> str:
        return {0: "0", 1: f"⟨{self.d}⟩", 2: f"{self.d}⊥", 3: "ℝ³"}[self.dim]


ZERO, ALL = Space(0), Space(3)


def line(d) -> Space:
    return Space(1, d)


def plane(d) -> Space:
    return Space(2, d)


class Oracle(Protocol):
    """What the algebra asks of a geometry (see `lattice.Template`)."""

    def parallel(self, a, b) -> bool: ...

    def perpendicular(self, a, b) -> bool: ...

    def on_axis(self, p, q, w) -> bool: ...  # p on the line through q along w

    def axes_meet(self) -> bool: ...  # the two axes of the pair meet (at a point, maybe unnamed)


def cross(a, b):
    """cross(a, b) of two named directions; the algebra only forms it for those."""
    return Cross(a.name, b.name)


def contains(s: Space, x, o: Oracle) -> bool:
    """Does the space hold the direction x?"""
    return s.dim == 3 or (s.dim == 1 and o.parallel(x, s.d)) or (s.dim == 2 and o.perpendicular(x, s.d))


def holds_normal(s: Space, w, o: Oracle) -> bool:
    """Does the space hold every translation perpendicular to w?"""
    return s.dim == 3 or (s.dim == 2 and o.parallel(s.d, w))


def subset(a: Space, b: Space, o: Oracle) -> bool:
    if a.dim == 0 or b.dim == 3:
        return True
    if a.dim == 1:
        return contains(b, a.d, o)
    return a.dim == 2 and b.dim == 2 and o.parallel(a.d, b.d)


def meet_spaces(a: Space, b: Space, o: Oracle) -> Space:
    if a.dim > b.dim:
        a, b = b, a
    if a.dim == 0 or b.dim == 3:
        return a
    if a.dim == 1:
        return a if contains(b, a.d, o) else ZERO
    return a if o.parallel(a.d, b.d) else line(cross(a.d, b.d))


def add_spaces(a: Space, b: Space, o: Oracle) -> Space:
    if a.dim > b.dim:
        a, b = b, a
    if a.dim == 0 or b.dim == 3:
        return b
    if a.dim == 1 and b.dim == 1:
        return a if o.parallel(a.d, b.d) else plane(cross(a.d, b.d))
    if a.dim == 1:
        return b if o.perpendicular(a.d, b.d) else ALL
    return a if o.parallel(a.d, b.d) else ALL


def closure(s: Space, w, o: Oracle) -> Space:
    """The smallest space holding s that rotations about w map into itself: [(w, ·), (0, t)] =
    (0, w × t), so a translation off ⟨w⟩ brings all of w⊥."""
    if s.dim == 0 or s.dim == 3:
        return s
    if s.dim == 1:
        if o.parallel(s.d, w):
            return line(w)
        return plane(w) if o.perpendicular(s.d, w) else ALL
    return plane(w) if o.parallel(s.d, w) else ALL


# -- the shape of an instance --------------------------------------------------------------

@dataclass(frozen=True)
class Shape:
    """The three parts of an instance's Lie algebra (see the module's docstring)."""

    rot: object  # None, a direction (the rotations about it), or "all"
    trans: Space
    anchor: Pt | None = None  # a point of the axis (R, H, C) or the fixed point (S)
    pitch: Pitch | None = None  # where T does not hold the rotation's direction

    @property
    def axis(self) -> bool:
        """Rotations about one line (R, H, C), as opposed to a point (S) or any parallel line."""
        return self.anchor is not None and self.rot not in (None, "all")


def shape(s: Sub) -> Shape:
    k, a = s.kind, s.args
    return {
        "I": lambda: Shape(None, ZERO),
        "T": lambda: Shape(None, line(a[0])),
        "P": lambda: Shape(None, plane(a[0])),
        "T3": lambda: Shape(None, ALL),
        "R": lambda: Shape(a[1], ZERO, a[0], ZERO_PITCH),
        "H": lambda: Shape(a[1], ZERO, a[0], a[2]),
        "C": lambda: Shape(a[1], line(a[1]), a[0]),
        "G": lambda: Shape(a[0], plane(a[0]), None, ZERO_PITCH),
        "Y": lambda: Shape(a[0], plane(a[0]), None, a[1]),
        "X": lambda: Shape(a[0], ALL),
        "S": lambda: Shape("all", ZERO, a[0], ZERO_PITCH),
        "D": lambda: Shape("all", ALL),
    }[k]()


@dataclass
class Work:
    """The sentences of a computation, in order: the proof of a table entry."""

    lines: list[str] = field(default_factory=list)

    def say(self, text: str) -> None:
        self.lines.append(text)


def _common_axis(a: Shape, b: Shape, w, o: Oracle) -> bool:
    """Both anchored: do their axes along w coincide (or does the fixed point lie on the axis)?"""
    if a.axis:
        return o.on_axis(b.anchor, a.anchor, w)
    return o.on_axis(a.anchor, b.anchor, w)


def inside(a: Shape, b: Shape, o: Oracle, work: Work | None = None) -> bool:
    """𝔞 ⊆ 𝔟: rotations, translations, and each rotation's translation part."""
    say = work.say if work else (lambda text: None)
    if a.rot == "all" and b.rot != "all":
        return False
    if a.rot not in (None, "all") and b.rot is None:
        return False
    if a.rot not in (None, "all") and b.rot != "all" and not o.parallel(a.rot, b.rot):
        return False
    if not subset(a.trans, b.trans, o):
        return False
    if a.rot == "all":
        # s(N) ⊆ s(M) needs (N − M) × ω = 0 for every ω: N = M; s(N) ⊆ d always.
        return b.trans.dim == 3 or a.anchor == b.anchor
    if a.rot is None:
        return True
    w = a.rot
    if not holds_normal(b.trans, w, o):
        if a.anchor is None or b.anchor is None or not _common_axis(a, b, w, o):
            return False
        say(f"the axis of the first lies on the second's {'axis' if b.axis else 'fixed point'}")
    if not contains(b.trans, w, o):
        if a.pitch != b.pitch:
            return False
    return True


def translation(s: Space) -> Sub:
    """The translation subgroup with these translations."""
    return {0: lambda: Sub("I"), 1: lambda: Sub("T", (s.d,)), 2: lambda: Sub("P", (s.d,)),
            3: lambda: Sub("T3")}[s.dim]()


def rotating(w, t: Space, anchor, pitch, o: Oracle) -> Sub:
    """The subgroup with rotations about w, translations t (0, ⟨w⟩, w⊥ or all), and that
    anchor and pitch where t needs them."""
    if t.dim == 0:
        return Sub("R", (anchor, w)) if pitch is None or pitch.zero else Sub("H", (anchor, w, pitch))
    if t.dim == 1 and o.parallel(t.d, w):
        return Sub("C", (anchor, w))
    if t.dim == 2 and o.parallel(t.d, w):
        return Sub("G", (w,)) if pitch is None or pitch.zero else Sub("Y", (w, pitch))
    if t.dim == 3:
        return Sub("X", (w,))
    raise AssertionError(f"no subgroup rotates about {w} with translations {t}")


def _pitch(a: Shape, b: Shape, w, o: Oracle):
    """The pitch of an operand whose translations do not hold w (it fixes the pitch)."""
    for s in (a, b):
        if s.rot not in (None,) and not contains(s.trans, w, o):
            return s.pitch
    return None


def _anchor(a: Shape, b: Shape):
    """The anchor of the result: an axis's point first, else a fixed point."""
    for s in (a, b):
        if s.axis:
            return s.anchor
    return a.anchor or b.anchor


def meet(a: Shape, b: Shape, o: Oracle, work: Work) -> Sub:
    """The subgroup whose Lie algebra is 𝔞 ∩ 𝔟."""
    t = meet_spaces(a.trans, b.trans, o)
    work.say(f"translations: {a.trans} ∩ {b.trans} = {t}")
    if a.rot is None or b.rot is None:
        work.say("one of them has no rotation, so the intersection has none")
        return translation(t)
    if a.rot == "all" and b.rot == "all":
        if a.anchor is None or b.anchor is None or a.anchor == b.anchor:  # D, or one fixed point
            work.say("every rotation lies in both")
            return Sub("S", (a.anchor or b.anchor,)) if t.dim == 0 else Sub("D")
        # s(N) ∩ s(M), N ≠ M: (ω, N × ω) = (ω, M × ω) needs (N − M) × ω = 0.
        n, m = a.anchor, b.anchor
        work.say(f"a rotation ω about both {n} and {m} has ({n} − {m}) × ω = 0: ω lies along line({n}, {m})")
        return Sub("R", (n, LineDir(n.name, m.name)))
    w = a.rot if a.rot != "all" else b.rot
    if a.rot != "all" and b.rot != "all" and not o.parallel(a.rot, b.rot):
        work.say(f"rotations: ⟨{a.rot}⟩ ∩ ⟨{b.rot}⟩ = 0, as {a.rot} ∦ {b.rot}")
        return translation(t)
    total = add_spaces(a.trans, b.trans, o)
    # A rotation about w lies in both iff c_A(w) − c_B(w) = (N − M) × w + (p − q) w lies in T_A + T_B.
    if not holds_normal(total, w, o) and not _common_axis(a, b, w, o):
        work.say(f"a rotation about {w} in both would need one axis (or the fixed point on the axis): there is none")
        return translation(t)
    if not contains(total, w, o) and a.pitch != b.pitch:
        work.say(f"a rotation about {w} in both would need one pitch: {a.pitch} ≠ {b.pitch}")
        return translation(t)
    work.say(f"a rotation about {w} lies in both")
    return rotating(w, t, _anchor(a, b), _pitch(a, b, w, o), o)


def join(a: Shape, b: Shape, o: Oracle, work: Work, contained) -> Sub | None:
    """The subgroup A and B generate: the smallest subalgebra holding 𝔞 + 𝔟. None where it is
    S(O) at a point no argument names (two axes that meet). `contained(x, point)` says whether
    the operand x lies in S(point)."""
    t = add_spaces(a.trans, b.trans, o)
    rots = [s.rot for s in (a, b) if s.rot is not None]
    if not rots:
        work.say(f"translations only: {a.trans} + {b.trans} = {t}")
        return translation(t)
    if "all" in rots or (len(rots) == 2 and not o.parallel(*rots)):
        work.say("rotations about two directions generate every rotation")
        if t.dim == 0 and all(s.pitch is None or s.pitch.zero for s in (a, b)):
            for p in (a.anchor, b.anchor):
                if p is not None and contained(a, p) and contained(b, p):
                    work.say(f"both fix {p}")
                    return Sub("S", (p,))
            if o.axes_meet():
                work.say("both fix the point where the axes meet, which no name gives")
                return None
            work.say("no point is fixed by both, so the brackets bring translations: every displacement")
        return Sub("D")
    w = rots[0]
    extra = t
    if len(rots) == 2:
        # (w, c_A) − (w, c_B) = (0, (N − M) × w + (p − q) w) is in the generated algebra.
        if a.anchor is not None and b.anchor is not None and not _common_axis(a, b, w, o):
            work.say(f"the axes along {w} differ: their difference is a translation ⊥ {w}")
            extra = add_spaces(extra, plane(w), o)
        pa, pb = (s.pitch for s in (a, b))
        if pa is not None and pb is not None and pa != pb and not contains(extra, w, o):
            work.say(f"the pitches differ: their difference is a translation along {w}")
            extra = add_spaces(extra, line(w), o)
    closed = closure(extra, w, o)
    work.say(f"translations {extra}, closed under the rotations about {w}: {closed}")
    anchor = _anchor(a, b) if not holds_normal(closed, w, o) else None
    pitch = _pitch(a, b, w, o) if not contains(closed, w, o) else None
    return rotating(w, closed, anchor, pitch, o)


def direction_of(s: Sub):
    """The direction argument of an instance, if it has one."""
    return next((x for x in s.args if isinstance(x, (Dir, LineDir, Cross))), None)


def point_of(s: Sub) -> Pt | None:
    return next((x for x in s.args if isinstance(x, Pt)), None)


def pitch_of(s: Sub) -> Pitch | None:
    return next((x for x in s.args if isinstance(x, Pitch)), None)
