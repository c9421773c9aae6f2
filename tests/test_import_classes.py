"""`dexgroup import` of the classes of real models that used not to import, with small model
files made for the tests (tests/models/classes), each checked against an independent
computation: MuJoCo's own kinematics of the file at random postures within the joint limits
(tests/model_kinematics.py), never dexgroup's reading of it.
"""

from __future__ import annotations

import json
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


# -- (c) the model's actuators are the hand's actuation -------------------------------------

ALLEGRO_JOINTS = [f"{f}_{k}" for f in ("index", "middle", "ring") for k in ("abd", "1", "2", "3")] + \
    [f"thumb_{k}" for k in ("rot", "abd", "1", "2")]


def test_sixteen_joint_actuators_are_one_actuate_line_of_sixteen_axes(tmp_path):
    text = (MODELS / "allegro_like.xml").read_text()
    joints = re.findall(r'<joint name="([^"]+)"', text)
    assert len(joints) == 16
    motors = "".join(f'<position name="m_{j}" joint="{j}" kp="1"/>' for j in joints)
    p = tmp_path / "allegro_actuated.xml"
    p.write_text(text.replace("</mujoco>", f"<actuator>{motors}</actuator>\n</mujoco>"))
    imp = import_model(p)
    (act,) = imp.hand.actuations
    assert act.name == "model" and len(act.axes) == 16 and not act.combined
    # a one-axis joint is named by its joint alone, a universal joint's axes by theirs
    line = next(x for x in imp.text.splitlines() if x.strip().startswith("actuate"))
    assert line.split("#")[0].split()[2:] == [j.replace(".", "_") for j in joints]
    assert "universal index_abd_1 along index_abd, index_1" in imp.text
    a = analyze(imp.hand, actuate=["index_1", "index_2"])  # the merged joint's second name is an alias
    assert a.actuated == ("index_2:u_index_2", "index_abd_1:index_1")
    # fully actuated, the model's actuators control the object: MuJoCo's Jacobians agree
    x = analyze(imp.hand).actuation[0]
    tips = contact_points(imp)
    assert x.dim == 0 == generic_dim(text, tips, joints, held=[{j: 1.0} for j in joints])


def test_a_tendon_actuator_is_one_actuator_driving_its_joints(tmp_path):
    # tendon_2f.xml without its equality: the tendon a_flex (a_prox + a_dist) is pulled, not held
    text = (MODELS / "tendon_2f.xml").read_text().replace('<equality><tendon tendon1="a_flex"/></equality>', "")
    text = text.replace("</actuator>", '<motor name="b_motor" joint="b_prox"/></actuator>')
    p = tmp_path / "pulled.xml"
    p.write_text(text)
    imp = import_model(p)
    (act,) = imp.hand.actuations
    assert [c.text for c in act.combined] == ["(1 * a_prox:u_a_prox + 1 * a_dist:u_a_dist)"] and len(act.axes) == 2
    assert "    actuate model: b_prox (1 * a_prox + 1 * a_dist)" in imp.text or \
        "    actuate model: (1 * a_prox + 1 * a_dist) b_prox" in imp.text
    assert imp.report["actuators"][0]["kind"] == "tendon" and imp.hand.couplings == ()
    x = analyze(imp.hand).actuation[0]
    # held still, the tendon holds a_prox + a_dist; b_dist is free: by MuJoCo's Jacobians of the file
    expected = generic_dim(plain(text), contact_points(imp), ["a_prox", "a_dist", "b_prox", "b_dist"],
                           held=[{"a_prox": 1.0, "a_dist": 1.0}, {"b_prox": 1.0}])
    assert x.analysis.certificate.finite_dim == expected == 2
    assert "uncontrolled" in analyze(imp.hand).text()


# -- (b) contacts where fingertips are -------------------------------------------------------


def _off_axes(text: str, tip: str, point, joints: list[str], samples: int = 5) -> float:
    """The least distance of the contact point from the joints' axes at random postures, by
    MuJoCo's own forward kinematics of the file."""
    import mujoco

    from model_kinematics import load, random_posture

    _, m = load(text)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(1)
    least = np.inf
    for _ in range(samples):
        for n, v in random_posture(m, rng, joints).items():
            d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]] = v
        mujoco.mj_kinematics(m, d)
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, tip)
        c = d.xpos[b] + d.xmat[b].reshape(3, 3) @ point
        for n in joints:
            j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
            least = min(least, float(np.linalg.norm(np.cross(c - d.xanchor[j], d.xaxis[j]))))
    return least


