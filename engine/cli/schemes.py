"""`schemes`: step 5 for every actuation scheme of a hand, of one size, every size, or the fewest."""

from __future__ import annotations

import sys

import click

from .. import api
from ..present import schemes as rep
from .analyze import RULES, user_rules
from .common import FORCE, FORMATS, _emit, _plain, _progress, _write_new, plot_target
from .models import load_file, model_options


class _Size(click.ParamType):
    name = "K|all"

    def convert(self, value, param, ctx):
        if isinstance(value, int) or value == "all":
            return value
        try:
            return int(value)
        except ValueError:
            self.fail(f"{value!r} is neither a number of axes nor 'all'", param, ctx)


@click.command()
@click.argument("file", type=click.Path())
@click.option("--size", type=_Size(),
              help="How many axes each scheme actuates (default: the structural mobility M); 'all': every K.")
@click.option("--minimal", is_flag=True, help="The least K for which some scheme controls the object, and those schemes.")
@click.option("--among", metavar="NAME",
              help="Choose among the actuators of the `actuate NAME:` line (`model` for an imported model's own), a"
                   " combined one `(1 * A2 + 1 * A3)` counted as one, instead of among the axes.")
@click.option("--certify", is_flag=True,
              help="Settle each unreduced failing class by the local analysis of one of its schemes, and name what"
                   " still escapes.")
@click.option("--list", "list_", is_flag=True, help="Stream every failing scheme as JSON Lines instead of the summary.")
@click.option("--limit", type=click.IntRange(min=0), default=None,
              help="How many classes to print (default 20); the rest are counted.")
@click.option("--plot", type=click.Path(), help="With --size all: draw the table, e.g. sizes.svg.")
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation.")
@RULES
@model_options
@FORCE
def schemes(file: str, size, minimal: bool, among: str | None, certify: bool, list_: bool, limit: int | None,
            plot: str | None, fmt: str, ascii: bool, rule_files: tuple[str, ...], force: bool, **model) -> None:
    """Step 5 for every actuation scheme of FILE: which control the object, and what escapes the others.
    FILE may be a URDF or MJCF model, read as `import` reads it."""
    from ..actuation.schemes import actuable_axes, certify_failing, minimal as fewest, sizes, survey  # numpy

    hand = load_file(file, **model)
    m = api.mobility(hand)
    line = _line(hand, among)
    n_axes = len(actuable_axes(hand, line))  # a coupled follower is driven by its leaders' actuator
    if plot and size != "all":
        raise click.BadParameter("--plot draws the table of --size all", param_hint="--plot")
    if minimal and size is not None:
        raise click.BadParameter("--minimal finds the least K itself; leave out --size", param_hint="--size")
    for flag, given in (("--certify", certify), ("--list", list_)):
        if given and (minimal or size == "all"):
            raise click.BadParameter(f"{flag} goes with one size of scheme, not with "
                                     f"{'--minimal' if minimal else '--size all'}", param_hint=flag)
    if limit is not None and (list_ or size == "all"):
        raise click.BadParameter(f"--limit counts the classes printed, which {'--list' if list_ else '--size all'}"
                                 " does not print", param_hint="--limit")
    plot_target(plot)  # before the survey
    limit = rep.LIMIT if limit is None else limit
    rules = user_rules(rule_files)  # after the arguments' checks, before the survey

    def object_dim() -> int:
        """The derivation's, or the certificate's where the derivation may only bound it: with
        couplings, or for a graph of bodies (one that is not series-parallel is an outer bound)."""
        from ..analysis.pipeline import derived_dim
        from ..certificate.certify import certify

        return derived_dim(hand, rules) if hand.serial and not hand.couplings else certify(hand).finite_dim

    if minimal or size == "all":
        with _progress("schemes", fmt) as progress:
            if minimal:
                s = fewest(hand, rules, progress=progress, among=line)
                done = s is None or s.complete
                obj = object_dim()
                text, data = rep.minimal_text(hand, s, m, obj, limit, line), rep.minimal_json(hand, s, m, obj, line)
                if s is not None:
                    text, data = _at_model(hand, s, text, data)
                _emit(fmt, _plain(text, ascii), data)
            else:
                table = sizes(hand, rules, progress=progress, among=line)
                done = table[-1].complete
                if plot:
                    _write_new(plot, lambda tmp: rep.sizes_plot(hand, table, tmp, m.M), force)
                    click.echo(f"wrote {plot}", err=True)
                _emit(fmt, _plain(rep.sizes_text(hand, table, m), ascii), rep.sizes_json(hand, table, m, object_dim()))
        if not done:
            click.echo("interrupted: the answer above covers the sizes surveyed so far", err=True)
            sys.exit(130)
        return
    k = m.M if size is None else size
    if size is None and k > n_axes:  # the user never asked for this K: say why it cannot be
        click.echo(_plain(f'hand "{hand.name}": {rep.too_few_axes(hand, k, n_axes, line)}', ascii))
        return
    if not 0 <= k <= n_axes:
        raise click.BadParameter(f"the hand has {n_axes} {'axes' if line is None else 'actuators in that line'};"
                                 f" --size must be between 0 and {n_axes}", param_hint="--size")
    with _progress("schemes", "json" if list_ else fmt) as progress:
        result = survey(hand, k, rules, progress=progress, among=line)
    if certify and result.complete:
        with _progress("finite surveys", fmt) as progress:
            try:
                certify_failing(result, progress=progress)
            except KeyboardInterrupt:  # what is certified so far stays, the rest stays unreduced
                click.echo("interrupted: some unreduced classes were not surveyed", err=True)
    if list_:
        rep.stream_failing(result, sys.stdout.write, ascii)
    else:
        obj = object_dim()
        text, data = _at_model(hand, result, rep.schemes_text(hand, result, m, obj, ascii, limit),
                               rep.schemes_json(hand, result, m, obj, ascii))
        _emit(fmt, _plain(text, ascii), data)
    if not result.complete:
        click.echo("interrupted: the summary above covers the schemes classified so far", err=True)
        sys.exit(130)


