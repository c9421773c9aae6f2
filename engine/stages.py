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
certificate checks; nothing here reduces anything itself.
"""

from __future__ import annotations

from dataclasses import dataclass

from .algebra.terms import Term, has_meet
from .derive import Derivation
from .graph import OBJECT, PALM, constraint_graph
from .hand.model import Hand
from .hand_terms import contact_term, joint_term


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
    written = []
    for f in hand.fingers:
        previous = PALM
        for k, j in enumerate(f.joints, 1):
            link = f"{f.name}.{k}"
            written.append(Edge(j.label, previous, link, joint_term(j), "joint", f.name))
            previous = link
        written.append(Edge(f.contact.name, previous, OBJECT, contact_term(f.contact), "contact", f.name))
    out = [Stage("a", "as written", nodes, tuple(written))]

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
            status = ("  (unresolved)" if e.status == "unresolved" else "") + \
                ("  (an outer bound: coupled joints)" if e.relation == "⊆" else "")
            out.append(f"  {num[e.source]:>3} – {num[e.target]:<3} {e.name:<{width}}  {e.subgroup.render(ascii)}{status}")
    result = "\n".join(out)
    if ascii:
        from .algebra.terms import ASCII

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
            style = ", style=dashed" if e.kind == "contact" else ", color=red3, fontcolor=red3" if e.status == "unresolved" else ""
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

    from .errors import DexgroupError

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
