"""`report`: one self-contained HTML page of a hand or a robot model."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from .. import api
from ..errors import DexgroupError
from .common import DISAGREES, FORCE, FORMATS, MODEL_SUFFIXES, _axes, _emit, _write_new
from .models import _model_options, model_options, refuse_model_options


@click.command()
@click.argument("file", type=click.Path())
@click.option("-o", "--output", required=True, type=click.Path(), help="OUT.html: the page.")
@click.option("--actuate", help="Comma-separated axes the actuators hold, e.g. A1,B1; what escapes them in red.")
@model_options
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True,
              help="What to print besides the file: a line, or what the page holds.")
@FORCE
def report(file: str, output: str, actuate: str | None, palm, tips, contact, at, tol, posture, fmt: str,
           force: bool) -> None:
    """One self-contained HTML page of FILE (a URDF or MJCF model at its real geometry, read as
    `import` reads it): an interactive 3-D view of the hand and the object's screws, with a
    slider per screw, the derivation, the staged graphs, the actuation schemes. The page
    fetches nothing."""
    if Path(output).suffix.lower() not in (".html", ".htm"):  # before any work
        raise DexgroupError(f"cannot write a report as '{Path(output).suffix}': use .html", path=output,
                            label="bad-output")
    model = Path(file).suffix.lower() in MODEL_SUFFIXES
    source = file if model else api.load(file)  # first: a missing file is no such file, whatever the options
    if not model:
        refuse_model_options(file, palm, tips, contact, at, tol, posture)
    page = api.report(source, actuate=_axes(actuate),
                      options=_model_options(palm, tips, contact, at, tol, posture) if model else None)
    _write_new(output, page.save, force)
    a, size = page.analysis, len(page.html.encode("utf-8"))
    scene = page.scene
    _emit(fmt, f"wrote {output} ({size / 2**20:.1f} MB): hand \"{a.hand.name}\", {a.status}; "
               f"{len(scene['screws'])} screws, {sum(s['mode'] == 'finite' for s in scene['screws'])} along a finite"
               " branch",
          {"written": output, "bytes": size, "hand": a.hand.name, "status": a.status,
           "screws": [{"title": s["title"], "role": s["role"], "mode": s["mode"]} for s in scene["screws"]]})
    if not a.ok:
        sys.exit(DISAGREES)
