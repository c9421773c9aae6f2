"""`simplify`: an expression of Hervé's algebra reduced under given relations, step by step."""

from __future__ import annotations

import json
import sys

import click

from .. import api
from ..certificate.verdicts import Verdict
from .common import DISAGREES, Choice


@click.command()
@click.argument("expression")
@click.option("--given", "relations", multiple=True, metavar="RELATION",
              help="A relation between the expression's directions, as a .hand file writes it: 'perpendicular v u', "
                   "'parallel u v w', 'parallel line(A, B) u' (B on the axis through A along u). Repeatable.")
@click.option("--format", "fmt", type=Choice(["text", "json", "latex"]), default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation (* for ·, & for ∩) for terminals without Unicode.")
@click.option("--no-certificate", is_flag=True, help="Skip the numeric comparison of the result with the expression.")
def simplify(expression: str, relations: tuple[str, ...], fmt: str, ascii: bool, no_certificate: bool) -> None:
    """EXPRESSION reduced by the rules and Hervé's lattice under the given relations, step by step
    like a derivation, with the rules and lattice facts used; x, y, z are the palm's orthonormal
    frame, other names are generic unless related.

    Exit code 1 when the certificate (random geometry meeting the relations) disagrees.
    """
    s = api.simplify(expression, relations, certificate=not no_certificate)
    if fmt == "json":
        click.echo(json.dumps(s.to_json(ascii), indent=2, ensure_ascii=ascii))
    elif fmt == "latex":
        click.echo(s.latex())
    else:
        click.echo(s.text(ascii))
    if s.certificate is not None and s.certificate.verdict != Verdict.HOLDS:
        sys.exit(DISAGREES)
