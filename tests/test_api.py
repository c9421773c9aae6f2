"""The Python API as a script or a notebook uses it: short reprs, loading by name and from a
string, the version, and errors that do not speak in command-line words."""

from __future__ import annotations

import json
import re
import tomllib
from pathlib import Path

import pytest

import dexgroup
from dexgroup.cli import main
from support import CATALOG, HANDS_DIR

ROOT = Path(__file__).resolve().parent.parent


def test_hand_and_finger_reprs_are_short():
    hand = dexgroup.load(HANDS_DIR / "2F-2RR.hand")
    assert repr(hand) == f'<Hand "2F-2RR": 2 fingers, 4 axes, from {HANDS_DIR / "2F-2RR.hand"}>'
    assert str(hand) == repr(hand)
    assert repr(hand.fingers[0]) == "<Finger 1: revolute A1, revolute B1, contact C1 point-with-friction>"
    big = dexgroup.load(HANDS_DIR / "5F-21axes.hand")
    assert len(repr(big)) < 120 and "5 fingers, 21 axes" in repr(big)


def test_analysis_repr_and_result_in_the_papers_notation():
    a = dexgroup.analyze(dexgroup.load("2F-2RR"), certificate=False)
    assert repr(a) == '<Analysis of "2F-2RR": {G(y)}·{R(C1, line(C1,C2))} (dim 4; proved; 11 steps)>'
    # what the REPL shows for a.result, and inside a list
    assert repr(a.result) == "{G(y)}·{R(C1, line(C1,C2))}"
    assert repr([a.result.factors[0]]) == "[{G(y)}]"
    b = dexgroup.analyze(dexgroup.load("2F-2RR"), actuate=["A1", "B1", "A2", "B2"], certificate=False)
    assert repr(b).startswith('<Analysis of "2F-2RR" with A1:u1, A2:u2, B1:v1, B2:v2 actuated: {R(C1, line(C1,C2))}')


@pytest.mark.parametrize("name", [c.removesuffix(".hand") for c in CATALOG])
def test_load_by_catalog_name(name):
    by_name = dexgroup.load(name)
    assert by_name == dexgroup.load(HANDS_DIR / f"{name}.hand") and by_name.name == name
    assert dexgroup.load(f"{name}.hand") == by_name  # the file's name works too


def test_a_path_that_exists_wins_over_a_catalog_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("2F-2RR").write_text('hand "mine" { finger 1 { revolute A1 along z  contact C1 pcwf } }', encoding="utf-8")
    assert dexgroup.load("2F-2RR").name == "mine"


def test_an_unknown_name_suggests_a_catalog_hand():
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.load("2F-2R")
    assert info.value.label == "no-file"
    assert "no catalog hand is called that; did you mean '2F-2RR'?" in info.value.message
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.load("no/such/2F-2RR")  # a path with folders is a path, never a name
    assert "catalog" not in info.value.message


def test_the_cli_takes_a_catalog_name(capsys):
    main(["check", "2F-2RR"])
    assert capsys.readouterr().out.startswith(f'hand "2F-2RR" ({HANDS_DIR / "2F-2RR.hand"}): 2 fingers, ok')


def test_catalog_lists_every_hand(capsys):
    main(["catalog"])
    lines = capsys.readouterr().out.strip().split("\n")
    assert [line.split()[0] for line in lines] == [c.removesuffix(".hand") for c in CATALOG]
    assert re.match(r"2F-2RR +2 fingers, +4 axes, M = 4 +Fig\. 3 of the paper", lines[CATALOG.index("2F-2RR.hand")])
    main(["catalog", "--format", "json"])
    hands = json.loads(capsys.readouterr().out)["hands"]
    assert {h["name"]: h["M"] for h in hands}["3F-2UR1RR"] == 5
    assert all(Path(h["file"]).is_file() for h in hands)


def test_loads_parses_a_string():
    text = (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8")
    hand = dexgroup.loads(text)
    assert hand.path == "<string>" and hand.fingers == dexgroup.load("2F-2RR").fingers
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.loads('hand "e" { finger 1 { contact C1 nope } }', path="mine")
    assert info.value.render().startswith("mine:1:34: error[unknown-contact]")


def test_version_is_the_package_metadata():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert dexgroup.__version__ == project["version"]
    assert "__version__" in dexgroup.__all__


def test_api_errors_name_the_argument_not_an_option(capsys):
    hand = dexgroup.load("2F-2RR")
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.analyze(hand, actuate=["Q1"], certificate=False)
    assert info.value.render().startswith("<actuate>: error[unknown-axis]: no joint axis is called 'Q1'")
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.verify(hand, "{G(y)}·{R(C9, line(C1,C2))}")
    assert info.value.render().startswith("<claim>:1:11: error[bad-expression]")
    assert "--" not in info.value.render().split("\n")[0]
    # the command line names its own option
    with pytest.raises(SystemExit):
        main(["analyze", "2F-2RR", "--actuate", "Q1", "--no-certificate"])
    assert capsys.readouterr().err.startswith("--actuate: error[unknown-axis]")


def test_the_cli_gives_the_garbage_collector_back_as_it_was(capsys):
    # The CLI sets the hand aside from the collector while a command runs (engine/cli.py, _load);
    # a caller in the same process must not be left with everything frozen.
    import gc

    assert gc.get_freeze_count() == 0
    main(["check", "2F-2RR"])
    assert capsys.readouterr().out.startswith('hand "2F-2RR"')
    assert gc.get_freeze_count() == 0


def test_a_hand_pickled_into_another_process_hashes_as_there():
    """A hand keeps its hash once computed; pickled, it must not carry it into a process
    whose string hashes differ (it would then miss every cache keyed by the equal hand)."""
    import os
    import pickle
    import subprocess
    import sys

    hand = dexgroup.load("2F-2RR")
    hash(hand)  # kept from here on
    child = ("import pickle, sys, dexgroup\n"
             "h = pickle.loads(sys.stdin.buffer.read())\n"
             "print(h == dexgroup.load('2F-2RR'), hash(h) == hash(dexgroup.load('2F-2RR')))")
    run = subprocess.run([sys.executable, "-c", child], input=pickle.dumps(hand), capture_output=True,
                         env={**os.environ, "PYTHONHASHSEED": "1"}, timeout=60)
    assert run.stdout.decode().split() == ["True", "True"], run.stderr.decode()
