"""`dexgroup import`: the real hands of tests/models/real, two coupled models made for
the tests, and bad files.

Expected values are reasoned out here and confirmed by the certificate at the real
geometry (the imported joints at the grasp configuration, `Imported.witness`), not only at
random geometry that satisfies the relations.

Structural mobility (eq. 2 over the imported fingers, point contacts with friction, 3 dof
each, fingers − 1 loops): D'Claw 9 + 9 − 6·2 = 6; Allegro and LEAP 16 + 12 − 6·3 = 10;
Shadow, wrist left out, 22 + 15 − 6·4 = 13. Every finger of these hands is D: three or more
axes of which no three are parallel, after a point contact, span all six twists (e.g.
R(A, a)·G(v)·S(C) with a ∦ v). So the object's displacement set is D, dim 6.
"""

from __future__ import annotations

import json
import subprocess
import sys
from itertools import product as cartesian
from math import comb
from pathlib import Path

import numpy as np
import pytest

import dexgroup
from dexgroup.certificate import lie
from dexgroup.api import analyze
from dexgroup.certificate.certify import certify
from dexgroup.errors import DexgroupError
from dexgroup.derivation.hand_terms import finger_term
from dexgroup.models.importer import Options, import_model
from dexgroup.hand.mobility import mobility
from dexgroup.certificate.chains import chain
from dexgroup.actuation.schemes import survey

REPO = Path(__file__).resolve().parents[1]
MODELS = Path(__file__).parent / "models"
REAL = REPO / "tests" / "models" / "real"  # the real hands' URDFs, with their licences (MANIFEST.md)

# file: (fingers, M, failing schemes of M axes). The failing ones lock two whole fingers,
# leaving the rotation about the line through their contacts, while every other finger
# keeps all six twists. A 4-axis finger keeps them with one axis locked unless the
# remaining three are parallel-flexion-only (locking the abduction axis of an Allegro or
# Shadow finger leaves G(v)·S(C), dim 5); LEAP's fingers have no such axis.
#   D'Claw: 3 fingers of 3; K = 6 = two whole fingers: C(3,2) = 3.
#   Allegro: fingers of 4 axes, three with 3 good single locks, the thumb with 4:
#     two index-type fingers locked: 3 pairs × 3·4 = 36; one and the thumb: 3 × 3·3 = 27; 63.
#   LEAP: 4 good single locks in every finger: C(4,2) pairs × 4·4 = 96.
#   Shadow (FF, MF, RF 4 axes, 3 good single locks; LF 5 axes, 9 good pairs of locks; TH 5,
#     10 good pairs): two of FF/MF/RF: 3 × 3·9·10 = 810; one and LF: 3 × 3·3·10 = 270;
#     one and TH: 3 × 3·3·9 = 243; LF and TH: 3·3·3 = 27; 1350.
HANDS = {
    "robel_dclaw.urdf": (3, 6, 3),
    "allegro_hand_right.urdf": (4, 10, 63),
    "leap_hand_right.urdf": (4, 10, 96),
    "shadow_hand_right.urdf": (5, 13, 1350),
}


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "dexgroup.cli", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300)


@pytest.fixture(scope="module")
def imported():
    # at the import's first random sample, a generic posture (the reference posture, straight
    # fingers, is a singular grasp of most of these hands: test_posture)
    return {name: import_model(REAL / name, Options(posture="random:0")) for name in HANDS}


@pytest.mark.parametrize("name", HANDS)
def test_real_hand_imports_checks_and_analyses(name, imported):
    imp = imported[name]
    fingers, M, _ = HANDS[name]
    assert len(imp.hand.fingers) == fingers
    assert mobility(imp.hand).M == M
    a = analyze(imp.hand)
    assert (str(a.result), a.dim, a.status) == ("{D}", 6, "proved")
    assert a.derivation.relation == "="
    assert a.certificate.finite_dim == 6 and not a.certificate.unstable
    real = certify(imp.hand, witness=imp.witness)  # at the real joints, grasp configuration
    assert (real.tangent_dim, real.finite_dim) == (6, 6)
    # no idle motion beyond M's count: the chain mobility at the real geometry is M
    assert real.chain_mobility == M


