"""Exit codes that mean something, and the guard: a derivation the certificate refutes is
never reported as proved.

0 all agree, 1 a claim or rule fails or the certificate contradicts the derivation,
2 bad input, 130 interrupted.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import dexgroup
from dexgroup.cli import main
from dexgroup.resources import data_dir
from dexgroup.rulebook.files import load_rules
from support import HANDS_DIR

# A false intersection rule: the two point conditions also leave the rotation about
# the line C1C2, so the true intersection is 4-dimensional, not G(u)'s 3. Handed to
# the engine directly, it does not pass through the property check that `--rules`
# runs (the controlled injection of a rule that slipped past).
WRONG = '''rule aaa-wrong-GS-GS "two point conditions along one normal (false)" {
    family intersection
    match  G(u) · S(A) ∩ G(u) · S(B)
    gives  G(u)
    when   distinct(A, B)
    cite   "a deliberately wrong rule"
}
'''


@pytest.fixture
def wrong_rules(tmp_path):
    path = tmp_path / "wrong.rules"
    path.write_text(WRONG, encoding="utf-8")
    return load_rules([path, *sorted(data_dir("rules").glob("*.rules"))])


def run(*args, stdin=None):
    return subprocess.run([sys.executable, "-m", "dexgroup.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=120)


def exit_code(args) -> int:
    try:
        main([str(a) for a in args])
    except SystemExit as exc:
        return exc.code
    return 0


def test_the_guard_names_the_step_the_certificate_refutes(wrong_rules):
    a = dexgroup.analyze(dexgroup.load(HANDS_DIR / "2F-2RR.hand"), rules=wrong_rules)
    last = a.derivation.steps[-1]
    assert last.rule == "aaa-wrong-GS-GS" and a.dim == 3  # the wrong rule was taken
    assert a.certificate.finite_dim == 4 and a.agrees is False
    assert a.status == "contradicted" and a.contradicted_at == last.number and not a.ok
    assert a.displacement()["status"] == "contradicted"
    headline = a.text().split("\n")[len(a.derivation.steps) + 1]
    assert headline.startswith("displacement set of the object: {G(y)} (dim 3; CONTRADICTED")
    assert f"step ({last.number})" in headline and "proved" not in headline
    assert a.to_json()["displacement"]["status"] == "contradicted"


def test_the_true_rules_are_not_contradicted():
    a = dexgroup.analyze(dexgroup.load(HANDS_DIR / "2F-2RR.hand"))
    assert (a.status, a.agrees, a.contradicted_at, a.ok) == ("proved", True, None, True)


def test_a_contradicted_analysis_exits_1(wrong_rules, monkeypatch, capsys):
    monkeypatch.setattr("dexgroup.analysis.pipeline.default_rules", lambda: wrong_rules)
    assert exit_code(["analyze", HANDS_DIR / "2F-2RR.hand"]) == 1
    out, err = capsys.readouterr()
    assert "CONTRADICTED" in out and "DISAGREES with dim 3" in out
    assert "error: the analysis is contradicted: step (11) fails its own certificate" in err
    assert exit_code(["analyze", HANDS_DIR / "2F-2RR.hand", "--format", "json"]) == 1
    shown = json.loads(capsys.readouterr().out)["displacement"]
    assert (shown["status"], shown["contradicted_at"]) == ("contradicted", 11)


# A false rule that only step 5 takes: with 2F-2RR's four axes locked, each finger is its
# contact S(Ci), and S(C1) ∩ S(C2) is the rotation about line(C1, C2) (dim 1), not {I}.
WRONG_STEP_5 = '''rule aaa-wrong-S-S "two spherical subgroups meet in the identity only (false)" {
    family intersection
    match  S(A) ∩ S(B)
    gives  I
    when   distinct(A, B)
    cite   "a deliberately wrong rule"
}
'''
LOCKED = ["A1:u1", "A2:u2", "B1:v1", "B2:v2"]  # the file's `actuate A1 B1 A2 B2`


@pytest.fixture
def wrong_step_5(tmp_path):
    path = tmp_path / "wrong.rules"
    path.write_text(WRONG_STEP_5, encoding="utf-8")
    return load_rules([path, *sorted(data_dir("rules").glob("*.rules"))])


def test_the_guard_covers_the_actuate_lines(wrong_step_5):
    a = dexgroup.analyze(dexgroup.load(HANDS_DIR / "2F-2RR.hand"), rules=wrong_step_5)
    assert (a.status, a.agrees) == ("proved", True)  # steps 1-4 do not take the wrong rule
    (x,) = a.actuation
    alone = dexgroup.analyze(a.hand, actuate=LOCKED, rules=wrong_step_5)  # its steps, as `--actuate` prints them
    assert alone.derivation.steps[alone.contradicted_at - 1].rule == "aaa-wrong-S-S"
    assert (x.actuated, str(x.result), x.dim) == (tuple(LOCKED), "{I}", 0)
    assert (x.status, x.agrees, x.contradicted_at) == ("contradicted", False, alone.contradicted_at)
    assert not x.ok and not a.ok
    line = next(t for t in a.text().splitlines() if t.startswith("actuate "))
    assert f"CONTRADICTED: the certificate refutes step ({x.contradicted_at}) of `analyze --actuate" in line
    assert "controls the object" not in line and "proved" not in line
    shown = a.to_json()["actuation"][0]["uncontrollable"]
    assert (shown["status"], shown["contradicted_at"]) == ("contradicted", x.contradicted_at)


def test_the_true_rules_do_not_contradict_the_actuate_lines():
    a = dexgroup.analyze(dexgroup.load(HANDS_DIR / "2F-2RR.hand"))
    (x,) = a.actuation
    assert (x.status, x.agrees, x.contradicted_at, x.ok, x.dim) == ("proved", True, None, True, 1)
    assert "contradicted_at" not in a.to_json()["actuation"][0]["uncontrollable"]
    assert dexgroup.analyze(a.hand, certificate=False).actuation[0].agrees is None  # no certificate, no verdict


@pytest.mark.slow  # every step of the derivation and of the actuate line, at the witness
def test_with_certify_steps_a_false_step_of_an_actuate_line_contradicts_it(tmp_path):
    """A false rule of the right dimension: S(C1) ∩ S(C2) is a rotation about line(C1, C2),
    not the translation along it. The dimensions agree; the step certificates tell, and so
    does (without --certify-steps) the line's membership check, by its tangent space."""
    path = tmp_path / "wrong.rules"
    path.write_text(WRONG_STEP_5.replace("gives  I", "gives  T(line(A, B))"), encoding="utf-8")
    rules = load_rules([path, *sorted(data_dir("rules").glob("*.rules"))])
    hand = dexgroup.load(HANDS_DIR / "2F-2RR.hand")
    steps = dexgroup.analyze(hand, actuate=LOCKED, rules=rules, certificate=False).derivation.steps
    for certify_steps in (False, True):
        a = dexgroup.analyze(hand, rules=rules, certify_steps=certify_steps)
        (x,) = a.actuation
        assert (str(x.result), x.dim, x.agrees) == ("{T(line(C1,C2))}", 1, True)
        assert x.status == "contradicted" and steps[x.contradicted_at - 1].rule == "aaa-wrong-S-S"
        assert a.status == "proved" and not a.ok


