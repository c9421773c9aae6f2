"""Steps 3 and 4 for any graph of bodies: Hervé's reduction of the graph of kinematic constraints.

A hand that is not serial fingers from the palm (a spread joint several fingers share, a loop
inside a finger) is reduced in the order its graph allows (`hand.bodies.series_parallel`): a
path through links that two edges join becomes one edge, the product of its subgroups from its
palm side (a serial reduction, by the product rules), and edges between the same two bodies
become one, their intersection (a parallel reduction, by the engine's own pair and group rules),
round after round, until one edge joins the palm to the object. An edge walked from its object
side is the set of its inverses (`hand_terms.inverse`). A graph that is not series-parallel
keeps edges no reduction replaces: the derivation says so, and the certificate, which follows
any graph, gives its dimension.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from ..algebra.terms import Term, has_meet, meet, product
from ..errors import DexgroupError
from ..hand.bodies import OBJECT, PALM, Arc, links, series_parallel
from ..hand.couplings import active_couplings
from ..hand.model import Contact
from .hand_terms import inverse, part_term
from .steps import Derivation, Status


class Engine(Protocol):
    """What the reduction asks of the engine (derivation.engine.Engine): its serial and parallel
    reductions, which write the steps."""

    def in_series(self, d: Derivation, label: str, raw: Term, note: str, relation: str = "=",
                  premises: tuple[int, ...] = ()) -> tuple[int, Term, int | None]: ...

    def parallel_reduce(self, d: Derivation, reduced: list[tuple[str, Term, int | None]], source: str = PALM,
                        target: str = OBJECT) -> int | None: ...


@dataclass(frozen=True)
class _Edge:
    """What an arc of the reduction carries: its label, its term, the step that derived it, its
    edge in the derivation's graph, and "⊆" where it is an outer bound (coupled joints)."""

    label: str
    term: Term
    last: int | None
    edge: int
    relation: str = "="
    axes: frozenset[str] = frozenset()


def graph_reduce(engine: Engine, d: Derivation, locked: frozenset[str]) -> int | None:
    """Reduce the hand's graph into d (steps, d.result, d.status, the recorded graph); returns the
    last step's number."""
    hand, graph = d.hand, d.graph
    assert graph is not None  # the derivation records its graph
    coupled = [c for c in active_couplings(hand, locked)]
    arcs: list[Arc[_Edge]] = []
    for i, x in enumerate(links(hand)):
        label = x.part.name if isinstance(x.part, Contact) else x.part.label
        axes = frozenset() if isinstance(x.part, Contact) else frozenset(a.name for a in x.part.axes())
        arcs.append(Arc(x.source, x.target, _Edge(label, part_term(x.part, locked, finite=True), None, i, axes=axes)))
    written = {f.name: tuple(e.id for e in graph.of(f.name)) for f in hand.fingers}

    def oriented(walk) -> list[Term]:
        try:
            return [a.value.term if forward else inverse(a.value.term) for a, forward in walk]
        except ValueError as exc:
            raise DexgroupError(f"the graph of hand \"{hand.name}\" walks a contact backwards: {exc}", path=hand.path,
                                label="not-series-parallel") from None

    def serial(walk, source: str, target: str) -> _Edge:
        edges: list[_Edge] = [a.value for a, _ in walk]
        ids = tuple(e.edge for e in edges)
        finger = next((f for f, of in written.items() if of == ids), None)  # a whole finger, as written
        label = f"S{finger}" if finger is not None else "S(" + ", ".join(e.label for e in edges) + ")"
        axes = frozenset().union(*(e.axes for e in edges))
        ties = [c for c in coupled if c[1] & axes]
        relation = "⊆" if ties or any(e.relation == "⊆" for e in edges) else "="
        what = f"finger {finger}: its joints and its contact" if finger is not None else ", ".join(e.label for e in edges)
        note = f"{what}, in series, from body {source} to body {target}"
        if ties:
            d.relation = "⊆"
            note += ("; coupled (" + "; ".join(c[0] for c in ties) + "), so its set is only contained in the"
                     " uncoupled chain's, an outer bound")
        premises = tuple(e.last for e in edges if e.last is not None)
        first, t, last = engine.in_series(d, label, product(*oriented(walk)), note, relation, premises)
        if finger is not None:
            d.fingers[finger] = t
        e = graph.reduce("serial", label, source, target, t, tuple(range(first, (last or first) + 1)),
                         tuple(x.label for x in edges), ids, relation, finger)
        return _Edge(label, t, last, e.id, relation, axes)

    def parallel(walk, source: str, target: str) -> _Edge:
        edges: list[_Edge] = [a.value for a, _ in walk]
        last = engine.parallel_reduce(d, [(e.label, t, e.last) for e, t in zip(edges, oriented(walk))], source, target)
        e = graph.alive()[-1]
        assert d.result is not None
        return _Edge(e.name, d.result, last, e.id, e.relation, frozenset().union(*(x.axes for x in edges)))

    left = series_parallel(arcs, serial, parallel)
    if len(left) != 1:
        return _unreduced(d, left, oriented)
    (arc,) = left
    d.result = arc.value.term if arc.source == PALM else inverse(arc.value.term)
    d.status = Status.UNRESOLVED if has_meet(d.result) else Status.PROVED
    return arc.value.last


def _unreduced(d: Derivation, left: list[Arc[_Edge]], oriented) -> int:
    """A graph that is not series-parallel: the edges left, which no serial or parallel reduction
    replaces, are kept. Each path of them from the palm to the object carries the object, so their
    products' intersection contains its set: the result is that outer bound (⊆), unresolved, its
    dimension the certificate's, which follows the graph itself."""
    assert d.graph is not None
    paths = [product(*oriented(p)) for p in _walks(left, PALM, OBJECT, [])]
    d.result, d.status, d.relation = meet(*paths), Status.UNRESOLVED, "⊆"
    bodies = sorted({b for a in left for b in (a.source, a.target)} - {PALM, OBJECT})
    edges = [a.value for a in left]
    s = d.add(label="P", lhs=d.result, rhs=d.result, relation="⊆", rule="unreduced",
              premises=tuple(e.last for e in edges if e.last is not None),
              note=f"not series-parallel: bodies {', '.join(bodies)} stay joined by edges "
                   f"{', '.join(e.label for e in edges)}, which no serial or parallel reduction replaces; the"
                   f" {len(paths)} paths from the palm to the object each carry it, so their intersection contains"
                   " the object's set, an outer bound, with its dimension from the certificate")
    d.graph.reduce("unreduced", "P", PALM, OBJECT, d.result, (s.number,), tuple(e.label for e in edges),
                   tuple(e.edge for e in edges), "⊆", bound="not series-parallel")
    return s.number


def _walks(arcs: list[Arc[_Edge]], at: str, end: str, seen: list[str]):
    """The simple paths from body `at` to `end` over the arcs, each arc with the way it is taken."""
    if at == end:
        yield []
        return
    for a in arcs:
        for here, there, forward in ((a.source, a.target, True), (a.target, a.source, False)):
            if here == at and there not in seen and there != at:
                for rest in _walks(arcs, there, end, [*seen, at]):
                    yield [(a, forward), *rest]
