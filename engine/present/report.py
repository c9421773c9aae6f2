"""The report page's text: its header (the hand, the result and its status) and its sections (the
derivation, the staged graphs, the analysis with the actuated axes locked, the schemes), as HTML
for `render.page`."""

from __future__ import annotations

from ..derivation.steps import Status
from .graphs_html import figures
from .html import HTML, MATHML, esc, math
from .printers import content


def _result_line(x, what: str) -> str:
    """'<status> what: set (dim d)': one status word, then the set in MathML."""
    rel = x.derivation.relation if hasattr(x, "derivation") else getattr(x, "relation", "=")
    near = " near the grasp" if getattr(x, "scope", "local") == "local" and x.status != Status.CONTRADICTED else ""
    return (f'<p class="result"><span class="status {esc(x.status)}">{esc(x.status)}</span> {esc(what + near)} '
            f'{math(MATHML.mo(rel if rel != "=" else ":") + MATHML.doprint(x.result))} (dim {x.dim})</p>')


def report_parts(a, u=None, where: str = "", notes=(), schemes: str = "", fewest: str = "") -> tuple[str, list]:
    """The report page's header and sections (id, heading, HTML) for the analysis `a`, and `u`
    the analysis with the actuated axes locked; `where` says what geometry is drawn, `notes`
    the drawing's notes, `schemes` and `fewest` the text of `schemes` and `schemes --minimal`."""
    hand = a.hand
    header = [f"<h1>Hand “{esc(hand.name)}”</h1>", f'<p class="file">File: <code>{esc(hand.path)}</code></p>',
              _result_line(a, "displacement set of the object")]
    if u is not None:
        header.append(_result_line(u, "uncontrolled with " + ", ".join(u.actuators) + " actuated"))
    view = f'<p class="hint">Drawn at {esc(where)}.</p>' if where else ""
    view += '<ul class="facts">' + "".join(f"<li>{esc(n)}</li>" for n in notes) + "</ul>"
    sections = [("view", "3-D view", view),
                ("derivation", "Derivation", HTML.doprint(content(a))),
                ("graphs", "The graph of kinematic constraints, stage by stage", figures(hand, a.derivation))]
    if u is not None:
        sections.append(("actuated", "With " + ", ".join(u.actuators) + " actuated", HTML.doprint(content(u))))
    if schemes or fewest:
        sections.append(("schemes", "Actuation schemes",
                         "".join(f"<pre>{esc(t)}</pre>" for t in (schemes, fewest) if t)))
    return "\n".join(header), sections
