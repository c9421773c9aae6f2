"""`dexgroup import` of a URDF hand whose tree has a joint that several fingers share (a spread
joint between the palm and the link two fingers start from), with mimic joints within a finger,
across fingers and on the shared joint: imported as a graph-language hand (`body`, a joint of
the hand `from palm to` that body, fingers `from` it), every coupling kept. Checked against an
independent computation: the file's own numbers read here with the standard library's XML
parser, and the object's twists at a posture by a small numpy Jacobian, never dexgroup's
reading of the model.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from dexgroup.api import analyze
from dexgroup.hand.mobility import mobility
from dexgroup.models.importer import Options, import_model

SPREAD = Path(__file__).parent / "models" / "classes" / "spread_3f.urdf"


# -- the independent computation -------------------------------------------------------------


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """URDF's roll, pitch, yaw about the fixed axes: Rz(y) Ry(p) Rx(r)."""
    return _turn(np.array([0.0, 0, 1]), y) @ _turn(np.array([0.0, 1, 0]), p) @ _turn(np.array([1.0, 0, 0]), r)


def _turn(axis: np.ndarray, a: float) -> np.ndarray:
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


class Urdf:
    """The file's links, joints and mimics, as its text gives them."""

    def __init__(self, path: Path):
        root = ET.parse(path).getroot()
        self.joint = {}  # child link -> (name, type, parent, xyz, R, axis)
        self.limits, self.mimic = {}, {}
        self.collision = {link.get("name"): np.array([float(v) for v in o.get("xyz").split()])
                          for link in root.iter("link") if (o := link.find("collision/origin")) is not None}
        for j in root.iter("joint"):
            o = j.find("origin")
            xyz = np.array([float(v) for v in o.get("xyz", "0 0 0").split()])
            R = _rpy(*[float(v) for v in o.get("rpy", "0 0 0").split()])
            a = j.find("axis")
            axis = np.array([float(v) for v in a.get("xyz").split()]) if a is not None else np.zeros(3)
            child = j.find("child").get("link")
            self.joint[child] = (j.get("name"), j.get("type"), j.find("parent").get("link"), xyz, R, axis)
            if (lim := j.find("limit")) is not None:
                self.limits[j.get("name")] = (float(lim.get("lower")), float(lim.get("upper")))
            if (m := j.find("mimic")) is not None:
                self.mimic[j.get("name")] = (m.get("joint"), float(m.get("multiplier")), float(m.get("offset")))
        self.moving = [v[0] for v in self.joint.values() if v[1] != "fixed"]

    def posture(self, rng) -> dict[str, float]:
        """Random within the limits, each mimic where its leader puts it."""
        q = {n: rng.uniform(*self.limits[n]) for n in self.moving}
        for f, (leader, r, offset) in self.mimic.items():
            q[f] = offset + r * q[leader]
        return q

    def pose(self, link: str, q) -> tuple[np.ndarray, np.ndarray, list]:
        """The link's rotation and origin in the root's frame, and the world lines (name, point,
        direction) of the moving joints above it."""
        if link not in self.joint:
            return np.eye(3), np.zeros(3), []
        name, kind, parent, xyz, R, axis = self.joint[link]
        Rp, pp, lines = self.pose(parent, q)
        Rj, pj = Rp @ R, Rp @ xyz + pp
        if kind == "fixed":
            return Rj, pj, lines
        return Rj @ _turn(axis, q[name]), pj, [*lines, (name, pj, Rj @ axis)]

    def object_dims(self, tips: dict[str, np.ndarray], q, coupled: bool = True, held=()) -> tuple[int, int]:
        """(the object's twists, all the motions: joints, contact rotations, object) at q with
        point contacts with friction at the tips' points, the mimics kept (or not), the `held`
        joints still."""
        free = [n for n in self.moving if not (coupled and n in self.mimic)]
        C = {n: np.eye(len(free))[free.index(n)] for n in free}  # q̇_n = C[n] · ψ
        for f, (leader, r, _) in self.mimic.items():
            if coupled:
                C[f] = r * C[leader]
        width = 6 + len(free) + 3 * len(tips)
        rows = []
        for i, (tip, local) in enumerate(tips.items()):
            R, p, lines = self.pose(tip, q)
            c = R @ local + p
            row = np.zeros((6, width))
            row[:, :6] = np.eye(6)
            for name, point, w in lines:  # the joint's twist at the origin: (ω, point × ω)
                row[:, 6:6 + len(free)] -= np.outer(np.r_[w, np.cross(point, w)], C[name])
            for k, e in enumerate(np.eye(3)):  # the contact's rotations about c
                row[:, 6 + len(free) + 3 * i + k] = -np.r_[e, np.cross(c, e)]
            rows.append(row)
        for n in held:  # q̇_n = 0
            rows.append(np.r_[np.zeros(6), C[n], np.zeros(3 * len(tips))][None])
        A = np.vstack(rows)
        _, s, vt = np.linalg.svd(A)
        null = vt[int(np.sum(s > 1e-9 * s[0])):]
        return int(np.linalg.matrix_rank(null[:, :6], 1e-9)), len(null)


