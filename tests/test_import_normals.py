"""`dexgroup import --contact TYPE` with a contact type that needs a normal: the normal is the z
axis of the frame of the site or geom the contact point is (MJCF: the geom's orientation; URDF:
its collision origin's rpy), written as a direction of the `.hand` file with its coordinates at
the posture. Checked against an independent computation: MuJoCo's own geom frames (geom_xmat)
for MJCF, the URDF's rpy composed by hand here, and the object's first-order motions at the
posture from the joints' and the contact's twists in numpy, never dexgroup's reading of the model.

The models (tests/models/normals) are two RR fingers whose pads are rotated in their tip bodies:
finger a's pad normal lies along its last joint's axis (so the contact's rotation about the
normal and that joint's rotation differ by a translation the contact allows already), finger b's
at a generic angle. With a planar frictionless contact G(n) the object then keeps 3 first-order
motions; with a generic normal on finger a it would keep 4, so the dimension sees the normal.
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from dexgroup.api import analyze
from dexgroup.cli import main
from dexgroup.models.importer import Options, import_model

MODELS = Path(__file__).parent / "models" / "normals"
MJCF, URDF = MODELS / "pads_2f.xml", MODELS / "pads_2f.urdf"
FINGERS = ("a", "b")


# -- the independent computation -------------------------------------------------------------


def _turn(axis, a: float) -> np.ndarray:
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """URDF's roll, pitch, yaw about the fixed axes: Rz(y) Ry(p) Rx(r)."""
    return _turn([0, 0, 1], y) @ _turn([0, 1, 0], p) @ _turn([1, 0, 0], r)


def _floats(s: str | None, default: str = "0 0 0") -> np.ndarray:
    return np.array([float(v) for v in (s or default).split()])


def urdf_geometry(q: dict) -> dict:
    """Per finger: its joints' (point, axis), its pad's centre and z axis, in the palm's frame at q,
    from the URDF's text (each link's frame: its joint's origin, then the turn about its axis)."""
    root = ET.parse(URDF).getroot()
    pads = {link.get("name"): link.find("collision/origin") for link in root.iter("link")}
    frame = {"palm": (np.eye(3), np.zeros(3))}
    lines = {}
    for j in root.iter("joint"):  # (the file lists parents first)
        o = j.find("origin")
        R0, p0 = frame[j.find("parent").get("link")]
        R = R0 @ _rpy(*_floats(o.get("rpy")))
        p = R0 @ _floats(o.get("xyz")) + p0
        axis = R @ _floats(j.find("axis").get("xyz"))
        lines[j.get("name")] = (p, axis)
        frame[j.find("child").get("link")] = (R @ _turn(_floats(j.find("axis").get("xyz")), q[j.get("name")]), p)
    out = {}
    for f in FINGERS:
        R, p = frame[f"{f}_tip"]
        o = pads[f"{f}_tip"]
        out[f] = ([lines[f"{f}_prox"], lines[f"{f}_dist"]], R @ _floats(o.get("xyz")) + p,
                  (R @ _rpy(*_floats(o.get("rpy"))))[:, 2])
    return out


def mjcf_geometry(q: dict) -> dict:
    """The same from MuJoCo at q: joints' xanchor/xaxis, the pad geoms' xpos and geom_xmat's z."""
    mujoco = pytest.importorskip("mujoco")
    m = mujoco.MjModel.from_xml_path(str(MJCF))
    d = mujoco.MjData(m)
    for name, v in q.items():
        d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)]] = v
    mujoco.mj_kinematics(m, d)
    palm = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "palm")
    Rp, pp = d.xmat[palm].reshape(3, 3), d.xpos[palm]

    def point(x):
        return Rp.T @ (x - pp)

    out = {}
    for f in FINGERS:
        js = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{f}_{k}") for k in ("prox", "dist")]
        g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{f}_pad")
        out[f] = ([(point(d.xanchor[j]), Rp.T @ d.xaxis[j]) for j in js], point(d.geom_xpos[g]),
                  Rp.T @ d.geom_xmat[g].reshape(3, 3)[:, 2])
    return out


def _twist(p, w) -> np.ndarray:
    """A rotation about the line through p along w, as (ω, v) at the palm's origin."""
    return np.concatenate([w, np.cross(p, w)])


