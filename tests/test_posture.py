"""Answers at a model's own geometry in a posture (`--posture`, `certificate.model`).

The expected dimensions come from a computation written here, independently of dexgroup's
importer and certificate: the URDF's forward kinematics by hand (its joint origins, rpy and
axes, read with ElementTree), the MJCF's by MuJoCo's own `mj_kinematics`; each finger's twists
at the posture (its joints', a coupled pair as one combined twist, and the three rotations about
its contact point); the object's twists are their intersection, whose dimension is
6 − rank of the fingers' stacked annihilators.

The two models are 2F-2RR's architecture (two planar RR fingers about y, point contacts), with
finger a's joints coupled (a URDF mimic θ_d = 0.8 θ_p + 0.1; an MJCF tendon held at its length,
θ_p + θ_d constant): the object's dimension is 3 at a generic posture. With finger b's contact on
the line of its joints' points (a straight finger, b_dist = 0) the finger is singular and the
model is not generic there.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import dexgroup
import dexgroup.models.importer
from dexgroup.cli.main import main
from dexgroup.errors import DexgroupError
from support import run_json

MODELS = Path(__file__).parent / "models"
TIPS = {"mimic_2f.urdf": ["a_tip@0.001,0,0.002", "b_tip@-0.002,0,0.001"],
        "tendon_2f.xml": ["a_tip@0.004,0,0.001", "b_tip@0.003,0,-0.002"]}
COUPLED = {"mimic_2f.urdf": ("a_prox", "a_dist", 0.8), "tendon_2f.xml": ("a_prox", "a_dist", -1.0)}


# -- the independent computation ---------------------------------------------------------------


def _rot(axis, angle) -> np.ndarray:
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def _rpy(r, p, y) -> np.ndarray:
    return _rot([0, 0, 1], y) @ _rot([0, 1, 0], p) @ _rot([1, 0, 0], r)


def urdf_lines(path: Path, q: dict) -> tuple[dict, dict]:
    """Each joint's world (point, direction) and each link's world pose (R, p) at q."""
    root = ET.parse(path).getroot()
    joints = {j.get("name"): j for j in root.findall("joint")}
    by_child = {j.find("child").get("link"): j for j in joints.values()}
    poses: dict = {}

    def pose(link):
        if link in poses:
            return poses[link]
        j = by_child.get(link)
        if j is None:
            poses[link] = (np.eye(3), np.zeros(3))
            return poses[link]
        R0, p0 = pose(j.find("parent").get("link"))
        o = j.find("origin")
        xyz = [float(v) for v in (o.get("xyz", "0 0 0").split() if o is not None else [0, 0, 0])]
        rpy = [float(v) for v in (o.get("rpy", "0 0 0").split() if o is not None else [0, 0, 0])]
        R, p = R0 @ _rpy(*rpy), p0 + R0 @ np.array(xyz)
        if j.get("type") in ("revolute", "continuous"):
            axis = [float(v) for v in j.find("axis").get("xyz").split()]
            R = R @ _rot(axis, q.get(j.get("name"), 0.0))
        poses[link] = (R, p)
        return poses[link]

    lines = {}
    for name, j in joints.items():
        if j.get("type") in ("revolute", "continuous"):
            R, p = pose(j.find("child").get("link"))
            axis = np.array([float(v) for v in j.find("axis").get("xyz").split()])
            lines[name] = (p, R @ axis / np.linalg.norm(axis))
    for link in root.findall("link"):
        pose(link.get("name"))
    return lines, poses


def mjcf_lines(path: Path, q: dict) -> tuple[dict, dict]:
    """The same, by MuJoCo's forward kinematics at q (the mesh asset, missing, left out)."""
    mujoco = pytest.importorskip("mujoco")
    text = path.read_text().replace('<geom type="mesh" mesh="palm_mesh"/>', "")
    text = text.replace('<asset><mesh name="palm_mesh" file="missing_palm.stl"/></asset>', "")
    text = text.replace('<compiler angle="radian"/>', '<compiler angle="radian" boundmass="1e-6" boundinertia="1e-9"/>')
    m = mujoco.MjModel.from_xml_string(text)
    d = mujoco.MjData(m)
    for name, v in q.items():
        d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)]] = v
    mujoco.mj_kinematics(m, d)
    lines = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j): (d.xanchor[j].copy(), d.xaxis[j].copy())
             for j in range(m.njnt)}
    poses = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b): (d.xmat[b].reshape(3, 3).copy(), d.xpos[b].copy())
             for b in range(m.nbody)}
    return lines, poses


