"""The numeric certificate, on the catalog hands.

Expected values come from reasoning written here, not from the paper. The
invariant description (docs: Mathematics, point invariants) does most of it: a finger whose joints
generate G(u) and whose contact at C is a point with friction (or a soft finger)
constrains the object exactly by `u·(g(C) − C) = 0`, one scalar condition, so its
constraint is 5-dimensional, and n such independent conditions leave 6 − n.
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dexgroup
from dexgroup.certificate import lie
from dexgroup.api import verify
from dexgroup.certificate.certify import certify, grasp_classes
from dexgroup.certificate.witness import make_witness

HANDS = Path(__file__).resolve().parents[1] / "catalogs" / "hands"


def hand(name):
    return dexgroup.load(HANDS / f"{name}.hand")


@pytest.mark.parametrize(
    "name, tangent, finite, chain",
    [
        # Two conditions y·(g(Ci) − Ci) = 0: 6 − 2 = 4; each finger's 5 generators are
        # independent, so no idle motion and the chain mobility is 4 as well.
        pytest.param("2F-2RR", 4, 4, 4, id="2F-2RR"),
        # Fingers 1 and 2 (R(A,z)·R(A,u)·R(B,u)·S(C)) generate D: no condition. The thumb
        # gives x·(g(C3) − C3) = 0: 6 − 1 = 5.
        pytest.param("3F-2UR1RR", 5, 5, 5, id="3F-2UR1RR"),
        # Four conditions, on C1, C3 along u1 and C2, C4 along u2: 6 − 4 = 2.
        pytest.param("4F-4RRR", 2, 2, 2, id="4F-4RRR"),
        # Three conditions z·(g(Ci) − Ci) = 0 on three points: 6 − 3 = 3.
        pytest.param("3F-3RR-planar", 3, 3, 3, id="planar"),
        # Each jaw lets its contact move only along x: g(Ci) − Ci ∥ x, two conditions each;
        # with line(C1, C2) ∥ x what is left is sliding along and turning about that line: 2.
        pytest.param("2F-2P-gripper", 2, 2, 2, id="gripper"),
        # Each D'Claw finger is R(A, a)·R(B, b)·R(D, b)·S(C): six generators spanning D, as
        # eq. (8) of the paper: no condition at all, the object moves freely: 6.
        pytest.param("3F-3RRR-dclaw", 6, 6, 6, id="dclaw"),
        # The cylindrical finger C(A1, z)·R(B1, u1)·S(C1) has six independent generators (D);
        # the helical finger H·R·S has five: one condition on the object: 5.
        pytest.param("2F-1CR1HR", 5, 5, 5, id="cylindrical-helical"),
    ],
)
def test_object_mobility(name, tangent, finite, chain):
    c = certify(hand(name))
    assert (c.tangent_dim, c.finite_dim, c.chain_mobility) == (tangent, finite, chain)
    assert not c.branch_point and c.unstable == []


def test_contacts_at_one_level_make_a_singular_grasp():
    """With C3 − C1 ∥ u2 and C4 − C2 ∥ u1, the first-order conditions
    u1·(ω × (C3 − C1)) = 0 and u2·(ω × (C4 − C2)) = 0 both say ω·z = 0, so only three
    of the four are independent at the grasp: a 3-dimensional tangent space. Any motion
    moves the contacts off their common levels, the four conditions become independent
    again, and nearby the set is 2-dimensional: the grasp is a singular point."""
    c = certify(hand("4F-4RRR-level"))
    assert (c.tangent_dim, c.finite_dim) == (3, 2)
    assert c.branch_point


def test_grasp_classes_of_2f_2rr():
    """Two hard contacts constrain 3 + 3 translation components; 4 joints.
    N(Gᵀ): object twists that move neither contact point, the rotation about line C1C2: 1.
    N(G): the squeeze along C1C2: 1. J is 6×4 of rank 4: N(J) = 0, N(Jᵀ) = 2. No force is
    both internal and unresisted by the joints: hyperstatic 0."""
    h = hand("2F-2RR")
    assert grasp_classes(h, make_witness(h, 0)) == {
        "redundant": 0, "indeterminate": 1, "graspable": 1, "defective": 2, "hyperstatic": 0,
    }


@pytest.mark.parametrize(
    "name, claim, holds",
    [
        # G(y) keeps y-levels; a rotation about the line C1C2 fixes both contacts; 3 + 1 = 4.
        pytest.param("2F-2RR", "{G(y)}·{R(C1, line(C1,C2))}", True, id="2F-true", marks=pytest.mark.slow),
        pytest.param("2F-2RR", "{G(x)}·{R(C1, line(C1,C2))}", False, id="2F-wrong-plane",
                     marks=pytest.mark.slow),
        pytest.param("3F-2UR1RR", "{G(x)}·{S(C3)}", True, id="3F-true"),
        # Eq. (20) of the paper: a rotation about line C1C2 moves C3 off its u1-level.
        pytest.param("4F-4RRR", "{T(z)}·{R(C1, line(C1,C2))}", False, id="paper-eq20", marks=pytest.mark.slow),
        # Eq. (23): 3-dimensional, but the set is 2-dimensional near the grasp.
        pytest.param("4F-4RRR-level", "{T(z)}·{R(C1, u2)}·{R(C2, u1)}", False, id="paper-eq23",
                     marks=pytest.mark.slow),
    ],
)
def test_claims(name, claim, holds):
    _, _, cmp = verify(hand(name), claim)
    assert cmp.verdict == ("holds" if holds else "fails")


@pytest.mark.slow
def test_paper_eq20_fails_by_tangent_not_dimension():
    _, _, cmp = verify(hand("4F-4RRR"), "{T(z)}·{R(C1, line(C1,C2))}")
    assert (cmp.lhs_dim, cmp.rhs_dim) == (2, 2)
    assert not cmp.same_tangent and not cmp.rhs_in_lhs


def test_witness_satisfies_relations_and_nothing_more():
    h = hand("4F-4RRR-level")
    w = make_witness(h, 5)
    d = lambda n: w.direction(dexgroup.algebra.terms.Dir(n))
    c = w.points
    assert np.linalg.norm(np.cross(c["C3"] - c["C1"], d("u2"))) < 1e-9
    assert np.linalg.norm(np.cross(c["C4"] - c["C2"], d("u1"))) < 1e-9
    assert abs(d("u1") @ d("u2")) < 1e-9 and abs(d("u1") @ d("z")) < 1e-9
    # undeclared: C1C2 is neither parallel nor perpendicular to u1
    l12 = c["C2"] - c["C1"]
    assert abs(l12 @ d("u1")) > 1e-3 * np.linalg.norm(l12)
    assert np.allclose(make_witness(h, 5).points["A1"], w.points["A1"])
    assert not np.allclose(make_witness(h, 6).points["A1"], w.points["A1"])


def test_exp_log_and_adjoint():
    from scipy.linalg import expm

    rng = np.random.default_rng(3)
    xi, h = rng.normal(size=6), lie.exp(rng.normal(size=6))
    X = np.zeros((4, 4))
    X[:3, :3], X[:3, 3] = lie.hat(xi[:3]), xi[3:]
    assert np.allclose(lie.exp(xi, 0.7), expm(0.7 * X))
    assert np.allclose(lie.exp(lie.log(lie.exp(xi, 0.7))), lie.exp(xi, 0.7))
    assert np.allclose(h @ lie.exp(xi) @ np.linalg.inv(h), lie.exp(lie.adjoint(h) @ xi))


def run(*args):
    return subprocess.run([sys.executable, "-m", "dexgroup.cli", *args], capture_output=True, text=True)


@pytest.mark.slow
def test_verify_cli_json():
    r = run("verify", str(HANDS / "4F-4RRR-level.hand"), "--format", "json", "--claim", "{T(z)}·{R(C1, u2)}·{R(C2, u1)}")
    assert r.returncode == 1, r.stderr  # the claim does not hold
    data = json.loads(r.stdout)
    assert data["certificate"]["branch_point"] is True
    assert data["claim"] | {} and data["claim"]["holds"] is False and data["claim"]["set_dim"] == 2


def test_claim_naming_an_unknown_point_is_an_error():
    r = run("verify", str(HANDS / "2F-2RR.hand"), "--claim", "{G(y)}·{R(C9, line(C1,C2))}")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "C9" in r.stderr and "^^" in r.stderr


def test_the_caret_of_a_claims_unknown_name_is_under_the_name():
    """`{S(C)}` after a `C1`: the caret stands under the C of S(C), not inside C1."""
    from support import caret_columns

    claim = "{G(y)}·{R(C1, line(C1,C2))}·{S(C)}"
    r = run("verify", str(HANDS / "2F-2RR.hand"), "--claim", claim)
    assert r.returncode == 2 and "the claim names 'C'" in r.stderr
    [(line, col)] = caret_columns(r.stderr)
    assert line == claim and col == claim.index("S(C)") + 3


def test_a_claim_with_a_definite_counterexample_does_not_hold():
    """R(C1, line(C1, C2))·G(y) has the set's dimension and tangent space, and is not the set: a
    sampled element of each is not in the other, every solve settling away from it. That is a
    counterexample, not an inconclusive check (issue 21, item 9)."""
    r = run("verify", str(HANDS / "2F-2RR.hand"), "--claim", "{R(C1, line(C1,C2))}·{G(y)}")
    assert r.returncode == 1, r.stderr
    claim = r.stdout[r.stdout.index("claim "):]
    assert "does not hold:" in claim and "inconclusive" not in claim
    assert "a sampled element of the claim is not in the set (every solve settled away from it)" in claim
    _, _, cmp = verify(hand("2F-2RR"), "{R(C1, line(C1,C2))}·{G(y)}")
    assert (cmp.lhs_dim, cmp.rhs_dim, cmp.same_tangent, cmp.definite, cmp.verdict) == (4, 4, True, True, "fails")


# Random hand 7 of benchmarks/random_hands.py at seed 3171: finger 1 reaches D, finger 2 is three
# rotations along y and a hard contact, so the set is G(y)·S(C2) = G(y)·S2(C2) near the grasp.
GLIDING_FINGER = """hand "random-3171-7" {
    finger 1 { cylindrical E1 along z  revolute A1 along y  contact C1 point-with-friction }
    finger 2 { revolute A2 along u2  revolute B2 along v2  contact C2 point-with-friction }
    perpendicular y z
    parallel u2 y
    parallel u2 v2
}
"""


def test_membership_compares_germs_where_the_witness_is_nearly_singular():
    """At seed 0, y is nearly tangent to the contact at C2 (y·n = 0.08), so the product
    G(y)·R(C2, t1)·R(C2, t2) reaches only a small neighbourhood of the identity: a sampled finite
    motion of the hand lies just beyond it, where every solve settles away. That is no
    counterexample to an equality of germs: the same motion a quarter of the way along its path is
    found, and the proved set passes (it was refuted, and the analysis contradicted, before)."""
    from dexgroup.algebra.terms import Dir
    from dexgroup.certificate import membership
    from dexgroup.language.expressions import parse_term

    h = dexgroup.parse_text(GLIDING_FINGER, "random.hand")
    w = make_witness(h, 0)
    t1, t2 = w.tangents["C2"]
    assert abs(w.direction(Dir("y")) @ np.cross(t1, t2)) < 0.1
    verdict, detail = membership.check_membership(parse_term("{G(y)}·{S2(C2)}"), h)
    assert verdict == "holds" and "at seed 0" in detail, detail
    # and a set of the same dimension and tangent space that is not the hand's is still refuted
    assert membership.check_membership(parse_term("{S2(C2)}·{G(y)}"), h)[0] == "fails"


def test_membership_refutes_at_the_first_seed_with_a_definite_counterexample(monkeypatch):
    """A definite counterexample at seed 0 is not outvoted by a later seed (issue 21, item 3);
    only a solve that did not settle is asked again at the next."""
    from dexgroup.certificate import membership
    from dexgroup.language.expressions import parse_term

    h = hand("2F-2RR")
    verdict, detail = membership.check_membership(parse_term("{R(C1, line(C1,C2))}·{G(y)}"), h)
    assert verdict == "fails" and "at seed 0" in detail and "settled away" in detail
    assert membership.check_membership(parse_term("{G(y)}·{R(C1, line(C1,C2))}"), h)[0] == "holds"
    seen = []
    monkeypatch.setattr(membership, "locate", lambda *a, **k: seen.append(1) or "unknown")
    verdict, detail = membership.check_membership(parse_term("{G(y)}·{R(C1, line(C1,C2))}"), h)
    assert verdict == "inconclusive" and len(seen) == len(membership.MEMBERSHIP_SEEDS)  # each seed asked once
