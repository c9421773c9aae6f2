"""`verify`: the numeric certificate of a hand, and with `--claim`, whether a set is the object's."""

from __future__ import annotations

import sys

import click

from .. import api
from ..certificate.verdicts import Verdict
from ..present.verify import verify_json, verify_text
from .common import DISAGREES, FORMATS, _emit, _stages
from .models import load_file, model_options


@click.command()
@click.argument("file", type=click.Path())
@click.option("--claim", help='A displacement set to check, e.g. "{T(z)}·{R(C1, line(C1,C2))}".')
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="First of the three witness seeds.")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
@model_options
def verify(file: str, claim: str | None, seed: int, fmt: str, **model) -> None:
    """The numeric certificate of FILE: witness geometry, twist spaces, finite survey; for a URDF
    or MJCF model (read as `import` reads it), at its own geometry in its posture too.

    With --claim, also whether the claimed displacement set is the object's: exit code 0
    when it is, 1 when it is not or the seeds cannot settle it.
    """
    hand = load_file(file, **model)
    seeds = (seed, seed + 1, seed + 2)
    with _stages("verify") as progress:
        result = api.verify(hand, claim, seeds, progress=progress)
    text, data = verify_text(hand, *result), verify_json(hand, *result)
    if hand.coordinates is not None:  # the certificate at the model's own geometry too
        from ..analysis.model import at_model

        at = at_model(hand, frozenset(), result[0])
        assert at is not None  # (the hand has coordinates)
        text += "\n" + "\n".join("  " + line for line in at.lines())
        m = at.to_json()
        data["certificate"]["model"] = {**{k: v for k, v in m.items() if k != "screws"}, "free": m["screws"]}
    _emit(fmt, text, data)
    comparison = result[2]
    if comparison is not None and (comparison.verdict != Verdict.HOLDS or comparison.unstable):
        sys.exit(DISAGREES)
