"""Models with closed loops (MJCF `connect` and `weld` equalities), joint equalities across the
two sides of a gripper and a tendon actuator: `import` writes a graph hand (bodies, the loops'
joints as joints of the hand `from B to B'`, a connect as a ball joint), and `check`, `analyze`,
`schemes` agree with MuJoCo's own computation at random postures within the joint limits.

The independent computation is MuJoCo's, not dexgroup's: at the posture dexgroup reports, MuJoCo's
forward kinematics must close every equality (its constraint residuals vanish) with every joint
within its range; its constraint Jacobian (the equalities' rows), the Jacobians of the fingertip
sites and the actuator's moment arm then give the object's twists: t = Jᵢ q̇ + Rᵢ ρᵢ for every
finger (Rᵢ: the three rotations about contact i, a point contact with friction), J_eq q̇ = 0, and
the actuator's a · q̇ = 0 when it holds still (a scheme of `schemes`: its joints' q̇ = 0). Their
dimension is the rank of the solutions' projection onto t.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from dexgroup.cli.main import main
from dexgroup.models.importer import import_model
from support import run_json

mujoco = pytest.importorskip("mujoco")

LOOPS = Path(__file__).parent / "models" / "loops"
GRIPPER = LOOPS / "adaptive_2f.xml"  # four-bar (connect) and five-bar (connect), cranks coupled, a tendon motor
WELDED = LOOPS / "weld_4bar.xml"  # a four-bar closed by a weld, a serial finger, three joint motors
PADS = {"adaptive_2f.xml": ("r_pad", "l_pad"), "weld_4bar.xml": ("a_pad", "b_pad")}


def mujoco_at(path: Path, posture: dict[str, float]):
    spec = mujoco.MjSpec.from_file(str(path))
    spec.compiler.boundmass, spec.compiler.boundinertia = 1e-6, 1e-9  # bodies without geoms: no mass
    m = spec.compile()
    m.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    d = mujoco.MjData(m)
    for n, v in posture.items():
        d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]] = v
    mujoco.mj_forward(m, d)
    return m, d


def closure_residual(m, d) -> float:
    eq = d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    return float(np.max(np.abs(d.efc_pos[:d.nefc][eq]))) if eq.any() else 0.0


def object_dim(path: Path, posture: dict[str, float], held: bool = False, locked=()) -> int:
    """MuJoCo's dimension of the object's twists at the posture (the actuators held with `held`, the
    joints `locked` held still)."""
    m, d = mujoco_at(path, posture)
    J_eq = d.efc_J[:d.nefc * m.nv].reshape(d.nefc, m.nv)[d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY]
    pads = PADS[path.name]
    n = n_unknowns = 6 + m.nv + 3 * len(pads)  # unknowns: t, q̇, ρ per contact
    rows = [np.hstack([np.zeros((len(J_eq), 6)), J_eq, np.zeros((len(J_eq), 3 * len(pads)))])]
    for i, pad in enumerate(pads):
        s = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, pad)
        c = d.site_xpos[s]
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, s)
        J = np.vstack([jr, jp - np.cross(jr.T, c).T])  # the tip's twist at the world origin
        R = np.vstack([np.eye(3), -np.array([np.cross(e, c) for e in np.eye(3)]).T])
        row = np.zeros((6, n))
        row[:, :6], row[:, 6:6 + m.nv] = np.eye(6), -J
        row[:, 6 + m.nv + 3 * i:9 + m.nv + 3 * i] = -R
        rows.append(row)
    if held:
        moment = np.zeros((m.nu, m.nv))
        mujoco.mju_sparse2dense(moment, d.actuator_moment, d.moment_rownnz, d.moment_rowadr, d.moment_colind)
        rows.append(np.hstack([np.zeros((m.nu, 6)), moment, np.zeros((m.nu, 3 * len(pads)))]))
    for n in locked:
        row = np.zeros((1, n_unknowns))
        row[0, 6 + m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]] = 1.0
        rows.append(row)
    A = np.vstack(rows)
    _, s, vt = np.linalg.svd(A)
    N = vt[int(np.sum(s > 1e-9 * s[0])):].T
    return int(np.linalg.matrix_rank(N[:6], tol=1e-8)) if N.size else 0


def limits_hold(path: Path, posture: dict[str, float]) -> bool:
    m, _ = mujoco_at(path, {})
    for n, v in posture.items():
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
        lo, hi = m.jnt_range[j]
        if m.jnt_limited[j] and not lo - 1e-9 <= v <= hi + 1e-9:
            return False
    return True


# -- the .hand file ------------------------------------------------------------------------------


def test_gripper_imports_as_a_graph_hand_with_its_coupling_and_tendon(tmp_path, capsys):
    imp = import_model(GRIPPER)
    text = imp.text
    assert "body " in text and "closed-loop" not in text
    # the loops: the cranks' chains are joints of the hand; each connect a ball joint between links
    assert "revolute r_crank along u_r_crank from palm to r_crank" in text
    assert "revolute l_link along u_l_link from l_crank to l_link" in text
    assert "spherical r_pin from r_dist to r_crank" in text and "spherical l_pin from l_dist to l_link" in text
    assert "revolute r_dist along u_r_dist to r_dist" in text  # where the finger meets its loop
    # the cross-side joint equality and the tendon motor
    assert "couple l_crank = 1 * r_crank" in text
    assert "actuate model: (0.5 * r_crank + 0.5 * l_crank)" in text
    assert [f["tip"] for f in imp.report["fingers"]] == ["r_tip", "l_tip"]  # the loops' ends are no fingertips
    hand = tmp_path / "gripper.hand"
    hand.write_text(text)
    main(["check", str(hand)])  # the written file reads back (exit 0)
    assert "error" not in capsys.readouterr().err


# -- at random postures, against MuJoCo ----------------------------------------------------------


def test_a_weld_makes_its_bodies_one_link():
    text = import_model(WELDED).text
    assert "body a_crank a_dist" in text  # a_rod is welded into a_dist's link
    assert "revolute a_rod along u_a_rod from a_crank to a_dist" in text
    assert "revolute a_dist along u_a_dist to a_dist" in text
    assert "actuate model: a_crank b_prox b_dist" in text and "spherical" not in text


@pytest.mark.parametrize("path", [GRIPPER, WELDED], ids=lambda p: p.stem)
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_posture_closes_the_loops_within_the_limits(path, seed):
    imp = import_model(path, dexgroup_options(f"random:{seed}"))
    q = imp.report["posture"]["values"]
    m, d = mujoco_at(path, q)
    assert closure_residual(m, d) < 1e-7  # MuJoCo's own residuals: connects, welds, the joint equality
    assert limits_hold(path, q)
    assert max(abs(v) for v in q.values()) > 0.05  # moved off the reference
    # the coordinates (written to nine digits) are MuJoCo's positions of the joints at that posture
    c = imp.hand.coordinates
    assert c is not None
    j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "a_rod" if path == WELDED else "l_link")
    assert np.allclose(dict(c.points)["a_rod" if path == WELDED else "l_link"], d.xanchor[j], atol=1e-8)


def dexgroup_options(posture: str):
    from dexgroup.models.importer import Options

    return Options(posture=posture)


# The object's dimension, free and with the actuators held, by reasoning: the gripper's right tip
# runs on a curve (a four-bar), its left tip, with its crank tied to the right one, on a curve too
# for each crank angle: one planar motion keeps the tips' distance, and the object turns about the
# line through its two contacts; held, that turn alone. The welded hand's tip a runs on a curve,
# tip b anywhere in the plane: two planar motions and the turn; held, the turn.
EXPECTED = {GRIPPER: (2, 1), WELDED: (3, 1)}


@pytest.mark.slow
@pytest.mark.parametrize("path", [GRIPPER, WELDED], ids=lambda p: p.stem)
@pytest.mark.parametrize("seed", [1, 2])
def test_analyze_agrees_with_mujoco_at_random_postures(capsys, path, seed):
    r = run_json(capsys, "analyze", str(path), "--posture", f"random:{seed}")
    model = r["certificate"]["model"]
    q = model["posture"]["values"]
    m, d = mujoco_at(path, q)
    assert closure_residual(m, d) < 1e-7 and limits_hold(path, q)
    free, held = object_dim(path, q), object_dim(path, q, held=True)  # MuJoCo's, the motors holding still
    assert (free, held) == EXPECTED[path]
    assert model["tangent_dim"] == model["finite_dim"] == free and model["generic"]
    assert r["certificate"]["tangent_dim"] == free  # the architecture, at generic witnesses
    assert r["mobility"]["object"] == free
    (unc,) = model["uncontrolled"]
    assert unc["tangent_dim"] == held
    assert r["actuation"][0]["uncontrollable"]["dim"] == held


def test_a_given_posture_keeps_its_values_and_closes_the_rest():
    q = import_model(GRIPPER, dexgroup_options("r_crank=-0.2")).report["posture"]["values"]
    assert q["r_crank"] == pytest.approx(-0.2, abs=1e-9) and q["l_crank"] == pytest.approx(-0.2, abs=1e-8)
    m, d = mujoco_at(GRIPPER, q)
    assert closure_residual(m, d) < 1e-7 and limits_hold(GRIPPER, q)


def test_at_a_given_configuration_the_loops_are_closed():
    from dexgroup.models.importer import Options

    imp = import_model(GRIPPER, Options(at={"r_crank": -0.2}))
    q = imp.report["posture"]["values"]
    assert q["r_crank"] == pytest.approx(-0.2, abs=1e-9)
    m, d = mujoco_at(GRIPPER, q)
    assert closure_residual(m, d) < 1e-7


def test_a_keyframe_is_closed_too():
    q = import_model(GRIPPER, dexgroup_options("keyframe:half")).report["posture"]["values"]
    m, d = mujoco_at(GRIPPER, q)
    assert closure_residual(m, d) < 1e-7 and limits_hold(GRIPPER, q) and q["r_crank"] != 0


def test_a_weld_to_the_world_is_refused_by_name(tmp_path):
    from dexgroup.errors import DexgroupError

    p = tmp_path / "world.xml"
    p.write_text(WELDED.read_text().replace('<weld name="rigid_coupler" body1="a_dist" body2="a_rod"/>',
                                            '<weld name="to_world" body1="a_rod"/>'))
    with pytest.raises(DexgroupError) as exc:
        import_model(p)
    assert exc.value.label == "closed-loop" and "to_world" in exc.value.message and "world" in exc.value.message


def test_a_given_posture_the_loops_cannot_close_at_is_refused():
    from dexgroup.errors import DexgroupError

    with pytest.raises(DexgroupError) as exc:  # the four-bar has one freedom: two of its joints given
        import_model(GRIPPER, dexgroup_options("r_prox=0.7,r_crank=-0.4"))
    assert exc.value.label == "bad-posture" and "loops do not close" in exc.value.message


# -- schemes: each scheme's uncontrolled dimension, against MuJoCo with its joints locked ---------


def scheme_dims(r: dict):
    """(the joints a scheme actuates, the dimension `schemes` gives it) for every failing scheme."""
    for c in r["schemes"]["failing"]:
        for p in c["products"]:
            for combo in itertools.product(*[f["choices"] for f in p["fingers"]]):
                yield [a.split(":")[0] for choice in combo for a in choice], c["uncontrollable"]["dim"]


@pytest.mark.slow
@pytest.mark.parametrize(("path", "args"), [(WELDED, ["--size", "2"]), (GRIPPER, ["--size", "1", "--certify"])],
                         ids=["weld_4bar", "adaptive_2f"])
def test_schemes_agree_with_mujoco_at_a_random_posture(capsys, path, args):
    r = run_json(capsys, "schemes", str(path), "--posture", "random:2", *args)
    q = r["model"]["posture"]["values"]
    found = list(scheme_dims(r))
    # every scheme of K axes (the gripper's coupled cranks one unit: six axes to choose from, not seven)
    assert len(found) == r["schemes"]["total"] == {WELDED: 15, GRIPPER: 6}[path]
    for axes, dim in found:
        assert dim == object_dim(path, q, locked=axes), axes
    # no scheme controls the object: two point contacts leave the turn about the line through them
    assert r["schemes"]["controlling"] == 0 == r["model"]["rigid"]
    assert object_dim(path, q, locked=[j for j in q]) == 1


@pytest.mark.slow
def test_schemes_minimal_finds_none_as_mujoco_does(capsys):
    r = run_json(capsys, "schemes", str(WELDED), "--posture", "random:1", "--minimal")
    assert r["schemes"]["minimal"] is None
    q = import_model(WELDED, dexgroup_options("random:1")).report["posture"]["values"]
    assert object_dim(WELDED, q, locked=list(q)) == 1  # even every joint locked leaves one turn


def test_a_loop_that_cannot_close_is_refused_by_name(tmp_path):
    from dexgroup.errors import DexgroupError

    # a connect of two sites a centimetre apart across the plane the four-bar moves in
    text = GRIPPER.read_text().replace(
        '<joint name="r_crank" class="pin" range="-0.5 0.7"/>',
        '<joint name="r_crank" class="pin" range="-0.5 0.7"/><site name="crank_end" pos="-0.01 0.01 0.062"/>').replace(
        '<connect name="r_pin" body1="r_dist" body2="r_crank" anchor="0.01 0 0.012"/>',
        '<connect name="r_pin" site1="r_dist_pin" site2="crank_end"/>').replace(
        '<joint name="r_dist" class="pin" range="-0.6 0.9"/>',
        '<joint name="r_dist" class="pin" range="-0.6 0.9"/><site name="r_dist_pin" pos="0.01 0 0.012"/>')
    p = tmp_path / "apart.xml"
    p.write_text(text)
    with pytest.raises(DexgroupError) as exc:
        import_model(p)
    assert exc.value.label == "closed-loop" and "do not close" in exc.value.message and "r_pin" in exc.value.message
    assert "connect" in text.splitlines()[exc.value.span.line - 1]