# -- the import ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def spread():
    return Urdf(SPREAD)


def test_a_shared_spread_joint_is_a_joint_of_the_hand_that_both_fingers_start_from():
    imp = import_model(SPREAD)
    h = imp.hand
    assert [b.name for b in h.bodies] == ["spread_link"]
    (s,) = h.joints
    assert (s.point, s.source, s.target) == ("spread", "palm", "spread_link")
    assert [(f.name, f.base, [j.point for j in f.joints]) for f in h.fingers] == [
        ("a_tip", "spread_link", ["a_prox", "a_dist"]), ("b_tip", "spread_link", ["b_prox", "b_dist"]),
        ("c_tip", "palm", ["c_rot", "c_prox", "c_dist"])]
    assert "revolute spread along u_spread from palm to spread_link" in imp.text
    # every mimic kept: within finger c, across fingers a and b, and on the shared joint
    assert sorted(c["follower"] for c in imp.report["couplings"]) == ["b_dist", "c_dist", "c_rot"]
    assert "couple c_rot = -1.5 * spread" in imp.text and "couple b_dist = 1 * a_dist" in imp.text
    assert not imp.warnings
    assert imp.report["shared"] == [{"from": "palm", "to": "spread_link", "bodies": ["spread_link"],
                                     "joints": [{"kind": "revolute", "point": "spread", "sources": ["spread"]}]}]


def test_the_imported_geometry_is_the_file_s(spread):
    # the contacts where the tips' collision boxes are, at a random posture, by the file's own numbers
    q = spread.posture(np.random.default_rng(3))
    imp = import_model(SPREAD, Options(posture=",".join(f"{n}={v!r}" for n, v in q.items())))
    points = dict(imp.hand.coordinates.points)
    for tip, local in spread.collision.items():
        R, p, _ = spread.pose(tip, q)
        assert np.allclose(points[f"C_{tip}"], R @ local + p, atol=1e-8)
    assert np.allclose(points["spread"], spread.pose("spread_link", q)[1])


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_analyze_at_random_postures_agrees_with_the_jacobians_of_the_file(spread, seed):
    q = spread.posture(np.random.default_rng(seed))
    coupled, motions = spread.object_dims(spread.collision, q)
    uncoupled, _ = spread.object_dims(spread.collision, q, coupled=False)
    assert (coupled, uncoupled) == (2, 5)  # (the couplings matter: dropping one would show)
    a = analyze(str(SPREAD), posture=",".join(f"{n}={v!r}" for n, v in q.items()))
    assert a.model is not None and a.model.generic
    assert a.model.report.tangent_dim == a.model.report.finite_dim == coupled
    assert a.certificate.finite_dim == coupled  # at the generic witnesses too
    assert a.model.report.chain_mobility_grasp == motions == a.mobility.M
    assert a.dim == uncoupled  # the derivation's set: of the uncoupled chains, an outer bound
    assert "finds dim 2, inside the outer bound of dim 5" in a.text()


