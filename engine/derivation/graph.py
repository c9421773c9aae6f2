"""Steps 3 and 4 as one structure: the graph of kinematic constraints and its reductions.

Nodes are bodies (the palm, the links, the object), numbered like the paper's figures: the
palm is 1, links follow finger by finger from the palm outwards, the object is last. Edges
are the subgroups of the joints and contacts, each from its palm side to its object side.
The engine records every reduction here as a graph operation, with the derivation's steps
that derive it: a serial reduction replaces a path by one edge (the product of its
subgroups), a parallel reduction replaces edges between the same two bodies by one (their
intersection). Nothing is removed: an edge keeps the stage it was made at and the stage
it was replaced at, so every stage of the reduction is a view of the one record
(dexgroup.derivation.stages), and so is the graph as written.

A stage is a round of reductions: an operation joins the current round as long as the
edges it replaces were there when the round began (so S1 ∩ S3 and S2 ∩ S4 make one stage,
as in the paper's Fig. 5).

The record is plain data; `to_networkx` gives it as a networkx MultiGraph (the `graph`
command's, with the attributes its printers read: dexgroup.present.graph), which the
derivation itself does not import: importing networkx costs more than a whole derivation.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..algebra.terms import Term, has_meet
from ..hand.bodies import OBJECT, PALM, bodies, links
from ..hand.catalog import contact_names, load_contacts
from ..hand.model import Contact, Hand, Joint
from .hand_terms import contact_term, joint_term, plain

__all__ = ["OBJECT", "PALM", "ConstraintGraph", "Edge", "Node", "constraint_graph"]

WRITTEN = ("joint", "contact")


@dataclass(frozen=True)
class Node:
    id: str  # "palm", "object", or "FINGER.k" for the k-th link of a finger
    number: int  # the paper's numbering: palm 1, links finger by finger, object last
    kind: str  # "palm", "link" or "object"


@dataclass(frozen=True)
class Edge:
    name: str  # the joint's point (A1), the contact (C1), or the reduction's label (S1, P1)
    source: str  # palm side
    target: str  # object side
    subgroup: Term
    kind: str  # "joint", "contact", "serial", "parallel" or "unreduced"
    finger: str | None = None
    operands: tuple[str, ...] = ()  # what a reduction replaced: a finger (serial), edges (parallel)
    relation: str = "="  # "⊆": an outer bound (a finger with coupled joints, or made from one)
    id: int = 0  # its place in the record
    stage: int = 0  # the stage that made it (0: as written)
    steps: tuple[int, ...] = ()  # the derivation's steps that derive it
    replaced: tuple[int, ...] = ()  # the edges it replaced, by id
    part: Joint | Contact | None = None  # a written edge's joint or contact
    bound: str = "coupled joints"  # why an outer bound ("⊆") is one

    @property
    def status(self) -> str:
        return "unresolved" if has_meet(self.subgroup) else "proved"


class ConstraintGraph:
    """The graph of kinematic constraints of one hand and every reduction made on it."""

    def __init__(self, name: str, nodes: list[Node]):
        self.name = name
        self.nodes = {n.id: n for n in nodes}
        self.edges: list[Edge] = []
        self.ended: dict[int, int] = {}  # edge id -> the stage that replaced it
        self.stage = 0  # the last stage so far
        self._fresh: set[int] = set()  # the edges the current stage made

    @classmethod
    def written(cls, hand: Hand) -> ConstraintGraph:
        """The graph as the file writes it: a joint's subgroup, a contact's equivalent."""
        names = bodies(hand)
        kind = {PALM: "palm", OBJECT: "object"}
        g = cls(hand.name, [Node(b, i, kind.get(b, "link")) for i, b in enumerate(names, 1)])
        for x in links(hand):
            finger = x.finger.name if x.finger is not None else None  # None: a joint of the hand
            if isinstance(x.part, Contact):
                e = Edge(x.part.name, x.source, x.target, contact_term(x.part), "contact", finger, part=x.part)
            else:
                e = Edge(x.part.label, x.source, x.target, joint_term(x.part), "joint", finger, part=x.part)
            g.edges.append(replace(e, id=len(g.edges)))
        return g

    @property
    def loops(self) -> int:
        """λ, the graph's cycle rank as written: edges − bodies + 1 (it is connected)."""
        written = [e for e in self.edges if e.kind in WRITTEN]
        return len(written) - len(self.nodes) + 1

    def of(self, finger: str) -> tuple[Edge, ...]:
        """A finger's edges as written."""
        return tuple(e for e in self.edges if e.kind in WRITTEN and e.finger == finger)

    def alive(self, stage: int | None = None) -> list[Edge]:
        """The edges at a stage (the last one by default), in the order they were made."""
        stage = self.stage if stage is None else stage
        return [e for e in self.edges if e.stage <= stage and self.ended.get(e.id, stage + 1) > stage]

    def nodes_at(self, stage: int | None = None) -> tuple[Node, ...]:
        """The bodies an edge still joins at a stage, in the paper's numbering."""
        ends = {b for e in self.alive(stage) for b in (e.source, e.target)}
        return tuple(sorted((n for n in self.nodes.values() if n.id in ends), key=lambda n: n.number))

    def made(self, stage: int) -> list[Edge]:
        return [e for e in self.edges if e.stage == stage and e.kind not in WRITTEN]

    def reduce(self, kind: str, name: str, source: str, target: str, subgroup: Term, steps: tuple[int, ...],
               operands: tuple[str, ...] = (), replaced: tuple[int, ...] | None = None, relation: str = "=",
               finger: str | None = None, bound: str = "coupled joints") -> Edge:
        """Record a reduction: a new edge `name` in place of the edges `replaced` (by default the
        edges now named `operands`). It opens a new stage when it replaces an edge the current
        stage made, or when it is the first."""
        if replaced is None:
            current = {e.name: e.id for e in self.alive()}
            replaced = tuple(current[n] for n in operands)
        if self.stage == 0 or self._fresh.intersection(replaced):
            self.stage += 1
            self._fresh = set()
        e = Edge(name, source, target, subgroup, kind, finger, operands, relation, len(self.edges), self.stage,
                 steps, replaced, bound=bound)
        for i in replaced:
            self.ended[i] = self.stage
        self.edges.append(e)
        self._fresh.add(e.id)
        return e

    def present(self, subgroup: Term, step: int) -> None:
        """The final set written in the paper's minimal form (a presentation rule's step): the
        last edge, where parallel reduction made it, carries it."""
        (e,) = self.alive()
        if e.kind in ("parallel", "unreduced"):
            self.edges[e.id] = replace(e, subgroup=subgroup, steps=e.steps + (step,))

    def to_networkx(self, stage: int = 0):
        """The graph at a stage (as written by default) as a networkx MultiGraph: nodes with their
        number and kind (a link with its finger), edges with their kind, joint or contact type,
        name (`at`), finger, subgroup as the catalogs write it, and degrees of freedom."""
        import networkx as nx  # here, not at the top: the derivation need not pay for it

        catalog = contact_names(load_contacts())
        g = nx.MultiGraph(name=self.name)
        g.add_node(PALM, number=self.nodes[PALM].number, kind="palm")
        for e in self.alive(stage):
            if e.source not in g:  # a named body a finger starts from, before the joint that leads to it
                g.add_node(e.source, number=self.nodes[e.source].number, kind="link")
            if e.target != OBJECT and e.target not in g:
                link = {"finger": e.finger} if e.finger is not None else {}
                g.add_node(e.target, number=self.nodes[e.target].number, kind="link", **link)
            if isinstance(e.part, Contact):
                g.add_edge(e.source, e.target, kind="contact", contact=e.part.type, at=e.name, finger=e.finger,
                           subgroup=plain(e.subgroup), dof=catalog[e.part.type].dof)
            elif isinstance(e.part, Joint):
                g.add_edge(e.source, e.target, kind="joint", joint=e.part.kind, at=e.name, finger=e.finger,
                           subgroup=plain(e.subgroup), dof=e.part.dof)
            else:
                g.add_edge(e.source, e.target, kind=e.kind, at=e.name, subgroup=str(e.subgroup),
                           relation=e.relation, steps=list(e.steps))
        g.add_node(OBJECT, number=self.nodes[OBJECT].number, kind="object")
        return g


def constraint_graph(hand: Hand):
    """The graph of kinematic constraints as written, a networkx MultiGraph: bodies as nodes,
    joint and contact subgroups as edges. Its printers (DOT, text, JSON): dexgroup.present.graph."""
    return ConstraintGraph.written(hand).to_networkx()


def span(first: int, last: int | None) -> tuple[int, ...]:
    """The numbers of a reduction's steps, `first` to `last`."""
    return tuple(range(first, (first if last is None else last) + 1))


def record_parallel(d, kind: str, label: str, t: Term, first: int, last: int | None,
                    operands: tuple[str, ...], source: str = PALM, target: str = OBJECT) -> None:
    """A parallel reduction of the edges `operands` into the edge `label`, between two bodies (the
    palm and the object), in the derivation's graph, with its steps (`first` to `last`); an outer
    bound if one of them is."""
    if d.graph is None:
        return
    alive = {e.name: e for e in d.graph.alive()}
    relation = "⊆" if any(alive[o].relation == "⊆" for o in operands) else "="
    d.graph.reduce(kind, label, source, target, t, span(first, last), operands, relation=relation)
