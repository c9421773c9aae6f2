"""What a cold `dexgroup check` and `analyze --no-certificate` import.

The start-up time of the command line (issue 12; timed by benchmarks/bench_startup.py) rests
on heavy libraries being imported only by the commands and functions that need them. These
tests run the commands in a fresh interpreter and read `sys.modules` at the end, so that an
eager import slipped into a module at start-up fails here rather than silently costing a
tenth of a second.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from support import CATALOG, HANDS_DIR

# Imported by neither command: the certificate's least squares (scipy), the drawings
# (matplotlib), MJCF import (mujoco), the graphs of kinematic constraints (networkx); and
# pydantic, which validates a catalog only when it is not in the cache yet (its import and
# validators cost about 0.15 s); Dask, which only `design`, `repair` and `sweep` with --workers or
# --scheduler start.
NEVER = ("scipy", "matplotlib", "mujoco", "networkx", "pydantic", "dask", "distributed")
# `check` computes nothing numeric: not even numpy, nor BLAS's thread limits.
NOT_FOR_CHECK = NEVER + ("numpy", "threadpoolctl")
# dexgroup's own modules that only the certificate, the identification and `--rules` need.
CERTIFICATE = ("certificate.certify", "certificate.compare", "certificate.membership", "certificate.steps",
               "certificate.rulecheck", "naming.identify", "naming.learn")

# Runs each command in this one process, as `dexgroup ARGS` would, then prints the names of
# every module imported.
CHILD = """
import json, sys
from dexgroup.cli import main
for args in json.loads(sys.argv[1]):
    try:
        main(args)
    except SystemExit as exit:
        if exit.code:
            raise
print("\\nMODULES " + json.dumps(sorted(sys.modules)))
"""


def imported_by(commands: list[list[str]]) -> tuple[set[str], set[str]]:
    """The libraries (top-level names) and dexgroup's own modules that the commands import, with
    the caches warm (the usual start-up: a first run, here the one before, fills them)."""
    subprocess.run([sys.executable, "-c", CHILD, json.dumps(commands[:1])], capture_output=True, timeout=120)
    run = subprocess.run([sys.executable, "-c", CHILD, json.dumps(commands)], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    names = json.loads(run.stdout.rsplit("\nMODULES ", 1)[1])
    return {m.split(".")[0] for m in names}, {m.split(".", 1)[1] for m in names if m.startswith("dexgroup.")}


def test_check_of_every_catalog_hand_imports_nothing_heavy():
    modules, _ = imported_by([["check", str(HANDS_DIR / h)] for h in CATALOG]
                             + [["check", "--format", "json", str(HANDS_DIR / CATALOG[0])]])
    assert "dexgroup" in modules and "click" in modules  # the commands did run
    assert not (heavy := modules & set(NOT_FOR_CHECK)), f"check imported {sorted(heavy)}"


def test_a_command_loads_its_own_family_of_commands_only():
    _, own = imported_by([["check", str(HANDS_DIR / CATALOG[0])]])
    assert {m for m in own if m.startswith("cli.")} <= {"cli.main", "cli.common", "cli.hands"}


def test_help_lists_every_command_of_the_table_under_its_name():
    from click.testing import CliRunner

    from dexgroup.cli.main import COMMANDS, cli

    listed = CliRunner().invoke(cli, ["--help"]).output.split("Commands:", 1)[1]
    assert [line.split()[0] for line in listed.strip().splitlines()] == sorted(COMMANDS)
    assert all(cli.get_command(None, name).name == name for name in COMMANDS)


@pytest.mark.slow
@pytest.mark.parametrize("fmt", ["text", "json"])
def test_analyze_without_certificate_imports_nothing_heavy(fmt):
    modules, own = imported_by([["analyze", "--no-certificate", "--format", fmt, str(HANDS_DIR / h)]
                                for h in CATALOG])
    assert "dexgroup" in modules and "click" in modules  # the commands did run
    assert not (heavy := modules & set(NEVER)), f"analyze --no-certificate imported {sorted(heavy)}"
    # Nor the certificate and the identification of sets, nor the property check of user rules.
    assert not (extra := own & set(CERTIFICATE)), f"analyze --no-certificate imported {sorted(extra)}"


@pytest.mark.slow
@pytest.mark.parametrize("name", CATALOG)
def test_analyze_without_certificate_imports_numpy_only_to_measure_a_line(name):
    """Without the certificate, a line's dimension comes from the symbols (a subgroup's, a product
    of two by its intersection's rule) or from a line the derivation equates it with; numpy is
    imported exactly where a line has neither and is measured at the witness (a result no rule
    reduces: its dimension is the numbers'), in the analysis or in one of its `actuate` lines'. A
    proved hand such as 2F-2RR imports none."""
    from dexgroup import analyze, load

    a = analyze(load(HANDS_DIR / name), certificate=False)  # with its `actuate` lines' analyses
    measured = [(x.derivation.hand.name, n) for x in [a, *(act.analysis for act in a.actuation)]
                for n, (_, how) in x.dims.items() if how.startswith("numeric")]
    for fmt in ("text", "json"):
        modules, _ = imported_by([["analyze", "--no-certificate", "--format", fmt, str(HANDS_DIR / name)]])
        assert "dexgroup" in modules and "click" in modules  # the command did run
        assert ("numpy" in modules) == bool(measured), (fmt, measured)
    if name in ("2F-2RR.hand", "3F-2UR1RR.hand", "5F-21axes.hand"):  # proved, every line's dimension symbolic
        assert not measured
