"""`dexgroup design`: the space of fingers, the canonical form of designs, the first-order
pruning, and the search itself, in this process and on a real Dask cluster.

Expected designs come from reasoning the certificate confirms: three planar 2R fingers with
friction give G(z) (the catalog's 3F-3RR-planar, whose analysis proves it and whose fewest
actuators `schemes --minimal` finds); a finger whose tangent space at the grasp misses a
direction of G(z)'s algebra cannot contain G(z)."""

from __future__ import annotations

import json

import pytest

import dexgroup
from dexgroup.actuation.schemes import minimal
from dexgroup.certificate.certify import certify
from dexgroup.cli import main
from dexgroup.design import first_order as fo
from dexgroup.design.hands import canonical, canonical_hash, hand_text
from dexgroup.design.search import Problem, design
from dexgroup.design.space import DesignSpec, FingerSpec, Vocabulary
from dexgroup.design.work import target_algebra
from dexgroup.errors import DexgroupError

PLANAR = "R(z) R(z) point-with-friction"
SMALL = Vocabulary(kinds=("R",), contacts=("point-with-friction",), max_joints=2)


def test_every_finger_of_the_vocabulary_is_a_valid_hand_and_reads_back_from_its_text():
    fingers = list(Vocabulary(max_joints=1).fingers())[::4]
    fingers += [f for f in Vocabulary(max_joints=2).fingers() if f.joint_count == 2][::401]
    assert len({f.text for f in fingers}) == len(fingers) > 100
    for f in fingers:
        assert FingerSpec.parse(f.text) == f
        hand = dexgroup.loads(hand_text(DesignSpec.of([f]).hand()))
        assert len(hand.fingers[0].joints) == f.joint_count


def renamed(hand):
    """The hand with every name of a point, direction or pitch changed, and its fingers reversed."""
    text = hand_text(hand.model_copy({"fingers": tuple(reversed(hand.fingers))}),
                     rename=lambda n: n if n in "xyz" else f"q{n}")
    return dexgroup.loads(text)


@pytest.mark.parametrize("name", ["2F-2RR", "3F-2UR1RR", "4F-4RRR-level", "2F-2P-gripper", "5F-21axes"])
def test_the_canonical_form_ignores_finger_order_and_names(name):
    hand = dexgroup.load(name)
    assert canonical(renamed(hand)) == canonical(hand)
    assert canonical_hash(dexgroup.loads(hand_text(hand))) == canonical_hash(hand)


def test_the_canonical_form_reads_relations_as_the_knowledge_base_does():
    stated = dexgroup.load("3F-3RR-planar").model_copy({"actuations": ()})  # along u1 …, parallel z u1 v1 …
    design = DesignSpec.parse(" / ".join([PLANAR] * 3))  # along z
    assert design.hash == canonical_hash(stated)
    fewer = stated.model_copy({"relations": ()})  # generic axes: another design
    assert canonical_hash(fewer) != canonical_hash(stated)


@pytest.mark.parametrize("text, contains", [
    (PLANAR, True),  # R(A, z)·R(B, z)·S(C) ⊇ R(A, z)·R(B, z)·R(C, z) = G(z)
    ("R(a) R(b) point-with-friction", False),  # five generic twists: no room for all of G(z)'s three
    ("planar-without-friction(normal=z)", True),  # the contact is G(z)
    ("P(a) point-with-friction; a perp z", False),  # one translation in the plane: the other is missing
])
def test_a_finger_is_kept_only_where_its_tangent_space_contains_the_target_and_the_certificate_agrees(text, contains):
    spaces = fo.spaces(text, 1)
    assert fo.contains(spaces, target_algebra("G(z)")) is contains
    hand = DesignSpec.parse(text).hand()  # one finger: the object's set is the finger's
    assert spaces.codim == 6 - certify(hand).tangent_dim


@pytest.mark.slow
def test_the_search_rediscovers_the_planar_three_finger_hand():
    result = design(Problem("G(z)", (3, 3), SMALL, limit=3))
    best = result.designs[0]
    catalog = dexgroup.load("3F-3RR-planar")
    assert best.hash == canonical_hash(catalog.model_copy({"actuations": ()}))
    assert best.actuators == minimal(catalog).size == 3
    assert best.check["status"] == "proved" and best.check["set"] == "{G(z)}" and best.check["certificate"] == 3
    assert best.check["escapes"]["dim"] == 0
    assert result.exhausted and result.stats.pruned > 0 and result.stats.fingers_pruned > 0