@pytest.mark.slow
def test_each_coupling_counts(spread, tmp_path):
    # a mimic taken out of the file frees the object by one more motion, by the Jacobians and by
    # dexgroup alike, whichever it is: none of the three is lost on the way
    q = spread.posture(np.random.default_rng(4))
    posture = ",".join(f"{n}={v!r}" for n, v in q.items())
    for follower in list(spread.mimic):
        kept = spread.mimic.pop(follower)
        expected = spread.object_dims(spread.collision, q)[0]
        spread.mimic[follower] = kept
        p = tmp_path / f"without_{follower}.urdf"
        p.write_text(re.sub(rf'(<joint name="{follower}".*?)<mimic [^>]*/>', r"\1", SPREAD.read_text(), flags=re.S))
        a = analyze(str(p), posture=posture)
        assert len(a.hand.couplings) == 2
        assert a.model.report.tangent_dim == a.certificate.finite_dim == expected == 3, follower


def test_check_reads_the_shared_joint_and_the_couplings(tmp_path, capsys):
    from dexgroup.cli import main

    p = tmp_path / "spread.hand"
    p.write_text(import_model(SPREAD).text)
    assert main(["check", str(p)]) in (0, None)
    out = capsys.readouterr().out
    assert "joint spread from palm to spread_link" in out and out.count("couple ") == 3
    assert "finger a_tip from spread_link" in out
    assert mobility(import_model(SPREAD).hand).M == 2


def test_a_frame_on_the_shared_link_is_not_a_fingertip(tmp_path):
    # a sensor frame fixed to the spread link moves with the shared joint only: skipped, not a finger
    text = SPREAD.read_text().replace("</robot>", '<link name="imu"/><joint name="imu_mount" type="fixed">'
                                      '<parent link="spread_link"/><child link="imu"/></joint>\n</robot>')
    p = tmp_path / "imu.urdf"
    p.write_text(text)
    imp = import_model(p)
    assert [f.name for f in imp.hand.fingers] == ["a_tip", "b_tip", "c_tip"]
    assert any(x["body"] == "imu" and "moves with another tip's chain" in x["why"] for x in imp.report["skipped_leaves"])


def test_given_tips_on_one_side_of_the_spread_joint_make_it_that_finger_s():
    # with tips a and c, the spread joint is finger a's first joint; b's mimic goes, with a warning
    imp = import_model(SPREAD, Options(tips=[("a_tip", None), ("c_tip", None)]))
    assert imp.hand.serial and [j.point for j in imp.hand.fingers[0].joints] == ["spread", "a_prox", "a_dist"]
    assert any("b_dist" in w and "outside the fingers" in w for w in imp.warnings)
    assert "couple c_rot = -1.5 * spread" in imp.text


@pytest.mark.slow
@pytest.mark.parametrize("axes", ["apart", "concurrent"])
def test_an_mjcf_body_two_fingers_share_imports_the_same_way(tmp_path, axes):
    # two joints carry the shared link: a link between them is a body of the hand too, or, where
    # their axes meet, they are one universal joint; checked against MuJoCo's own Jacobians of the
    # file (tests/model_kinematics.py) at random postures
    pytest.importorskip("mujoco")
    from model_kinematics import load, object_dim, random_posture

    text = SPREAD.with_suffix(".xml").read_text()
    if axes == "concurrent":  # the tilt axis through the spread joint's point
        text = text.replace('<body name="tilt_link" pos="0.004 0.012 0.015">', '<body name="tilt_link">')
    path = tmp_path / "spread.xml"
    path.write_text(text)
    tips = {"a_tip": np.array([0.004, 0.002, 0.018]), "b_tip": np.array([0.003, -0.002, 0.02]),
            "c_tip": np.array([-0.004, 0.003, 0.021])}
    couplings = [("c_rot", [(-1.5, "spread")]), ("b_dist", [(1.0, "a_dist")])]
    joints = ["spread", "tilt", "a_prox", "a_dist", "b_prox", "b_dist", "c_rot", "c_prox", "c_dist"]
    _, m = load(text)
    rng = np.random.default_rng(7)
    for _ in range(2):
        q = random_posture(m, rng, joints)
        for f, [(r, leader)] in couplings:
            q[f] = r * q[leader]
        a = analyze(str(path), posture=",".join(f"{n}={v!r}" for n, v in q.items()))
        assert [(j.kind, j.point, j.source, j.target) for j in a.hand.joints] == (
            [("revolute", "spread", "palm", "spread_link"), ("revolute", "tilt", "spread_link", "tilt_link")]
            if axes == "apart" else [("universal", "spread_tilt", "palm", "tilt_link")])
        assert len(a.hand.couplings) == 2
        expected = object_dim(text, tips, q, couplings=couplings)
        assert a.model.report.tangent_dim == a.certificate.finite_dim == expected == 4
        assert a.dim == object_dim(text, tips, q) == 6


