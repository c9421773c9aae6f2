"""`dexgroup import` of the classes of real models that used not to import, with small model
files made for the tests (tests/models/classes), each checked against an independent
computation: MuJoCo's own kinematics of the file at random postures within the joint limits
(tests/model_kinematics.py), never dexgroup's reading of it.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from dexgroup.api import analyze
from dexgroup.errors import DexgroupError
from dexgroup.models.importer import Options, import_model
from model_kinematics import generic_dim

CLASSES = Path(__file__).parent / "models" / "classes"
MODELS = Path(__file__).parent / "models"


def plain(text: str) -> str:
    """The model without the lines that name a plugin, mesh, texture, material or height field:
    what MuJoCo itself loads, for the reference computation."""
    drop = re.compile(r"<(/?extension|/?plugin|instance|config|texture|material|mesh|hfield)\b|\b(mesh|hfield)=")
    return "\n".join(line for line in text.splitlines() if not drop.search(line))


def contact_points(imp) -> dict[str, np.ndarray]:
    """Each finger's tip body and its contact point in the tip's frame, as the .hand file records it."""
    out = {}
    for f in imp.report["fingers"]:
        m = re.search(rf"contact {f['contact']} .*\(([-0-9.e, ]+)\)", imp.text)
        out[f["tip"]] = np.array([float(v) for v in m[1].split(",")])
    return out


# -- (a) what a model may carry that the kinematics do not need -----------------------------


def test_plugins_and_missing_assets_are_stripped_with_a_note():
    path = CLASSES / "plugin_hand.xml"
    imp = import_model(path)
    notes = " ".join(imp.report["notes"])
    assert "plugins stripped (acme.servo_pid)" in notes and "# note: plugins stripped" in imp.text
    assert "1 mesh, 1 height field, 1 texture" in notes  # the material naming the texture stays, without it
    # the object's motions at the model's own geometry, by MuJoCo's kinematics of the file itself
    joints = ["a_prox", "a_dist", "b_prox", "b_dist", "c_spread", "c_flex"]
    expected = generic_dim(plain(path.read_text()), contact_points(imp), joints)
    a = analyze(imp.hand)
    assert a.dim == expected == a.certificate.finite_dim == 3


def test_plugin_lines_keep_their_line_numbers(tmp_path):
    # MuJoCo's errors point at the file's own lines after the plugins are blanked out
    text = (CLASSES / "plugin_hand.xml").read_text().replace('<motor name="c_flex_motor" joint="c_flex"/>',
                                                            '<motor name="c_flex_motor" joint="no_such_joint"/>')
    p = tmp_path / "bad.xml"
    p.write_text(text)
    with pytest.raises(DexgroupError) as exc:
        import_model(p)
    assert exc.value.label == "bad-model" and "no_such_joint" in text.splitlines()[exc.value.span.line - 1]


def test_an_include_names_the_file_to_import_instead(tmp_path):
    (tmp_path / "scene.xml").write_text('<mujoco model="scene">\n  <include file="right_hand.xml"/>\n'
                                        '  <worldbody/>\n</mujoco>\n')
    with pytest.raises(DexgroupError) as exc:
        import_model(tmp_path / "scene.xml")
    e = exc.value
    assert e.label == "include" and e.span.line == 2
    assert "import the model file itself instead" in e.message and str(tmp_path / "right_hand.xml") in e.message


def test_a_wrong_tip_lists_the_candidate_leaf_bodies():
    with pytest.raises(DexgroupError) as exc:
        import_model(CLASSES / "plugin_hand.xml", Options(tips=[("tip_a", None)]))
    assert "the candidate fingertips" in exc.value.message
    assert "a_tip, b_tip, c_tip" in exc.value.message
    with pytest.raises(DexgroupError) as exc:  # a body that is not below the palm chosen
        import_model(CLASSES / "plugin_hand.xml", Options(palm="a1", tips=[("b_tip", None)]))
    assert exc.value.label == "bad-tip" and "a_tip" in exc.value.message
