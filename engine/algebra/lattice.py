"""Hervé's lattice of displacement subgroups as data: inclusions, meets and products of two instances.

The twelve kinds (`subgroups.KINDS`) are ordered by inclusion. Between two *instances* the
answer depends on their relative position: two directions are parallel, perpendicular or
neither; two points coincide, one lies on the other's axis, both axes meet or neither; two
pitches are equal or not. A `Position` names one such case, and the table holds, for every
ordered pair of kinds and every position the language can state:

- whether one instance lies in the other, and by which entry of `INCLUSIONS` (each a theorem
  with its condition, proof and citation, like a rule);
- their meet A ∩ B, the subgroup with the intersection of their Lie algebras;
- the subgroup J they generate, and whether the product set A·B is J: it is exactly when
  dim A + dim B − dim(A ∩ B) = dim J (the product is the orbit of A × B through the
  identity, so it is a neighbourhood of the identity in J then, and a proper part of J
  otherwise). A product that is not a subgroup is never written as one.

The table is computed from the kinds' Lie algebras (`subgroups`), so idempotence, absorption
and commutativity are consequences, not entries. Every answer is a `Fact`: a statement over
the pair's template names (A = K(N, u, p), B = K'(M, v, q)), its conditions, its proof, its
scope (`global`: equal as sets; `local`: equal near the identity) and its citation.

On instances, `classify` reads the position from a knowledge base (anything with
`parallel(a, b)` and `perpendicular(a, b)` on direction terms, and `directions()`); what the
relations do not imply is generic, and the answer records those genericity assumptions, only
the ones the answer needs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import cache

from . import subgroups as sg
from .subgroups import KINDS, ORDER
from .terms import Cross, Dir, LineDir, Pitch, Pt, Sub, map_args

CITE = "Hervé (1978); Hervé (1999)"
REFS = (("herve1978", ""), ("herve1999", ""))  # the same, as keys of the shipped bibliography (rules/references.bib)
AXES = ("R", "H", "C")  # kinds that rotate about one line
LAW = {"inclusion": "A ⊆ B", "meet": "the intersection of the Lie algebras",
       "product": "the subgroup generated, and the product's dimension"}


@dataclass(frozen=True)
class Position:
    """The relative position of two instances A and B, by what can differ: their directions
    (`general`, `perpendicular`, `parallel`), their points (`general`, `same`, `on-A`: B's
    point on A's axis, `on-B`, `axis`: one axis, `meet`: the axes meet at another point) and
    their pitches (`different`, `same`); None where a kind has no such argument."""

    dirs: str | None = None
    points: str | None = None
    pitch: str | None = None

    def special(self) -> tuple[str, ...]:
        """The tags of the special values: what a fact's id shows."""
        tags = {"parallel": "par", "perpendicular": "perp", "same": "same", "on-A": "onA", "on-B": "onB",
                "axis": "axis", "meet": "meet"}
        out = [tags[x] for x in (self.dirs, self.points) if x in tags]
        return tuple(out) + (("pitch",) if self.pitch == "same" else ())

    def swapped(self) -> Position:
        flip = {"on-A": "on-B", "on-B": "on-A"}
        return replace(self, points=flip.get(self.points or "", self.points))


def _has(kind: str, arg: str) -> bool:
    return arg in KINDS[kind].args


def positions(k1: str, k2: str) -> tuple[Position, ...]:
    """Every relative position of an instance of k1 and one of k2 that the language can state."""
    dirs = ("general", "perpendicular", "parallel") if _has(k1, "d") and _has(k2, "d") else (None,)
    out = []
    for d in dirs:
        points: tuple[str | None, ...]
        if not (_has(k1, "p") and _has(k2, "p")):
            points = (None,)
        elif d == "parallel":
            points = ("general", "same", "axis")
        else:
            points = ("general", "same") + (("on-A",) if k1 in AXES else ()) + (("on-B",) if k2 in AXES else ()) \
                + (("meet",) if k1 in AXES and k2 in AXES else ())
        for p in points:
            for h in (("different", "same") if _has(k1, "h") and _has(k2, "h") else (None,)):
                out.append(Position(d, p, h))
    return tuple(out)


def templates(k1: str, k2: str, pos: Position) -> tuple[Sub, Sub]:
    """A = k1(N, u, p) and B = k2(M, v, q), with the names merged where the position says so."""
    m = "N" if pos.points == "same" else "M"
    v = "u" if pos.dirs == "parallel" else "v"
    q = "p" if pos.pitch == "same" else "q"

    def make(kind, point, direction, pitch):
        arg = {"p": Pt(point), "d": Dir(direction), "h": Pitch(pitch)}
        return Sub(kind, tuple(arg[k] for k in KINDS[kind].args))

    return make(k1, "N", "u", "p"), make(k2, m, v, q)


@dataclass(frozen=True)
class Template:
    """The oracle of a position over the template names: nothing holds but what it states."""

    pos: Position

    def parallel(self, a, b) -> bool:
        """Equal names, or line(N, M) along the axis that the position puts a point on."""
        if a == b:
            return True
        if LineDir("N", "M") not in (a, b):
            return False
        other = b if a == LineDir("N", "M") else a
        return (self.pos.points in ("on-A", "axis") and other == Dir("u")) or \
            (self.pos.points == "on-B" and other == Dir("v"))

    def perpendicular(self, a, b) -> bool:
        if {a, b} == {Dir("u"), Dir("v")}:
            return self.pos.dirs == "perpendicular"
        c = a if isinstance(a, Cross) else b if isinstance(b, Cross) else None
        other = b if c is a else a
        return c is not None and isinstance(other, Dir) and other.name in (c.u, c.v)

    def on_axis(self, p, q, w) -> bool:
        if p == q:
            return True
        pts = {p.name, q.name}
        if self.pos.points == "axis":
            return pts == {"N", "M"}
        if self.pos.points == "on-A":
            return (p.name, q.name, w) == ("M", "N", Dir("u"))
        if self.pos.points == "on-B":
            return (p.name, q.name, w) == ("N", "M", Dir("v"))
        return False

    def axes_meet(self) -> bool:
        return self.pos.points in ("same", "on-A", "on-B", "axis", "meet")


@dataclass(frozen=True)
class Inclusion:
    """A ⊆ B for instances of two kinds, when `when` holds of their position (oriented A, B)."""

    small: str
    big: str
    condition: str  # over the template names, "" when always
    proof: str
    when: Callable[[Position], bool] | None = None  # None: always

    @property
    def id(self) -> str:
        return f"incl-{self.small}-{self.big}"

    def holds(self, pos: Position) -> bool:
        return self.when is None or self.when(pos)


def _par(p: Position) -> bool:
    return p.dirs == "parallel"


def _perp(p: Position) -> bool:
    return p.dirs == "perpendicular"


def _one_axis(p: Position) -> bool:
    return p.dirs == "parallel" and p.points in ("same", "axis")


ALGEBRA = "a connected subgroup lies in another exactly when its Lie algebra does; "
INCLUSIONS: tuple[Inclusion, ...] = tuple(
    [Inclusion("I", k, "", "the identity lies in every subgroup") for k in ORDER] + [
        Inclusion("T", "T", "u ∥ v", ALGEBRA + "⟨(0, u)⟩ = ⟨(0, v)⟩ iff u ∥ v", _par),
        Inclusion("T", "P", "u ⊥ v", ALGEBRA + "(0, u) ∈ p(v) iff u ⊥ v", _perp),
        Inclusion("T", "C", "u ∥ v", ALGEBRA + "the translations of c(M, v) are those along v", _par),
        Inclusion("T", "T3", "", "every translation lies in T3"),
        Inclusion("T", "G", "u ⊥ v", ALGEBRA + "the translations of g(v) are those ⊥ v", _perp),
        Inclusion("T", "Y", "u ⊥ v", ALGEBRA + "the translations of y(v, q) are those ⊥ v", _perp),
        Inclusion("T", "X", "", "X(v) holds every translation"),
        Inclusion("R", "R", "u ∥ v, M on the axis (N, u)", ALGEBRA + "(u, N × u) spans r(M, v) iff the axes coincide",
                  _one_axis),
        Inclusion("R", "C", "u ∥ v, M on the axis (N, u)",
                  ALGEBRA + "(u, N × u) ∈ r(M, v) + t(v) iff the axes coincide", _one_axis),
        Inclusion("R", "G", "u ∥ v", ALGEBRA + "(u, N × u) with N × u ⊥ u lies in g(v) iff u ∥ v", _par),
        Inclusion("R", "S", "M on the axis (N, u)", ALGEBRA + "(u, N × u) = (u, M × u) iff (N − M) × u = 0",
                  lambda p: p.points in ("same", "on-A")),
        Inclusion("R", "X", "u ∥ v", ALGEBRA + "x(v) holds the rotations along v about every point", _par),
        Inclusion("H", "H", "u ∥ v, M on the axis (N, u), p = q", ALGEBRA + "one screw axis and one pitch",
                  lambda p: _one_axis(p) and p.pitch == "same"),
        Inclusion("H", "C", "u ∥ v, M on the axis (N, u)", ALGEBRA + "(u, N × u + p u) ∈ r(M, v) + t(v) iff the "
                  "axes coincide", _one_axis),
        Inclusion("H", "Y", "u ∥ v, p = q", ALGEBRA + "(u, N × u + p u) ∈ y(v, q) iff u ∥ v and p = q",
                  lambda p: _par(p) and p.pitch == "same"),
        Inclusion("H", "X", "u ∥ v", ALGEBRA + "x(v) holds every twist (λ v, t)", _par),
        Inclusion("P", "P", "u ∥ v", ALGEBRA + "u⊥ = v⊥ iff u ∥ v", _par),
        Inclusion("P", "T3", "", "every translation lies in T3"),
        Inclusion("P", "G", "u ∥ v", ALGEBRA + "the translations of g(v) are v⊥", _par),
        Inclusion("P", "Y", "u ∥ v", ALGEBRA + "the translations of y(v, q) are v⊥", _par),
        Inclusion("P", "X", "", "X(v) holds every translation"),
        Inclusion("C", "C", "u ∥ v, M on the axis (N, u)", ALGEBRA + "one axis", _one_axis),
        Inclusion("C", "X", "u ∥ v", ALGEBRA + "x(v) holds r(N, v) and t(v) for every N", _par),
        Inclusion("T3", "T3", "", "T3 is T3"),
        Inclusion("T3", "X", "", "X(v) holds every translation"),
        Inclusion("G", "G", "u ∥ v", ALGEBRA + "g(u) = g(v) iff u ∥ v", _par),
        Inclusion("G", "X", "u ∥ v", ALGEBRA + "g(u) = {(λ u, t) : t ⊥ u} ⊆ x(v) iff u ∥ v", _par),
        Inclusion("Y", "Y", "u ∥ v, p = q", ALGEBRA + "y(u, p) = y(v, q) iff u ∥ v and p = q",
                  lambda p: _par(p) and p.pitch == "same"),
        Inclusion("Y", "X", "u ∥ v", ALGEBRA + "y(u, p) ⊆ x(v) iff u ∥ v", _par),
        Inclusion("S", "S", "M = N", ALGEBRA + "s(N) = s(M) iff N = M", lambda p: p.points == "same"),
        Inclusion("X", "X", "u ∥ v", ALGEBRA + "x(u) = x(v) iff u ∥ v", _par),
    ] + [Inclusion(k, "D", "", "D is the whole group") for k in ORDER])
BY_PAIR: dict[tuple[str, str], Inclusion] = {(i.small, i.big): i for i in INCLUSIONS}


def inclusion(k1: str, k2: str, pos: Position) -> Inclusion | None:
    """The entry that puts an instance of k1 inside one of k2 at this position, if any."""
    i = BY_PAIR.get((k1, k2))
    return i if i is not None and i.holds(pos) else None


def hasse() -> list[tuple[str, str]]:
    """The kinds' covering relation: K ⋖ K' when some instance of K lies in one of K' and no
    kind lies strictly between them (the Hasse diagram)."""
    below = {(i.small, i.big) for i in INCLUSIONS if i.small != i.big}
    return [(a, b) for a, b in sorted(below, key=lambda e: (ORDER.index(e[0]), ORDER.index(e[1])))
            if not any((a, c) in below and (c, b) in below for c in ORDER)]


# -- the table -------------------------------------------------------------------------------

@dataclass(frozen=True)
class Entry:
    """What the lattice says of a pair of templates at one position."""

    a: Sub
    b: Sub
    position: Position
    inside: Inclusion | None  # a ⊆ b
    outside: Inclusion | None  # b ⊆ a
    meet: Sub
    meet_proof: tuple[str, ...]
    generated: Sub | None  # the subgroup a and b generate (None: S(O) at an unnamed point)
    join_proof: tuple[str, ...]
    product_dim: int  # dim a + dim b − dim(a ∩ b)

    @property
    def product(self) -> Sub | None:
        """The subgroup the product set a·b is, or None where it is not one."""
        if self.inside is not None:
            return self.b
        if self.outside is not None:
            return self.a
        g = self.generated
        return g if g is not None and g.dim == self.product_dim else None


@cache
def entry(k1: str, k2: str, pos: Position) -> Entry:
    a, b = templates(k1, k2, pos)
    o = Template(pos)
    sa, sb = sg.shape(a), sg.shape(b)
    inside, outside = inclusion(k1, k2, pos), inclusion(k2, k1, pos.swapped())
    work = sg.Work()
    m = sg.meet(sa, sb, o, work)
    meet_proof = tuple(work.lines)
    work = sg.Work()

    def contained(s, point):
        return sg.inside(s, sg.shape(Sub("S", (point,))), o)

    j = sg.join(sa, sb, o, work, contained)
    return Entry(a, b, pos, inside, outside, m, meet_proof, j, tuple(work.lines), a.dim + b.dim - m.dim)


def pairs() -> list[tuple[str, str]]:
    """Every unordered pair of kinds, in the kinds' order."""
    return [(k1, k2) for i, k1 in enumerate(ORDER) for k2 in ORDER[i:]]


def table() -> list[Entry]:
    """Every entry of every unordered pair of kinds at every position: the docs' table."""
    return [entry(k1, k2, p) for k1, k2 in pairs() for p in positions(k1, k2)]


# -- facts: what an entry states, under which conditions, with its proof and scope -----------

@dataclass(frozen=True)
class Fact:
    """A theorem of the lattice, as a rule is one: its id, title, statement over the template
    names, conditions, proof, scope (`global`: equal as sets; `local`: near the identity) and
    citation. `name` is the title printers show beside the id."""

    id: str
    statement: str
    conditions: tuple[str, ...]
    proof: tuple[str, ...]
    scope: str
    cite: str = CITE
    refs: tuple = REFS

    @property
    def name(self) -> str:
        return self.statement + (f" if {', '.join(self.conditions)}" if self.conditions else "")


GENERIC = {"dirs": "general", "points": "general", "pitch": "different"}
EXCLUDE = {("dirs", "parallel"): "u ∦ v", ("dirs", "perpendicular"): "u not ⊥ v", ("points", "same"): "N ≠ M",
           ("points", "on-A"): "M not on the axis (N, u)", ("points", "on-B"): "N not on the axis (M, v)",
           ("points", "axis"): "M not on the axis (N, u)", ("points", "meet"): "the axes do not meet",
           ("pitch", "same"): "p ≠ q"}
STATE = {("dirs", "perpendicular"): "u ⊥ v", ("points", "on-A"): "M on the axis (N, u)",
         ("points", "on-B"): "N on the axis (M, v)", ("points", "axis"): "M on the axis (N, u)",
         ("points", "meet"): "the axes meet"}


def _merge(pos: Position):
    """The renaming from the general templates to those of `pos` (names it merges)."""
    names: dict = {}
    if pos.dirs == "parallel":
        names[Dir("v")] = Dir("u")
    if pos.points == "same":
        names[Pt("M")] = Pt("N")
    if pos.pitch == "same":
        names[Pitch("q")] = Pitch("p")

    def arg(a):
        if isinstance(a, Cross):
            return Cross(*(names.get(Dir(x), Dir(x)).name for x in (a.u, a.v)))
        if isinstance(a, LineDir):
            return LineDir(*(names.get(Pt(x), Pt(x)).name for x in (a.p, a.q)))
        return names.get(a, a)

    return lambda t: None if t is None else map_args(t, arg)


def answer(op: str, k1: str, k2: str, pos: Position):
    """What an operation gives at a position: the meet, or (generated, product) for "product"."""
    e = entry(k1, k2, pos)
    return e.meet if op == "meet" else (e.generated, e.product)


def _agrees(op: str, k1: str, k2: str, general: Position, special: Position) -> bool:
    """Does the answer at `general`, read with the names `special` merges, hold at `special`?"""
    f = _merge(special)
    a, b = answer(op, k1, k2, general), answer(op, k1, k2, special)
    return (f(a) == b) if op == "meet" else (f(a[0]), f(a[1])) == b


def _included(k1: str, k2: str, pos: Position) -> bool:
    e = entry(k1, k2, pos)
    return e.inside is not None or e.outside is not None


def alternatives(k1: str, k2: str, pos: Position, atom: str) -> list[Position]:
    """The valid positions that differ from `pos` in one atom only, with a special value there."""
    valid = positions(k1, k2)
    return [p for p in valid if p != pos and all(getattr(p, a) == getattr(pos, a) for a in GENERIC if a != atom)
            and getattr(p, atom) != GENERIC[atom]]


def canonical(op: str, k1: str, k2: str, pos: Position) -> Position:
    """The most general position whose answer, read at `pos`, is the answer at `pos`: where a
    special value does not change the answer, the fact does not need it."""
    changed = True
    while changed:
        changed = False
        for atom, generic in GENERIC.items():
            if getattr(pos, atom) in (None, generic):
                continue
            cand = replace(pos, **{atom: generic})
            if cand in positions(k1, k2) and not _included(k1, k2, cand) and _agrees(op, k1, k2, cand, pos):
                pos, changed = cand, True
    return pos


def needed(op: str, k1: str, k2: str, pos: Position) -> list[tuple[str, str]]:
    """The exclusions the answer at `pos` needs: (atom, special value) where the answer differs."""
    out = []
    for atom, generic in GENERIC.items():
        if getattr(pos, atom) == generic:
            out += [(atom, getattr(p, atom)) for p in alternatives(k1, k2, pos, atom)
                    if not _agrees(op, k1, k2, pos, p)]
    return out


@cache
def meeting_matters(k1: str, k2: str, dirs: str | None) -> bool:
    """Does any answer for the pair, directions `dirs`, depend on whether its axes meet (at a
    point no name gives)? Only then is the knowledge base asked (`instances.classify`): of the
    table's pairs, two rotations, whose product generates S at the point where they meet."""
    return any(answer(op, k1, k2, replace(p, points="general")) != answer(op, k1, k2, p)
               for p in positions(k1, k2) if p.dirs == dirs and p.points == "meet" for op in ("meet", "product"))


def _abelian(j: Sub) -> bool:
    return j.kind in ("I", "T", "P", "T3", "R", "H", "C")


def _normal(x: Sub, j: Sub) -> bool:
    """Is x (a subgroup of j) normal in j? Translations closed under j's rotations, the unanchored
    kinds along j's direction inside X, T3 in D."""
    if x == j or x.kind == "I":
        return True
    if j.kind == "D":
        return x.kind == "T3"
    if j.kind in ("G", "Y", "X"):
        w = j.args[0]
        return (x.kind in ("T", "P") and x.args[0] == w) or (x.kind == "T3" and j.kind == "X") or \
            (x.kind in ("G", "Y") and j.kind == "X")
    return False


def _orbit(a: Sub, b: Sub, j: Sub) -> bool:
    """A·S(N) = {g : g(N) ∈ A(N)} is D globally when A moves N to every point (A ⊇ T3, or Y)."""
    return j.kind == "D" and any(x.kind == "S" and y.kind in ("T3", "X", "Y", "D") for x, y in ((a, b), (b, a)))


def fact(op: str, k1: str, k2: str, pos: Position) -> Fact:
    """The fact an operation uses at a position (k1, k2 in the kinds' order)."""
    e = entry(k1, k2, pos)
    inc = e.inside or e.outside
    if inc is not None and (op == "meet" or e.product is not None):
        return inclusion_fact(inc)
    pos = canonical(op, k1, k2, pos)
    e = entry(k1, k2, pos)
    a, b = e.a, e.b
    conds = [STATE[(atom, getattr(pos, atom))] for atom in GENERIC if (atom, getattr(pos, atom)) in STATE]
    conds += [EXCLUDE[x] for x in needed(op, k1, k2, pos)]
    fid = "-".join((op if op == "meet" else "prod", k1, k2) + pos.special())
    if op == "meet":
        pitched = any(s.kind in ("H", "Y") for s in (a, b))
        scope = "local" if pitched else "global"
        proof = ("the identity component of A ∩ B is the connected subgroup of 𝔞 ∩ 𝔟",) + e.meet_proof
        if pitched:
            proof += ("a screw turned by 2π is a translation, so A ∩ B may have further parts away from the "
                      "identity: equal near the identity",)
        return Fact(fid, f"{a} ∩ {b} = {e.meet}", tuple(conds), proof, scope)
    j, k = e.generated, e.product_dim
    dims = f"dim A·B = dim A + dim B − dim(A ∩ B) = {a.dim} + {b.dim} − {e.meet.dim} = {k}"
    if e.product is None:
        jtext = str(j) if j is not None else "S(O), O where the axes meet"
        return Fact(fid, f"{a}·{b} is not a subgroup; it generates {jtext}", tuple(conds),
                    e.join_proof + (f"{dims} < {j.dim if j is not None else 3}: a subgroup holding A and B holds "
                                    f"{jtext}, so the product is a proper part of it",), "global")
    assert j is not None  # a product that is a subgroup generates itself
    if _abelian(j) or _normal(a, j) or _normal(b, j) or _orbit(a, b, j):
        why = ("J is abelian, so A·B = B·A is a subgroup" if _abelian(j) else
               "one factor is normal in J, so A·B = B·A is a subgroup" if _normal(a, j) or _normal(b, j) else
               "A·S(N) = {g : g(N) ∈ A(N)} and A moves N to every point")
        scope, how = "global", f"{why}; it is open in J, which is connected, so it is J"
    else:
        scope, how = "local", "so A·B contains a neighbourhood of the identity in J"
    return Fact(fid, f"{a}·{b} = {b}·{a} = {j}", tuple(conds),
                e.join_proof + (f"{dims} = dim {j}: the product, an orbit of A × B, is open in J; {how}",), scope)


def inclusion_fact(i: Inclusion) -> Fact:
    a, b = templates(i.small, i.big, Position())
    return Fact(i.id, f"{a} ⊆ {b}", (i.condition,) if i.condition else (), (i.proof,), "global")