def _at_model(hand, s, text: str, data: dict) -> tuple[str, dict]:
    """For a model's hand: the schemes rigid at first order at the model's own geometry in its
    posture, against those at the generic witness; those rigid generically and not there are
    degenerate at the posture, at least as many as the difference (more where some scheme is
    rigid there and not generically)."""
    from ..actuation.schemes import rigid_at_model

    there = rigid_at_model(hand, s.size, s.among) if s.complete else None
    if there is None or hand.coordinates is None:
        return text, data
    c = hand.coordinates
    degenerate = max(s.rigid - there, 0)
    text += (f"\n  at the model's own geometry ({c.how} posture): {rep.plural(there, 'scheme')} of {s.size}"
             f" {'axes' if s.among is None else 'actuator' if s.size == 1 else 'actuators'} rigid"
             f" at first order there, {s.rigid:,} generically; at least {degenerate:,} degenerate at this posture")
    data["model"] = {"posture": {"how": c.how, "values": dict(c.posture)}, "size": s.size, "rigid": there,
                     "rigid_generic": s.rigid, "degenerate_at_least": degenerate}
    return text, data


def _line(hand, among: str | None):
    """The `actuate NAME:` line that `--among NAME` names, or None without it."""
    if among is None:
        return None
    lines = {a.name: a for a in hand.actuations if a.name is not None}
    if among not in lines:
        from ..errors import DexgroupError, did_you_mean

        named = f"its named lines are {', '.join(lines)}" if lines else "it has no named `actuate NAME:` line"
        raise DexgroupError(f"the hand has no `actuate {among}:` line{did_you_mean(among, lines)}; {named}",
                            path="--among", label="unknown-actuation")
    return lines[among]