def test_a_contradicted_actuate_line_exits_1(wrong_step_5, monkeypatch, capsys):
    monkeypatch.setattr("dexgroup.analysis.pipeline.default_rules", lambda: wrong_step_5)
    assert exit_code(["analyze", HANDS_DIR / "2F-2RR.hand"]) == 1
    out, err = capsys.readouterr()
    assert "agrees with dim 4" in out and "CONTRADICTED" in out
    assert ("error: the analysis is contradicted: actuate A1:u1 A2:u2 B1:v1 B2:v2: step (5) of"
            " `analyze --actuate A1:u1,A2:u2,B1:v1,B2:v2` fails its own certificate") in err
    assert exit_code(["analyze", HANDS_DIR / "2F-2RR.hand", "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["displacement"]["status"] == "proved"
    assert data["actuation"][0]["uncontrollable"]["status"] == "contradicted"


@pytest.mark.slow
def test_an_analysis_that_agrees_exits_0():
    r = run("analyze", HANDS_DIR / "2F-2RR.hand")
    assert r.returncode == 0, r.stderr
    assert "agrees with dim 4" in r.stdout and r.stderr == ""  # no progress line on a pipe


GRIPPER = HANDS_DIR / "2F-2P-gripper.hand"  # the smallest hand: its claims compare fast


@pytest.mark.parametrize("claim, code", [
    pytest.param("{C(C1, x)}", 0, id="holds", marks=pytest.mark.slow),
    pytest.param("{T(x)}", 1, id="fails", marks=pytest.mark.slow),
    pytest.param("{C(C9, x)}", 2, id="bad-claim"),
])
def test_verify_claim_exit_codes(claim, code):
    r = run("verify", GRIPPER, "--claim", claim)
    assert r.returncode == code, r.stderr
    assert "Traceback" not in r.stderr
    if code == 2:
        assert r.stderr.startswith("--claim:1:")  # the CLI names its option


def test_bad_input_exits_2(tmp_path):
    assert exit_code(["analyze", tmp_path / "nope.hand"]) == 2


@pytest.mark.slow  # the property check of a rule, in a subprocess
def test_check_rules_that_fail_exits_1(tmp_path):
    path = tmp_path / "wrong.rules"
    path.write_text(WRONG, encoding="utf-8")
    r = run("check-rules", path)
    assert r.returncode == 1 and "FAILS" in r.stdout and "error[rule-fails]" in r.stderr
    # and `--rules` refuses it before it is used: bad input
    r = run("analyze", HANDS_DIR / "2F-2RR.hand", "--rules", path, "--no-certificate")
    assert r.returncode == 2 and r.stdout == ""


def test_interrupted_exits_130(monkeypatch, capsys):
    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("dexgroup.api.verify", interrupt)
    assert exit_code(["verify", HANDS_DIR / "2F-2RR.hand"]) == 130
    assert "interrupted" in capsys.readouterr().err


@pytest.mark.slow  # two claims compared, and an analysis with its certificate
def test_progress_only_on_a_terminal(monkeypatch, capsys):
    """Stages go to stderr when it is a terminal, and the line is cleared at the end."""
    assert exit_code(["verify", GRIPPER, "--claim", "{C(C1, x)}"]) == 0
    assert capsys.readouterr().err == ""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert exit_code(["verify", GRIPPER, "--claim", "{C(C1, x)}"]) == 0
    out, err = capsys.readouterr()
    assert "verify: certificate (" in err and "verify: comparing the claim" in err
    assert err.endswith("\r\x1b[K") and "verify:" not in out
    assert exit_code(["analyze", GRIPPER]) == 0
    err = capsys.readouterr().err
    assert "analyze: deriving" in err and "analyze: certificate" in err


# A false rule of the right dimension and tangent space: the true intersection is
# G(u)·R(A, line(A, B)), and R(A, line(A, B))·G(u) is another 4-dimensional set with the
# same tangent space at the identity (the rotation conjugates G(u) to G(u') for u' ≠ u).
# Only sampled elements tell them apart.
WRONG_ORDER = WRONG.replace("aaa-wrong-GS-GS", "aaa-wrong-order").replace(
    "gives  G(u)", "gives  R(A, line(A, B)) · G(u)")


@pytest.mark.slow
def test_a_wrong_set_of_the_right_dimension_is_contradicted_by_plain_analyze(tmp_path, monkeypatch, capsys):
    path = tmp_path / "wrong.rules"
    path.write_text(WRONG_ORDER, encoding="utf-8")
    rules = load_rules([path, *sorted(data_dir("rules").glob("*.rules"))])
    a = dexgroup.analyze(dexgroup.load(HANDS_DIR / "2F-2RR.hand"), rules=rules)
    last = a.derivation.steps[-1]
    assert last.rule == "aaa-wrong-order" and str(a.result) == "{R(C1, line(C1,C2))}·{G(y)}"
    assert a.derivation.status == "proved" and a.agrees is True  # the dimension alone does not tell
    assert a.membership[0] != "holds" and a.status == "contradicted" and not a.ok
    assert a.contradicted_at == last.number
    monkeypatch.setattr("dexgroup.analysis.pipeline.default_rules", lambda: rules)
    assert exit_code(["analyze", HANDS_DIR / "2F-2RR.hand"]) == 1
    out, err = capsys.readouterr()
    assert "CONTRADICTED" in out and "membership: the derived set FAILS" in out
    assert f"error: the analysis is contradicted: step ({last.number}) fails its own certificate" in err
    assert exit_code(["analyze", HANDS_DIR / "2F-2RR.hand", "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert (data["displacement"]["status"], data["displacement"]["contradicted_at"]) == ("contradicted", last.number)
    assert data["certificate"]["membership"]["verdict"] != "holds"


def test_a_proved_set_says_its_membership_was_checked():
    a = dexgroup.analyze(dexgroup.load(HANDS_DIR / "2F-2RR.hand"))
    assert a.membership[0] == "holds" and a.status == "proved"
    assert any(line.startswith("membership: the derived set passes two-way membership") for line in a.text().splitlines())
    assert a.to_json()["certificate"]["membership"]["verdict"] == "holds"
    assert dexgroup.analyze(a.hand, certificate=False).membership is None  # no certificate, no check