def _first_order_failing(hand, w, size: int) -> int:
    """Schemes of `size` locked axes whose fingers' twist spans still share a direction,
    at the witness w: the first-order certificate, scheme by scheme, batched."""
    grams, names = [], []
    for f in hand.fingers:
        axes = [a.name for a in f.axes()]
        by_size: dict[int, list[np.ndarray]] = {}
        for mask in range(1 << len(axes)):
            locked = frozenset(n for b, n in enumerate(axes) if mask >> b & 1)
            J = chain(finger_term(f, locked), w)  # rows: the finger's twists at the grasp
            N = lie.null_space(J) if len(J) else np.eye(6)  # columns: the twists it excludes
            by_size.setdefault(len(locked), []).append(N @ N.T)
        grams.append({k: np.array(v) for k, v in by_size.items()})
        names.append(len(axes))
    failing = 0
    for sizes in cartesian(*[range(n + 1) for n in names]):
        if sum(sizes) != size:
            continue
        total = np.zeros((1, 6, 6))
        for g, k in zip(grams, sizes):
            total = (total[:, None] + g[k][None]).reshape(-1, 6, 6)
        # a common twist: the sum of the excluded projectors is singular. The threshold is the
        # certificate's rank tolerance (σ < 1e-8 relative, so eigenvalues below ~1e-16): at the
        # real Shadow grasp 27 schemes are nearly degenerate (least eigenvalue ~1e-13, σ ~ 3e-7)
        # and the certificate's finite survey finds them rigid.
        failing += int(np.sum(np.linalg.eigvalsh(total)[:, 0] < 1e-15))
    return failing


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n.startswith("shadow") else n for n in HANDS])
def test_real_hand_schemes(name, imported):
    imp = imported[name]
    _, M, failing = HANDS[name]
    s = survey(imp.hand, M)
    assert s.total == comb(len(imp.hand.axes()), M)
    assert s.total - s.controlling == failing
    assert _first_order_failing(imp.hand, imp.witness, M) == failing  # at the real geometry
    # one failing scheme of a proved class, and the certificate's finite survey at the real geometry
    cls = next(c for c in s.classes if not c.outcome.controls and c.outcome.status == "proved")
    scheme = frozenset(next(cls.schemes()))
    assert str(cls.outcome.term).startswith("{R(C_")
    assert certify(imp.hand, witness=imp.witness, locked=scheme).finite_dim == 1


@pytest.mark.slow
@pytest.mark.parametrize("name", HANDS)
def test_real_hand_cli_end_to_end(name, tmp_path):
    out = tmp_path / "imported.hand"
    r = cli("import", str(REAL / name), "-o", str(out))
    assert r.returncode == 0, r.stderr
    _, M, failing = HANDS[name]
    assert "fingers, ok" in cli("check", str(out)).stdout
    assert "{D} (dim 6; proved" in cli("analyze", str(out)).stdout
    r = cli("verify", str(out), "--format", "json")
    assert r.returncode == 0 and json.loads(r.stdout)["certificate"]["finite_dim"] == 6
    r = cli("schemes", str(out), "--format", "json")
    assert r.returncode == 0
    schemes = json.loads(r.stdout)["schemes"]
    assert schemes["total"] - schemes["controlling"] == failing
    # importing again gives the same text, and -o leaves a different file alone
    assert cli("import", str(REAL / name)).stdout == out.read_text()
    out.write_text(out.read_text() + "# mine\n")
    r = cli("import", str(REAL / name), "-o", str(out))
    assert r.returncode == 2 and "not overwritten" in r.stderr and out.read_text().endswith("# mine\n")


