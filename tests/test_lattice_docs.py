"""The lattice reference page (docs/hooks/lattice.py, generated when the docs are built): the
Hasse diagram drawn from the inclusions, and the table of intersections and products made from
the lattice's data, one row per pair of kinds and position."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

from dexgroup.algebra import lattice as L
from dexgroup.algebra.subgroups import KINDS

HOOK = Path(__file__).resolve().parent.parent / "docs" / "hooks" / "lattice.py"


def _hook():
    spec = importlib.util.spec_from_file_location("docs_lattice_hook", HOOK)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


hook = _hook()


def test_the_hasse_diagram_draws_every_kind_at_its_dimension_and_every_covering():
    svg = hook.hasse_svg()
    assert svg.count("<rect ") == len(L.ORDER) == 12
    assert all(f">{hook.LABEL[k]}</text>" in svg for k in L.ORDER)
    assert all(k in hook.ROWS[KINDS[k].dim] for k in L.ORDER)  # a kind's height is its dimension
    lines = re.findall(r'<line x1="(\d+)" y1="(\d+)" x2="(\d+)" y2="(\d+)"/>', svg)
    assert len(lines) == len(L.hasse())
    for (a, b), drawn in zip(L.hasse(), lines):
        (xa, ya), (xb, yb) = _centre(a), _centre(b)
        assert tuple(map(int, drawn)) == (round(xa), round(ya - 13), round(xb), round(yb + 13)), (a, b)
        assert ya > yb  # up, from the smaller kind to the bigger


def _centre(kind):
    """Where the diagram puts a kind's box, at the row of its dimension."""
    rank = {d: i for i, d in enumerate(sorted(hook.ROWS))}
    return 100 + hook.COLUMN[kind] * 95, 430 - 35 - rank[KINDS[kind].dim] * 70


def test_the_table_has_a_row_for_every_pair_and_position_as_the_lattice_says():
    page = hook.lattice_markdown()
    rows = [r for r in page.splitlines() if r.startswith("| ") and r.count(" | ") == 5 and "`" in r]
    assert len(rows) == len(L.table()) == 236 and "78 pairs, 236 positions" in page
    for row, e in zip(rows, L.table()):
        cells = [c.strip() for c in row.strip("|").split(" | ")]
        assert cells[2] == str(e.meet).strip("{}")
        assert cells[3] == f"`{L.fact('meet', e.a.kind, e.b.kind, e.position).id}`"
        assert cells[4].startswith(str(e.product).strip("{}") if e.product is not None else "not a subgroup")
        assert cells[5] == f"`{L.fact('product', e.a.kind, e.b.kind, e.position).id}`"
    assert "| G(u), G(v) | general | T(cross(u,v)) | `meet-G-G` | not a subgroup (generates D, dim 5) |" in page
    assert "| T(u), R(M, v) | u ⊥ v | I | `meet-T-R` | not a subgroup (generates G(v), dim 2) |" in page
    for fid in {c for r in rows for c in re.findall(r"`([^`]+)`", r)}:  # every fact cited is stated
        assert f"| `{fid}` |" in page, fid