def object_twists(model: str, q: dict, tips: dict, palm: str) -> np.ndarray:
    """A basis of the object's twists at posture q in the palm's frame: the intersection of
    the fingers' spans (joint twists, a coupled pair combined, three rotations at the contact)."""
    lines, poses = (urdf_lines if model.endswith(".urdf") else mjcf_lines)(MODELS / model, q)
    Rp, pp = poses[palm]

    def twist(p, w):  # a rotation about the line through p along w, in the palm's frame
        p, w = Rp.T @ (p - pp), Rp.T @ w
        return np.concatenate([w, np.cross(p, w)])

    leader, follower, ratio = COUPLED[model]
    annihilators = []
    for finger, tip in tips.items():
        R, p = poses[tip[0]]
        c = p + R @ tip[1]
        cols = [twist(*lines[f"{finger}_prox"]), twist(*lines[f"{finger}_dist"])]
        if finger == leader[0]:
            cols = [cols[0] + ratio * cols[1]]
        cols += [twist(c, e) for e in np.eye(3) @ Rp.T]  # any three independent directions at c
        U, s, _ = np.linalg.svd(np.array(cols).T)
        annihilators.append(U[:, int(np.sum(s > 1e-9 * s[0])):])
    N = np.hstack(annihilators)
    _, s, Vt = np.linalg.svd(N.T)
    rank = int(np.sum(s > 1e-9 * s[0]))
    return Vt[rank:].T  # the twists every finger allows


def _tips(model: str) -> dict:
    out = {}
    for t in TIPS[model]:
        body, xyz = t.split("@")
        out[body[0]] = (body, np.array([float(v) for v in xyz.split(",")]))
    return out


def _screw_twist(s: dict) -> np.ndarray:
    d = np.array(s["direction"])
    if s["pitch"] is None:
        return np.concatenate([np.zeros(3), d])
    p = np.array(s["point"])
    return np.concatenate([d, np.cross(p, d) + s["pitch"] * d])


def _same_span(A: np.ndarray, B: np.ndarray) -> bool:
    r = np.linalg.matrix_rank
    return r(A, 1e-7) == r(B, 1e-7) == r(np.hstack([A, B]), 1e-7)


# -- the tests -----------------------------------------------------------------------------------


@pytest.mark.parametrize("model", ["mimic_2f.urdf", "tendon_2f.xml"])
def test_analyze_at_a_random_posture_matches_a_hand_built_computation(model, capsys):
    tips = [a for t in TIPS[model] for a in ("--tip", t)]
    data = run_json(capsys, "analyze", str(MODELS / model), "--posture", "random:1", *tips)
    m = data["certificate"]["model"]
    q = m["posture"]["values"]
    assert m["posture"]["how"] == "random:1" and set(q) == {"a_prox", "a_dist", "b_prox", "b_dist"}
    assert all(-0.5 <= q[j] <= 1.5 for j in ("a_prox", "b_prox"))  # within the limits of both files
    leader, follower, ratio = COUPLED[model]
    if model.endswith(".urdf"):  # the mimic: θ_d = 0.8 θ_p + 0.1
        assert q[follower] == pytest.approx(0.8 * q[leader] + 0.1)
    else:  # the tendon held at its length at qpos0 (zero): θ_p + θ_d = 0
        assert q[follower] == pytest.approx(-q[leader])
    T = object_twists(model, q, _tips(model), "palm")
    assert T.shape[1] == 3 == m["tangent_dim"] == m["finite_dim"]
    assert m["generic"] is True and m["verdict"] == "finite"
    free = np.array([_screw_twist(s) for s in m["free"]]).T
    assert _same_span(free, T)  # the free screws are the object's twists there, in the palm's frame, metres
    assert data["certificate"]["finite_dim"] == 3  # the architecture's, at the generic witnesses


def test_a_straight_finger_is_a_special_posture(capsys):
    """Finger b's contact on the line of its two joint points (b_dist = 0, the contact point
    moved onto the finger's line): the finger is singular, the object has fewer twists there
    than generically, as the hand-built computation finds too."""
    tips = ["--tip", "a_tip@0.001,0,0.002", "--tip", "b_tip@-0.005,0,0"]
    data = run_json(capsys, "analyze", str(MODELS / "mimic_2f.urdf"), "--posture", "a_prox=0.4,b_prox=0.2,b_dist=0",
                    *tips)
    m = data["certificate"]["model"]
    q = m["posture"]["values"]
    assert q["b_dist"] == 0 and q["a_dist"] == pytest.approx(0.8 * 0.4 + 0.1)
    T = object_twists("mimic_2f.urdf", q, {"a": ("a_tip", np.array([0.001, 0, 0.002])),
                                           "b": ("b_tip", np.array([-0.005, 0, 0]))}, "palm")
    assert m["tangent_dim"] == T.shape[1] < 3
    assert m["generic"] is False
    assert "NOT as the architecture generically" in _text(capsys, "analyze", str(MODELS / "mimic_2f.urdf"),
                                                          "--posture", "a_prox=0.4,b_prox=0.2,b_dist=0", *tips)


