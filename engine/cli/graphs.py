"""`graph` and `draw`: the graph of kinematic constraints (step 3) and its stages (step 4), and the
3-D drawing of a hand with its free motions."""

from __future__ import annotations

import json
import math
from pathlib import Path

import click

from ..derivation.engine import derive
from ..derivation.graph import constraint_graph
from ..derivation.stages import stages as reductions
from ..errors import DexgroupError, require
from ..language.degenerate import degenerate_contacts
from ..present import graph as gr, stages as st
from ..present.caveats import warned_dot
from .common import FORCE, FORMATS, Choice, _axes, _emit, _plain, _write_new
from .models import load_file, model_options


@click.command()
@click.argument("file", type=click.Path())
@click.option("--format", "fmt", type=Choice(["dot", "json", "text"]), default=None,
              help="What to print (default dot; text with --stages); with -o, what to write when OUT is not .svg/.png/.pdf.")
@click.option("--stages", is_flag=True, help="The graph as written, after serial reduction and after each parallel reduction.")
@click.option("--ascii", is_flag=True, help="Plain ASCII notation in the text output.")
@click.option("-o", "--output", type=click.Path(), help="Write to OUT; .svg, .png or .pdf are drawn by Graphviz's dot.")
@model_options
@FORCE
def graph(file: str, fmt: str | None, stages: bool, ascii: bool, output: str | None, force: bool, **model) -> None:
    """The graph of kinematic constraints of FILE (step 3), or with --stages its reductions (step 4);
    FILE may be a URDF or MJCF model, read as `import` reads it."""
    hand = load_file(file, **model)
    if stages:
        staged = reductions(hand, derive(hand))
        dot, data, text = st.to_dot(hand, staged), st.to_json(hand, staged, ascii), st.text(hand, staged, ascii)
    else:
        g = constraint_graph(hand)
        dot, data, text = gr.to_dot(g), gr.to_json(g), _plain(gr.text(g), ascii)
    # the file's degenerate contacts, in every format (a drawn graph: on stderr)
    warnings = degenerate_contacts(hand)
    dot, data = warned_dot(hand, dot), {**data, "warnings": warnings}
    text += "".join(f"\nwarning: {_plain(w, ascii)}" for w in warnings)
    if output and fmt is None:  # the file's suffix says what to write
        suffix = Path(output).suffix.lower().lstrip(".")
        if suffix in st.RENDER_FORMATS:
            _write_new(output, lambda tmp: st.render(dot, tmp), force)
            for w in warnings:
                click.echo(f"warning: {w}", err=True)
            return
        fmt = {"dot": "dot", "gv": "dot", "json": "json", "txt": "text"}.get(suffix)
        if fmt is None:
            raise DexgroupError(f"cannot tell what to write to '{output}' from its suffix: use .svg, .png, .pdf "
                                f"(drawn by Graphviz), .dot, .json or .txt, or give --format", path=output,
                                label="bad-output")
    fmt = fmt or ("text" if stages else "dot")
    out = dot if fmt == "dot" else json.dumps(data, indent=2, ensure_ascii=ascii) + "\n" if fmt == "json" else text + "\n"
    if output:
        _write_new(output, lambda tmp: Path(tmp).write_text(out, encoding="utf-8"), force)
    else:
        click.echo(out, nl=False)


@click.command()
@click.argument("file", type=click.Path())
@click.option("--actuate", help="Comma-separated axes the actuators hold, e.g. A1,B1,A2:z; draws what escapes them in red.")
@click.option("--at", "at", multiple=True, metavar="AXIS=VALUE",
              help="Draw the hand with this axis turned (radians) or slid by VALUE from the grasp, the rest of the "
                   "chain following (repeatable).")
@click.option("-o", "--output", required=True, type=click.Path(), help="OUT.svg, OUT.png or OUT.pdf.")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True,
              help="What to print besides the file: a summary, or the drawing's data (coordinates of every element).")
@model_options(at=False)
@FORCE
def draw(file: str, actuate: str | None, at: tuple[str, ...], output: str, fmt: str, force: bool, **model) -> None:
    """A 3-D drawing of FILE's hand at its witness geometry (a URDF or MJCF model: at its real
    geometry, imported with the defaults of `import`): links, joint axes, contacts with their
    normals, and the object's free motions as screw axes."""
    from ..render.drawing import drawing  # numpy: not for `check`
    from ..render.figure import FORMATS as DRAWN

    if Path(output).suffix.lstrip(".").lower() not in DRAWN:  # before any work
        raise DexgroupError(f"cannot draw as '{Path(output).suffix}': use .svg, .png or .pdf", path=output,
                            label="bad-output")
    require("matplotlib", "dexgroup draw", output)
    geometry = where = None
    hand = load_file(file, **model)
    if hand.coordinates is not None:  # a URDF or MJCF model: drawn at its own geometry in its posture
        from ..certificate.witness import model_witness  # numpy

        geometry = model_witness(hand)
        where = f"real geometry of {file} in its {hand.coordinates.how} posture"
    values = {}
    for item in at:
        name, _, value = item.partition("=")
        try:
            values[name.strip()] = float(value)
        except ValueError:
            values[name.strip()] = float("nan")
        if not math.isfinite(values[name.strip()]):
            raise click.BadParameter(f"'{item}' is not AXIS=VALUE with a finite number VALUE", param_hint="--at")
    axes = _axes(actuate)
    d = drawing(hand, actuate=axes, at=values or None, geometry=geometry, where=where)
    _write_new(output, d.save, force)
    warnings = degenerate_contacts(hand)  # the file's degenerate contacts, in both formats
    _emit(fmt, "\n".join([f"{output}: {d.title}", *d.notes, *(f"warning: {w}" for w in warnings)]),
          {**d.to_json(), "warnings": warnings})