def object_dim(geometry: dict, contact: str) -> int:
    """The object's first-order motions relative to the palm: the intersection, over the fingers,
    of each finger's joint twists plus its contact's (planar frictionless G(n): the rotation about
    the normal through C and the two translations across it; point frictionless P(n)·S(C): the
    three rotations about C and those two translations)."""
    complements = []
    for lines, C, n in geometry.values():
        n = n / np.linalg.norm(n)
        across = np.linalg.svd(n[None, :])[2][1:]  # two unit vectors perpendicular to n
        rotations = [n] if contact == "planar-without-friction" else list(np.eye(3))
        S = np.array([_twist(p, w) for p, w in lines] + [_twist(C, w) for w in rotations]
                     + [np.concatenate([np.zeros(3), t]) for t in across])
        _, s, Vt = np.linalg.svd(S)
        rank = int((s > 1e-9 * s[0]).sum())
        complements.append(Vt[rank:])  # the twists orthogonal to the finger's (Euclidean, of R^6)
    return 6 - np.linalg.matrix_rank(np.vstack(complements), tol=1e-9)


GEOMETRY = {"MJCF": (MJCF, mjcf_geometry), "URDF": (URDF, urdf_geometry)}


# -- the tests ---------------------------------------------------------------------------------


@pytest.mark.parametrize("fmt", ["MJCF", "URDF"])
def test_the_normal_is_the_pad_s_z_axis_at_the_posture(fmt):
    path, geometry = GEOMETRY[fmt]
    imp = import_model(str(path), Options(contact="planar-without-friction", posture="random:1"))
    c = imp.hand.coordinates
    assert c is not None
    q, dirs, pts = dict(c.posture), dict(c.directions), dict(c.points)
    want = geometry(q)
    for f in FINGERS:
        contact = next(x for x in imp.hand.fingers if x.name == f"{f}_tip").contact
        assert contact.normal is not None and contact.normal.name == f"n_{f}_tip"
        assert np.allclose(dirs[f"n_{f}_tip"], want[f][2], atol=1e-7)  # the direction, sign and all
        assert np.allclose(pts[f"C_{f}_tip"], want[f][1], atol=1e-7)
    assert "contact C_a_tip planar-without-friction normal n_a_tip" in imp.text
    # finger a's pad is turned onto its last axis: an architectural relation, kept
    assert "parallel u_a_dist n_a_tip" in imp.text
    assert [x.get("normal") for x in imp.report["fingers"]] == ["n_a_tip", "n_b_tip"]


@pytest.mark.parametrize("contact, expected", [("planar-without-friction", 3), ("point-without-friction", 6)])
@pytest.mark.parametrize("fmt", ["MJCF", "URDF"])
def test_analyze_of_the_hand_file_at_the_posture_gives_the_numpy_dimension(fmt, contact, expected, tmp_path):
    path, geometry = GEOMETRY[fmt]
    imp = import_model(str(path), Options(contact=contact, posture="random:2"))
    q = dict(imp.hand.coordinates.posture)
    assert object_dim(geometry(q), contact) == expected
    if contact == "planar-without-friction":  # (a generic normal on finger a would leave one more)
        generic = dict(geometry(q), a=(*geometry(q)["a"][:2], np.array([0.3, 0.5, 0.8])))
        assert object_dim(generic, contact) == expected + 1
    hand_file = tmp_path / "pads.hand"
    hand_file.write_text(imp.text)
    a = analyze(str(hand_file))  # the .hand file alone: its coordinates give the model's geometry
    assert a.model is not None
    assert a.model.report.tangent_dim == a.model.report.finite_dim == expected


def test_analyze_json_of_the_model_with_a_normal_contact(capsys):
    main(["analyze", str(URDF), "--contact", "planar-without-friction", "--posture", "random:1", "--format", "json"])
    model = json.loads(capsys.readouterr().out)["certificate"]["model"]
    q = model["posture"]["values"]
    assert model["tangent_dim"] == object_dim(urdf_geometry(q), "planar-without-friction") == 3


