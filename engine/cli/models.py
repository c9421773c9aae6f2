"""`import`: a URDF or MJCF model as a `.hand` file; and the options of how a model is read, which
`report` takes too."""

from __future__ import annotations

import json
from pathlib import Path

import click

from .common import FORCE, FORMATS, MODEL_SUFFIXES, _write_new

POSTURE = click.option(
    "--posture", metavar="reference|random[:SEED]|keyframe:NAME|JOINT=VALUE,…",
    help="A URDF or MJCF model's posture, at whose own geometry the certificate is also evaluated (default"
         " reference; random draws within the joint limits; VALUEs in radians and metres).")


def model_options(command=None, *, at: bool = True):
    """The options of how a URDF or MJCF model is read, as `import` takes them (and `report`,
    `analyze`, `schemes`, `verify`, `graph`; `draw` without `--at`, which means something else there)."""
    if command is None:
        return lambda c: model_options(c, at=at)
    options = [
        click.option("--palm", help="The palm body (default: where the tips' chains meet)."),
        click.option("--tip", "tips", multiple=True, metavar="BODY[@x,y,z|@NAME]",
                     help="A fingertip body, and the contact point in its frame, or the site or geom NAME of the"
                          " body it is at (repeatable; default: the leaf bodies)."),
        click.option("--contact", default="point-with-friction", show_default=True,
                     help="The contact type of every tip; one that needs a normal takes the z axis of the"
                          " frame of the site or geom the contact point is."),
        *([click.option("--at", "at", multiple=True, metavar="JOINT=VALUE",
                        help="Analyse this one configuration (radians, metres; repeatable); the relations that hold"
                             " there are kept.")] if at else []),
        click.option("--tol", metavar="DEG,METRES", help="Tolerance of the relations (default 0.5,0.0005)."),
        POSTURE,
    ]
    for option in reversed(options):
        command = option(command)
    return command


def load_file(file: str, palm=None, tips=(), contact="point-with-friction", at=(), tol=None, posture=None):
    """FILE as a Hand: a `.hand` file or catalog name, or a URDF or MJCF model imported with these
    options (its warnings on stderr), with its own geometry at `posture`. The model options with
    a `.hand` file are refused."""
    from .. import api

    if Path(file).suffix.lower() not in MODEL_SUFFIXES:
        hand = api.load(file)  # first: a missing file is no such file, whatever the options
        refuse_model_options(file, palm, tips, contact, at, tol, posture)
        return hand
    from ..models.importer import import_model  # numpy, and mujoco for MJCF: not for `check`

    imp = import_model(file, _model_options(palm, tips, contact, at, tol, posture))
    for w in imp.warnings:
        click.echo(f"warning: {w}", err=True)
    return imp.hand


def refuse_model_options(file: str, palm=None, tips=(), contact="point-with-friction", at=(), tol=None,
                         posture=None) -> None:
    """The model options given with a `.hand` file (or catalog hand) `file`, refused."""
    given = [o for o, v in (("--palm", palm), ("--tip", tips), ("--at", at), ("--tol", tol), ("--posture", posture),
                            ("--contact", contact != "point-with-friction")) if v]
    if given:
        verb = "reads" if len(given) == 1 else "read"
        raise click.BadParameter(f"{', '.join(given)} {verb} a URDF or MJCF model; {file} is a .hand file",
                                 param_hint=given[0])


def _model_options(palm, tips, contact, at, tol, posture=None):
    """The importer's Options from `model_options`."""
    from ..models.importer import Options  # numpy: not for `check`

    opts = Options(palm=palm, tips=[_tip(t) for t in tips], contact=contact, posture=posture)
    if at:
        opts.at = dict(_assignment(a) for a in at)
    if tol:
        try:
            opts.tol_deg, opts.tol_m = (float(x) for x in tol.split(","))
        except ValueError:
            raise click.BadParameter(f"'{tol}': write DEG,METRES, e.g. 0.5,0.0005", param_hint="--tol") from None
    return opts


@click.command("import")
@click.argument("file", type=click.Path())
@model_options
@click.option("-o", "out", type=click.Path(),
              help="Write the .hand file here (never over a different file without --force).")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
@FORCE
def import_(file: str, palm, tips, contact, at, tol, posture, out, fmt, force) -> None:
    """A URDF or MJCF model FILE as a .hand file: fingers, architectural relations, couplings."""
    from ..models.importer import import_model  # numpy, and mujoco for MJCF: not for `check`

    imp = import_model(file, _model_options(palm, tips, contact, at, tol, posture))
    for w in imp.warnings:
        click.echo(f"warning: {w}", err=True)
    if out:
        _write_new(out, lambda tmp: Path(tmp).write_text(imp.text, encoding="utf-8"), force)
    if fmt == "json":
        click.echo(json.dumps({**imp.report, "hand": imp.text, **({"written": out} if out else {})}, indent=2,
                              ensure_ascii=False))
    elif not out:
        click.echo(imp.text, nl=False)
    else:
        click.echo(f"wrote {out}: {len(imp.hand.fingers)} fingers, {len(imp.report['relations'])} relations,"
                   f" {len(imp.report['couplings'])} couplings")


def _tip(text: str):
    import numpy as np  # not for `check`

    body, _, at = text.partition("@")
    if not at:
        return body, None
    if "," not in at:  # BODY@NAME: a site or geom of the body, its point and its frame
        return body, at
    try:
        xyz = np.array([float(v) for v in at.split(",")])
    except ValueError:
        xyz = np.zeros(0)
    if xyz.size != 3:
        raise click.BadParameter(f"'{text}': write BODY@x,y,z with three numbers, or BODY@NAME with a site or geom"
                                 " of the body", param_hint="--tip")
    return body, xyz


def _assignment(text: str):
    name, _, value = text.partition("=")
    try:
        return name, float(value)
    except ValueError:
        raise click.BadParameter(f"'{text}': write JOINT=VALUE, e.g. joint_1=0.3", param_hint="--at") from None
