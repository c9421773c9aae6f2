"""The graph of kinematic constraints, stage by stage, as the paper's figures draw it.

Stage (a) is the graph as written: bodies as nodes, each joint's and contact's subgroup as
an edge. Serial reduction composes each finger's edges into one edge S_i from the palm to
the object (b). Each round of parallel reduction then replaces edges by their
intersections P_k (c, d, …), until one edge is left: the object's displacement set.

Every stage is a view of the reductions the engine recorded in the derivation's graph
(dexgroup.derivation.graph), whose steps the numeric certificate checks; nothing here
reduces anything itself. The printers (text, JSON, DOT and Graphviz's drawing) are
dexgroup.present.stages.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..hand.model import Hand
from .graph import Edge, Node
from .steps import Derivation

__all__ = ["Edge", "Node", "Stage", "stages"]


@dataclass(frozen=True)
class Stage:
    letter: str  # "a", "b", … as the paper's figures are lettered
    caption: str
    nodes: tuple[Node, ...]
    edges: tuple[Edge, ...]
    made: tuple[Edge, ...] = ()  # the reductions this stage made (its new edges)


def caption(made: list[Edge]) -> str:
    """What a stage did: serial reduction, or its parallel reductions P1 = S1 ∩ S3, …"""
    if not made:
        return "as written"
    if all(e.kind == "serial" for e in made):
        return "after serial reduction"
    what = ", ".join(f"{e.name} = {' ∩ '.join(e.operands)}" for e in made)
    return ("no rule reduces: " if made[-1].kind == "unreduced" else "after parallel reduction ") + what


def stages(hand: Hand, d: Derivation) -> list[Stage]:
    """The written graph, the graph after serial reduction, and after each round of
    parallel reductions, as the derivation `d` of `hand` recorded them."""
    g = d.graph
    if g is None:
        raise ValueError("a scratch derivation (step 5's) records no graph")
    out = []
    for k in range(g.stage + 1):
        made = g.made(k)
        serial = made and all(e.kind == "serial" for e in made)
        out.append(Stage(chr(ord("a") + k), caption(made), g.nodes_at(k), tuple(g.alive(k)),
                         () if serial else tuple(made)))
    return out
