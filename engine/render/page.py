"""The report page: one self-contained HTML file that fetches nothing.

`page(title, sections, scene)` puts together the sections (HTML the printers made, every name
in them already escaped), the 3-D view's scene (JSON, in a data block), the vendored three.js
and the page's own script and style, all inlined. The page's Content-Security-Policy allows
exactly those two scripts and that style, by their SHA-256, and nothing else: no other
script (an injected one, or an event-handler attribute) runs, and no request leaves the page.
"""

from __future__ import annotations

import base64
import hashlib
import html
import json
from functools import cache
from importlib import resources

from ..errors import DexgroupError

LIMIT = 8 * 1024 * 1024  # the largest page written, in bytes
THREE = "three.min.js"


@cache
def asset(name: str) -> str:
    return resources.files(__package__).joinpath("assets", name).read_text(encoding="utf-8")


def _sha256(text: str) -> str:
    return "'sha256-" + base64.b64encode(hashlib.sha256(text.encode("utf-8")).digest()).decode("ascii") + "'"


def data_block(value) -> str:
    """JSON for a <script type="application/json"> element: no '<', '>' or '&' in it (a name
    holding '</script>' cannot end the element), nor the two line separators JavaScript
    once treated as line ends."""
    text = json.dumps(value, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    for c, ref in (("<", "\\u003c"), (">", "\\u003e"), ("&", "\\u0026"), ("\u2028", "\\u2028"), ("\u2029", "\\u2029")):
        text = text.replace(c, ref)
    return text


def _inline_script(code: str) -> str:
    if "</script" in code.lower() or "<!--" in code:
        raise ValueError("an inlined script holds '</script' or '<!--'")  # it would end the element early
    return f"<script>{code}</script>"


VIEWER = """<div class="viewer">
<div id="view3d" aria-label="3-D view of the hand: drag to turn, scroll to zoom, right-drag to pan">
<div id="tip" class="tip" hidden></div></div>
<div class="controls">
<fieldset><legend>fingers</legend><div id="finger-toggles"></div></fieldset>
<fieldset><legend>screws</legend><div id="screw-controls"></div></fieldset>
</div>
</div>
<p class="hint">Drag to turn, scroll to zoom, right-drag to pan; hover a part for its name. The free motions are blue,
what the actuators leave uncontrolled red. A slider moves the object along its screw and the fingers follow, where the
certificate shows a finite motion; elsewhere it says “first order only” and moves the object alone.</p>"""


def page(title: str, header: str, sections: list[tuple[str, str, str]], scene: dict, footer: str = "") -> str:
    """The page. `title` is plain text (escaped here); `header`, each section's HTML and the
    footer are markup made by the printers; a section is (id, heading, html), and the one with
    id "view" gets the 3-D view before its html."""
    style, script, three = asset("report.css"), asset("report.js"), asset(THREE)
    csp = ("default-src 'none'; "
           f"script-src {_sha256(three)} {_sha256(script)}; style-src {_sha256(style)}; "
           "img-src data:; base-uri 'none'; form-action 'none'")
    body = [f"<header>{header}</header>"]
    for sid, heading, inner in sections:
        body.append(f'<section id="{html.escape(sid)}"><h2>{html.escape(heading)}</h2>'
                    + (VIEWER if sid == "view" else "") + inner + "</section>")
    out = "\n".join([
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f'<meta http-equiv="Content-Security-Policy" content="{csp}">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title>",
        f"<style>{style}</style>",
        "</head><body>",
        *body,
        f"<footer>{footer}</footer>" if footer else "",
        f'<script type="application/json" id="dexgroup-scene">{data_block(scene)}</script>',
        _inline_script(three),
        _inline_script(script),
        "</body></html>",
        "",
    ])
    size = len(out.encode("utf-8"))
    if size > LIMIT:
        raise DexgroupError(f"the report would be {size / 2**20:.1f} MB, over the {LIMIT // 2**20} MB a page may be",
                            label="too-large")
    return out


class Page:
    """A written report page: `.html` (the text), `.save(path)`, and shown inline in Jupyter
    in a sandboxed frame (its scripts run there, under its own policy, apart from the notebook's)."""

    def __init__(self, text: str, title: str, analysis=None, scene: dict | None = None):
        self.html, self.title = text, title
        self.analysis, self.scene = analysis, scene  # what it shows: the Analysis, and the 3-D view's data

    def __repr__(self) -> str:
        return f"<report page {self.title!r}: {len(self.html.encode('utf-8')):,} bytes>"

    def save(self, path) -> None:
        from pathlib import Path

        Path(path).write_text(self.html, encoding="utf-8")

    def _repr_html_(self) -> str:
        return (f'<iframe title="{html.escape(self.title)}" sandbox="allow-scripts" srcdoc="{html.escape(self.html)}" '
                'width="100%" height="900" frameborder="0"></iframe>')
