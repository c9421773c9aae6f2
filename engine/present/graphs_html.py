"""The staged graphs of kinematic constraints as inline SVG, for the report page.

The same pictures as the LaTeX figures (`tikz`): the palm at the top, the object at the
bottom, the fingers left to right in file order; the written graph's edges carry their
subgroups (in the paper's notation, as SVG text holds no MathML), a reduced graph's edges
their names (S1, P1), whose subgroups the page lists below in MathML. Every label is
escaped text: an SVG holds no markup from the hand.
"""

from __future__ import annotations

from ..derivation.stages import Stage, stages
from ..derivation.steps import Status
from .html import MATHML, esc, math
from .stages import layout

UNIT = 62.0  # pixels per unit of the layout
R = 13.0  # a body's radius


def svg(stage: Stage) -> str:
    at = layout(stage)
    xs = [x for x, _ in at.values()]
    x0, width = min(xs) - 1.6, max(xs) - min(xs) + 3.2
    height = max(y for _, y in at.values()) + 1.2
    px = {k: ((x - x0) * UNIT, (y + 0.6) * UNIT) for k, (x, y) in at.items()}
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" class="graph" width="{width * UNIT:.0f}" '
           f'height="{height * UNIT:.0f}" viewBox="0 0 {width * UNIT:.0f} {height * UNIT:.0f}" role="img">']
    n = len(stage.edges)
    for k, e in enumerate(stage.edges):
        (x1, y1), (x2, y2) = px[e.source], px[e.target]
        color = "#c0392b" if e.status == Status.UNRESOLVED else "#333"
        if stage.letter == "a":
            dash = ' stroke-dasharray="5 4"' if e.kind == "contact" else ""
            out.append(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" stroke="{color}"{dash}/>')
            t = 0.35 if e.kind == "contact" else 0.7 if e.source == "palm" else 0.5
            text, lx, ly = e.subgroup.render(), x1 + t * (x2 - x1), y1 + t * (y2 - y1)
        else:
            dx = (k - (n - 1) / 2) * 1.6 * UNIT
            cx = x1 + dx
            out.append(f'<path d="M{x1:.1f},{y1:.1f} C{cx:.1f},{y1 + 1.0 * UNIT:.1f} {cx:.1f},{y1 + 2.2 * UNIT:.1f} '
                       f'{x2:.1f},{y2:.1f}" fill="none" stroke="{color}"/>')
            text, lx, ly = e.name, x1 + 0.75 * dx, (y1 + y2) / 2
        out.append(f'<text x="{lx:.1f}" y="{ly + 4:.1f}" text-anchor="middle" fill="{color}" stroke="#fff" '
                   f'stroke-width="4" paint-order="stroke">{esc(text)}</text>')
    for node in stage.nodes:
        x, y = px[node.id]
        ring = ' stroke-width="3"' if node.kind != "link" else ""
        out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{R}" fill="#fff" stroke="#333"{ring}/>')
        out.append(f'<text x="{x:.1f}" y="{y + 4:.1f}" text-anchor="middle">{node.number}</text>')
        if node.kind in ("palm", "object"):
            dy = -R - 6 if node.kind == "palm" else R + 16
            out.append(f'<text x="{x:.1f}" y="{y + dy:.1f}" text-anchor="middle" fill="#555">{node.kind}</text>')
    out.append("</svg>")
    return "".join(out)


def caption(st: Stage) -> str:
    if not st.made:
        return esc(st.caption)
    lead = "no rule reduces" if st.made[-1].kind == "unreduced" else "after parallel reduction"
    what = ", ".join(math(MATHML.label(e.name) + MATHML.mo("=") + MATHML.mo("∩").join(map(MATHML.label, e.operands)))
                     for e in st.made)
    return f"{lead} {what}"


def figures(hand, derivation) -> str:
    """Each stage as a figure: its picture, its caption, and (reduced stages) its edges' subgroups."""
    out = ['<div class="graphs">']
    for st in stages(hand, derivation):
        items = ""
        if st.letter != "a":
            lis = []
            for e in st.edges:
                rel = "⊆" if e.relation == "⊆" else "="
                what = " (no rule reduces it)" if e.status == Status.UNRESOLVED else ""
                what += f" (an outer bound: {e.bound})" if e.relation == "⊆" else ""
                equation = MATHML.label(e.name) + MATHML.mo(rel) + MATHML.doprint(e.subgroup)
                lis.append(f"<li>{math(equation)}{esc(what)}</li>")
            items = '<ul class="edges">' + "".join(lis) + "</ul>"
        out.append(f"<figure>{svg(st)}<figcaption>({st.letter}) {caption(st)}{items}</figcaption></figure>")
    out.append("</div>")
    return "\n".join(out)

