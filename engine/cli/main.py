"""The `dexgroup` command: a thin layer over the Python API, one module per family of commands.

Every command takes `--format`; JSON keys are documented in the docs (Reference: JSON output) and
kept stable. Exit codes: 0 when everything agrees, 1 when a claim or a rule
fails or the certificate contradicts the derivation, 2 for bad input (one
located message per error on stderr, no traceback), 130 when interrupted.
"""

from __future__ import annotations

import json
import sys
from importlib import import_module

import click

from ..errors import DexgroupError

# Where an API error stands (its `path`), which the command line gives as an option.
API_ARGUMENTS = ("<claim>", "<actuate>", "<at>", "<tip>", "<palm>", "<contact>", "<given>")


# Each command, and the module of its family that defines it (module:function).
COMMANDS = {"check": "hands:check", "catalog": "hands:catalog", "contacts": "contacts:contacts",
            "graph": "graphs:graph", "draw": "graphs:draw", "report": "report:report",
            "analyze": "analyze:analyze", "check-rules": "analyze:check_rules", "schemes": "schemes:schemes",
            "verify": "verify:verify", "simplify": "simplify:simplify", "import": "models:import_",
            "design": "design:design", "repair": "design:repair", "sweep": "design:sweep"}


class Commands(click.Group):
    """The group of commands, each read from its family's module when it is asked for: a command
    starts with its own family's modules, not with every command's (click's lazy subcommands)."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in COMMANDS:
            return None
        module, function = COMMANDS[cmd_name].split(":")
        return getattr(import_module(f".{module}", __package__), function)


@click.group(cls=Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="dexgroup")
def cli() -> None:
    """What a multi-fingered hand can do with an object held in its fingertips."""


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
