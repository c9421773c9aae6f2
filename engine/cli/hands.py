"""`check` and `catalog`: a hand as its file states it, and the catalog's hands."""

from __future__ import annotations

import json
import textwrap

import click

from ..hand.mobility import mobility
from ..present.hand import summary_json, summary_text
from ..sources import catalog as hands, load
from .common import FORMATS, _emit


@click.command()
@click.argument("file", type=click.Path())
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
def check(file: str, fmt: str) -> None:
    """Parse and validate FILE; one line per finger, and the structural mobility."""
    hand = load(file)
    # Only the format asked for: on a 1 MB file each costs a fifth of a second or more.
    click.echo(json.dumps(summary_json(hand), indent=2, ensure_ascii=False) if fmt == "json"
               else summary_text(hand))


@click.command()
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
def catalog(fmt: str) -> None:
    """The catalog's hands: each name, which any command takes in place of a FILE."""
    rows: list[dict] = []
    for name, path in hands().items():
        hand = load(path)
        rows.append({"name": name, "file": str(path), "fingers": len(hand.fingers), "axes": len(hand.axes()),
                     "M": mobility(hand).M, "description": _leading_comment(path)})
    width = max(len(str(r["name"])) for r in rows)
    text = "\n".join(f"{r['name']:<{width}}  {r['fingers']} fingers, {r['axes']:>2} axes, M = {r['M']:<2}  {r['description']}"
                     for r in rows)
    _emit(fmt, text, {"hands": rows})


def _leading_comment(path, width: int = 64) -> str:
    """A file's opening comment, shortened at a word to `width` characters."""
    words = []
    for line in path.read_text(encoding="utf-8").split("\n"):
        if not line.startswith("#"):
            break
        words.append(line.lstrip("#").strip())
    return textwrap.shorten(" ".join(words), width, placeholder=" …")
