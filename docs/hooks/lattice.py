"""MkDocs hook: the lattice reference page, made from `dexgroup.algebra.lattice` at build time.

The page shows what the engine uses: the twelve kinds, their Hasse diagram (drawn here as SVG
from the inclusion data, no layout engine needed), every inclusion with its condition and
proof, and the generated table of intersections and products of two instances at every
relative position, each with the id of the fact a derivation cites.
"""

from __future__ import annotations

PAGE = "reference/lattice.md"

# Columns of the diagram, one row per dimension (0 at the bottom, 6 at the top).
ROWS = {0: ("I",), 1: ("T", "R", "H"), 2: ("P", "C"), 3: ("T3", "G", "Y", "S"), 4: ("X",), 6: ("D",)}
COLUMN = {"I": 2.5, "T": 0.6, "R": 2.5, "H": 4.4, "P": 1.1, "C": 3.5, "T3": 0, "G": 2, "Y": 3.9, "S": 5.6, "X": 2.5,
          "D": 4}
LABEL = {"I": "{I}", "T": "T(u)", "R": "R(N, u)", "H": "H(N, u, p)", "P": "P(u)", "C": "C(N, u)", "T3": "T3",
         "G": "G(u)", "Y": "Y(u, p)", "S": "S(N)", "X": "X(u)", "D": "D"}


def hasse_svg() -> str:
    """The kinds' Hasse diagram: a box per kind at its dimension's height, a line per covering."""
    from dexgroup.algebra import lattice as L

    w, h, dx, dy = 700, 430, 95, 70
    level = {k: d for d, ks in ROWS.items() for k in ks}
    rank = {d: i for i, d in enumerate(sorted(ROWS))}

    def at(k):
        return 100 + COLUMN[k] * dx, h - 35 - rank[level[k]] * dy

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" role="img" '
           'aria-label="Hasse diagram of the twelve kinds of displacement subgroups">',
           '<g stroke="#555" stroke-width="1.4">']
    for a, b in L.hasse():
        (x1, y1), (x2, y2) = at(a), at(b)
        out.append(f'<line x1="{x1:.0f}" y1="{y1 - 13:.0f}" x2="{x2:.0f}" y2="{y2 + 13:.0f}"/>')
    out.append("</g>")
    for d in sorted(ROWS):
        out.append(f'<text x="8" y="{h - 30 - rank[d] * dy}" font-size="12" fill="#777">dim {d}</text>')
    for k in L.ORDER:
        x, y = at(k)
        out.append(f'<rect x="{x - 42:.0f}" y="{y - 13:.0f}" width="84" height="26" rx="5" fill="#eef3fb" '
                   'stroke="#3a6ea5"/>')
        out.append(f'<text x="{x:.0f}" y="{y + 5:.0f}" font-size="14" text-anchor="middle" '
                   f'font-family="serif">{LABEL[k]}</text>')
    out.append("</svg>")
    return "\n".join(out)


def _cell(s: str) -> str:
    return s.replace("|", "\\|").replace("{", "").replace("}", "")


def _position(pos) -> str:
    words = {"general": "", "perpendicular": "u ⊥ v", "parallel": "u ∥ v", "same": "M = N",
             "on-A": "M on the axis (N, u)", "on-B": "N on the axis (M, v)", "axis": "one axis",
             "meet": "the axes meet", "different": "", }
    parts = [words[x] for x in (pos.dirs, pos.points) if x is not None and words[x]]
    if pos.pitch == "same":
        parts.append("p = q")
    return ", ".join(parts) or "general"


def lattice_markdown() -> str:
    from dexgroup.algebra import lattice as L
    from dexgroup.algebra.subgroups import KINDS

    facts: dict = {}
    rows = []
    for e in L.table():
        k1, k2 = e.a.kind, e.b.kind
        m, p = L.fact("meet", k1, k2, e.position), L.fact("product", k1, k2, e.position)
        facts[m.id], facts[p.id] = m, p
        prod = f"{_cell(str(e.product))}" if e.product is not None else \
            f"not a subgroup (generates {_cell(str(e.generated)) if e.generated else 'S(O), O unnamed'}, " \
            f"dim {e.product_dim})"
        rows.append(f"| {_cell(str(e.a))}, {_cell(str(e.b))} | {_position(e.position)} | {_cell(str(e.meet))} "
                    f"| `{m.id}` | {prod} | `{p.id}` |")
    kinds = ["| kind | arguments | dim | what it is | Lie algebra |", "|---|---|---|---|---|"]
    for k in KINDS.values():
        args = ", ".join({"p": "point", "d": "direction", "h": "pitch"}[a] for a in k.args) or "none"
        kinds.append(f"| `{LABEL[k.name]}` | {args} | {k.dim} | {k.title} | `{k.algebra}` |")
    inclusions = ["| id | statement | condition | proof |", "|---|---|---|---|"]
    for i in L.INCLUSIONS:
        f = L.inclusion_fact(i)
        inclusions.append(f"| `{f.id}` | {_cell(f.statement)} | {i.condition or 'always'} | {i.proof} |")
    lattice_facts = ["| id | statement | conditions | scope |", "|---|---|---|---|"]
    for f in sorted((f for f in facts.values() if not f.id.startswith("incl-")), key=lambda f: f.id):
        lattice_facts.append(f"| `{f.id}` | {_cell(f.statement)} | {', '.join(f.conditions) or 'none'} | {f.scope} |")
    count = len(L.table())
    return "\n".join([
        "# The subgroup lattice", "",
        "Generated from `dexgroup.algebra.lattice` when these pages are built: what the engine uses "
        "when it reduces two subgroups. How it is used and why it is sound: "
        "[The subgroup lattice](../lattice.md).", "",
        "## The twelve kinds", "", *kinds, "",
        "## Hasse diagram", "",
        "A line joins a kind to one above it when some instance of the lower kind lies in an instance of "
        "the upper one and no kind lies between them; the condition on the two instances is in the "
        "table of inclusions below.", "",
        hasse_svg(), "",
        "## Inclusions", "",
        "A ⊆ B for an instance A = K(N, u, p) and B = K'(M, v, q) exactly when the condition holds. "
        "Every inclusion is global (an inclusion of connected subgroups is one of their Lie algebras).", "",
        *inclusions, "",
        "## Intersections and products", "",
        f"Every unordered pair of kinds at every relative position: {len(L.pairs())} pairs, {count} "
        "positions. A = the first kind's template K(N, u, p), B = the second's K'(M, v, q), with names "
        "merged where the position says (u for v when parallel, N for M when the points are the same, "
        "p for q when the pitches are). The product is the subgroup it is, or not a subgroup: then "
        "its dimension dim A + dim B − dim(A ∩ B) is below that of the subgroup it generates.", "",
        "| A, B | position | A ∩ B | fact | A·B | fact |", "|---|---|---|---|---|---|", *rows, "",
        "## The facts", "",
        "Each fact once, with the conditions it needs (`global`: an equality of sets; `local`: of germs "
        "at the identity). An intersection with a screw motion may have further parts away from the "
        "identity (a screw turned by 2π is a translation), so those are stated locally.", "",
        *lattice_facts, ""])


def on_files(files, config):
    from mkdocs.structure.files import File

    files.append(File.generated(config, PAGE, content=lattice_markdown()))
    return files
