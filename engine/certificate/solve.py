"""The certificate's solvers of small dense nonlinear systems and searches, in one place.

- `least_squares`: Levenberg–Marquardt, for membership (is a displacement reached by a chain's
  parameters?): a solve that does not reach zero says how far it stayed.
- `project`: least-norm Gauss–Newton steps onto a closure variety, from a start near it.
- `gauss_newton`: least-norm Gauss–Newton steps with each independent block of the system
  capped, for the witness's relations, whose gauge freedoms (a direction free to turn about a
  palm axis) least-norm steps converge along where trust regions crawl.
- `nelder_mead`: the downhill simplex, for the local analysis' search of a definite
  combination of second-order forms (a few variables, a function without a gradient).

Small problems (6 to a few hundred unknowns), solved thousands of times per analysis: a few
lines of numpy each, where a general solver's set-up per call cost more than the solve.
"""

from __future__ import annotations

import numpy as np

GN_TOL = 1e-11  # gauss_newton stops when every residual is below this (the witness accepts 1e-10)

SOLVE_EVALS = 400  # residual evaluations per solve, at most


SOLVE_TOL = 1e-14  # a solve stops when its residual is below this, far under MEMBER_TOL


def least_squares(f, x: np.ndarray, evals: int = SOLVE_EVALS) -> tuple[np.ndarray, float]:
    """Levenberg–Marquardt on f(x) = (residual, Jacobian): the parameters found and the
    residual's norm there. Small dense problems (6 to 30 unknowns), solved thousands of times
    per analysis: a few lines of numpy, where a general solver's set-up per call cost more
    than the solve. Damping as Madsen, Nielsen & Tingleff (2004), §3.2: a step that lowers
    the cost relaxes it, one that does not doubles it (and doubles the doubling)."""
    r, J = f(x)
    cost = float(r @ r)
    if not np.isfinite(cost):
        return x, np.inf
    A, grad = J.T @ J, J.T @ r
    floor = 1e-15 * max(float(np.max(np.diag(A))) if A.size else 0.0, 1e-12)  # A + μI stays invertible
    mu, nu = 1e9 * floor, 2.0
    for _ in range(evals - 1):
        if np.sqrt(cost) < SOLVE_TOL:
            break
        if not grad.size or float(np.max(np.abs(grad))) < 1e-30:
            break  # stationary: no direction lowers the cost
        step = np.linalg.solve(A + mu * np.eye(A.shape[0]), -grad)
        if np.linalg.norm(step) < 1e-16 * (np.linalg.norm(x) + 1e-16):
            break  # the damping has shrunk the step to nothing: no progress is possible
        rn, Jn = f(x + step)
        cn = float(rn @ rn)
        if np.isfinite(cn) and cn < cost:
            predicted = float(step @ (mu * step - grad))  # the model's decrease (twice its value)
            rho = (cost - cn) / predicted if predicted > 0 else 1.0
            x, r, J, cost = x + step, rn, Jn, cn
            A, grad = J.T @ J, J.T @ r
            mu = max(mu * max(1 / 3, 1 - (2 * rho - 1) ** 3), floor)
            nu = 2.0
        else:
            mu *= nu
            nu *= 2
    return x, float(np.sqrt(cost))


def project(f, residual, x: np.ndarray, iterations: int = 60) -> np.ndarray | None:
    """Least-norm Gauss–Newton onto residual(x) = 0 from x, f(x) giving (residual, Jacobian);
    None if it does not converge."""
    for _ in range(iterations):
        r, J = f(x)
        if r.size == 0 or np.linalg.norm(r) < 1e-13:
            return x
        x = x - np.linalg.lstsq(J, r, rcond=None)[0]
    return x if np.linalg.norm(residual(x)) < 1e-10 else None


