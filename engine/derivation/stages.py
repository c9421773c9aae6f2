"""The graph of kinematic constraints, stage by stage, as the paper's figures draw it.

Stage (a) is the graph as written: bodies as nodes, each joint's and contact's
subgroup as an edge. Serial reduction composes each finger's edges into one
edge S_i from the palm to the object (b). Each round of parallel reduction then
replaces pairs of edges by their intersections P_k (c, d, …), until one edge is
left: the object's displacement set. A round takes the pairs the derivation
intersects one after the other as long as each pair is made of edges that were
there when the round began, so that S1 ∩ S3 and S2 ∩ S4 make one stage, as in
the paper's Fig. 5.

Every stage is read from the engine's derivation, whose steps the numeric
certificate checks; nothing here reduces anything itself. The printers (text, JSON,
DOT and Graphviz's drawing) are dexgroup.present.stages.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..algebra.terms import Term, has_meet
from ..hand.model import Contact, Hand
from .graph import OBJECT, PALM, constraint_graph, links
from .hand_terms import contact_term, joint_term
from .steps import Derivation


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
    operands: tuple[str, ...] = ()  # the edges a reduction replaced
    relation: str = "="  # "⊆": an outer bound (a finger with coupled joints, or made from one)

    @property
    def status(self) -> str:
        return "unresolved" if has_meet(self.subgroup) else "proved"


@dataclass(frozen=True)
class Stage:
    letter: str  # "a", "b", … as the paper's figures are lettered
    caption: str
    nodes: tuple[Node, ...]
    edges: tuple[Edge, ...]
    made: tuple[Edge, ...] = ()  # the reductions this stage made (its new edges)


def stages(hand: Hand, d: Derivation) -> list[Stage]:
    """The written graph, the graph after serial reduction, and after each round of
    parallel reductions, from the derivation `d` of `hand`."""
    g = constraint_graph(hand)
    nodes = tuple(Node(n, data["number"], data["kind"]) for n, data in sorted(g.nodes(data=True), key=lambda x: x[1]["number"]))
    written = tuple(Edge(part.name, a, b, contact_term(part), "contact", f.name) if isinstance(part, Contact)
                    else Edge(part.label, a, b, joint_term(part), "joint", f.name) for f, a, b, part in links(hand))
    out = [Stage("a", "as written", nodes, written)]

    ends = tuple(n for n in nodes if n.id in (PALM, OBJECT))
    last: dict[str, Term] = {}  # label -> its latest right-hand side
    bound: set[str] = set()  # labels whose set is an outer bound
    label_of: dict[int, str] = {}  # step number -> its label
    groups: list[tuple[str, list]] = []
    for s in d.steps:
        label_of[s.number] = s.label
        last[s.label] = s.rhs
        if s.relation == "⊆" or any(label_of[p] in bound for p in s.premises):
            bound.add(s.label)
        if not groups or groups[-1][0] != s.label:
            groups.append((s.label, [s]))
        else:
            groups[-1][1].append(s)
    def rel(label: str) -> str:
        return "⊆" if label in bound else "="

    serial = [Edge(f"S{f.name}", PALM, OBJECT, last[f"S{f.name}"], "serial", f.name, (f.name,), rel(f"S{f.name}"))
              for f in hand.fingers]
    out.append(Stage("b", "after serial reduction", ends, tuple(serial)))

    reductions = [(label, steps) for label, steps in groups if label == "P" or (label[:1] == "P" and label[1:].isdigit())]
    current = list(serial)
    k = 0
    while k < len(reductions):
        at_start = {e.name for e in current}
        consumed: set[str] = set()
        made = []
        while k < len(reductions):
            label, steps = reductions[k]
            operands = tuple(label_of[p] for p in steps[0].premises)
            if not set(operands) <= at_start - consumed:
                break
            consumed.update(operands)
            kind = "unreduced" if steps[0].rule == "unreduced" else "parallel"
            made.append(Edge(label, PALM, OBJECT, last[label], kind, None, operands, rel(label)))
            k += 1
        current = [e for e in current if e.name not in consumed] + made
        if k == len(reductions) and len(current) == 1 and d.result is not None:
            # the paper's minimal form of the final set, when a presentation rule gave one
            e = current[0]
            current = [Edge(e.name, PALM, OBJECT, d.result, e.kind, None, e.operands, e.relation)]
        what = ", ".join(f"{e.name} = {' ∩ '.join(e.operands)}" for e in made)
        caption = ("no rule reduces: " if made and made[-1].kind == "unreduced" else "after parallel reduction ") + what
        out.append(Stage(chr(ord("a") + len(out)), caption, ends, tuple(current), tuple(made)))
    return out
