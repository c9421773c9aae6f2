"""The hand as a graph: its bodies (the palm, the links, the object) and the joints and
contacts that join them, each from its palm side to its object side, in file order.

Plain data, no graph library: `check`, step 2's count and the derivation read it, and
the derivation's recorded graph (dexgroup.derivation.graph) is built from it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

from .model import Contact, Finger, Hand, Joint

PALM, OBJECT = "palm", "object"


@dataclass(frozen=True)
class Link:
    """A joint or a contact of the hand between two bodies: `source` on the palm side (where
    the finger's chain comes from), `target` on the object side."""

    finger: Finger | None  # None: a joint of the hand (`from B to B'`), not of one finger
    source: str
    target: str
    part: Joint | Contact


def links(hand: Hand) -> tuple[Link, ...]:
    """The hand's joints and contacts, finger by finger in file order, each from the palm (or
    the finger's base) outwards, then the hand's own joints between named bodies. A finger's
    k-th link is the body "FINGER.k", unless its joint leads `to` a named body."""
    out = []
    for f in hand.fingers:
        previous = f.base
        for k, j in enumerate(f.joints, 1):
            link = j.target or f"{f.name}.{k}"
            out.append(Link(f, previous, link, j))
            previous = link
        out.append(Link(f, previous, OBJECT, f.contact))
    out += [Link(None, j.source or PALM, j.target or PALM, j) for j in hand.joints]
    return tuple(out)


def bodies(hand: Hand, joined: tuple[Link, ...] | None = None) -> list[str]:
    """The bodies in the paper's numbering: the palm first, the links finger by finger from the
    palm outwards (a named one where a link first names it), the object last. `joined`: the
    hand's `links`, where the caller has them already."""
    out = dict.fromkeys([PALM])  # a dict as an ordered set: a long file's check stays linear
    for x in links(hand) if joined is None else joined:
        for b in (x.source, x.target):
            if b != OBJECT:
                out.setdefault(b)
    return [*out, OBJECT]


# -- the graph's loops, for the certificate ------------------------------------------------

Walk = list[tuple[int, bool]]  # links(hand) by index, each walked forward (palm side first) or back


def walks(hand: Hand) -> list[Walk]:
    """Walks from the palm to the object, one more than the graph has loops, whose agreeing is
    the graph's every loop closing: the path to the object in a spanning tree (links taken in
    file order), and for each link off the tree, the tree's path to its palm side, the link, and
    the tree's path from its other side on to the object. For serial fingers: the fingers."""
    ls = links(hand)
    root: dict[str, str] = {}

    def find(b: str) -> str:
        while root.setdefault(b, b) != b:
            b = root[b]
        return b

    adjacent: dict[str, list[tuple[str, int, bool]]] = {}
    off: list[int] = []
    for i, x in enumerate(ls):
        a, b = find(x.source), find(x.target)
        if a == b:
            off.append(i)
            continue
        root[a] = b
        adjacent.setdefault(x.source, []).append((x.target, i, True))
        adjacent.setdefault(x.target, []).append((x.source, i, False))
    path: dict[str, Walk] = {PALM: []}
    todo = [PALM]
    while todo:
        b = todo.pop(0)
        for c, i, forward in adjacent.get(b, ()):
            if c not in path:
                path[c] = path[b] + [(i, forward)]
                todo.append(c)

    def onward(b: str) -> Walk:  # from body b to the object, in the tree
        back = [(i, not forward) for i, forward in reversed(path[b])]
        return back + path[OBJECT]

    return [_cancel(w) for w in [path[OBJECT], *(path[ls[i].source] + [(i, True)] + onward(ls[i].target) for i in off)]]


def _cancel(w: Walk) -> Walk:
    """The walk without a link walked there and straight back."""
    out: Walk = []
    for i, forward in w:
        if out and out[-1] == (i, not forward):
            out.pop()
        else:
            out.append((i, forward))
    return out


# -- Hervé's reduction of the graph -------------------------------------------------------


V = TypeVar("V")


@dataclass
class Arc(Generic[V]):
    """An edge of the graph under reduction: its ends and its value (a term, a label …)."""

    source: str
    target: str
    value: V


def series_parallel(arcs: list[Arc[V]], serial: Callable[..., V], parallel: Callable[..., V],
                    ends: tuple[str, ...] = (PALM, OBJECT)) -> list[Arc[V]]:
    """Hervé's reduction of a graph, in the order the graph allows: each round replaces every
    path through bodies that two arcs join (other than `ends`) by one arc, `serial(walk, source,
    target)`, then every set of arcs between the same two bodies by one, `parallel(walk, source,
    target)`; a walk is the arcs with the direction each is taken in (True: source to target).
    A loop that comes back to its body moves the rest nothing and goes. Returns the arcs left:
    one, from the palm to the object, where the graph is series-parallel."""
    arcs = list(arcs)
    while True:
        paths = _paths(arcs, ends)
        for walk, source, target in paths:
            new = Arc(source, target, serial(walk, source, target))
            at = min(arcs.index(a) for a, _ in walk)
            arcs = [a for a in arcs if all(a is not b for b, _ in walk)]
            if source != target:
                arcs.insert(at, new)
        groups: dict[frozenset, list[Arc]] = {}
        for a in arcs:
            groups.setdefault(frozenset((a.source, a.target)), []).append(a)
        many = [g for g in groups.values() if len(g) > 1]
        for g in many:
            source, target = g[0].source, g[0].target
            walk = [(a, a.source == source) for a in g]
            new = Arc(source, target, parallel(walk, source, target))
            at = arcs.index(g[0])
            arcs = [a for a in arcs if all(a is not b for b in g)]
            arcs.insert(at, new)
        if not paths and not many:
            return arcs


def _paths(arcs: list[Arc], ends: tuple[str, ...]) -> list[tuple[list[tuple[Arc, bool]], str, str]]:
    """The maximal paths through bodies joined by exactly two arcs (not `ends`), each walked from
    the palm, or towards the object, or else in its first arc's direction."""
    touching: dict[str, list[Arc]] = {}
    for a in arcs:
        touching.setdefault(a.source, []).append(a)
        touching.setdefault(a.target, []).append(a)

    def inner(b: str) -> bool:
        return b not in ends and len(touching[b]) == 2

    used: set[int] = set()
    out = []
    for a in arcs:
        if id(a) in used or not (inner(a.source) or inner(a.target)):
            continue
        walk = [(a, True)]
        end = a.target
        while inner(end) and len(walk) < len(arcs):  # onwards from the arc's target
            nxt = next(b for b in touching[end] if b is not walk[-1][0])
            walk.append((nxt, nxt.source == end))
            end = nxt.target if nxt.source == end else nxt.source
        start = a.source
        while inner(start) and len(walk) < len(arcs):  # and back from its source
            prv = next(b for b in touching[start] if b is not walk[0][0])
            walk.insert(0, (prv, prv.target == start))
            start = prv.source if prv.target == start else prv.target
        if end == PALM or start == OBJECT:
            walk = [(b, not forward) for b, forward in reversed(walk)]
            start, end = end, start
        used.update(id(b) for b, _ in walk)
        out.append((walk, start, end))
    return out
