"""The `dexgroup` command: a thin layer over the Python API, one module per family of commands.

Every command takes `--format`; JSON keys are documented in the docs (Reference: JSON output) and
kept stable. Exit codes: 0 when everything agrees, 1 when a claim or a rule
fails or the certificate contradicts the derivation, 2 for bad input (one
located message per error on stderr, no traceback), 130 when interrupted.
"""

from __future__ import annotations

import json
import sys

import click

from ..errors import DexgroupError
from . import analyze, design, graphs, hands, models, report, schemes, simplify, verify

# Where an API error stands (its `path`), which the command line gives as an option.
API_ARGUMENTS = ("<claim>", "<actuate>", "<at>", "<tip>", "<palm>", "<contact>", "<given>")


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="dexgroup")
def cli() -> None:
    """What a multi-fingered hand can do with an object held in its fingertips."""


for command in (hands.check, graphs.graph, graphs.draw, report.report, analyze.analyze, analyze.check_rules, schemes.schemes,
                verify.verify, simplify.simplify, models.import_, hands.contacts, hands.catalog, design.design,
                design.repair):
    cli.add_command(command)


def main(argv: list[str] | None = None) -> None:
    args = list(argv if argv is not None else sys.argv[1:])
    # Errors come out as JSON too when the user asked for JSON output.
    fmt_json = any(a.lower() == "--format=json" or (a == "--format" and b.lower() == "json")
                   for a, b in zip(args, args[1:] + [""]))
    try:
        cli.main(args=argv, prog_name="dexgroup", standalone_mode=False)
    except DexgroupError as err:
        if err.path in API_ARGUMENTS:  # the API names its argument; here it is an option
            err.path = "--" + err.path[1:-1]
        click.echo(err.render(), err=True)
        if fmt_json:
            click.echo(json.dumps(err.to_json(), indent=2, ensure_ascii=False))
        sys.exit(2)
    except click.exceptions.Abort:
        click.echo("interrupted", err=True)
        sys.exit(130)
    except click.ClickException as err:
        err.show()
        if fmt_json and err.exit_code == 2:  # a bad option or argument: as JSON too, where JSON was asked for
            hint = None
            if isinstance(err, click.BadParameter):
                hint = err.param_hint if isinstance(err.param_hint, str) else (
                    err.param.get_error_hint(err.ctx) if err.param else None)
            click.echo(json.dumps(DexgroupError(err.format_message(), path=(hint or "<command line>").strip("'"),
                                                label="usage").to_json(), indent=2, ensure_ascii=False))
        sys.exit(err.exit_code)
