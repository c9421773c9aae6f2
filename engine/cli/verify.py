"""`verify`: the numeric certificate of a hand, and with `--claim`, whether a set is the object's."""

from __future__ import annotations

import sys

import click

from .. import api
from ..present.verify import verify_json, verify_text
from .common import DISAGREES, FORMATS, _emit, _stages


@click.command()
@click.argument("file", type=click.Path())
@click.option("--claim", help='A displacement set to check, e.g. "{T(z)}·{R(C1, line(C1,C2))}".')
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="First of the three witness seeds.")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
def verify(file: str, claim: str | None, seed: int, fmt: str) -> None:
    """The numeric certificate of FILE: witness geometry, twist spaces, finite survey.

    With --claim, also whether the claimed displacement set is the object's: exit code 0
    when it is, 1 when it is not or the seeds cannot settle it.
    """
    hand = api.load(file)
    seeds = (seed, seed + 1, seed + 2)
    with _stages("verify") as progress:
        result = api.verify(hand, claim, seeds, progress=progress)
    _emit(fmt, verify_text(hand, *result), verify_json(hand, *result))
    comparison = result[2]
    if comparison is not None and (comparison.verdict != "holds" or comparison.unstable):
        sys.exit(DISAGREES)
