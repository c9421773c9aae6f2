"""The lattice's table, every entry against the certificate's numbers (issue 20).

For every unordered pair of Hervé's twelve kinds and every relative position the language can
state (`lattice.positions`: directions general, perpendicular or parallel; points the same, one
on the other's axis, on one axis, on axes that meet, or apart; pitches equal or not), two
random geometries in that position are drawn, and at each the numbers must agree with the
table:

- inclusion: A ⊆ B exactly when 𝔞 ⊆ 𝔟 (and the entry of INCLUSIONS that says so agrees with
  the inclusion the algebra computes);
- meet: the meet's Lie algebra is 𝔞 ∩ 𝔟;
- generated: the closure of 𝔞 + 𝔟 under the bracket is the generated subgroup's algebra
  (a 3-dimensional s(O) where the table says "S(O) at a point no name gives");
- product: the product map's rank at sampled elements (the left-translated tangent spaces
  Ad(b⁻¹)𝔞 + 𝔟) is the table's dimension; where the table says the product is the subgroup J,
  𝔞 + 𝔟 = 𝔧 is closed under the bracket and the left-translated tangent space is 𝔧 at every
  sample; where it says it is not a subgroup, 𝔞 + 𝔟 is not closed and the left-translated
  tangent space turns away from 𝔞 + 𝔟 at some sample (certifiably not a subgroup);
- a product fact claimed `global` holds far from the identity: sampled elements of J with large
  parameters are products a·b (least squares).
"""

from __future__ import annotations

import numpy as np
import pytest

from dexgroup.certificate import lie
from dexgroup.algebra import lattice as L, subgroups as sg
from dexgroup.algebra.terms import Product
from dexgroup.certificate.numeric import contains
from dexgroup.certificate.chains import generators
from dexgroup.certificate.witness import Valuation

SEEDS = (0, 1)
CASES = [(k1, k2, p) for k1, k2 in L.pairs() for p in L.positions(k1, k2)]


def _unit(v):
    return v / np.linalg.norm(v)


def geometry(pos: L.Position, rng) -> Valuation:
    """Random numbers in the position `pos` (the template names N, u, p and M, v, q)."""
    u = _unit(rng.normal(size=3))
    normal = _unit(np.cross(u, rng.normal(size=3)))
    v = {"parallel": u, "perpendicular": normal}.get(pos.dirs, _unit(rng.normal(size=3)))
    N = rng.normal(size=3)
    t = rng.choice([-1, 1]) * rng.uniform(0.5, 1.5)
    M = {"same": N, "on-A": N + t * u, "axis": N + t * u}.get(pos.points, rng.normal(size=3))
    if pos.points == "on-B":
        N = M + t * v
    if pos.points == "meet":
        M = N + t * u + rng.uniform(0.5, 1.5) * v
    p = float(rng.choice([-1, 1]) * rng.uniform(0.3, 2))
    q = p if pos.pitch == "same" else -p + float(rng.uniform(0.3, 1))
    return Valuation(points={"N": N, "M": M}, directions={"u": u, "v": v}, pitches={"p": p, "q": q})


def algebra(s, val) -> np.ndarray:
    g = generators(s, val)
    return lie.span(np.array(g).T) if g else np.zeros((6, 0))


def bracket(x, y):
    return np.concatenate([np.cross(x[:3], y[:3]), np.cross(x[:3], y[3:]) - np.cross(y[:3], x[3:])])


def closure(B: np.ndarray) -> np.ndarray:
    while True:
        cols = [B[:, i] for i in range(B.shape[1])]
        more = np.column_stack(cols + [bracket(x, y) for x in cols for y in cols]) if cols else B
        C = lie.span(more)
        if C.shape[1] == B.shape[1]:
            return C
        B = C


def same(A, B) -> bool:
    if A.shape[1] == 0 or B.shape[1] == 0:
        return A.shape[1] == B.shape[1]
    return lie.same_space(A, B)


def within(A, B) -> bool:
    return A.shape[1] == 0 or (B.shape[1] > 0 and lie.rank(np.hstack([A, B])) == B.shape[1])


def body_tangent(a, b, val, rng, scale=0.7):
    """g⁻¹·T_g(A·B) at a sampled g = a·b: the body twists of the product map there."""
    chain = np.array(generators(a, val) + generators(b, val)).reshape(-1, 6)
    theta = rng.uniform(-scale, scale, chain.shape[0])
    g, J = lie.forward(chain, theta)
    return lie.span(lie.adjoint(lie.inverse(g)) @ J), g