def test_structure_of_the_real_hands(imported):
    shadow = imported["shadow_hand_right.urdf"].report
    assert shadow["palm"] == "palm"
    assert [x["joint"] for x in shadow["left_out"]] == ["WRJ2", "WRJ1"]
    assert {x["body"] for x in shadow["skipped_leaves"]} == {"ee_link", "imu"}
    allegro = imported["allegro_hand_right.urdf"]
    assert [x["body"] for x in allegro.report["skipped_leaves"]] == ["wrist"]
    # the index finger's abduction and first flexion axes cross: one universal joint
    assert allegro.report["fingers"][0]["joints"][0] == {"kind": "universal", "point": "joint_0_0_1_0",
                                                         "sources": ["joint_0.0", "joint_1.0"]}
    # LEAP's joints are named 0..15, out of chain order: names sanitised, chain order kept
    leap = imported["leap_hand_right.urdf"].report["fingers"][0]
    assert [j["sources"] for j in leap["joints"]] == [["1"], ["0"], ["2"], ["3"]]
    assert [j["point"] for j in leap["joints"]] == ["j1", "j0", "j2", "j3"]


def test_relations_are_architectural(imported):
    """Allegro's flexion axes of two fingers are parallel at the reference pose (abduction at
    zero) but not in general: a comment, not a relation. A finger's own flexion axes stay
    parallel at every configuration: a relation. D'Claw's measured axes are parallel within
    0.09°: kept at the default tolerance, dropped at a tighter one."""
    allegro = imported["allegro_hand_right.urdf"]
    kept = [r["text"] for r in allegro.report["relations"]]
    assert "parallel joint_1_0 u_joint_2_0 u_joint_3_0" in kept  # (a universal joint's axes: by their joints)
    assert not any("joint_1_0" in r and "joint_5_0" in r for r in kept)
    assert any(r["text"] == "perpendicular x joint_1_0" for r in allegro.report["reference_only"])
    assert "    # perpendicular x joint_1_0    [" in allegro.text
    dclaw = imported["robel_dclaw.urdf"]
    assert "parallel y u_joint_f3_0" in [r["text"] for r in dclaw.report["relations"]]
    tight = import_model(REAL / "robel_dclaw.urdf", Options(tol_deg=0.01))
    assert "parallel y u_joint_f3_0" not in [r["text"] for r in tight.report["relations"]]


def test_at_keeps_the_relations_of_that_grasp():
    """At the reference pose the middle finger points straight (flexion axes along the palm's
    y) and the index finger's tip lies on its own abduction axis: kept for that grasp, and
    the degenerate contact is warned about."""
    imp = import_model(REAL / "allegro_hand_right.urdf", Options(at={}))  # every joint at its reference value
    kept = [r["text"] for r in imp.report["relations"]]
    assert "parallel y joint_5_0 u_joint_6_0 u_joint_7_0" in kept
    assert "given by --at" in imp.text
    assert any("C_link_3_0_tip" in w and "lies on the axis joint_0_0" in w for w in imp.warnings)


# -- coupled models made for the tests ------------------------------------------------


@pytest.mark.parametrize("model", ["mimic_2f.urdf", "tendon_2f.xml"])
def test_coupled_model(model):
    """Two planar RR fingers along y (2F-2RR's architecture): uncoupled, the object moves in
    G(y)·R(C1, line(C1,C2)), dim 4. Finger a's joints are coupled (URDF mimic, 0.8; MJCF
    tendon held at its length, q_prox + q_dist constant, so −1): one parameter fewer and no
    idle motion, so the object's mobility is 3, which the derivation bounds by 4."""
    imp = import_model(MODELS / model, Options(posture="random:0"))
    assert len(imp.hand.couplings) == 1
    c = imp.hand.couplings[0]
    ratio = 0.8 if model.endswith(".urdf") else -1.0
    assert (c.axis.text, [(r, ref.text) for r, ref in c.terms]) == ("a_dist:u_a_dist", [(ratio, "a_prox:u_a_prox")])
    assert mobility(imp.hand).M == 3
    a = analyze(imp.hand)
    assert a.derivation.relation == "⊆" and a.dim == 4
    assert str(a.result) == "{G(y)}·{R(C_a_tip, line(C_a_tip,C_b_tip))}"
    assert a.certificate.finite_dim == 3
    real = certify(imp.hand, witness=imp.witness)
    assert (real.tangent_dim, real.finite_dim, real.chain_mobility) == (3, 3, 3)
    assert "⊆" in a.text() and "outer bound" in a.text()
    assert import_model(MODELS / model, Options(posture="random:0")).text == imp.text  # stable


