"""The fewest of a model's own actuators that control the object (`schemes --minimal --among
model`), a tendon actuator over two joints counted as one, against an independent computation:
MuJoCo's own kinematics of the file (tests/model_kinematics.py) at random postures within the
joint limits, where holding an actuator still holds its joints' combination (a · q̇ = 0).

tests/models/tendon_3f.xml has Shadow's actuators: per finger a spread, a proximal flexion and a
tendon over the two distal joints (9 actuators on 11 joints). Holding fewer than 6 cannot
control the object's 6 dimensions; holding more only removes motions, so where no 6 do, no
fewer do either.
"""

from __future__ import annotations

import json
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

from dexgroup.actuation.actuators import among_units, unit_name
from dexgroup.actuation.schemes import minimal, rigid_at_model, survey
from dexgroup.models.importer import Options, import_model
from model_kinematics import load, object_dim, random_posture
from test_import_classes import contact_points, plain

MODEL = Path(__file__).parent / "models" / "tendon_3f.xml"
JOINTS = [f"{f}_j{k}" for f in ("ff", "mf") for k in (4, 3, 2, 1)] + ["th_j3", "th_j2", "th_j1"]


def _units(imp):
    """The line's actuators as the survey names them, and each one's held combination for MuJoCo
    (the report's actuators are in the line's order)."""
    (line,) = imp.hand.actuations
    names = [unit_name(u) for u in among_units(imp.hand, line)]
    held = {n: {t["joint"]: t["coefficient"] for t in a["terms"]} for n, a in zip(names, imp.report["actuators"])}
    return line, names, held


def _controlling(imp, names, held, postures, k) -> set[frozenset[str]]:
    """The k-subsets of the actuators that leave the object no motion at every posture, by MuJoCo."""
    text, tips = plain(MODEL.read_text()), contact_points(imp)
    return {frozenset(s) for s in combinations(names, k)
            if all(object_dim(text, tips, q, held=[held[n] for n in s]) == 0 for q in postures)}


@pytest.mark.slow
def test_the_fewest_of_the_model_s_own_actuators_agree_with_mujoco():
    imp = import_model(MODEL)
    line, names, held = _units(imp)
    assert line.name == "model" and len(names) == 9 and sum(n.startswith("(") for n in names) == 2
    _, m = load(plain(MODEL.read_text()))
    rng = np.random.default_rng(0)
    postures = [random_posture(m, rng, JOINTS) for _ in range(2)]
    s = minimal(imp.hand, among=line)
    assert s is not None and s.size == 7 and s.total == 36  # C(9, 7): each tendon one actuator
    assert not _controlling(imp, names, held, postures, 6)  # so none of fewer either
    got = {frozenset(x) for c in s.controlling_classes() for x in c.schemes()}
    assert got == _controlling(imp, names, held, postures, 7) and len(got) == s.controlling == 2
    # every choice of 7 axes is another question, with more answers: a tendon is not two actuators
    axes = minimal(imp.hand)
    assert axes is not None and axes.size == 7 and axes.controlling > s.controlling


@pytest.mark.parametrize("posture, counts", [("random:1", (2, 9)), ("reference", (2, 6))])
def test_at_the_model_s_posture_as_mujoco_counts(posture, counts):
    # at the reference posture (every finger straight) 3 of the 9 schemes of 8 that control the
    # object generically are degenerate
    imp = import_model(MODEL, Options(posture=posture))
    line, names, held = _units(imp)
    q = dict(imp.hand.coordinates.posture)
    assert set(q) == set(JOINTS)
    for k, n in zip((7, 8), counts):
        assert rigid_at_model(imp.hand, k, line) == len(_controlling(imp, names, held, [q], k)) == n


@pytest.mark.slow
def test_schemes_among_the_model_s_actuators_on_the_command_line(capsys):
    from dexgroup.cli import main

    main(["schemes", str(MODEL), "--minimal", "--among", "model", "--format", "json"])
    data = json.loads(capsys.readouterr().out)
    assert data["among"] == "model" and data["schemes"]["minimal"]["size"] == 7
    examples = [c["example"] for c in data["schemes"]["minimal"]["classes"]]
    assert len(examples) == 2 and all(sum(a.startswith("(1 * ") for a in e) == 1 for e in examples)
    main(["schemes", str(MODEL), "--among", "model", "--size", "7"])
    out = capsys.readouterr().out
    assert out.startswith('hand "tendon-3f": 36 schemes of 7 actuators of `actuate model:`')
    assert "summary: 2 control the object, 34 do not" in out
    main(["schemes", str(MODEL), "--among", "model", "--size", "all"])
    out = capsys.readouterr().out
    assert out.startswith('hand "tendon-3f": how many schemes of K actuators of `actuate model:` control the object,'
                          " K = 0 … 9 (M = 8)")


@pytest.mark.parametrize("args, words", [
    (["--among", "modl", "--minimal"], ["no `actuate modl:` line", "did you mean 'model'?"]),
    (["--among", "model", "--size", "10"], ["between 0 and 9"]),
])
def test_a_wrong_among_is_refused(capsys, args, words):
    from dexgroup.cli import main

    with pytest.raises(SystemExit) as info:
        main(["schemes", str(MODEL), *args])
    err = capsys.readouterr().err
    assert info.value.code == 2 and all(w in err for w in words), err
