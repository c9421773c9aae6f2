"""`dexgroup repair`: the single edits of a hand, the screen and the verification, and the
repairs of the catalog's 2F-2RR, whose actuators leave the spin about the line through its two
contacts, R(C1, line(C1,C2)), uncontrolled (two point contacts with friction hold the object
like an axle). Expected repairs come from reasoning the certificate confirms: a contact that
also resists that spin (a soft finger, a line or a plane with friction) removes it."""

from __future__ import annotations

import json

import pytest

import dexgroup
from dexgroup.cli import main
from dexgroup.design.hands import canonical_hash, hand_text
from dexgroup.design.repair import _resolved, edits, repair, screen, verify

# 3F-3RR-planar with two of its six joints actuated: G(z) has three dimensions, one escapes.
UNDER = dexgroup.loads(hand_text(dexgroup.load("3F-3RR-planar").model_copy({"actuations": ()}))
                       .replace("\n}", "\n    actuate A1 A2\n}"))


def test_the_edits_are_those_a_designer_makes():
    said = [what for what, _ in edits(UNDER)]
    for kind in ("point-with-friction → soft-finger", "revolute B1 removed", "revolute A1 → prismatic",
                 "helical E1 along z added before A1", "`parallel", "dropped", "`perpendicular",
                 "`actuate A1 A2`: B1 added", "`actuate A1 A2`: A1 → B3"):
        assert any(kind in s for s in said), kind
    assert len(said) == len(set(said))


def test_a_retyped_joint_keeps_its_actuator_on_its_new_axis():
    [hand] = [h for w, h in edits(UNDER) if w.endswith("revolute A1 → cylindrical")]
    text = hand_text(hand)
    # A1 has two axes now: its rotation is written by its full name, A2 by its point
    assert "cylindrical A1 along u1" in text and "actuate A1:u1 A2\n" in text
    assert dexgroup.loads(text).actuations[0].axes[0].text == "A1:u1"


@pytest.mark.slow
def test_a_third_actuator_passes_the_screen_and_a_moved_one_does_not_and_the_analysis_confirms_it():
    line = [(w, hand_text(h)) for w, h in edits(UNDER) if w.startswith("`actuate A1 A2`")]
    added = [(w, t) for w, t in line if w.endswith("added")]
    moved = [(w, t) for w, t in line if "→" in w]
    # three planar motions, generic fingers: any three driven axes hold them, two never do
    assert len(added) == 4 and screen([t for _, t in added], None) == [True] * 4
    assert len(moved) == 8 and screen([t for _, t in moved], None) == [False] * 8
    check = verify(added[0][1], None)
    assert check["repaired"] and check["actuations"][0]["dim"] == 0


def test_a_repaired_hand_names_its_axes_as_a_designer_writes_them():
    hand = dexgroup.load("2F-2RR")
    text = hand_text(dict(edits(hand))["finger 1: contact C1 point-with-friction → soft-finger"])
    assert "actuate A1 B1 A2 B2\n" in text
    assert _resolved(dexgroup.loads(text)) == _resolved(hand) == [["A1:u1", "B1:v1", "A2:u2", "B2:v2"]]


def test_finger_order_and_names_make_no_other_repair():
    ones = [h for w, h in edits(dexgroup.load("2F-2RR")) if w.endswith("→ soft-finger")]
    assert len(ones) == 2 and len({canonical_hash(h) for h in ones}) == 1


def test_a_hand_without_actuate_line_has_nothing_to_repair(tmp_path, capsys):
    path = tmp_path / "bare.hand"
    path.write_text(hand_text(UNDER.model_copy({"actuations": ()})))
    with pytest.raises(SystemExit) as exit:
        main(["repair", str(path)])
    assert exit.value.code == 2 and "no actuate line" in capsys.readouterr().err


@pytest.mark.slow
def test_repair_2F_2RR_gives_repairs_each_of_which_leaves_nothing_uncontrolled(capsys):
    main(["repair", "catalogs/hands/2F-2RR.hand", "--format", "json"])
    data = json.loads(capsys.readouterr().out)
    assert data["before"]["actuations"][0]["dim"] == 1 and data["edits"] == 1
    assert len(data["repairs"]) >= 3 and all(set(r) >= {"edit", "hand"} for r in data["repairs"])
    assert any("soft-finger" in r["edit"] for r in data["repairs"])
    for r in data["repairs"]:
        a = dexgroup.analyze(dexgroup.loads(r["hand"]), suggest=False)
        assert a.ok and a.actuation and all(x.dim == 0 and x.ok for x in a.actuation), r["edit"]
    assert len({canonical_hash(dexgroup.loads(r["hand"])) for r in data["repairs"]}) == len(data["repairs"])


@pytest.mark.slow
def test_a_hand_that_needs_no_repair_gets_none():
    result = repair(dexgroup.load("3F-3RR-planar"))
    assert result.before["repaired"] and result.repairs == [] and result.tried == 0