def test_mimic_model_reports_what_it_skipped():
    imp = import_model(MODELS / "mimic_2f.urdf")
    assert imp.report["skipped_leaves"][0]["body"] == "imu"
    assert "couple a_dist = 0.8 * a_prox    # mimic: a_dist, line 18" in imp.text


def test_tendon_pulled_but_not_held_is_reported_not_coupled(tmp_path):
    text = (MODELS / "tendon_2f.xml").read_text().replace('<equality><tendon tendon1="a_flex"/></equality>', "")
    p = tmp_path / "pulled.xml"
    p.write_text(text)
    imp = import_model(p)
    assert imp.hand.couplings == ()
    assert any("a_motor pulls tendon a_flex" in n for n in imp.report["notes"])
    assert "# note: actuator a_motor pulls tendon a_flex" in imp.text


# -- bad files --------------------------------------------------------------------------

GOOD = (MODELS / "mimic_2f.urdf").read_text()


def _bad(tmp_path, text, name="bad.urdf"):
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(DexgroupError) as exc:
        import_model(p)
    return exc.value


def test_malformed_xml_is_located(tmp_path):
    err = _bad(tmp_path, GOOD.replace("<link name=\"a1\"/>", "<link name=\"a1\">"))
    assert err.label == "malformed-xml" and err.span.line > 1 and "mismatched tag" in err.message


def test_joint_cycle(tmp_path):
    cycle = GOOD.replace('<parent link="palm"/><child link="a1"/>', '<parent link="a2"/><child link="a1"/>')
    err = _bad(tmp_path, cycle)
    assert err.label == "joint-cycle"
    two_parents = GOOD.replace('<parent link="b1"/><child link="b2"/>', '<parent link="b1"/><child link="a2"/>')
    err = _bad(tmp_path, two_parents)
    assert err.label == "joint-cycle" and "child of two joints" in err.message


def test_missing_link(tmp_path):
    err = _bad(tmp_path, GOOD.replace('<child link="b2"/>', '<child link="b_two"/>'))
    assert err.label == "missing-link" and "'b_two'" in err.message
    assert GOOD.splitlines()[err.span.line - 1].strip().startswith("<parent link=\"b1\"/>")


def test_tip_that_is_not_a_body():
    with pytest.raises(DexgroupError) as exc:
        import_model(MODELS / "mimic_2f.urdf", Options(tips=[("a_tipp", None)]))
    assert exc.value.label == "missing-body" and "did you mean 'a_tip'" in exc.value.message
    assert exc.value.path == "<tip>" and "--" not in exc.value.message  # the API speaks no CLI words


def test_a_bad_option_is_named_as_the_option_on_the_command_line():
    r = cli("import", str(MODELS / "mimic_2f.urdf"), "--tip", "a_tipp")
    assert r.returncode == 2 and r.stderr.startswith("--tip: error[missing-body]")


@pytest.mark.parametrize("doctype", [
    '<!DOCTYPE r [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">]>',
    '<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>',
], ids=["entity-bomb", "external-entity"])
def test_entities_are_refused(tmp_path, doctype):
    text = GOOD.replace('<robot name="mimic-2f">', doctype + '\n<robot name="&c;">' if "ENTITY c" in doctype
                        else doctype + '\n<robot name="&x;">')
    err = _bad(tmp_path, text)
    assert err.label == "unsafe-xml" and err.span.line == text.splitlines().index(doctype) + 1