def min_norm_step(J: np.ndarray, r: np.ndarray, blocks, rcond: float = 1e-9) -> np.ndarray:
    """`lstsq(J, r, rcond)`, one independent block at a time. J is block diagonal up to
    the order of rows and columns, so its singular values are those of its blocks, and the
    minimum-norm solution is the blocks' own with one cutoff (rcond times the largest
    singular value of all). The same step, at the cost of the blocks' sizes cubed instead of
    the whole system's: for a hand of many fingers, linear instead of cubic."""
    if blocks is None:
        return np.linalg.lstsq(J, r, rcond=rcond)[0]
    parts = [np.linalg.svd(J[np.ix_(rows, cols)], full_matrices=False) for rows, cols in blocks]
    cut = rcond * max((s[0] for _, s, _ in parts if s.size), default=0.0)
    step = np.zeros(J.shape[1])
    for (rows, cols), (U, s, Vt) in zip(blocks, parts):
        k = s > cut
        step[cols] = Vt[k].T @ ((U[:, k].T @ r[rows]) / s[k])
    return step


def gauss_newton(f, x: np.ndarray, jacobian=None, blocks=None, iterations: int = 50) -> np.ndarray:
    """Minimum-norm Gauss–Newton steps: the relations leave gauge freedoms (a direction
    free to turn about z), where least-norm steps converge and trust regions crawl.
    `blocks`, when given, are the system's independent parts (rows, columns), each of
    which takes its own steps (the witness's relations: `witness._blocks`)."""
    h = 1e-7
    for _ in range(iterations):
        r = f(x)
        if not np.all(np.isfinite(r)) or np.max(np.abs(r)) < GN_TOL:
            break
        if jacobian is not None:
            J = jacobian(x)
        else:
            J = np.empty((r.size, x.size))
            for i in range(x.size):
                e = np.zeros(x.size)
                e[i] = h
                J[:, i] = (f(x + e) - f(x - e)) / (2 * h)
        if not np.all(np.isfinite(J)):
            break
        try:
            step = min_norm_step(J, r, blocks)
        except np.linalg.LinAlgError:
            break
        # At most a unit step in each block: stay near the start. (One cap on the whole
        # step shrank every block's by the square root of their number: a 128-finger
        # witness took 32 steps instead of 11.)
        for cols in [c for _, c in blocks] if blocks else [slice(None)]:
            step[cols] /= max(1.0, np.linalg.norm(step[cols]))
        x = x - step
    return x


def nelder_mead(f, x0: np.ndarray, xatol: float = 1e-10, fatol: float = 1e-14, maxiter: int = 400) -> np.ndarray:
    """A local minimum of f near x0 by Nelder and Mead's downhill simplex (Comput. J. 7, 1965),
    with the usual coefficients: reflect by 1, expand by 2, contract and shrink by 1/2. The first
    simplex moves each coordinate of x0 in turn by 5 % (to 0.00025 where it is 0). It stops when
    every point and value of the simplex is within xatol and fatol of its best, or after
    maxiter − 1 steps, and returns the best point."""
    x0 = np.asarray(x0, dtype=float)
    n = x0.size
    sim = np.array([x0] + [np.where(np.arange(n) == k, x0[k] * 1.05 if x0[k] != 0 else 0.00025, x0)
                           for k in range(n)])
    fsim = np.array([f(x) for x in sim])
    order = np.argsort(fsim)
    sim, fsim = sim[order], fsim[order]
    for _ in range(maxiter - 1):
        if np.max(np.abs(sim[1:] - sim[0])) <= xatol and np.max(np.abs(fsim[0] - fsim[1:])) <= fatol:
            break
        centre = np.add.reduce(sim[:-1], 0) / n
        worst = sim[-1]
        xr = 2 * centre - worst
        fr = f(xr)
        if fr < fsim[0]:
            xe = 3 * centre - 2 * worst
            fe = f(xe)
            sim[-1], fsim[-1] = (xe, fe) if fe < fr else (xr, fr)
        elif fr < fsim[-2]:
            sim[-1], fsim[-1] = xr, fr
        else:
            outside = fr < fsim[-1]  # contract towards the reflected point, else towards the worst
            xc = 1.5 * centre - 0.5 * worst if outside else 0.5 * centre + 0.5 * worst
            fc = f(xc)
            if (fc <= fr) if outside else (fc < fsim[-1]):
                sim[-1], fsim[-1] = xc, fc
            else:  # shrink towards the best point
                for j in range(1, n + 1):
                    sim[j] = sim[0] + 0.5 * (sim[j] - sim[0])
                    fsim[j] = f(sim[j])
        order = np.argsort(fsim)
        sim, fsim = sim[order], fsim[order]
    return sim[0]