@pytest.mark.slow
def test_schemes_of_the_shared_joint_hand_are_the_jacobians_held_schemes(spread, capsys):
    # every set of the model's own independent axes (the mimics' leaders), held still: does the
    # object stay still? By the Jacobians at a random posture, and by dexgroup's schemes there.
    # (A coupling lost would leave the object three motions, and some pairs would not hold it.)
    import itertools
    import json

    from dexgroup.cli import main

    q = spread.posture(np.random.default_rng(5))
    leaders = [n for n in spread.moving if n not in spread.mimic]
    posture = ",".join(f"{n}={v!r}" for n, v in q.items())
    for size in (1, 2):
        held = list(itertools.combinations(leaders, size))
        controlling = sum(spread.object_dims(spread.collision, q, held=h)[0] == 0 for h in held)
        main(["schemes", str(SPREAD), "--size", str(size), "--posture", posture, "--format", "json"])
        out = json.loads(capsys.readouterr().out)
        assert (out["schemes"]["total"], out["schemes"]["controlling"]) == (len(held), controlling)
        assert out["model"]["rigid"] == controlling
    assert controlling == 10  # (size 1: none, size 2: all ten)
    main(["schemes", str(SPREAD), "--minimal", "--posture", posture, "--format", "json"])
    minimal = json.loads(capsys.readouterr().out)["schemes"]["minimal"]
    assert (minimal["size"], minimal["controlling"]) == (2, 10)


@pytest.mark.slow
def test_analyze_json_at_random_1_gives_the_model_s_dimension_there(spread, capsys):
    import json

    from dexgroup.cli import main

    main(["analyze", str(SPREAD), "--posture", "random:1", "--format", "json"])
    model = json.loads(capsys.readouterr().out)["certificate"]["model"]
    q = model["posture"]["values"]
    assert model["posture"]["how"] == "random:1" and sorted(q) == sorted(spread.moving)
    assert all(spread.limits[n][0] <= v <= spread.limits[n][1] for n, v in q.items())
    assert model["tangent_dim"] == model["finite_dim"] == spread.object_dims(spread.collision, q)[0] == 2


@pytest.mark.slow
def test_an_actuator_on_the_shared_joint_is_an_axis_of_the_model_s_actuation(spread, tmp_path):
    # a transmission on the spread joint: the model's one actuator; held still, it leaves what the
    # Jacobians leave with that joint (and c_rot, which mimics it) still
    trans = ('<transmission name="t_spread"><type>transmission_interface/SimpleTransmission</type>'
             '<joint name="spread"/><actuator name="m_spread"/></transmission>\n')
    p = tmp_path / "actuated.urdf"
    p.write_text(SPREAD.read_text().replace("</robot>", trans + "</robot>"))
    q = spread.posture(np.random.default_rng(6))
    a = analyze(str(p), posture=",".join(f"{n}={v!r}" for n, v in q.items()))
    (act,) = a.hand.actuations
    assert [r.text for r in act.axes] == ["spread"]
    (x,) = a.actuation
    assert x.analysis.certificate.finite_dim == spread.object_dims(spread.collision, q, held=["spread"])[0] == 1