def test_size_limit(tmp_path):
    p = tmp_path / "huge.urdf"
    p.write_text(GOOD.replace("</robot>", "<!--" + "x" * 6_000_000 + "--></robot>"))
    with pytest.raises(DexgroupError) as exc:
        import_model(p)
    assert exc.value.label == "too-large"


def test_names_with_shell_and_latex_metacharacters_are_sanitised(tmp_path):
    evil = GOOD.replace('robot name="mimic-2f"', 'robot name="$(rm -rf ~)\\x&amp;%#{}"') \
               .replace('"a_prox"', '"a;prox`$HOME\\textbf{x}_^~"') \
               .replace('joint="a_prox"', 'joint="a;prox`$HOME\\textbf{x}_^~"')
    p = tmp_path / "evil.urdf"
    p.write_text(evil)
    imp = import_model(p)
    body = [line.split("#")[0] for line in imp.text.splitlines()]
    assert not any(ch in "".join(body) for ch in "$`;\\^~&%"), imp.text
    assert 'hand "__rm -rf ___x_____"' in imp.text  # inert in a quoted name, and in LaTeX
    assert "couple a_dist = 0.8 * a_prox_HOME_textbf_x" in imp.text
    tex = analyze(imp.hand, certificate=False).latex()
    assert "$(rm" not in tex and "`$HOME" not in tex


def test_floating_joint_inside_a_finger_is_refused(tmp_path):
    err = _bad(tmp_path, GOOD.replace('<joint name="a_dist" type="revolute">', '<joint name="a_dist" type="floating">'))
    assert err.label == "bad-joint" and "floating" in err.message and "a_dist" in err.message


def test_connect_across_fingers_is_a_ball_joint_between_their_links(tmp_path):
    text = (MODELS / "tendon_2f.xml").read_text().replace(
        '<equality><tendon tendon1="a_flex"/></equality>',
        '<equality><connect name="fourbar" body1="a2" body2="b2" anchor="0 0 0"/></equality>')
    p = tmp_path / "loop.xml"
    p.write_text(text)
    imp = import_model(p)  # (tests/test_import_loops.py: loops inside fingers, against MuJoCo)
    assert "spherical fourbar from a2 to b2" in imp.text and "body a2 b2" in imp.text
    assert "revolute a_dist along u_a_dist to a2" in imp.text and "revolute b_dist along u_b_dist to b2" in imp.text
    assert [f["tip"] for f in imp.report["fingers"]] == ["a_tip", "b_tip"]


@pytest.mark.slow
def test_cli_bad_file_exits_2_with_a_located_message(tmp_path):
    p = tmp_path / "bad.urdf"
    p.write_text(GOOD.replace('<child link="b2"/>', '<child link="b_two"/>'))
    r = cli("import", str(p))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert f"{p}:" in r.stderr and "error[missing-link]" in r.stderr and "^" in r.stderr
    r = cli("import", str(p), "--format", "json")
    assert r.returncode == 2 and json.loads(r.stdout)["error"] == "missing-link"


def test_shadow_nearly_degenerate_scheme_is_rigid_at_the_real_geometry(imported):
    """One of the 27 schemes whose fingers' excluded twists nearly fail to span at the real
    Shadow grasp (least eigenvalue ~1e-13): the certificate, first order and finite, at the
    real geometry and at the witness, finds the object held."""
    imp = imported["shadow_hand_right.urdf"]
    locked = frozenset(["FFJ4_3:FFJ3", "MFJ4_3:MFJ4", "MFJ4_3:MFJ3", "RFJ4_3:RFJ3", "RFJ1:u_RFJ1", "LFJ5:u_LFJ5",
                        "LFJ4_3:LFJ4", "LFJ4_3:LFJ3", "LFJ2:u_LFJ2", "LFJ1:u_LFJ1", "THJ5_4:THJ4", "THJ3_2:THJ3",
                        "THJ1:u_THJ1"])
    real = certify(imp.hand, witness=imp.witness, locked=locked)
    assert (real.tangent_dim, real.finite_dim) == (0, 0)
    assert certify(imp.hand, locked=locked).finite_dim == 0


