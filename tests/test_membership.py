"""The numeric membership machinery: chain evaluation, the least-squares solve, paths."""

import numpy as np
import pytest

from dexgroup.certificate import lie
from dexgroup.certificate.numeric import MEMBER_TOL, follows_path
from dexgroup.certificate.solve import least_squares
from dexgroup.language.expressions import parse_term
from dexgroup.certificate.witness import make_witness

from support import catalog_hand


def _rodrigues_chain(C, theta):
    """The chain one exponential at a time, with lie.exp (the scalar formula)."""
    g, cols = np.eye(4), []
    for xi, t in zip(C, theta):
        cols.append(lie.adjoint(g) @ xi)
        g = g @ lie.exp(xi, t)
    return g, np.array(cols).T.reshape(6, -1)


@pytest.mark.parametrize("n", [0, 1, 3, 7])
def test_forward_is_the_product_of_exponentials_and_its_jacobian(n):
    rng = np.random.default_rng(n)
    C = rng.normal(size=(n, 6))
    if n:
        C[0, :3] = 0  # a translation among the rotations and screws
    for theta in (rng.uniform(-1, 1, n), np.full(n, 1e-14)):  # also exp's first-order branch
        g, J = lie.forward(C, theta)
        g0, J0 = _rodrigues_chain(C, theta)
        assert np.allclose(g, g0, atol=1e-13) and np.allclose(J, J0, atol=1e-13)
        assert np.allclose(lie.product(C, theta), g0, atol=1e-13)
        assert np.allclose(lie.inverse(g) @ g, np.eye(4), atol=1e-13)
    if n:  # the Jacobian is d/dθ of the displacement, in the palm frame: (dg) g⁻¹
        theta, h = rng.uniform(-1, 1, n), 1e-6
        for i in range(n):
            e = np.eye(n)[i] * h
            dg = (lie.product(C, theta + e) - lie.product(C, theta - e)) / (2 * h) @ lie.inverse(lie.product(C, theta))
            twist = np.concatenate([[dg[2, 1], dg[0, 2], dg[1, 0]], dg[:3, 3]])
            assert np.allclose(twist, lie.spatial_jacobian(C, theta)[:, i], atol=1e-7)


def test_one_exps_call_for_several_chains_gives_each_chain_its_own_numbers_to_the_bit():
    """Closed chains and linkages take every joint's exponential from one `exps` call and each
    chain's slice of it (`forward_from`): the same numbers as a call per chain, so batching them
    changed no answer. A translation, a screw and exp's first-order branch among them."""
    rng = np.random.default_rng(5)
    sizes = [1, 3, 5, 2]
    C = rng.normal(size=(sum(sizes), 6))
    C[2, :3] = 0
    for theta in (rng.uniform(-2, 2, len(C)), np.where(np.arange(len(C)) % 2, 1e-14, 0.3)):
        E = lie.exps(C, theta)
        cut = np.cumsum([0] + sizes)
        for a, b in zip(cut, cut[1:]):
            g, J = lie.forward_from(C[a:b], E[a:b])
            g0, J0 = lie.forward(C[a:b], theta[a:b])
            assert np.array_equal(g, g0) and np.array_equal(J, J0)


def _solve_for(C, h, x0):
    def f(theta):
        g, J = lie.forward(C, theta)
        gi = lie.inverse(g)
        return lie.log(gi @ h), -lie.adjoint(gi) @ J

    return least_squares(f, x0)


def test_least_squares_finds_a_reachable_displacement_of_a_redundant_chain():
    rng = np.random.default_rng(3)
    C = rng.normal(size=(7, 6))  # seven joints for six residuals: a redundant chain
    for _ in range(5):
        target = rng.uniform(-0.5, 0.5, 7)
        x, residual = _solve_for(C, lie.product(C, target), np.zeros(7))
        assert residual < 1e-12
        assert np.allclose(lie.product(C, x), lie.product(C, target), atol=1e-11)


def test_least_squares_does_not_reach_what_the_chain_cannot():
    """Two revolutes reach a two-dimensional set: a generic displacement stays far from it,
    and the solve says so (its residual is its best, not a pretended zero)."""
    rng = np.random.default_rng(4)
    C = np.array([lie.rotation_twist(rng.normal(size=3), [0, 0, 1.0]), lie.rotation_twist(rng.normal(size=3), [0, 1.0, 0])])
    h = lie.exp(rng.normal(size=6), 0.3)
    x, residual = _solve_for(C, h, np.zeros(2))
    assert residual > 1e3 * MEMBER_TOL
    assert residual == pytest.approx(np.linalg.norm(lie.log(lie.inverse(lie.product(C, x)) @ h)))


def test_a_set_without_parameters_is_decided_by_the_end_of_a_path():
    w = make_witness(catalog_hand("2F-2RR"), 0)
    assert not follows_path(parse_term("{I}"), w)
    assert follows_path(parse_term("{G(y)}·{R(C1, line(C1,C2))}"), w)
    assert follows_path(parse_term("{S(C1)} ∩ {S(C2)}"), w)


def test_locate_finds_an_element_in_and_a_settled_miss_out():
    """`numeric.locate`'s three answers are `Located` words: an element of the planar gliding
    G(y) is IN; a translation along y is OUT (every solve settles 0.1 away from it: G(y) moves no
    point along y), and so is any displacement but the identity for {I}, whose chain is empty."""
    from dexgroup.algebra.terms import Dir
    from dexgroup.certificate.chains import chain
    from dexgroup.certificate.numeric import locate
    from dexgroup.certificate.verdicts import Located

    w, rng = make_witness(catalog_hand("2F-2RR"), 0), np.random.default_rng(0)
    glide = parse_term("G(y)")
    inside = lie.product(chain(glide, w), np.array([0.3, -0.2, 0.4]))
    along_y = lie.exp(lie.translation_twist(w.direction(Dir("y"))), 0.1)
    assert locate(glide, inside, w, rng) is Located.IN
    assert locate(glide, along_y, w, rng) is Located.OUT
    assert locate(parse_term("I"), along_y, w, rng) is Located.OUT
    assert locate(parse_term("I"), np.eye(4), w, rng) is Located.IN
