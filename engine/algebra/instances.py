"""The lattice on instances: two subgroups of a hand, their relative position read from the
knowledge base, and the table's answer written in their own names.

`meet(a, b, rel)` and `product(a, b, rel)` answer for two instances of Hervé's subgroups;
`within(t, k, rel)` says whether every factor of a product t lies in the subgroup k (then
t ∩ k = t and t·k = k). `rel` is any knowledge base with `parallel(a, b)`,
`perpendicular(a, b)` and `directions()` over direction terms (the engine's `Context`): what
it does not imply is generic, and an answer records, as Phrases in the pair's names, only
the genericity assumptions its fact needs.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from . import lattice as L
from .lattice import AXES, Fact, Position
from .subgroups import direction_of, pitch_of, point_of
from .terms import Cross, Dir, LineDir, Phrase, Pitch, Product, Pt, Sub, Term, map_args, natural

LAWS = {
    "idempotence": Fact("law-idempotence", "A ∩ A = A", (), ("every set is its own intersection",), "global"),
    "identity": Fact("law-identity", "{I} ∩ A = {I}", ("A holds the identity",),
                     ("every product of subgroups holds the identity, and {I} holds nothing else",), "global"),
    "whole": Fact("law-whole", "D ∩ A = A and A·D = D·A = D", (),
                  ("D is every displacement: it holds every set, and D·g = D for every g",), "global"),
    "within": Fact("law-within", "A ∩ K = A and A·K = K·A = K", ("every factor of A lies in the subgroup K",),
                   ("a product of elements of a subgroup K lies in K, and K·K = K",), "global"),
}


class Unwritable(Exception):
    """The answer needs a direction the names cannot write (cross(·, ·) of a line, say)."""


@dataclass(frozen=True)
class Answer:
    """What the lattice says of two instances: the result (the meet, or the subgroup the product
    set is; None for a product that is not one), the fact it rests on, the genericity
    assumptions it needs, and for a product the subgroup generated and the product's dimension."""

    term: Term | None
    fact: Fact
    assumptions: tuple[Phrase, ...] = ()
    generated: Term | None = None
    dim: int | None = None


@dataclass(frozen=True)
class Reading:
    """Two instances in the table's order, their position, and the template names' values."""

    a: Sub
    b: Sub
    position: Position
    binding: dict
    known_pitch: bool  # two numeric pitches: equal or not is known, not assumed


def _meets(da, db, line, rel) -> bool:
    """Do the relations put two axes in one plane (so, not parallel, they meet)? Where some known
    direction is perpendicular to both and to the line joining their points."""
    return any(rel.perpendicular(w, da) and rel.perpendicular(w, db) and rel.perpendicular(w, line)
               for w in rel.directions())


def classify(a: Sub, b: Sub, rel) -> Reading:
    """The pair in the table's order (two of one kind by their names, so that the answer does not
    depend on the order they come in), and its position by the knowledge base."""
    if (L.ORDER.index(a.kind), natural(str(a))) > (L.ORDER.index(b.kind), natural(str(b))):
        a, b = b, a
    da, db, pa, pb, ha, hb = direction_of(a), direction_of(b), point_of(a), point_of(b), pitch_of(a), pitch_of(b)
    dirs = points = pitch = None
    if da is not None and db is not None:
        dirs = "parallel" if rel.parallel(da, db) else "perpendicular" if rel.perpendicular(da, db) else "general"
    if pa is not None and pb is not None:
        ab = LineDir(pa.name, pb.name) if pa != pb else None
        if ab is None:
            points = "same"
        elif dirs == "parallel":
            points = "axis" if rel.parallel(ab, da) else "general"
        elif a.kind in AXES and rel.parallel(ab, da):
            points = "on-A"
        elif b.kind in AXES and rel.parallel(ab, db):
            points = "on-B"
        elif a.kind in AXES and b.kind in AXES and L.meeting_matters(a.kind, b.kind, dirs) and \
                _meets(da, db, ab, rel):
            points = "meet"  # asked only where an answer depends on it: a search over every known direction
        else:
            points = "general"
    if ha is not None and hb is not None:
        pitch = "same" if ha == hb else "different"
    binding = {Pt("N"): pa, Dir("u"): da, Pitch("p"): ha, Pt("M"): pb, Dir("v"): db, Pitch("q"): hb}
    known = all(h is not None and not isinstance(h.value, str) for h in (ha, hb))
    return Reading(a, b, Position(dirs, points, pitch), binding, known)


def write(t: Term | None, r: Reading, rel) -> Term | None:
    """A template term in the pair's own names."""
    if t is None:
        return None
    b = r.binding

    def arg(x):
        if isinstance(x, (Pt, Dir, Pitch)):
            return b[x]
        if isinstance(x, LineDir):
            return LineDir(b[Pt(x.p)].name, b[Pt(x.q)].name)
        if isinstance(x, Cross):
            u, v = b[Dir(x.u)], b[Dir(x.v)]
            if isinstance(u, Dir) and isinstance(v, Dir):
                return Cross(u.name, v.name)
            for w in rel.directions():  # a known direction normal to both writes it
                if rel.perpendicular(w, u) and rel.perpendicular(w, v):
                    return w
            raise Unwritable(f"no name for the direction normal to {u} and {v}")
        return x

    return map_args(t, arg)


