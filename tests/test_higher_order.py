"""The higher-order local analysis at singular grasps (`dexgroup.certificate.higher_order`).

Expected values come from reasoning, and an independent computation confirms
them: a continuation that holds the object's displacement, projected on its
tangent space at the grasp, at t·ξ for a tangent twist ξ, and solves the rest by
least squares with exponentials and logarithms only (no brackets). A finite
motion tangent to ξ leaves a residual at rounding level; a twist that is a
motion to first order only leaves one that grows like t².
"""

import numpy as np
import pytest
from scipy.optimize import least_squares

from dexgroup.certificate import lie
from dexgroup.api import analyze
from dexgroup.certificate.certify import certify, closed_chain
from dexgroup.certificate.higher_order import analyze_chains, name_span, velocity_series
from dexgroup.certificate.numeric import generic_dim
from dexgroup.algebra.terms import Dir
from dexgroup.language.expressions import parse_term
from dexgroup.certificate.witness import make_witness
from support import catalog_hand

LEVEL = "4F-4RRR-level"
SEEDS = range(5)


def continuation(cc, xi: np.ndarray, T: np.ndarray, t: float) -> float:
    """Least-squares residual of the closure with P_T log g(Θ) held at t·ξ."""
    n = sum(cc.sizes)
    K = lie.null_space(cc.constraint_matrix(np.zeros(n)))
    X1 = cc.chains[0].T
    k = K @ np.linalg.lstsq(X1 @ K[: cc.sizes[0]], xi, rcond=None)[0]  # the chain motion that moves the object by ξ

    def res(Theta):
        return np.concatenate([cc.residual(Theta), T.T @ lie.log(cc.displacement(Theta)) - t * (T.T @ xi)])

    sol = least_squares(res, t * k, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
    return float(np.linalg.norm(res(sol.x)))


def twist(w, name: str) -> np.ndarray:
    """R(P, d) or T(d) at the witness, as a unit twist."""
    kind, args = name[0], name[2:-1].split(", ")
    if kind == "T":
        return lie.translation_twist(w.direction(Dir(args[0])))
    xi = lie.rotation_twist(w.point(args[0]), w.direction(Dir(args[1])))
    return xi / np.linalg.norm(xi)


def test_bracket_series_matches_the_chain_along_a_curve():
    """The bracket recursion against the spatial Jacobian evaluated along θ(t) = t q₁ + t² q₂ + t³ q₃:
    the truncated series of V(t) = J(θ(t)) θ̇(t) to order t³ errs by O(t⁴)."""
    rng = np.random.default_rng(4)
    X = np.array([lie.rotation_twist(rng.normal(size=3), (u := rng.normal(size=3)) / np.linalg.norm(u)) for _ in range(5)])
    q = rng.normal(size=(4, 5))
    q[3] = 0
    d = q * np.arange(1, 5)[:, None]
    series = velocity_series(X, d)
    errors = []
    for t in (1e-2, 2e-2):
        theta = sum(q[k] * t ** (k + 1) for k in range(4))
        dtheta = sum(d[k] * t**k for k in range(4))
        exact = lie.spatial_jacobian(X, theta) @ dtheta
        errors.append(np.linalg.norm(exact - sum(series[k] * t**k for k in range(4))))
    assert errors[0] < 1e-5 and 10 < errors[1] / errors[0] < 22  # ~ t⁴: doubling t gives ~16×


def test_eq23_is_a_branch_point_of_two_planes():
    """Eqs. (21) and (22) constrain the object to G(u1)·R(C1, u2) and G(u2)·R(C2, u1). T(z)
    lies in both G(u1) and G(u2) (z ⊥ u1, u2), R(C1, u2) lies in G(u2) and R(C2, u1) in G(u1);
    so T(z)·R(C1, u2) and T(z)·R(C2, u1) are 2-dimensional parts of the set, meeting along
    T(z). Their tangent spaces span the 3-dimensional tangent space at the grasp, which is
    therefore no manifold: two branches, each tangent to its own plane."""
    h = catalog_hand(LEVEL)
    for seed in SEEDS:
        w = make_witness(h, seed)
        local = analyze_chains(closed_chain(h, w).chains)
        assert (local.verdict, local.order, local.dim, local.tangent_dim) == ("branch-point", 2, 2, 3)
        spans = sorted(name_span(b.tangent, w) for b in local.branches)
        assert spans == [(["T(z)", "R(C1, u2)"], 0), (["T(z)", "R(C2, u1)"], 0)]


def test_eq23_continuation_finite_along_the_branches_first_order_between_them():
    h = catalog_hand(LEVEL)
    w = make_witness(h, 0)
    cc = closed_chain(h, w)
    T = cc.object_tangent(np.zeros(sum(cc.sizes)))
    on = twist(w, "R(C1, u2)") + twist(w, "T(z)")
    off = twist(w, "R(C1, u2)") + twist(w, "R(C2, u1)")
    assert continuation(cc, on, T, 0.02) < 1e-10
    r = [continuation(cc, off, T, t) for t in (0.01, 0.02)]
    assert r[0] > 1e-6 and 3 < r[1] / r[0] < 5  # ~ t²


@pytest.mark.slow
@pytest.mark.parametrize("pair", [("A1", "A3"), ("A1", "A2")])
def test_level_pairs_are_rigid_at_second_order(pair):
    """Locking two axes leaves one first-order motion (3 − 2). It is off both branches of
    eq. (23) (it is a combination of T(z), R(C1, u2) and R(C2, u1) that the locks pick,
    not a branch direction), so the second-order obstruction is nonzero: rigid at order 2.
    The continuation confirms it: its residual grows like t², either way along the
    first-order twist (a basis vector's sign is arbitrary), for t small enough that the
    third-order terms are negligible (at t = 0.02 one sign of seed 2's leaves that regime)."""
    h = catalog_hand(LEVEL)
    locked = frozenset(a.name for a in h.axes() if a.name.split(":")[0] in pair)
    for seed in SEEDS:
        w = make_witness(h, seed)
        cc = closed_chain(h, w, locked)
        local = analyze_chains(cc.chains)
        assert (local.verdict, local.order, local.dim, local.tangent_dim) == ("rigid", 2, 0, 1)
        assert local.numbers["obstruction"] > 1e-5
        T = cc.object_tangent(np.zeros(sum(cc.sizes)))
        for xi in (T[:, 0], -T[:, 0]):
            r = [continuation(cc, xi, T, t) for t in (0.005, 0.01)]
            assert r[0] > 1e-8 and 3 < r[1] / r[0] < 5
        # the first-order twist is not the paper's R(C1, u2), nor any named one
        assert name_span(T, w) == ([], 1)


@pytest.mark.parametrize("pair", [("A1", "A3"), ("A1", "A2")])
def test_analyze_actuate_is_stable_and_explained(pair):
    h = catalog_hand(LEVEL)
    a = analyze(h, actuate=list(pair))
    c = a.certificate
    assert (c.finite_dim, c.tangent_dim, c.unstable, c.branch_point, c.singular) == (0, 1, [], False, True)
    assert all(not r.sampled and r.local.verdict == "rigid" for r in c.seeds)
    text = a.text()
    assert "rigid at order 2" in text and "agrees with dim 0" in text and "UNSTABLE" not in text
    assert a.dim == 0  # the unreduced step's dimension from the same local analysis


def test_a_finite_motion_behind_a_redundant_constraint():
    """S(A) ∩ S(B) is the rotation about the line AB: one first-order motion, one redundant
    closure condition (c = 1), and an obstruction that vanishes at every order. The analysis
    goes to the highest order it resolves, then solves the reduced equation: a finite motion."""
    h = catalog_hand("2F-2RR")
    w = make_witness(h, 0)
    t = parse_term("{S(C1)} ∩ {S(C2)}")
    from dexgroup.certificate.chains import closed_chain as term_chain

    local = analyze_chains(term_chain(t, w).chains)
    assert (local.verdict, local.dim, local.kernel, local.cokernel) == ("finite", 1, 1, 1)
    assert local.order >= 3 and local.numbers["reduced_residual"] < 1e-11
    assert name_span(local.branches[0].tangent, w) == (["R(C1, line(C1,C2))"], 0)
    assert generic_dim(t, w, np.random.default_rng(0)) == 1


@pytest.mark.parametrize("name", ["2F-2RR", "3F-2UR1RR", "4F-4RRR", "5F-21axes"])
def test_regular_grasps_are_decided_at_first_order(name):
    """Where the closure Jacobian is onto, the implicit function theorem gives a manifold of
    the kernel's dimension; idle motions of redundant fingers are fibres, not object motion."""
    c = certify(catalog_hand(name))
    assert all(r.local.verdict == "finite" and r.local.order == 1 and not r.sampled for r in c.seeds)
    assert c.local_lines() == []


@pytest.mark.slow
def test_schemes_certify_settles_every_pair_of_the_level_hand():
    """Each of the 66 pairs is rigid at order 2 (each leaves one first-order motion, off both
    branches): all control the object, none unstable, none by sampling."""
    from dexgroup.actuation.schemes import certify_failing, survey

    s = survey(catalog_hand(LEVEL), 2)
    certify_failing(s)
    assert s.controlling == 66 and not s.failing()
    assert all(c.outcome.status == "certified" and c.outcome.verdict.startswith("rigid at order 2") for c in s.classes)


def test_a_first_order_coincidence_of_two_chains_is_rigid_at_second_order():
    """R(A, u) against R(B, u)·T(v) with v ∥ u × (A − B): to first order the rotation about A
    is the rotation about B plus a translation along v, so one first-order motion, and the
    closure has four self-stresses (6 − 2). At second order rot_B(θ)⁻¹·rot_A(θ) translates by
    (Rᵀ − I)(A − B), whose θ² term lies along A − B, not along v: rigid at order 2."""
    rng = np.random.default_rng(2)
    A, B, u = rng.normal(size=3), rng.normal(size=3), np.array([0.0, 0.0, 1.0])
    v = np.cross(u, A - B)
    chains = [np.array([lie.rotation_twist(A, u)]),
              np.array([lie.rotation_twist(B, u), lie.translation_twist(v / np.linalg.norm(v))])]
    local = analyze_chains(chains)
    assert (local.kernel, local.cokernel, local.verdict, local.order, local.dim) == (1, 4, "rigid", 2, 0)


class _Stub:
    """A kernel of three first-order motions whose object twists are the first three of six."""

    K = np.eye(3)

    @staticmethod
    def object_twist(q):
        return np.concatenate([q, np.zeros(3)])


@pytest.mark.parametrize(
    "eigenvalues, verdict, dim",
    [
        ((1.0, -2.0, 0.0), "branch-point", 2),  # rank 2, indefinite: (x₁ − √2 x₂)(x₁ + √2 x₂)
        ((1.0, 1.0, -1.0), "cone", 2),  # x₁² + x₂² = x₃²: one branch, a circular cone
        ((1.0, 0.0, 0.0), "undecided", None),  # x₁² = 0: every zero degenerate, order 2 says nothing
    ],
)
def test_one_self_stress_is_classified_by_its_form(eigenvalues, verdict, dim):
    from dexgroup.certificate.higher_order import _one_form

    local = _one_form(_Stub, np.diag(eigenvalues), {}, dict(tangent_dim=3, kernel=3, cokernel=1))
    assert (local.verdict, local.dim) == (verdict, dim)
    if verdict == "branch-point":
        def unit(n):
            n = np.ravel(n) / np.linalg.norm(n)
            return tuple(np.round(n * np.sign(n[0]), 6))

        normals = sorted(unit(lie.null_space(b.tangent[:3].T)) for b in local.branches)  # each plane's normal
        assert normals == sorted(unit(n) for n in ([1, -np.sqrt(2), 0], [1, np.sqrt(2), 0]))


def test_verify_reports_the_branches():
    import json
    import subprocess
    import sys

    from support import HANDS_DIR

    r = subprocess.run([sys.executable, "-m", "dexgroup.cli", "verify", str(HANDS_DIR / f"{LEVEL}.hand"), "--format", "json"],
                       capture_output=True, text=True)
    local = json.loads(r.stdout)["certificate"]["local"]
    assert (local["verdict"], local["order"], local["dim"]) == ("branch-point", 2, 2)
    assert [b["dim"] for b in local["branches"]] == [2, 2]


def _stretched_arm(points) -> np.ndarray:
    """A planar arm of revolutes about z through the given points (x, y, 0)."""
    z = np.array([0.0, 0.0, 1.0])
    return np.array([lie.rotation_twist(np.array([x, y, 0.0]), z) for x, y in points])


def _log_rank(chain: np.ndarray, theta: np.ndarray, h: float = 1e-6) -> int:
    """Rank of θ ↦ log g(θ) by central differences of exponentials (no brackets, no Jacobian)."""
    cols = []
    for j in range(len(theta)):
        e = np.zeros(len(theta))
        e[j] = h
        cols.append((lie.log(lie.forward(chain, theta + e)[0]) - lie.log(lie.forward(chain, theta - e)[0])) / (2 * h))
    s = np.linalg.svd(np.column_stack(cols), compute_uv=False)
    return int(np.sum(s > 1e-6 * s[0]))


SPATIAL = np.vstack([np.eye(6)[3:] @ np.eye(6), np.eye(6)[:3]])  # three rotations about the origin, three translations


def test_a_finger_singular_at_the_grasp_moves_the_object_by_its_generic_rank():
    """Finger 1 reaches every displacement (six independent twists), so the object moves as
    finger 2 does. Finger 2 is a planar 3R arm stretched along x: at the grasp its three
    twists span only R(z) and T(y) (rank 2), but bent it reaches an open set of planar
    displacements, so the object's set near the grasp is 3-dimensional (the arm's workspace,
    one side of the stretched pose), its tangent space at the grasp 2-dimensional. Exponentials
    confirm the rank 3 a little off the grasp."""
    arm = _stretched_arm([(0, 0), (1, 0), (2, 0)])
    local = analyze_chains([SPATIAL, arm])
    assert local.singular_fingers == [1]
    assert (local.verdict, local.order, local.dim, local.tangent_dim, local.kernel, local.chain_dim) == (
        "finite-image", 1, 3, 2, 3, 3)
    assert _log_rank(arm, np.zeros(3)) == 2 and _log_rank(arm, np.array([0.0, 0.03, -0.02])) == 3
    assert "rank 3 on the chain's set near the grasp" in local.describe()


def test_a_singular_finger_with_an_idle_motion():
    """Finger 2 is the stretched arm then a prismatic joint along y: T(y) lies in the arm's
    span at the grasp (rank 2 of 4) and the chain is planar (rank ≤ 3 anywhere), so the finger
    is singular with one idle motion nearby. Finger 1 is a local diffeomorphism onto
    displacements, so the chain's set is finger 2's joint space (dimension 4) and the object's
    set is the chain's planar workspace (dimension 3)."""
    chain = np.vstack([_stretched_arm([(0, 0), (1, 0), (2, 0)]), lie.translation_twist(np.array([0.0, 1.0, 0.0]))])
    local = analyze_chains([SPATIAL, chain])
    assert (local.verdict, local.dim, local.tangent_dim, local.chain_dim) == ("finite-image", 3, 2, 4)
    assert _log_rank(chain, np.array([0.0, 0.03, -0.02, 0.01])) == 3


def test_a_bent_finger_is_cut_not_imaged():
    """Negative control: the same arm bent (points (0, 0), (1, 0), (1, 1)) has rank 3 at the
    grasp and nearby: it is cut to independent twists (none to cut here), chain and object
    motions correspond one to one, and the verdict is the plain `finite` of a submersion."""
    local = analyze_chains([SPATIAL, _stretched_arm([(0, 0), (1, 0), (1, 1)])])
    assert (local.verdict, local.order, local.dim, local.singular_fingers, local.chain_dim) == ("finite", 1, 3, [], None)


def test_a_singular_finger_on_a_chain_that_is_not_a_manifold_stays_undecided():
    """Negative control: the image argument needs the chain's set to be a manifold. Given the
    chain of the first test as if its verdict were a cone (one branch, not smooth), the object's
    set stays undecided, and says why; the same chain as `finite` is imaged."""
    from dexgroup.certificate.higher_order import Branch, Local, _Loops, _object_image, reduce_fingers

    chains, idle, singular = reduce_fingers([SPATIAL, _stretched_arm([(0, 0), (1, 0), (2, 0)])])
    loops = _Loops(chains)
    base = dict(tangent_dim=2, kernel=3, cokernel=0, singular_fingers=singular)
    cone = Local("cone", 2, 2, branches=[Branch(2, np.zeros((6, 2)), smooth=False)], **base)
    local = _object_image(loops, cone, sum(idle))
    assert (local.verdict, local.dim) == ("undecided", None)
    assert "not in one-to-one correspondence" in local.reason and "not a manifold" in local.reason
    finite = Local("finite", 1, 3, reason="order 1", **base)
    assert _object_image(loops, finite, sum(idle)).verdict == "finite-image"


FRICTIONLESS_ON_FLEXION = """hand "frictionless-on-flexion" {
    finger 1 { revolute A1 along x  revolute B1 along v1  revolute D1 along w1  contact C1 soft-finger }
    finger 2 { revolute A2 along u2  revolute B2 along v2  contact C2 point-without-friction normal u2 }
    parallel x v1
    parallel x w1
    parallel u2 x
    parallel u2 v2
}
"""


def test_a_frictionless_fingertip_on_its_flexion_axis_is_decided_without_sampling():
    """Finger 2 flexes about x and its frictionless contact's normal is x: at the grasp the
    plane it may slide in holds its flexion twists' translations, so the finger's rank is
    lower there than nearby, and the object's tangent space (4) is smaller than its set.
    The closure is a submersion, so the chain's set is a manifold; the object's set is its
    image, of the rank the object's displacement has there. The survey of sampled nearby
    configurations (the fallback this replaces) finds the same dimension and chain mobility."""
    from dexgroup import loads

    h = loads(FRICTIONLESS_ON_FLEXION)
    c = certify(h)
    assert all(not r.sampled and r.local.verdict == "finite-image" for r in c.seeds)
    assert (c.tangent_dim, c.finite_dim, c.chain_mobility, c.unstable) == (4, 5, 6, [])
    assert c.seeds[0].local.singular_fingers == [1]
    rng = np.random.default_rng(7)
    w = make_witness(h, 0)
    cc = closed_chain(h, w)
    dims, mobs = [], []
    while len(dims) < 8:
        Theta = cc.sample(rng, 0.3)
        if Theta is not None:
            dims.append(cc.object_tangent(Theta).shape[1])
            mobs.append(cc.chain_mobility(Theta))
    assert (max(dims), max(mobs)) == (5, 6)


def test_seeds_that_differ_only_in_the_order_reached_are_not_unstable():
    """`UNSTABLE` is for seeds that disagree in a verdict or a dimension: rigid at order 2 at one
    seed and at order 3 at another is one verdict. A different dimension is unstable."""
    from dexgroup.certificate.certify import SeedReport, unstable
    from dexgroup.certificate.higher_order import Local

    def report(seed, order, dim=0):
        local = Local("rigid", order, dim, tangent_dim=1, kernel=1, cokernel=1)
        return SeedReport(seed, 1, dim, [], 0, 0, {"1": 0}, {}, local)

    assert unstable([report(0, 2), report(1, 3), report(2, 2)]) == []
    assert unstable([report(0, 2), report(1, 2, dim=1)]) == ["finite_dim", "verdict"]