@pytest.mark.parametrize("k1,k2,pos", [pytest.param(*c, id=f"{c[0]}-{c[1]}:{c[2].dirs}/{c[2].points}/{c[2].pitch}")
                                       for c in CASES])
def test_entry_agrees_with_the_numbers(k1, k2, pos):
    e = L.entry(k1, k2, pos)
    assert (e.inside is not None) == sg.inside(sg.shape(e.a), sg.shape(e.b), L.Template(pos)), "INCLUSIONS disagrees"
    assert (e.outside is not None) == sg.inside(sg.shape(e.b), sg.shape(e.a), L.Template(pos)), "INCLUSIONS disagrees"
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        val = geometry(pos, rng)
        A, B = algebra(e.a, val), algebra(e.b, val)
        assert within(A, B) == (e.inside is not None), f"{e.a} ⊆ {e.b}"
        assert within(B, A) == (e.outside is not None), f"{e.b} ⊆ {e.a}"
        assert same(algebra(e.meet, val), lie.intersect(A, B)), f"{e.a} ∩ {e.b} = {e.meet}"
        total = lie.span(np.hstack([A, B]))
        closed = closure(total)
        if e.generated is None:
            assert closed.shape[1] == 3 and lie.rank(closed[:3]) == 3, "S(O) at an unnamed point"
        else:
            assert same(algebra(e.generated, val), closed), f"{e.a}, {e.b} generate {e.generated}"
        assert total.shape[1] == e.product_dim
        tangents = [body_tangent(e.a, e.b, val, rng)[0] for _ in range(3)]
        assert all(t.shape[1] == e.product_dim for t in tangents), "the product's dimension"
        if e.product is not None:
            J = algebra(e.product, val)
            assert same(total, J) and same(closed, J), f"{e.a}·{e.b} = {e.product}"
            assert all(same(t, J) for t in tangents), "a subgroup's left-translated tangent space is fixed"
        else:
            assert closed.shape[1] > total.shape[1], "not closed under the bracket"
            assert any(not same(t, total) for t in tangents), "the left-translated tangent space turns"


GLOBAL_PRODUCTS = [(k1, k2, p) for k1, k2, p in CASES
                   if L.entry(k1, k2, p).product is not None and L.fact("product", k1, k2, p).scope == "global"
                   and not L.fact("product", k1, k2, p).id.startswith("incl-")]


@pytest.mark.parametrize("k1,k2,pos", [pytest.param(*c, id=f"{c[0]}-{c[1]}:{c[2].dirs}/{c[2].points}/{c[2].pitch}")
                                       for c in GLOBAL_PRODUCTS])
def test_a_global_product_reaches_far_elements(k1, k2, pos):
    """Far from the identity (rotations up to 2.5 rad, translations up to 4), an element of J is
    a product a·b: least squares over A's and B's parameters from random starts."""
    e = L.entry(k1, k2, pos)
    rng = np.random.default_rng(7)
    val = geometry(pos, rng)
    J = np.array(generators(e.product, val)).reshape(-1, 6)
    for _ in range(2):
        g = lie.product(J, rng.uniform(-2.5, 2.5, J.shape[0]))
        assert contains(Product((e.a, e.b)), g, val, rng, starts=12), f"{e.a}·{e.b} reaches {e.product} far away"


def test_the_table_covers_every_pair_and_position():
    """78 unordered pairs of kinds, each at every position of `positions`; the counts the docs quote."""
    assert len(L.pairs()) == 78
    assert len(L.table()) == len(CASES) == 236


def test_inclusions_are_a_partial_order_of_kinds():
    """Reflexive for every kind, {I} below and D above everything, and the Hasse diagram's
    covering edges generate the order."""
    below = {(i.small, i.big) for i in L.INCLUSIONS}
    assert all((k, k) in below and ("I", k) in below and (k, "D") in below for k in L.ORDER)
    reach = {(a, b) for a, b in L.hasse()} | {(k, k) for k in L.ORDER}
    changed = True
    while changed:
        extra = {(a, d) for a, b in reach for c, d in reach if b == c} - reach
        reach |= extra
        changed = bool(extra)
    assert reach == below
