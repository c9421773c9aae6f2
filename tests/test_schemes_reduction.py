"""Step 5 at scale derives what escapes a class of schemes by the engine's own parallel
reduction (`Engine.reduce`), so that `schemes` and `analyze --actuate` give the same answer
for every scheme: the same canonical order of the pairs, the rules of three parts or more,
the same presentation, and a user's rules (`--rules`) in both."""

from __future__ import annotations

import json

import pytest

import dexgroup
from dexgroup.actuation.schemes import survey
from dexgroup.cli import main
from dexgroup.rulebook.files import load_rules, parse_rules
from support import HANDS_DIR

PLANAR = HANDS_DIR / "3F-3RR-planar.hand"

# What the learner proposes for 3F-3RR-planar with A1, B1 actuated (`--suggest-rules`), as a
# user would keep it in a file: the planar gliding and a rotation about the line of the other
# two contacts, met with the first contact's sphere, leave the rotation about that contact.
USER_RULE = '''rule mine-gr-s "a planar gliding's rotation about a contact line, met with a third contact's sphere" {
    family intersection
    match  G(d1) · R(N1, line(N1, N2)) ∩ S(N3)
    gives  R(N3, d1)
    when   general(N1, N2, N3, d1)
    cite   "a test's own rule, property-checked"
}
'''


def _cli(capsys, *args) -> dict:
    try:
        main([str(a) for a in args])
    except SystemExit as exc:
        assert not exc.code, capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


def _agree(hand, size: int, rules=None) -> list[tuple]:
    """Each class of the survey beside `analyze --actuate` of its example: (example, the
    survey's term and status, the analysis's)."""
    out = []
    for c in survey(hand, size, rules).classes:
        a = dexgroup.analyze(hand, actuate=list(c.example()), rules=rules, certificate=False)
        out.append((c.example(), (str(c.outcome.term), c.outcome.status), (str(a.result), a.derivation.status)))
    return out


def test_a_user_rule_gives_the_same_answer_in_analyze_actuate_and_schemes(tmp_path, capsys):
    mine = tmp_path / "mine.rules"
    mine.write_text(USER_RULE, encoding="utf-8")
    a = _cli(capsys, "analyze", PLANAR, "--actuate", "A1,B1", "--rules", mine, "--no-certificate", "--format", "json")
    derived = {k: a["displacement"][k] for k in ("expression", "dim", "status")}
    assert derived == {"expression": "{R(C1, z)}", "dim": 1, "status": "proved"}
    s = _cli(capsys, "schemes", PLANAR, "--size", "2", "--rules", mine, "--format", "json")
    (cls,) = [c for c in s["schemes"]["failing"] if c["example"] == ["A1:u1", "B1:v1"]]
    assert cls["uncontrollable"] == derived
    # without the user's rule neither reduces it
    shipped = _cli(capsys, "schemes", PLANAR, "--size", "2", "--format", "json")
    (cls,) = [c for c in shipped["schemes"]["failing"] if c["example"] == ["A1:u1", "B1:v1"]]
    assert cls["uncontrollable"]["status"] == "unresolved"


def test_every_class_agrees_with_analyze_actuate_with_a_user_rule():
    rules = load_rules() + tuple(parse_rules(USER_RULE, "<test>"))
    rows = _agree(dexgroup.load(PLANAR), 2, rules)
    assert [r for r in rows if r[1] != r[2]] == []
    assert sum(r[1][1] == "proved" for r in rows) == 3  # the three fingers' pairs A·B, by the rule


@pytest.mark.parametrize("name, size", [("3F-3RR-planar", 2), ("3F-2UR1RR", 0), ("3F-3RRR-dclaw", 1)])
def test_every_class_agrees_with_analyze_actuate(name, size):
    """With the shipped rules: the pairs in the engine's canonical order (3F-3RR-planar), and the
    result's presentation (S2 for a sphere whose centre a G's rotations keep, 3F-2UR1RR, dclaw)."""
    rows = _agree(dexgroup.load(HANDS_DIR / f"{name}.hand"), size)
    assert rows and [r for r in rows if r[1] != r[2]] == []
