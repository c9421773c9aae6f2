"""The stages of the graph of kinematic constraints printed: as text, JSON and DOT, and drawn by
Graphviz's `dot`."""

from __future__ import annotations

from ..algebra.terms import ASCII
from ..derivation.stages import Edge, Stage
from ..derivation.steps import Status
from ..errors import DexgroupError
from ..hand.model import Hand


def layout(stage: Stage) -> dict[str, tuple[float, float]]:
    """Where the paper's figures put each body (x, y; y downwards, about a node's spacing as the
    unit): the palm at (0, 0) at the top, the object at the bottom; in the written graph the
    fingers left to right in file order, 3 apart, a link every 1.6; a reduced graph palm over
    object. TikZ (y upwards) and the report's SVG draw from it."""
    if stage.letter != "a":
        return _others(stage, {"palm": (0.0, 0.0), "object": (0.0, 3.2)}, 1.6)
    fingers: list[str] = []
    for e in stage.edges:
        if e.finger is not None and e.finger not in fingers:  # (a written edge is a finger's)
            fingers.append(e.finger)
    depth = dict.fromkeys(fingers, 0)
    at = {"palm": (0.0, 0.0)}
    for e in stage.edges:
        if e.kind == "joint" and e.finger is not None:
            depth[e.finger] += 1
            column = fingers.index(e.finger) - (len(fingers) - 1) / 2
            at[e.target] = (3.0 * column, 1.6 * depth[e.finger])
    at = _others(stage, at, 1.6)
    at["object"] = (0.0, max((y for _, y in at.values()), default=0.0) + 1.6)
    return at


def _others(stage: Stage, at: dict[str, tuple[float, float]], step: float) -> dict[str, tuple[float, float]]:
    """`at` with the bodies it has no place for (the named bodies of a graph): each a row below
    the nearest placed body it is joined to, side by side, 3 apart, to the right of the rest."""
    todo = [n.id for n in stage.nodes if n.id not in at and n.id != "object"]
    right = max((x for x, _ in at.values()), default=0.0)
    while todo:
        for b in list(todo):
            near = [at[e.source if e.target == b else e.target] for e in stage.edges
                    if b in (e.source, e.target) and (e.target if e.source == b else e.source) in at
                    and (e.target if e.source == b else e.source) != "object"]
            if near or b == todo[0]:
                right += 3.0
                at[b] = (right, (min(y for _, y in near) if near else 0.0) + step)
                todo.remove(b)
    return at


def header(hand: Hand, nodes) -> str:
    by_kind = {n.kind: n.number for n in nodes}
    return f'graph of kinematic constraints of "{hand.name}": palm = node {by_kind["palm"]}, object = node {by_kind["object"]}'


def _numbers(stage: Stage) -> dict[str, int]:
    return {n.id: n.number for n in stage.nodes}


def text(hand: Hand, staged: list[Stage], ascii: bool = False) -> str:
    out = [header(hand, staged[0].nodes)]
    for st in staged:
        num = _numbers(st)
        out.append(f"({st.letter}) {st.caption}: {len(st.nodes)} node{'s' * (len(st.nodes) != 1)}, "
                   f"{len(st.edges)} edge{'s' * (len(st.edges) != 1)}")
        width = max(len(e.name) for e in st.edges)
        for e in st.edges:
            status = ("  (unresolved)" if e.status == Status.UNRESOLVED else "") + \
                (f"  (an outer bound: {e.bound})" if e.relation == "⊆" else "")
            out.append(f"  {num[e.source]:>3} – {num[e.target]:<3} {e.name:<{width}}  {e.subgroup.render(ascii)}{status}")
    result = "\n".join(out)
    if ascii:
        result = result.translate(ASCII)
    return result


def to_json(hand: Hand, staged: list[Stage], ascii: bool = False) -> dict:
    return {
        "hand": hand.name,
        "stages": [
            {
                "stage": st.letter,
                "caption": st.caption,
                "nodes": [{"id": n.id, "number": n.number, "kind": n.kind} for n in st.nodes],
                "edges": [{"name": e.name, "source": e.source, "target": e.target, "kind": e.kind,
                           "subgroup": e.subgroup.render(ascii), "relation": e.relation, "status": e.status,
                           "finger": e.finger,
                           "operands": list(e.operands)} for e in st.edges],
            }
            for st in staged
        ],
    }


def _q(s) -> str:
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def edge_label(e: Edge) -> str:
    """The subgroup as written; a reduction's edge also carries its name (S1 = …)."""
    t = e.subgroup.render().replace(" ∩ ", "\n∩ ")  # an unreduced intersection, one part a line
    return t if e.kind in ("joint", "contact") else f"{e.name} {e.relation} {t}"


def to_dot(hand: Hand, staged: list[Stage]) -> str:
    """One Graphviz graph, a cluster per stage, side by side; in each the palm is at the
    top and the object at the bottom (every edge runs palm side to object side), and
    the fingers come in file order (`ordering=out`)."""
    out = [f"graph {_q(hand.name + ' (stages)')} {{", "  graph [ordering=out, fontname=Helvetica, nodesep=0.3];",
           "  node [shape=circle, fontname=Helvetica, fontsize=11];", "  edge [fontname=Helvetica, fontsize=9];"]
    for st in staged:
        out.append(f"  subgraph {_q('cluster_' + st.letter)} {{")
        out.append(f"    label={_q(f'({st.letter}) {st.caption}')}; labelloc=t; fontsize=11; color=gray70;")
        for n in st.nodes:
            shape = "" if n.kind == "link" else ", shape=doublecircle"
            label = str(n.number) if n.kind == "link" else f"{n.number}\\n{n.kind}"
            out.append(f"    {_q(st.letter + ':' + n.id)} [label=\"{label}\"{shape}];")
        for e in st.edges:
            style = (", style=dashed" if e.kind == "contact" else
                     ", color=red3, fontcolor=red3" if e.status == Status.UNRESOLVED else "")
            out.append(f"    {_q(st.letter + ':' + e.source)} -- {_q(st.letter + ':' + e.target)} "
                       f"[label={_q(edge_label(e))}{style}];")
        out.append("  }")
    out.append("}")
    return "\n".join(out) + "\n"


RENDER_FORMATS = ("svg", "png", "pdf")


def render(dot_source: str, path: str) -> None:
    """Write the drawing of a DOT graph with Graphviz's `dot`, in the format of the file's suffix."""
    import shutil
    import subprocess
    from pathlib import Path

    fmt = Path(path).suffix.lstrip(".").lower()
    if fmt not in RENDER_FORMATS:
        raise DexgroupError(f"cannot draw a graph as '.{fmt}': use .svg, .png or .pdf (or --format dot|json|text)",
                            path=path, label="bad-output")
    dot = shutil.which("dot")
    if dot is None:
        raise DexgroupError("Graphviz's `dot` is not installed, so the graph cannot be drawn (Debian: apt-get install "
                            "graphviz); `--format dot` prints its source", path=path, label="no-graphviz")
    r = subprocess.run([dot, f"-T{fmt}", "-o", path], input=dot_source.encode(), capture_output=True, timeout=120)
    if r.returncode != 0:
        raise DexgroupError(f"dot failed: {r.stderr.decode(errors='replace').strip()}", path=path, label="graphviz-failed")
