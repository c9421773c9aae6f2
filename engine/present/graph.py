"""The graph of kinematic constraints printed: as DOT for Graphviz, as text, as JSON."""

from __future__ import annotations

from ..derivation.graph import OBJECT, PALM


def _edges(g):
    """The edges finger by finger in file order, each from the palm outwards, palm side first."""
    number = {n: d["number"] for n, d in g.nodes(data=True)}
    out = []
    for a, b, d in g.edges(data=True):
        a, b = sorted((a, b), key=number.get)
        out.append((a, b, d))
    return sorted(out, key=lambda e: (number[e[1]] if e[0] == PALM else number[e[0]], number[e[0]]))


def to_dot(g) -> str:
    """DOT source: the palm at the top, the object at the bottom, the fingers left to right
    in file order. Every edge is written palm side first, finger by finger, so `dot` ranks
    the palm first and the object last, and `ordering=out` keeps the fingers' order."""

    def q(s) -> str:
        return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'

    out = [f"graph {q(g.graph['name'])} {{", "  graph [ordering=out];", "  node [shape=circle, fontname=Helvetica];",
           "  edge [fontname=Helvetica, fontsize=10];"]
    for n, data in sorted(g.nodes(data=True), key=lambda x: x[1]["number"]):
        # Node names are the language's identifiers, so they need no escaping;
        # "\\n" is DOT's line break.
        if data["kind"] == "link":
            out.append(f'  {q(n)} [label="{data["number"]}"];')
        else:
            out.append(f'  {q(n)} [label="{data["number"]}\\n{n}", shape=doublecircle];')
    for a, b, data in _edges(g):
        style = ", style=dashed" if data["kind"] == "contact" else ""
        out.append(f"  {q(a)} -- {q(b)} [label={q(data['subgroup'])}{style}];")
    out.append("}")
    return "\n".join(out) + "\n"


def text(g) -> str:
    """One line per edge, palm side first, under a header naming the palm and object nodes."""
    number = {n: d["number"] for n, d in g.nodes(data=True)}
    out = [f'graph of kinematic constraints of "{g.graph["name"]}": palm = node {number[PALM]}, '
           f"object = node {number[OBJECT]}; {g.number_of_nodes()} nodes, {g.number_of_edges()} edges"]
    for a, b, d in _edges(g):
        out.append(f"{number[a]:>3} – {number[b]:<3} {d['subgroup']}")
    return "\n".join(out)


def to_json(g) -> dict:
    return {
        "hand": g.graph["name"],
        "nodes": [{"id": n, **d} for n, d in sorted(g.nodes(data=True), key=lambda x: x[1]["number"])],
        "edges": [{"source": a, "target": b, **d} for a, b, d in g.edges(data=True)],
    }
