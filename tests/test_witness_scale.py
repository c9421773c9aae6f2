"""The witness at scale: its least squares solved one independent block at a time, and the
importer's check that stops at the first generic draw. Both must answer what the whole
computation would: the same step, the same yes or no."""

from __future__ import annotations

import numpy as np
import pytest

from dexgroup.errors import DexgroupError
from dexgroup.models.relations import _angle, _angles
from dexgroup.language.parser import parse_text
from dexgroup.certificate.witness import _blocks, admits_witness, make_witness
from dexgroup.certificate.solve import gauss_newton, min_norm_step
from support import catalog_hand


@pytest.mark.parametrize("seed", range(5))
def test_block_step_is_the_whole_systems_minimum_norm_step(seed):
    """Block diagonal up to a shuffle of rows and columns, blocks of every shape, some
    rank deficient and one far smaller than the rest (below the cutoff it is zero)."""
    rng = np.random.default_rng(seed)
    shapes = [(4, 6), (7, 3), (2, 2), (5, 5), (3, 8)]
    m, n = sum(s[0] for s in shapes), sum(s[1] for s in shapes)
    rows, cols = rng.permutation(m), rng.permutation(n)
    J, blocks, i, j = np.zeros((m, n)), [], 0, 0
    for k, (a, b) in enumerate(shapes):
        B = rng.normal(size=(a, b))
        if k == 1:
            B[:, 2] = B[:, 0] + B[:, 1]  # rank deficient
        if k == 2:
            B *= 1e-12  # under rcond times the largest singular value: no step there
        r, c = rows[i:i + a], cols[j:j + b]
        J[np.ix_(r, c)] = B
        blocks.append((r, c))
        i, j = i + a, j + b
    r = rng.normal(size=m)
    expected = np.linalg.lstsq(J, r, rcond=1e-9)[0]
    got = min_norm_step(J, r, blocks)
    assert np.allclose(got, expected, atol=1e-10)
    assert np.allclose(got[blocks[2][1]], 0.0)


def test_blocks_take_their_own_steps():
    """Independent blocks land where each would alone, however many there are; one cap
    on the whole step would shrink each block's with their number, and change where it
    lands (here by 0.2) after twice as many steps. Each block: a point on the unit sphere
    with v0·v1 = 0.3·v2, from a start far away."""
    rng = np.random.default_rng(1)
    k = 40
    x0 = 3 * rng.normal(size=3 * k)

    def f(x):
        v = x.reshape(-1, 3)
        return np.column_stack([(v**2).sum(1) - 1, v[:, 0] * v[:, 1] - 0.3 * v[:, 2]]).ravel()

    def jac(x):
        v, J = x.reshape(-1, 3), np.zeros((2 * len(x) // 3, len(x)))
        for b in range(len(v)):
            J[2 * b, 3 * b:3 * b + 3], J[2 * b + 1, 3 * b:3 * b + 3] = 2 * v[b], [v[b, 1], v[b, 0], -0.3]
        return J

    blocks = [(np.array([2 * b, 2 * b + 1]), np.arange(3 * b, 3 * b + 3)) for b in range(k)]
    whole = gauss_newton(f, x0, jac, blocks)
    assert np.max(np.abs(f(whole))) < 1e-10
    for b in range(k):
        alone = gauss_newton(f, x0[3 * b:3 * b + 3], jac, [(np.arange(2), np.arange(3))])
        assert np.allclose(whole[3 * b:3 * b + 3], alone, atol=1e-9)


def test_blocks_of_a_hand_are_its_fingers():
    """Each finger's directions and points form one block; the palm's axes join none."""
    from dexgroup.language.validate import geometry

    text = "hand \"h\" {\n" + "".join(
        f"    finger {k} {{\n        spherical P{k}\n        revolute A{k} along u{k}\n"
        f"        contact C{k} point-with-friction\n    }}\n" for k in range(3)) + "".join(
        f"    perpendicular u{k} z\n    perpendicular line(P{k}, C{k}) u{k}\n" for k in range(3)) + "}\n"
    hand = parse_text(text)
    g = geometry(hand)
    fixed = {g.find(("name", a)) for a in "xyz"}
    free = [r for r in g.roots() if r not in fixed]
    points = sorted({p for k in g.lines() for p in k[1:]})
    index = {r: 3 * i for i, r in enumerate(free)}
    at = {p: 3 * len(free) + 3 * i for i, p in enumerate(points)}
    blocks = _blocks(free, g.perpendicular_pairs(), g.lines(), g, index, at)
    assert len(blocks) == 3
    assert sorted(c for _, cs in blocks for c in cs) == list(range(3 * len(free) + 3 * len(points)))
    assert all(len(cs) == 12 for _, cs in blocks)  # u_k, line(P_k, C_k)'s class, P_k, C_k


def test_the_importers_check_answers_as_make_witness():
    """A hand the validator accepts but no geometry satisfies (line(P, R) = line(P, Q) +
    line(Q, R) lies in the x-y plane, so it can be along z only if the points meet): both
    say no. A catalog hand: both say yes."""
    bad = parse_text('hand "bad" {\n    finger 1 {\n        spherical P\n        revolute Q along u\n'
                     '        contact C point-with-friction\n    }\n    finger 2 {\n        spherical R\n'
                     '        contact D point-with-friction\n    }\n    parallel line(P, Q) x\n'
                     '    parallel line(Q, R) y\n    parallel line(P, R) z\n}\n')
    assert not admits_witness(bad, 0, attempts=3)
    with pytest.raises(DexgroupError, match="no geometry satisfies"):
        make_witness(bad, 0, 3)
    good = catalog_hand("3F-2UR1RR")
    assert admits_witness(good, 0) and make_witness(good, 0) is not None


def test_all_pairs_angles_are_the_per_pair_angles():
    """The importer decides and prints relations from all pairs' angles at once; they must
    be `_angle`'s numbers to the last bit, or the residuals a file prints would change."""
    rng = np.random.default_rng(3)
    names = [f"d{i}" for i in range(12)]
    geos = [({}, {n: rng.normal(size=3) for n in names}) for _ in range(4)]
    geos[0][1]["d5"] = 2.5 * geos[0][1]["d2"]  # parallel, with another length
    geos[1][1]["d7"] = -geos[1][1]["d3"]
    least, most = _angles(geos, names)
    exact = np.array([[[_angle(g[1][a], g[1][b]) for b in names] for a in names] for g in geos])
    assert np.array_equal(least, exact.min(axis=0)) and np.array_equal(most, exact.max(axis=0)), \
        "vecdot no longer takes a.dot(b)'s arithmetic: the printed residuals' last digits may change"
