"""The staged graphs of kinematic constraints as TikZ, for `analyze --format latex --figures`.

Each stage (dexgroup.derivation.stages) is one tikzpicture: the palm at the top, the object at
the bottom, the fingers left to right in file order. The written graph's edges carry
their subgroups; a reduced graph's edges carry their names (S1, P1), and the subgroups
follow as a list, where long expressions may break between factors. A picture wider
than the text is scaled down to fit (graphicx), so the document has no overfull box.
"""

from __future__ import annotations

from ..algebra.latex import tex_text
from ..algebra.terms import Term
from ..derivation.stages import Stage, stages
from ..derivation.steps import Status
from ..hand.model import Hand
from .printers import LatexPrinter
from .stages import layout

PREAMBLE = (r"\usepackage{graphicx}", r"\usepackage{tikz}")


def _math(t: Term) -> str:
    return LatexPrinter().doprint(t)


def _edge_name(name: str) -> str:
    """S1 -> \\mathcal{S}_{\\text{1}}, as the derivation's steps are labelled; the unreduced P alone."""
    return r"\mathcal{P}" if name == "P" else LatexPrinter().label(name)


def _fit(picture: str) -> str:
    # scale a picture wider than the line down to the line's width, never up
    return r"\resizebox{\ifdim\width>\linewidth\linewidth\else\width\fi}{!}{%" + "\n" + picture + "}"


STYLE = (r"[every node/.style={font=\footnotesize}, body/.style={circle, draw, minimum size=6mm, inner sep=1pt},"
         r" end/.style={body, double}, lab/.style={fill=white, inner sep=1pt, font=\scriptsize}]")


def _nodes(stage: Stage, at: dict[str, tuple[float, float]]) -> list[str]:
    out = []
    for n in stage.nodes:
        x, y = at[n.id]
        style = "body" if n.kind == "link" else "end"
        side = {"palm": "above", "object": "below"}.get(n.kind)
        extra = f", label={side}:{n.kind}" if side else ""
        out.append(rf"\node[{style}{extra}] (n{n.number}) at ({x:.2f},{y:.2f}) {{{n.number}}};")
    return out


def picture(stage: Stage) -> str:
    """One stage as a tikzpicture."""
    num = {n.id: n.number for n in stage.nodes}
    lines = [r"\begin{tikzpicture}" + STYLE]
    at = {k: (x, -y) for k, (x, y) in layout(stage).items()}  # TikZ's y points up
    lines += _nodes(stage, at)
    if stage.letter == "a":
        for e in stage.edges:
            style = "[dashed]" if e.kind == "contact" else ""
            # labels away from the palm's and the object's fans, where the edges crowd
            pos = 0.35 if e.kind == "contact" else 0.7 if e.source == "palm" else 0.5
            lines.append(rf"\draw{style} (n{num[e.source]}) -- node[lab, pos={pos}] {{${_math(e.subgroup)}$}} "
                         rf"(n{num[e.target]});")
    else:
        n = len(stage.edges)
        for k, e in enumerate(stage.edges):
            dx = (k - (n - 1) / 2) * 1.6
            style = "[red]" if e.status == Status.UNRESOLVED else ""
            lines.append(rf"\draw{style} (n{num[e.source]}) .. controls ({dx:.2f},-1.0) and ({dx:.2f},-2.2) .. "
                         rf"node[lab] {{${_edge_name(e.name)}$}} (n{num[e.target]});")
    lines.append(r"\end{tikzpicture}")
    return "\n".join(lines)


def caption(st: Stage) -> str:
    """The stage's caption, its reductions in math: (c) after parallel reduction P1 = S1 ∩ S2."""
    if not st.made:
        return tex_text(st.caption)
    lead = "no rule reduces" if st.made[-1].kind == "unreduced" else "after parallel reduction"
    what = ", ".join(f"{_edge_name(e.name)} = " + r" \cap ".join(map(_edge_name, e.operands)) for e in st.made)
    return f"{lead} ${what}$"


def figures(hand: Hand, derivation) -> str:
    """The stages as one LaTeX block: a picture per stage, and the reduced edges' subgroups."""
    out = [r"\subsection*{The graph of kinematic constraints, stage by stage}"]
    for st in stages(hand, derivation):
        out += [rf"\paragraph{{({st.letter}) {caption(st)}.}}", "", r"\begin{center}", _fit(picture(st)),
                r"\end{center}"]
        if st.letter != "a":
            out.append(r"{\raggedright\begin{itemize}")  # ragged: a long product breaks between factors
            for e in st.edges:
                what = " (no rule reduces it)" if e.status == Status.UNRESOLVED else ""
                rel = r"\subseteq" if e.relation == "⊆" else "="
                what += f" (an outer bound: {e.bound})" if e.relation == "⊆" else ""
                out.append(rf"\item ${_edge_name(e.name)} {rel} {_math(e.subgroup)}${what}")
            out.append(r"\end{itemize}\par}")
    return "\n".join(out)