def test_mjcf_joint_kinds_and_a_free_root():
    imp = import_model(MODELS / "kinds.xml", Options(posture="random:0"))
    assert imp.report["left_out"] == [{"joint": "float", "kind": "floating", "body": "base"}]
    kinds = [[j["kind"] for j in f["joints"]] for f in imp.report["fingers"]]
    assert kinds == [["prismatic", "spherical"], ["revolute"]]
    assert "range [-0.01745, 0.01745]" in imp.text  # MJCF's default angle unit is the degree
    assert "geom 'geom0' of b_tip: (0.002, 0, 0.01)" in imp.text
    # finger a: T(z)·S(A)·S(C_a), 1 + 3 + 3 dof; finger b: R(B, y)·S(C_b), 1 + 3: M = 11 − 6 = 5.
    # S(A)·S(C_a) is 5-dimensional (they share the rotation about the line A C_a, an idle
    # motion), and T(z) completes it to D; so the object moves as finger b allows: dim 4.
    assert mobility(imp.hand).M == 5
    real, witness = certify(imp.hand, witness=imp.witness), certify(imp.hand)
    assert (real.finite_dim, real.chain_mobility) == (witness.finite_dim, witness.chain_mobility) == (4, 5)


@pytest.mark.parametrize("polycoef,expect", [("0 0.5 0 0 0", "couple a_dist = 0.5 * a_prox"),
                                             ("0 0.5 0.1 0 0", "unsupported-coupling")])
def test_mjcf_joint_equality(tmp_path, polycoef, expect):
    text = (MODELS / "tendon_2f.xml").read_text().replace(
        '<equality><tendon tendon1="a_flex"/></equality>',
        f'<equality><joint joint1="a_dist" joint2="a_prox" polycoef="{polycoef}"/></equality>')
    p = tmp_path / "eq.xml"
    p.write_text(text)
    if expect.startswith("couple"):
        imp = import_model(p)
        assert expect in imp.text and certify(imp.hand).finite_dim == 3
    else:
        with pytest.raises(DexgroupError) as exc:
            import_model(p)
        assert exc.value.label == expect and "not linear" in exc.value.message
        assert "<joint joint1" in text.splitlines()[exc.value.span.line - 1]


def test_many_fingers_relations_by_reasoning(tmp_path):
    """The benchmark's synthetic hand of 8 fingers (benchmarks/bench_import.py). Finger f
    turns about the palm's z, then flexes about three axes along its own u_f, which the first
    joint turns: the first axes are all z; each finger's flexion axes are parallel and
    perpendicular to z; the knuckle, where z meets the first flexion axis, and the contact
    stay in the finger's plane, perpendicular to u_f. The fingers stand at 0.3·f rad round
    z, so no two u_f are parallel or perpendicular (at least 4° from both), and only finger
    0's u_0 lies along the palm's y at the reference pose: a comment."""
    sys.path.insert(0, str(REPO / "benchmarks"))
    from bench_import import synthetic

    n = 8
    p = tmp_path / "s.urdf"
    p.write_text(synthetic(n))
    imp = import_model(p)
    expected = {"parallel z " + " ".join(f"f{f}_j0" for f in range(n))}
    for f in range(n):
        expected |= {f"parallel f{f}_j1 u_f{f}_j2 u_f{f}_j3", f"perpendicular z f{f}_j1",
                     f"perpendicular line(f{f}_j0_1, C_f{f}_tip) f{f}_j1"}
    assert {r["text"] for r in imp.report["relations"]} == expected
    assert {r["text"] for r in imp.report["reference_only"]} == {"perpendicular x f0_j1", "parallel y f0_j1"}
    assert "relations between points are comments" not in imp.text  # a generic witness admits them
    assert import_model(p).text == imp.text