def test_a_contact_point_without_a_frame_is_refused_saying_how_to_give_one(capsys):
    # bare_tips' finger b has no site nor geom: its contact point is its origin, which has no frame
    bare = Path(__file__).parent / "models" / "classes" / "bare_tips.xml"
    pytest.importorskip("mujoco")
    with pytest.raises(SystemExit) as exit_:
        main(["import", str(bare), "--contact", "planar-without-friction"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert "contact-needs" in err and "finger b_tip" in err and "the origin of b_tip" in err
    assert "<site" in err and "rpy" in err and "Traceback" not in err


def test_a_point_given_by_tip_has_no_frame_and_a_line_contact_is_refused(capsys):
    for args, said in [(["--tip", "a_tip@0.01,0,0.03", "--tip", "b_tip", "--contact", "point-without-friction"],
                        "finger a_tip's contact point, given in a_tip's frame, has none"),
                       (["--contact", "line-without-friction"], "the direction of the contact line")]:
        with pytest.raises(SystemExit) as exit_:
            main(["import", str(URDF), *args])
        assert exit_.value.code == 2 and said in capsys.readouterr().err


def test_a_graph_hand_s_fingers_take_their_normals_too():
    """The spread hand (two fingers from a shared spread link, mimics across fingers): each tip's
    normal is its collision box's z axis, the tip link's own (no rpy), at the posture."""
    from test_import_shared import SPREAD, Urdf

    spread = Urdf(SPREAD)
    imp = import_model(str(SPREAD), Options(contact="planar-without-friction", posture="random:3"))
    c = imp.hand.coordinates
    assert c is not None and "body" in imp.text
    q, dirs = dict(c.posture), dict(c.directions)
    normals = [x["normal"] for x in imp.report["fingers"]]
    assert len(normals) == 3
    for f in imp.report["fingers"]:
        R, _, _ = spread.pose(f["tip"], q)
        assert np.allclose(dirs[f["normal"]], R[:, 2], atol=1e-7), f["tip"]


def test_tip_at_a_site_or_geom_name_gives_its_point_and_its_frame(capsys):
    """`--tip BODY@NAME`: the contact is that site's or geom's point, the normal its z axis (checked
    against MuJoCo as above); a name the body has not is refused with the body's names."""
    pytest.importorskip("mujoco")
    imp = import_model(str(MJCF), Options(tips=[("a_tip", "a_pad"), ("b_tip", "b_pad")],
                                          contact="planar-without-friction", posture="random:4"))
    c = imp.hand.coordinates
    assert c is not None
    want = mjcf_geometry(dict(c.posture))
    for f in FINGERS:
        assert np.allclose(dict(c.directions)[f"n_{f}_tip"], want[f][2], atol=1e-7)
        assert np.allclose(dict(c.points)[f"C_{f}_tip"], want[f][1], atol=1e-7)
    assert "geom 'a_pad' of a_tip, given by --tip" in imp.text
    with pytest.raises(SystemExit) as exit_:
        main(["import", str(MJCF), "--tip", "a_tip@a_pda", "--tip", "b_tip", "--contact", "planar-without-friction"])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and "no site or geom called 'a_pda'" in err and "a_pad" in err


def test_a_normal_from_a_sphere_s_frame_is_warned_about(tmp_path):
    """A sphere pad's frame (bare_tips' finger a in MJCF; a URDF collision sphere) has a z axis
    that is no normal the file means: the import says so; box pads say nothing."""
    pytest.importorskip("mujoco")
    bare = Path(__file__).parent / "models" / "classes" / "bare_tips.xml"
    imp = import_model(str(bare), Options(tips=[("a_tip", None)], contact="planar-without-friction"))
    assert any("geom 'a_pad' of a_tip, whose frame is not its surface's" in w for w in imp.warnings)
    assert "# warning: the contact normal of finger a_tip" in imp.text
    for path in (MJCF, URDF):
        boxes = import_model(str(path), Options(contact="planar-without-friction"))
        assert not any("contact normal" in w for w in boxes.warnings)
    sphere = tmp_path / "sphere.urdf"  # finger a's pad (the file's first) a sphere
    sphere.write_text(URDF.read_text().replace('<box size="0.016 0.016 0.004"/>', '<sphere radius="0.008"/>', 1))
    warned = import_model(str(sphere), Options(contact="planar-without-friction")).warnings
    assert [w for w in warned if "contact normal" in w] == [
        w for w in warned if "finger a_tip is the z axis of collision geometry 'collision 0' of a_tip" in w] != []
