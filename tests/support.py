"""Helpers shared by the tests: the catalog hands, positions marked in text, a command's JSON."""

from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path

import dexgroup

HANDS_DIR = Path(str(resources.files("dexgroup.catalogs.hands")))
CATALOG = sorted(p.name for p in HANDS_DIR.glob("*.hand"))
PAPER_HANDS = ["2F-2RR.hand", "3F-2UR1RR.hand", "4F-4RRR.hand"]


def catalog_hand(name: str) -> dexgroup.Hand:
    return dexgroup.load(HANDS_DIR / (name if name.endswith(".hand") else name + ".hand"))


# A test writes `«` where it expects an error and `‹` where it expects each note;
# `marked` removes the marks and says where they stood, as (line, column), 1-based.
PRIMARY, NOTE = "«", "‹"


def marked(text: str) -> tuple[str, tuple[int, int] | None, list[tuple[int, int]]]:
    clean, primary, notes = [], None, []
    for number, line in enumerate(text.split("\n"), 1):
        out = ""
        for ch in line:
            if ch == PRIMARY:
                primary = (number, len(out) + 1)
            elif ch == NOTE:
                notes.append((number, len(out) + 1))
            else:
                out += ch
        clean.append(out)
    return "\n".join(clean), primary, notes


def caret_columns(rendered: str) -> list[tuple[str, int]]:
    """Each excerpt of a rendered error: its source line and the column of its caret."""
    out = []
    lines = rendered.split("\n")
    for source, caret in zip(lines, lines[1:]):
        m, c = re.match(r" *(\d+) \| (.*)$", source), re.match(r" +\| ([ \t]*)\^", caret)
        if m and c:
            out.append((m[2], len(c[1]) + 1))
    return out


def run_json(capsys, *args) -> dict:
    """The JSON a command prints (`--format json`), the command exiting 0."""
    from dexgroup.cli.main import main

    try:
        main([*args, "--format", "json"])
    except SystemExit as exc:
        assert exc.code in (0, None), capsys.readouterr()
    return json.loads(capsys.readouterr().out)
