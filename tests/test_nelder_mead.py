"""The downhill simplex of the local analysis (`certificate.solve.nelder_mead`), which replaced
scipy's: it finds minima, it decides the stress search both ways, and it takes scipy's steps
exactly where scipy is there to compare (the test extra has it)."""

from __future__ import annotations

import numpy as np
import pytest

from dexgroup.certificate.higher_order import _stress
from dexgroup.certificate.solve import nelder_mead


def test_it_finds_the_minimum_of_a_quadratic_and_of_rosenbrock_s_valley():
    centre = np.array([0.3, -1.2, 2.0])
    x = nelder_mead(lambda x: float(np.sum((x - centre) ** 2 * [1, 10, 100])), np.ones(3), maxiter=4000)
    assert np.allclose(x, centre, atol=1e-6)
    x = nelder_mead(lambda x: (1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2, np.array([-1.2, 1.0]), maxiter=4000)
    assert np.allclose(x, [1, 1], atol=1e-5)


def test_the_stress_search_finds_a_definite_combination_where_no_start_is_one():
    # λ = (a, b) gives diag(a − b/2, b − a): definite for b/2 < a < b, which no ±eᵢ is.
    A = np.array([np.diag([1.0, -1.0]), np.diag([-0.5, 1.0])])
    lam, least = _stress(A)
    assert least > 0.05 and abs(np.linalg.norm(lam) - 1) < 1e-12
    assert np.linalg.eigvalsh(np.tensordot(lam, A, 1))[0] == pytest.approx(least)


def test_the_stress_search_finds_none_where_none_exists():
    # a·diag(1, −1) + b·[[0, 1], [1, 0]] has eigenvalues ±√(a² + b²): never definite.
    A = np.array([np.diag([1.0, -1.0]), np.array([[0.0, 1.0], [1.0, 0.0]])])
    _, least = _stress(A)
    assert least <= 0


@pytest.mark.slow  # 40 random pencils from every start, against scipy's own: 12 to 17 s of CPU under load
def test_its_steps_are_scipy_s():
    minimize = pytest.importorskip("scipy.optimize").minimize
    rng = np.random.default_rng(7)
    for _ in range(40):
        c, m = int(rng.integers(2, 5)), int(rng.integers(2, 5))
        A = rng.normal(size=(c, m, m))
        A = (A + A.transpose(0, 2, 1)) / 2
        f = lambda lam: -np.linalg.eigvalsh(np.tensordot(lam / np.linalg.norm(lam), A, 1))[0]
        for x0 in [s * e for e in np.eye(c) for s in (1, -1)]:
            ours = nelder_mead(f, x0)
            theirs = minimize(f, x0, method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-14, "maxiter": 400}).x
            assert np.array_equal(ours, theirs)
