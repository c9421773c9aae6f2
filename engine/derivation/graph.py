"""Step 3: the graph of kinematic constraints.

Nodes are bodies (the palm, each finger's links, the object), numbered like
the paper's figures: the palm is 1, links follow finger by finger from the
palm outwards, the object is last. Edges are the joints' and contacts'
subgroups, written over the hand's own names. Its printers (DOT, text, JSON) are
dexgroup.present.graph.
"""

from __future__ import annotations

from ..hand.catalog import contact_names, load_contacts
from ..hand.model import Contact, Hand
from .hand_terms import contact_equivalent, joint_subgroup

PALM, OBJECT = "palm", "object"


def links(hand: Hand):
    """The hand's joints and contacts, finger by finger in file order, each from the palm
    outwards: (finger, its palm-side body, its object-side body, the joint or contact). A
    finger's k-th link is the body "FINGER.k"."""
    for f in hand.fingers:
        previous = PALM
        for k, j in enumerate(f.joints, 1):
            link = f"{f.name}.{k}"
            yield f, previous, link, j
            previous = link
        yield f, previous, OBJECT, f.contact


def constraint_graph(hand: Hand):
    """A networkx MultiGraph: bodies as nodes, joint and contact subgroups as edges."""
    import networkx as nx  # here, not at the top: `check` need not pay for it

    g = nx.MultiGraph(name=hand.name)
    g.add_node(PALM, number=1, kind="palm")
    number = 2
    for f, a, b, part in links(hand):
        if isinstance(part, Contact):
            g.add_edge(a, b, kind="contact", contact=part.type, at=part.name, finger=f.name,
                       subgroup=contact_equivalent(part), dof=contact_names(load_contacts())[part.type].dof)
            continue
        g.add_node(b, number=number, kind="link", finger=f.name)
        number += 1
        g.add_edge(a, b, kind="joint", joint=part.kind, at=part.label, finger=f.name, subgroup=joint_subgroup(part),
                   dof=part.dof)
    g.add_node(OBJECT, number=number, kind="object")
    return g
