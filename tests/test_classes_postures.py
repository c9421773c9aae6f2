"""The model classes that import once their look is stripped (an actuator plugin; materials that
name missing textures), read by `check`, `analyze` and `schemes` from the model file itself at
random postures within the joint limits, against an independent computation: MuJoCo's own
kinematics of the file with those lines dropped (tests/model_kinematics.py), never dexgroup's
reading of it.

- `check`: the structural mobility of eq. (2) from MuJoCo's own counts (its degrees of freedom
  and the fingertips, three rotations each for a point contact with friction).
- `analyze --posture random:S`: the object's dimension at the model's own geometry in that
  posture (`certificate.model`), and generically (the greatest over random postures).
- `schemes --minimal --posture random:S`: the fewest locked joints that leave the object no
  first-order motion at random postures, which of them, and how many of them at the posture.
"""

from __future__ import annotations

import json
import re
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

from dexgroup.cli import main
from model_kinematics import generic_dim, load, object_dim, random_posture
from test_import_classes import plain

CLASSES = Path(__file__).parent / "models" / "classes"
# each class's model, and its fingertips' contact points in their tip bodies' frames (the file's)
MODELS = {
    "plugin_hand.xml": {"a_tip": (0.008, 0, 0.012), "b_tip": (0.008, 0, 0.012), "c_tip": (-0.008, 0, 0.012)},
    "textures_hand.xml": {"a_tip": (0.006, 0, 0.003), "b_tip": (0.006, 0, 0.002), "c_tip": (0.006, 0, 0.002)},
}


def _json(capsys, *args) -> dict:
    main([*args, "--format", "json"])
    return json.loads(capsys.readouterr().out)


def _reference(name: str):
    # the file without its look: the lines naming a plugin, mesh, texture, material or height
    # field, and the geoms' material attributes
    text = re.sub(r'\smaterial="[^"]*"', "", plain((CLASSES / name).read_text()))
    _, m = load(text)
    joints = [m.joint(j).name for j in range(m.njnt)]
    return text, m, joints, {b: np.array(p) for b, p in MODELS[name].items()}


@pytest.mark.parametrize("name", MODELS)
def test_check_counts_as_mujoco(capsys, name):
    _, m, joints, tips = _reference(name)
    mob = _json(capsys, "check", str(CLASSES / name))["mobility"]
    F, loops = m.nv + 3 * len(tips), len(tips) - 1  # joints' freedoms and the contacts' three rotations
    assert (mob["F"], mob["loops"], mob["M"]) == (F, loops, F - 6 * loops)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("name", MODELS)
def test_analyze_and_schemes_at_a_random_posture_as_mujoco(capsys, name, seed):
    text, m, joints, tips = _reference(name)
    model = str(CLASSES / name)
    a = _json(capsys, "analyze", model, "--posture", f"random:{seed}")
    at = a["certificate"]["model"]
    q = at["posture"]["values"]
    lo, hi = (np.array([m.jnt_range[m.joint(j).id][k] for j in q]) for k in (0, 1))
    assert set(q) == set(joints) and np.all((lo <= list(q.values())) & (list(q.values()) <= hi))
    assert at["tangent_dim"] == at["finite_dim"] == object_dim(text, tips, q)
    assert a["displacement"]["dim"] == a["certificate"]["finite_dim"] == generic_dim(text, tips, joints)

    s = _json(capsys, "schemes", model, "--posture", f"random:{seed}", "--minimal")
    fewest = s["schemes"]["minimal"]
    rng = np.random.default_rng(seed)
    postures = [random_posture(m, rng, joints) for _ in range(2)]

    def rigid(subset, at) -> bool:
        return all(object_dim(text, tips, p, held=[{j: 1.0} for j in subset]) == 0 for p in at)

    k = fewest["size"]
    assert not any(rigid(c, postures) for c in combinations(joints, k - 1))  # none of fewer
    expected = {frozenset(c) for c in combinations(joints, k) if rigid(c, postures)}
    got = {frozenset(axis.split(":")[0] for axis in c["example"]) for c in fewest["classes"]}
    assert got == expected and fewest["controlling"] == len(expected) == len(fewest["classes"])
    assert s["model"]["rigid"] == sum(rigid(c, [q]) for c in combinations(joints, k))  # at the posture