def test_a_fingertip_geom_keeps_the_contact_off_the_joint_axes():
    path = CLASSES / "bare_tips.xml"
    imp = import_model(path)
    points = contact_points(imp)
    # a_tip's mesh geom sits at its origin, on a_dist's axis: the pad geom is taken instead
    assert "geom 'a_pad' of a_tip: (0.006, 0, 0.02)" in imp.text
    assert _off_axes(plain(path.read_text()), "a_tip", points["a_tip"], ["a_prox", "a_mid", "a_dist"]) > 5e-3
    assert not any("C_a_tip" in w for w in imp.warnings)
    # the plugin hand's fingertip meshes keep their positions (files missing), off every axis
    plugin = import_model(CLASSES / "plugin_hand.xml")
    assert all("mesh geom" in f["contact_point"] for f in plugin.report["fingers"]) and not plugin.warnings


def test_a_tip_without_geoms_is_warned_about_by_every_later_command(tmp_path, capsys):
    from dexgroup.cli import main

    imp = import_model(CLASSES / "bare_tips.xml")
    assert any("C_b_tip" in w and "lies on the axis u_b_dist" in w for w in imp.warnings)
    assert _off_axes(plain((CLASSES / "bare_tips.xml").read_text()), "b_tip", np.zeros(3), ["b_dist"]) < 1e-9
    assert "parallel line(b_dist, C_b_tip) u_b_mid" in imp.text  # the degenerate contact is data in the file
    out = tmp_path / "bare.hand"
    out.write_text(imp.text)
    said = "contact C_b_tip of finger b_tip lies on the axis u_b_dist of its own joint b_dist"

    def run(*args):
        try:
            main([*args])
        except SystemExit as exc:
            assert not exc.code, args
        return capsys.readouterr().out

    for args in (["analyze", str(out)], ["analyze", str(out), "--format", "markdown"], ["check", str(out)],
                 ["schemes", str(out), "--limit", "1"], ["schemes", str(out), "--minimal"], ["verify", str(out)],
                 ["graph", str(out)], ["graph", str(out), "--format", "text"], ["graph", str(out), "--stages"],
                 ["draw", str(out), "-o", str(tmp_path / "d.svg"), "--force"]):
        assert said in run(*args).replace("\\_", "_"), args  # (markdown escapes the names' _)
    assert run("graph", str(out)).split("\n")[1].startswith(f"// warning: {said}")  # a DOT comment, after line 1
    for args in (["analyze", str(out), "--format", "json"], ["check", str(out), "--format", "json"],
                 ["schemes", str(out), "--format", "json"], ["schemes", str(out), "--minimal", "--format", "json"],
                 ["verify", str(out), "--format", "json"], ["graph", str(out), "--format", "json"],
                 ["graph", str(out), "--stages", "--format", "json"],
                 ["draw", str(out), "-o", str(tmp_path / "d.svg"), "--force", "--format", "json"]):
        assert [w for w in json.loads(run(*args))["warnings"] if said in w], args
    main(["graph", str(out), "-o", str(tmp_path / "g.dot")])
    assert f"// warning: {said}" in (tmp_path / "g.dot").read_text()


def test_urdf_transmissions_are_the_hand_s_actuators(tmp_path):
    text = (MODELS / "mimic_2f.urdf").read_text()
    trans = ('<transmission name="t_a"><type>transmission_interface/SimpleTransmission</type>'
             '<joint name="a_prox"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>'
             '<actuator name="m_a"><mechanicalReduction>50</mechanicalReduction></actuator></transmission>\n'
             '<transmission name="diff"><joint name="b_prox"/><joint name="b_dist"/></transmission>\n')
    p = tmp_path / "t.urdf"
    p.write_text(text.replace("</robot>", trans + "</robot>"))
    imp = import_model(p)
    (act,) = imp.hand.actuations
    assert [r.text for r in act.axes] == ["a_prox"] and imp.report["actuators"][0]["source"] == "transmission"
    assert any("transmission diff over b_prox, b_dist" in n for n in imp.report["notes"])
