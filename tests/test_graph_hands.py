"""Hands beyond serial fingers from the palm: named bodies, a joint several fingers share, closed
loops inside a finger. What the language reads, the graph it makes, and its errors."""

from __future__ import annotations

from pathlib import Path

import pytest

import dexgroup
from dexgroup.hand.bodies import bodies, links
from dexgroup.hand.mobility import mobility
from test_new_user import run

GRAPHS = Path(__file__).parent / "models" / "graphs"


def hand(name: str) -> dexgroup.Hand:
    return dexgroup.load(GRAPHS / f"{name}.hand")


def test_a_shared_spread_joint_is_one_edge_that_both_fingers_start_from():
    h = hand("spread")
    assert [b.name for b in h.bodies] == ["base"] and [f.base for f in h.fingers] == ["base", "base"]
    (s,) = h.joints
    assert (s.point, s.source, s.target) == ("S", "palm", "base")
    ends = [(x.source, x.target) for x in links(h)]
    assert ends == [("base", "1.1"), ("1.1", "1.2"), ("1.2", "object"), ("base", "2.1"), ("2.1", "2.2"),
                    ("2.2", "object"), ("palm", "base")]
    assert [a.name for a in h.axes()] == ["A1:u1", "B1:v1", "A2:u2", "B2:v2", "S:z"]  # the shared joint: one axis
    m = mobility(h)  # palm, base, four links, object; seven joints and contacts; one loop
    assert (m.L, m.J, m.F, m.loops) == (7, 7, 11, 1)


@pytest.mark.parametrize("name, loops, F", [("four-bar", 2, 12), ("five-bar", 2, 13)])
def test_a_loop_inside_a_finger_adds_to_the_graph_s_cycle_rank(name, loops, F):
    h = hand(name)
    m = mobility(h)
    assert m.loops == loops == m.J - m.L + 1 and m.F == F
    assert "coupler" in bodies(h) and h.fingers[0].joints[-1].target == "coupler"
    # the coupler is joined by the finger's B, the loop's last joint, and the contact
    assert sum("coupler" in (x.source, x.target) for x in links(h)) == 3


def test_a_serial_hand_has_no_bodies_and_its_graph_is_as_before():
    h = dexgroup.load("2F-2RR")
    assert h.serial and h.bodies == () and h.joints == ()
    assert bodies(h) == ["palm", "1.1", "1.2", "2.1", "2.2", "object"]


def _error(text: str) -> dexgroup.DexgroupError:
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.loads(text, "t.hand")
    return info.value


FOUR_BAR = (GRAPHS / "four-bar.hand").read_text(encoding="utf-8")


def test_a_joint_naming_an_unknown_body_is_located_with_a_caret_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.hand"
    bad.write_text(FOUR_BAR.replace("from rocker to coupler", "from rokcer to coupler"), encoding="utf-8")
    code, out, err = run(capsys, "check", bad)
    assert code == 2 and out == ""
    line = next(i for i, x in enumerate(bad.read_text().splitlines(), 1) if "rokcer" in x)
    column = bad.read_text().splitlines()[line - 1].index("rokcer") + 1
    assert err.startswith(f"{bad}:{line}:{column}: error[unknown-body]: joint E comes from 'rokcer', which is no body"
                          " of the hand; did you mean 'rocker'?")
    shown = err.splitlines()
    assert shown[1].endswith("revolute E along u from rokcer to coupler")
    assert shown[2].index("^") == shown[1].index("rokcer") and shown[2].count("^") == len("rokcer")
    assert "Traceback" not in err


@pytest.mark.parametrize("old, new, label, at", [
    ("revolute B along u to coupler", "revolute B along u to copuler", "unknown-body", "copuler"),
    ("finger 2 {", "finger 2 from base {", "unknown-body", "base"),
    ("body coupler rocker", "body coupler rocker coupler", "duplicate-body", "coupler"),
    ("body coupler rocker", "body coupler rocker palm", "reserved-body", "palm"),
    ("body coupler rocker", "body coupler rocker spare", "dead-end-body", "spare"),
    ("from rocker to coupler", "from rocker to object", "object-body", "object"),
    ("from rocker to coupler", "from rocker to rocker", "self-joint", "rocker"),
])
def test_errors_in_a_hand_s_bodies_are_located(old, new, label, at):
    text = FOUR_BAR.replace(old, new, 1)
    err = _error(text)
    assert err.label == label
    line = text.splitlines()[err.span.line - 1]
    assert line[err.span.column - 1 : err.span.end_column - 1] == at


def test_a_body_the_palm_does_not_reach_is_refused():
    text = FOUR_BAR.replace("body coupler rocker", "body coupler rocker p q").replace(
        "    revolute E along u", "    revolute P1 along u from p to q\n    revolute P2 along u from q to p\n"
                                 "    revolute E along u")
    err = _error(text)
    assert err.label == "floating-body" and "p" in err.message


def test_what_works_finger_by_finger_says_it_cannot_read_a_graph_hand(capsys):
    code, _, err = run(capsys, "schemes", GRAPHS / "spread.hand")
    assert code == 2 and "error[not-serial]" in err