def _text(capsys, *args) -> str:
    try:
        main(list(args))
    except SystemExit:
        pass
    return capsys.readouterr().out


def test_the_posture_is_read_with_located_errors():
    for posture, words in [("random:x", "not a whole number"), ("keyframe:home", "has no keyframe"),
                           ("a_prx=1", "did you mean 'a_prox'"), ("a_prox=up", "not JOINT=VALUE")]:
        with pytest.raises(DexgroupError) as exc:
            dexgroup.load(MODELS / "mimic_2f.urdf", posture=posture)
        assert exc.value.label == "bad-posture" and words in exc.value.message and exc.value.path == "<posture>"


def test_the_api_loads_a_model_at_a_posture():
    hand = dexgroup.load(MODELS / "tendon_2f.xml", posture="random:2")
    assert hand.coordinates is not None and hand.coordinates.how == "random:2"
    a = dexgroup.analyze(str(MODELS / "tendon_2f.xml"), posture="random:2")
    assert a.model is not None and a.model.report.finite_dim == 3
    with pytest.raises(DexgroupError):
        dexgroup.analyze(hand, posture="reference")  # a Hand is not re-read at another posture


def test_schemes_at_a_posture_count_the_degenerate_ones(capsys):
    """2F-2RR's architecture with finger a coupled: 3 actuable axes (a_prox drives a_dist), M = 3,
    one scheme, which fails generically (the rotation about the contacts' line escapes), and at
    a generic posture of the model too. The allegro-like MJCF at its reference posture (straight
    fingers) has fewer schemes rigid at first order than its architecture generically."""
    tips = [a for t in TIPS["mimic_2f.urdf"] for a in ("--tip", t)]
    data = run_json(capsys, "schemes", str(MODELS / "mimic_2f.urdf"), "--posture", "random:1", *tips)
    m = data["model"]
    assert (m["posture"]["how"], m["size"], m["rigid_generic"], m["rigid"]) == ("random:1", 3, 0, 0)
    assert m["degenerate_at_least"] == 0
    data = run_json(capsys, "schemes", str(MODELS / "allegro_like.xml"))
    m = data["model"]
    assert m["posture"]["how"] == "reference" and m["rigid_generic"] > 0
    assert m["rigid"] < m["rigid_generic"] and m["degenerate_at_least"] == m["rigid_generic"] - m["rigid"]


def test_a_hand_file_from_import_keeps_the_models_geometry(tmp_path, capsys):
    """`import` writes the model's coordinates at the posture into the .hand file; `analyze` of
    that file evaluates the certificate there as `analyze` of the model does."""
    out = tmp_path / "tendon.hand"
    main(["import", str(MODELS / "tendon_2f.xml"), "--posture", "random:1", "-o", str(out)])
    capsys.readouterr()
    text = out.read_text()
    assert 'coordinates "random:1" from "tendon_2f.xml" {' in text and 'joint "a_prox" = ' in text
    from_file = run_json(capsys, "analyze", str(out))["certificate"]["model"]
    from_model = run_json(capsys, "analyze", str(MODELS / "tendon_2f.xml"), "--posture", "random:1")["certificate"]["model"]
    keys = ("tangent_dim", "finite_dim", "verdict", "generic")
    assert [from_file[k] for k in keys] == [from_model[k] for k in keys] == [3, 3, "finite", True]
    assert from_file["posture"]["values"] == pytest.approx(from_model["posture"]["values"])
    assert _same_span(np.array([_screw_twist(s) for s in from_file["free"]]).T,
                      np.array([_screw_twist(s) for s in from_model["free"]]).T)


COORDINATE_ERRORS = [
    (lambda t: t.replace("u_a_dist = (0, 1, 0)", "u_a_dist = (0, 1, 0.2)"), "u_a_dist is 11° from", "u_a_dist ="),
    (lambda t: t.replace("        b_prox = ", "        q_prox = "), "q_prox is not a point nor a direction", "q_prox ="),
    (lambda t: t.replace("        u_b_dist = (-3.58979303e-09, -1, 0)\n", ""), "no vector for u_b_dist", "coordinates"),
]


@pytest.mark.parametrize("k", range(len(COORDINATE_ERRORS)))
def test_coordinates_that_break_the_relations_are_located_errors(k, tmp_path):
    edit, words, at = COORDINATE_ERRORS[k]
    text = edit(dexgroup.models.importer.import_model(MODELS / "tendon_2f.xml").text)
    with pytest.raises(DexgroupError) as exc:
        dexgroup.loads(text, "t.hand")
    err = exc.value
    assert err.label == "bad-coordinates" and words in err.message, err.message
    assert text.splitlines()[err.span.line - 1].strip().startswith(at)