def _phrase(atom: str, value: str, r: Reading) -> Phrase:
    """The genericity assumption that excludes `value` of `atom`, in the pair's names."""
    b = r.binding
    pa, pb, da, db = b[Pt("N")], b[Pt("M")], b[Dir("u")], b[Dir("v")]
    return {
        ("dirs", "parallel"): lambda: Phrase(da, " ∦ ", db),
        ("dirs", "perpendicular"): lambda: Phrase(da, " not ⊥ ", db),
        ("points", "same"): lambda: Phrase(pa, " ≠ ", pb),
        ("points", "on-A"): lambda: Phrase(pb, " is not on the axis (", pa, ", ", da, ")"),
        ("points", "axis"): lambda: Phrase(pb, " is not on the axis (", pa, ", ", da, ")"),
        ("points", "on-B"): lambda: Phrase(pa, " is not on the axis (", pb, ", ", db, ")"),
        ("points", "meet"): lambda: Phrase("the axes (", pa, ", ", da, ") and (", pb, ", ", db, ") do not meet"),
        ("pitch", "same"): lambda: Phrase(b[Pitch("p")], " ≠ ", b[Pitch("q")]),
    }[(atom, value)]()


@cache
def _basis(op: str, k1: str, k2: str, pos: Position) -> tuple:
    """(the fact, the exclusions it needs at its own position) for an operation at a position."""
    f = L.fact(op, k1, k2, pos)
    if f.id.startswith("incl-"):
        return f, ()
    return f, tuple(L.needed(op, k1, k2, L.canonical(op, k1, k2, pos)))


def _assumptions(op: str, r: Reading) -> tuple[Fact, tuple[Phrase, ...]]:
    f, needs = _basis(op, r.a.kind, r.b.kind, r.position)
    out = []
    for atom, value in needs:
        mine = getattr(r.position, atom)
        if mine != L.GENERIC[atom] or (atom == "pitch" and r.known_pitch):
            continue  # the instance's special value, or two numbers, excludes it by what is known
        out.append(_phrase(atom, value, r))
    return f, tuple(out)


def meet(a: Sub, b: Sub, rel) -> Answer | None:
    """A ∩ B of two instances of Hervé's subgroups, or None where the result has no name."""
    if a == b:
        return Answer(a, LAWS["idempotence"])
    r = classify(a, b, rel)
    e = L.entry(r.a.kind, r.b.kind, r.position)
    f, assumed = _assumptions("meet", r)
    try:
        if e.inside is not None or e.outside is not None:  # the smaller one, as it is written
            return Answer(r.a if e.inside is not None else r.b, f, assumed)
        return Answer(write(e.meet, r, rel), f, assumed)
    except Unwritable:
        return None


def product(a: Sub, b: Sub, rel) -> Answer | None:
    """What the lattice says of the product set A·B: `term` is the subgroup it is, or None (with
    `generated`, the subgroup it generates, and its dimension). None where a name is missing."""
    if a == b:
        return Answer(a, LAWS["within"], (), a, a.dim)
    r = classify(a, b, rel)
    e = L.entry(r.a.kind, r.b.kind, r.position)
    f, assumed = _assumptions("product", r)
    try:
        if e.inside is not None:
            return Answer(r.b, f, assumed, r.b, r.b.dim)
        if e.outside is not None:
            return Answer(r.a, f, assumed, r.a, r.a.dim)
        return Answer(write(e.product, r, rel), f, assumed, write(e.generated, r, rel), e.product_dim)
    except Unwritable:
        return None


def _within(s: Sub, k: Sub, rel) -> Answer | None:
    """s ⊆ k for one factor: S2(N) lies wherever S(N) does."""
    probe = Sub("S", s.args) if s.kind == "S2" else s
    if not probe.is_subgroup or not k.is_subgroup:
        return None
    if probe == k:
        return Answer(s, LAWS["within"])
    r = classify(probe, k, rel)
    e = L.entry(r.a.kind, r.b.kind, r.position)
    inc = e.inside if r.a is probe else e.outside
    if inc is None:
        return None
    return Answer(s, L.inclusion_fact(inc))


def within(t: Term, k: Sub, rel) -> tuple[Fact, ...] | None:
    """The inclusion facts that put every factor of t (subgroups, or S2) inside the subgroup k,
    or None where one does not follow. Every set lies in D."""
    if k == Sub("D"):
        return (LAWS["whole"],)
    fs = t.factors if isinstance(t, Product) else (t,)
    out = []
    for f in fs:
        if not isinstance(f, Sub):
            return None
        a = _within(f, k, rel)
        if a is None:
            return None
        out.append(a.fact)
    return tuple(dict.fromkeys(out))
