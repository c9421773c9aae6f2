"""The geometry knowledge base: what a hand's relations imply about its directions.

Directions are named (`u1`, the palm's `x y z`) or derived (`line(C1, C3)`).
The base closes the declared relations under their consequences:

- parallel classes (union–find over the declared `parallel` relations);
- perpendicularity passes through parallels (`u ⊥ v, v ∥ w ⇒ u ⊥ w`);
- two directions perpendicular to both of two perpendicular directions are
  parallel to each other (both are parallel to their cross product), e.g.
  `u ⊥ x, u ⊥ y ⇒ u ∥ z`;
- collinear points: `line(P, Q) ∥ line(Q, R) ⇒ line(P, R)` is parallel to both.

A direction parallel to a direction it is also perpendicular to is a
contradiction; `Contradiction` names the relations that lead to it.
Whatever the relations do not imply is generic.

The base is built with `add_*`, then `freeze()` closes it once and for all:
every `line(P, R)` that collinearity puts in a class is added then, so a
question about a line no relation names is answered (generic: parallel only
to itself) without changing the base. After `freeze()` only the query methods
below are used; `witness` and `derive` read nothing else.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from itertools import combinations

from ..errors import Note
from ..hand.model import Direction, DirectionName, Line

PALM = ("x", "y", "z")
PALM_FRAME = Note("the palm directions x, y, z are orthonormal")


def _natural(key: tuple) -> tuple:
    """Sort key of a term key: names with their numbers compared as numbers (u2 < u10)."""
    return tuple((0, int(p), "") if p.isdigit() else (1, 0, p) for part in key[1:] for p in re.split(r"(\d+)", part) if p)


@dataclass(frozen=True)
class Contradiction(Exception):
    a: Direction
    b: Direction
    reasons: frozenset[Note]


@dataclass(frozen=True)
class _Perp:
    a: tuple
    b: tuple
    reasons: frozenset[Note]


@dataclass
class Geometry:
    terms: dict[tuple, Direction] = field(default_factory=dict)
    order: list[tuple] = field(default_factory=list)
    _parent: dict[tuple, tuple] = field(default_factory=dict)
    _edges: dict = field(default_factory=dict)  # term -> {neighbour: reasons}: the parallel facts
    _perps: list[_Perp] = field(default_factory=list)
    # Set by freeze(): class roots, their members, and the perpendicular pairs of classes.
    _frozen: bool = False
    _root: dict = field(default_factory=dict)
    _members: dict = field(default_factory=dict)
    _perp_roots: frozenset = frozenset()

    @classmethod
    def palm(cls) -> Geometry:
        g = cls()
        for a, b in combinations(PALM, 2):
            g.add_perpendicular(DirectionName(name=a), DirectionName(name=b), frozenset({PALM_FRAME}))
        return g

    # -- terms and classes -------------------------------------------------
    def add_term(self, d: Direction) -> tuple:
        if self._frozen:
            raise RuntimeError("the knowledge base is closed; it is not changed by questions")
        k = d.key
        if k not in self.terms:
            self.terms[k] = d
            self.order.append(k)
            self._parent[k] = k
            self._edges[k] = {}
        return k

    def find(self, k: tuple) -> tuple:
        if self._frozen:
            return self._root[k]
        while self._parent[k] != k:
            self._parent[k] = self._parent[self._parent[k]]
            k = self._parent[k]
        return k

    def _union(self, a: tuple, b: tuple, reasons: frozenset[Note]) -> bool:
        ra, rb = self.find(a), self.find(b)
        if a != b:
            self._edges[a].setdefault(b, reasons)
            self._edges[b].setdefault(a, reasons)
        if ra == rb:
            return False
        self._parent[rb] = ra
        return True

    def explain_parallel(self, a: tuple, b: tuple) -> frozenset[Note]:
        """The reasons along one chain of parallel facts from a to b."""
        if a == b:
            return frozenset()
        came: dict = {a: None}
        frontier = [a]
        while frontier and b not in came:  # breadth first: a shortest chain of facts
            nxt = []
            for s in frontier:
                for t in self._edges[s]:
                    if t not in came:
                        came[t] = s
                        nxt.append(t)
            frontier = nxt
        out: frozenset[Note] = frozenset()
        t = b
        while came.get(t) is not None:
            out |= self._edges[t][came[t]]
            t = came[t]
        return out

    # -- facts -------------------------------------------------------------
    def add_parallel(self, a: Direction, b: Direction, reasons: frozenset[Note], close: bool = True) -> None:
        """With `close=False` the caller closes once after its last fact: closing after each
        one costs the number of terms each time, quadratic in the size of a hand."""
        if self._frozen:
            raise RuntimeError("the knowledge base is closed; it is not changed by questions")
        self._union(self.add_term(a), self.add_term(b), reasons)
        if close:
            self.close()

    def add_perpendicular(self, a: Direction, b: Direction, reasons: frozenset[Note], close: bool = True) -> None:
        if self._frozen:
            raise RuntimeError("the knowledge base is closed; it is not changed by questions")
        self._perps.append(_Perp(self.add_term(a), self.add_term(b), reasons))
        if close:
            self.close()

    def _perp_between(self, ra: tuple, rb: tuple) -> _Perp | None:
        for f in self._perps:
            fa, fb = self.find(f.a), self.find(f.b)
            if (fa, fb) in ((ra, rb), (rb, ra)):
                return f
        return None

    def _perp_index(self) -> tuple[dict, dict]:
        """The perpendicularity facts touching each class, and the first fact between each
        two classes (what `_perp_between` finds), in the order of the facts: looked up
        instead of searched, which made closing cubic in the number of fingers."""
        touching: dict[tuple, list[_Perp]] = {}
        first: dict[tuple, _Perp] = {}
        for f in self._perps:
            fa, fb = self.find(f.a), self.find(f.b)
            touching.setdefault(fa, []).append(f)
            if fb != fa:
                touching.setdefault(fb, []).append(f)
            first.setdefault((fa, fb), f)
            first.setdefault((fb, fa), f)
        return touching, first

    def _why_perp(self, f: _Perp, a: tuple, b: tuple) -> frozenset[Note]:
        """Reasons that a ⊥ b, through the stored fact f between their classes."""
        if self.find(f.a) != self.find(a):
            a, b = b, a
        return f.reasons | self.explain_parallel(f.a, a) | self.explain_parallel(f.b, b)

    def close(self) -> None:
        """Close the facts under their consequences; raise Contradiction if they clash."""
        changed = True
        while changed:
            changed = False
            self._check()
            # collinear points
            lines = [k for k in self.order if k[0] == "line"]
            for l1, l2 in combinations(lines, 2):
                if self.find(l1) != self.find(l2):
                    continue
                shared = set(l1[1:]) & set(l2[1:])
                if len(shared) == 1:
                    rest = tuple(sorted((set(l1[1:]) | set(l2[1:])) - shared))
                    third = ("line",) + rest
                    if third in self.terms and self.find(third) != self.find(l1):
                        why = self.explain_parallel(l1, l2) | {
                            Note(f"{self.terms[l1]} ∥ {self.terms[l2]}: the three points are collinear")
                        }
                        changed |= self._union(l1, third, frozenset(why))
            # common perpendiculars of two perpendicular directions are parallel
            index = self._perp_index()
            for f in list(self._perps):
                ra, rb = self.find(f.a), self.find(f.b)
                if ra == rb:
                    continue
                touching, first = index
                common = []
                for g in touching.get(ra, ()):
                    ga, gb = self.find(g.a), self.find(g.b)
                    if ga == ra and gb != rb:
                        common.append((gb, g))
                    elif gb == ra and ga != rb:
                        common.append((ga, g))
                partners = []
                for c, g in common:
                    h = first.get((c, rb))
                    if h is not None:
                        partners.append((c, g, h))
                for (c1, g1, h1), (c2, g2, h2) in combinations(partners, 2):
                    if self.find(c1) == self.find(c2):
                        continue
                    # c ⊥ f.a and c ⊥ f.b may hold through parallels: include those chains.
                    why = f.reasons
                    for c, g, h in ((c1, g1, h1), (c2, g2, h2)):
                        why |= self._why_perp(g, f.a, c) | self._why_perp(h, c, f.b)
                    a_name, b_name = self.terms[f.a], self.terms[f.b]
                    why |= {Note(f"both are perpendicular to {a_name} and to {b_name}, hence parallel to {a_name} × {b_name}")}
                    if self._union(c1, c2, frozenset(why)):
                        changed = True
                        index = self._perp_index()  # the classes changed: so do the facts between them
                    self._check()

    def _check(self) -> None:
        for f in self._perps:
            if self.find(f.a) == self.find(f.b):
                raise Contradiction(
                    self.terms[f.a], self.terms[f.b], f.reasons | self.explain_parallel(f.a, f.b)
                )

    def freeze(self) -> Geometry:
        """Close the base once and for all (see the module's docstring); returns it."""
        if self._frozen:
            return self
        changed = True
        while changed:  # collinear points: every line between two of them joins their class
            changed = False
            by_class: dict[tuple, list[tuple]] = {}
            for k in self.order:
                if k[0] == "line":
                    by_class.setdefault(self.find(k), []).append(k)
            for lines in by_class.values():
                for l1, l2 in combinations(lines, 2):
                    shared = set(l1[1:]) & set(l2[1:])
                    if len(shared) == 1:
                        p, q = sorted((set(l1[1:]) | set(l2[1:])) - shared)
                        if ("line", p, q) not in self.terms:
                            self.add_term(Line(p=p, q=q))
                            changed = True
            if changed:
                self.close()
        self._root = {k: self.find(k) for k in self.order}
        for k in self.order:
            self._members.setdefault(self._root[k], []).append(k)
        self._perp_roots = frozenset((self._root[f.a], self._root[f.b]) for f in self._perps) | \
            frozenset((self._root[f.b], self._root[f.a]) for f in self._perps)
        self._frozen = True
        return self

    # -- queries -----------------------------------------------------------
    def knows(self, d: Direction) -> bool:
        return d.key in self.terms

    def directions(self) -> list[Direction]:
        """Every direction the base knows, in declaration order."""
        return [self.terms[k] for k in self.order]

    def term(self, key: tuple) -> Direction:
        return self.terms[key]

    def roots(self) -> list[tuple]:
        """The key of each parallel class's first member, in order of first declaration."""
        out = []
        for k in self.order:
            r = self.find(k)
            if r not in out:
                out.append(r)
        return out

    def lines(self) -> list[tuple]:
        """The keys of the known `line(P, Q)` directions, in declaration order."""
        return [k for k in self.order if k[0] == "line"]

    def perpendicular_pairs(self) -> list[tuple[tuple, tuple]]:
        """(class, class) for each stated or derived perpendicularity fact."""
        return [(self.find(f.a), self.find(f.b)) for f in self._perps]

    def perpendicular_classes(self, ra: tuple, rb: tuple) -> bool:
        if self._frozen:
            return (ra, rb) in self._perp_roots
        return self._perp_between(ra, rb) is not None

    def parallel(self, a: Direction, b: Direction) -> bool:
        ka, kb = a.key, b.key
        if ka not in self.terms or kb not in self.terms:
            return ka == kb
        return self.find(ka) == self.find(kb)

    def perpendicular(self, a: Direction, b: Direction) -> bool:
        ka, kb = a.key, b.key
        if ka not in self.terms or kb not in self.terms:
            return False
        return self.perpendicular_classes(self.find(ka), self.find(kb))

    def classes(self) -> list[list[Direction]]:
        """Parallel classes, each in declaration order, in order of first declaration."""
        groups: dict[tuple, list[Direction]] = {}
        for k in self.order:
            groups.setdefault(self.find(k), []).append(self.terms[k])
        return list(groups.values())

    def representative(self, d: Direction) -> Direction:
        """The direction a derivation writes for d: a palm direction if d is parallel
        to one, else the class's named direction that sorts first (u1 before u3, in
        natural order, so the choice does not depend on the order of the fingers), as
        the paper writes G(y) for G(u1) when u1 ∥ y."""
        k = d.key
        if k not in self.terms:
            return d
        if self._frozen:
            members = self._members[self._root[k]]
        else:
            members = [m for m in self.order if self.find(m) == self.find(k)]
        for name in PALM:
            if ("name", name) in members:
                return self.terms[("name", name)]
        named = sorted((m for m in members if m[0] == "name"), key=_natural)
        return self.terms[(named or sorted(members, key=_natural))[0]]