@pytest.mark.slow
def test_every_axis_of_a_design_can_be_actuated_by_name_even_two_prismatic_joints_along_z():
    spec = DesignSpec.parse("P(z) S point-with-friction / P(z) S point-with-friction / R(z) R(z) point-with-friction")
    every = tuple(a.name for a in spec.hand().axes())
    hand = dexgroup.loads(hand_text(spec.hand(actuate=every)))
    assert len(set(every)) == len(every) and len(hand.actuations[0].axes) == len(every)
    assert "prismatic A1 along z" in hand_text(hand) and "revolute A3 along z" in hand_text(hand)
    # alone along z, it keeps no point
    assert "prismatic along z" in hand_text(DesignSpec.parse(" / ".join([PLANAR, "P(z) S point-with-friction"])).hand())


def test_at_equal_cost_a_design_whose_control_is_proved_ranks_before_one_only_certified():
    from dexgroup.design.search import Design

    spec = DesignSpec.parse(" / ".join([PLANAR] * 3))
    checks = [{"escapes": {"status": s, "dim": 0, "ok": True}} for s in ("certified", "proved", "identified")]
    designs = [Design(spec, 3, ("A1", "A2", "A3"), order, check) for order, check in enumerate(checks, 1)]
    assert [d.order for d in sorted(designs, key=lambda d: d.key)] == [2, 1, 3]
    # not certified yet: it may still be proved, so it is not ranked after what is
    assert Design(spec, 3, (), 9).key < designs[0].key


def test_a_design_no_actuation_controls_is_listed_only_when_asked():
    pads = Vocabulary(kinds=("R",), contacts=("planar-without-friction",), max_joints=0)
    assert design(Problem("G(z)", (3, 3), pads)).designs == []
    result = design(Problem("G(z)", (3, 3), pads, uncontrollable=True))
    [puck] = result.designs  # three frictionless pads under a puck: G(z) with no joint at all
    assert puck.actuators is None and puck.joints == 0
    assert puck.check["status"] == "proved" and puck.check["set"] == "{G(z)}"


@pytest.mark.slow
def test_design_writes_each_design_as_a_hand_that_analyses_to_the_target(tmp_path, capsys):
    out = tmp_path / "designs"
    main(["design", "--target", "G(z)", "--joints", "R", "--contacts", "point-with-friction", "--limit", "1",
          "-o", str(out), "--format", "json"])
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"designs", "stats"} and set(data["stats"]) >= {"candidates", "pruned", "seconds", "per_second"}
    [d] = data["designs"]
    assert set(d) >= {"hand", "joints", "actuators", "set", "status"} and d["status"] == "proved"
    [path] = out.iterdir()
    analysis = dexgroup.analyze(dexgroup.load(path))
    assert analysis.status == "proved" and str(analysis.result) == "{G(z)}" and analysis.ok
    assert all(x.dim == 0 for x in analysis.actuation)  # its actuate line leaves nothing uncontrolled
    assert "# displacement set of the object: {G(z)} (dim 3; proved" in path.read_text()


@pytest.mark.parametrize("target", ["G(u1)", "R(C1, z)", "{G(z)} ∩ {T(x)}"])
def test_a_target_names_the_palm_only(target):
    with pytest.raises(DexgroupError, match="palm's directions"):
        design(Problem(target, (3, 3), SMALL))


@pytest.mark.slow
def test_the_whole_vocabulary_gives_g_z_hands_of_at_most_six_joints_each_proved(tmp_path):
    """The issue's problem, `design --target 'G(z)' --fingers 3 --max-joints 2` (22,068 fingers):
    designs cheapest first, the cheapest of at most 6 joints (three planar 2R fingers are 6), each
    written .hand analysing to {G(z)}, proved, the certificate agreeing, nothing left uncontrolled."""
    result = design(Problem("G(z)", (3, 3), Vocabulary(max_joints=2), limit=3))
    assert len(result.designs) == 3 and result.designs[0].joints <= 6
    assert [d.key for d in result.designs] == sorted(d.key for d in result.designs)
    for d in result.designs:
        a = dexgroup.analyze(dexgroup.loads(d.check["hand"]), suggest=False)
        assert a.status == "proved" and str(a.result) == "{G(z)}" and a.ok
        assert a.certificate.finite_dim == 3 and [x.dim for x in a.actuation] == [0]
