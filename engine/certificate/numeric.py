"""Terms evaluated at a witness (or a rule's valuation): tangent spaces at the identity, generic
dimensions, sampled elements along paths, and membership.

A term is a mechanism (chains.py): a serial chain, the closed chain of an intersection, or a
linkage. Its dimension near the identity is decided by the higher-order local analysis where it
can be (higher_order.py), else by a survey of the closure variety; membership is a least-squares
solve (solve.py) whose residual is a checkable witness of it.
"""

from __future__ import annotations

import numpy as np

from ..algebra.terms import Meet, Term, has_meet
from . import lie
from .chains import SAMPLE_SCALE, ClosedChain, Linkage, Numbers, chain, closed_chain, nested, parts
from .higher_order import analyze_chains
from .solve import least_squares
from .verdicts import Located

SURVEY_SCALE = 0.3  # perturbations of the closure variety's survey


MEMBER_TOL = 1e-7


class NumericLimit(ValueError):
    """The numbers cannot answer honestly, e.g. a tangent space that would only be a guess."""


def honest_tangent(link: Linkage) -> np.ndarray:
    """The tangent space at the identity, where it is an honest upper bound.

    An intersection's tangent cone lies in each part's tangent space, hence in
    their intersection, when every part is a manifold at the identity: its
    chain's rank there is its generic rank. A part that is singular there may
    have tangent directions its differential misses, and then the
    intersection of differentials bounds nothing: NumericLimit."""
    rng = np.random.default_rng(0)
    for m in link.meets:
        for p in m.parts:
            at_identity = tangent_at_identity(p, link.w).shape[1]
            if at_identity < generic_dim(p, link.w, rng):
                raise NumericLimit(f"{p} is singular at the identity (rank {at_identity} there), so the "
                                   f"tangent space of {m} is not bounded by its parts'")
    return link.tangent(np.zeros(link.n))


def tangent_at_identity(t: Term, w: Numbers) -> np.ndarray:
    if nested(t):
        return honest_tangent(Linkage(t, w))
    return closed_chain(t, w).object_tangent(np.zeros(sum(closed_chain(t, w).sizes)))


def generic_dim(t: Term, w: Numbers, rng, samples: int = 4) -> int:
    """Dimension of the term's set at generic points near the identity.

    For an intersection of serial chains, the higher-order local analysis at the
    identity decides it without sampling (`higher_order`); only where it cannot
    is the closure variety surveyed, which near a singular point may land on
    parts of the variety that do not pass through the identity."""
    link: Linkage | ClosedChain
    if nested(t):
        link = Linkage(t, w)
        tangent, size = link.tangent, link.n
    else:
        cc = closed_chain(t, w)
        if len(cc.chains) == 1:
            return max(lie.rank(lie.spatial_jacobian(cc.chains[0], rng.uniform(-1, 1, cc.sizes[0]))) for _ in range(samples))
        local = analyze_chains(cc.chains)
        if local.decided and local.dim is not None:
            return local.dim
        link, tangent, size = cc, cc.object_tangent, sum(cc.sizes)
    dims = []
    for _ in range(samples * 3):
        Theta = link.sample(rng, SURVEY_SCALE)
        if Theta is not None:
            dims.append(tangent(Theta).shape[1])
        if len(dims) >= samples:
            break
    return max(dims) if dims else tangent(np.zeros(size)).shape[1]


PATH_STEPS = 16


def sample_path(t: Term, w: Numbers, rng, steps: int = PATH_STEPS) -> list[np.ndarray] | None:
    """Elements of t along a path from near the identity to a sampled element.

    Membership is decided by following this path (`contains`), warm-starting each
    solve from the last: an ill-conditioned chain has a small basin around the
    identity, and the path keeps every solve inside one.
    """
    if nested(t):
        link = Linkage(t, w)
        Theta0 = rng.uniform(-SAMPLE_SCALE, SAMPLE_SCALE, link.n)
        path = []
        for s in np.linspace(1.0 / steps, 1.0, steps):
            Theta = link.project(s * Theta0)
            if Theta is None:
                return None
            path.append(link.displacement(Theta))
        return path
    cc = closed_chain(t, w)
    Theta0 = rng.uniform(-SAMPLE_SCALE, SAMPLE_SCALE, sum(cc.sizes))
    path = []
    for s in np.linspace(1.0 / steps, 1.0, steps):
        if len(cc.chains) == 1:
            path.append(lie.product(cc.chains[0], s * Theta0))
            continue
        Theta = cc.project(s * Theta0)
        if Theta is None:
            return None
        path.append(cc.displacement(Theta))
    return path


def follows_path(t: Term, w: Numbers) -> bool:
    """Does `contains(t, path)` follow the path, or read only its end? Only a part with
    parameters is solved for along the path; a set without them, such as {I}, is decided
    by the end alone, so its callers need not draw the rest."""
    return any(has_meet(p) or chain(p, w).shape[0] for p in parts(t))


def contains(t: Term, g, w: Numbers, rng, starts: int = 4, far: bool = False) -> bool:
    """Is g (or the end of a path of elements, see `sample_path`) in the term's set
    near the identity? Least squares over each part's parameters: g is in it when the
    solve finds parameters whose displacement is g within MEMBER_TOL, a checkable witness
    of membership whatever the solver (a solve that does not is evidence, not proof).
    Where the path's solve does not reach g, `starts` more solves start at random parameters
    within ±1, or with `far` anywhere a far element's could be (`far_parameters`)."""
    return locate(t, g, w, rng, starts, far) == Located.IN


def locate(t: Term, g, w: Numbers, rng, starts: int = 4, far: bool = False) -> Located:
    """`contains`, with a verdict where g is not found: IN; OUT, a definite counterexample,
    where for some part every solve (the path's and each start's) settled at a local minimum of
    the residual (stationary: the residual normal to every direction the parameters move it in)
    at least OUT_GAP away from g; else UNKNOWN (a solve that stopped before it settled).

    Sets are compared as germs at the identity, so where a path's end is missed the element a
    quarter of the way along it, nearer the identity, is asked: found there, the path has only
    left the neighbourhood of the identity in which t is reached (a nearly singular product's is
    smaller than the sampling scale, where a true equality of germs would be refuted at some
    geometries and not at others), and the part holds it."""
    path = g if isinstance(g, list) else [g]
    unknown = False
    for p in parts(t):
        def solve(path, p=p):
            if has_meet(p):
                return _in_linkage(Linkage(p, w), path, rng, starts, far)
            return _in_chain(chain(p, w), path, rng, starts, far)

        verdict = solve(path)
        if verdict != Located.IN and len(path) >= 4 and solve(path[: len(path) // 4]) == Located.IN:
            verdict = Located.IN
        if verdict == Located.OUT:
            return Located.OUT
        unknown = unknown or verdict == Located.UNKNOWN
    return Located.UNKNOWN if unknown else Located.IN


OUT_GAP = 1e-6  # a settled residual this far from the target is a definite miss (10 × MEMBER_TOL)


def _settled(f, x: np.ndarray, res: float) -> bool:
    """Did a solve that ended at x with residual `res` settle at a local minimum far from a zero?"""
    if res < OUT_GAP:
        return False
    r, J = f(x)
    scale = float(np.linalg.norm(J)) * float(np.linalg.norm(r))
    return scale > 0 and float(np.linalg.norm(J.T @ r)) <= 1e-6 * scale


def _verdict(f, x0s, path, starts_x0) -> Located:
    """Where one part puts the path's end: follow the path from x0s, then try each start."""
    theta, best = x0s, np.inf
    for h in path:
        theta, best = least_squares(lambda x, h=h: f(x, h), theta)
    target = path[-1]

    def g(x):
        return f(x, target)

    settled = _settled(g, theta, best)
    for x0 in starts_x0():
        if best < MEMBER_TOL:
            break
        x, res = least_squares(g, x0)
        best = min(best, res)
        settled = settled and _settled(g, x, res)
    if best < MEMBER_TOL:
        return Located.IN
    return Located.OUT if settled else Located.UNKNOWN


def _in_chain(C: np.ndarray, path: list[np.ndarray], rng, starts: int, far: bool) -> Located:
    target = path[-1]
    if C.shape[0] == 0:
        return Located.IN if np.linalg.norm(lie.log(target)) <= MEMBER_TOL else Located.OUT

    def f(theta, h):
        g, J = lie.forward(C, theta)
        gi = lie.inverse(g)
        # The Jacobian to first order in the residual, −Ad(g⁻¹)·J (exact at a solution).
        return lie.log(gi @ h), -lie.adjoint(gi) @ J

    def x0s():
        for _ in range(starts):
            yield far_parameters(C, rng) if far else rng.uniform(-1, 1, C.shape[0])

    return _verdict(f, np.zeros(C.shape[0]), path, x0s)


def _in_linkage(link: Linkage, path: list[np.ndarray], rng, starts: int, far: bool = False) -> Located:
    """Membership in a Linkage's set: least squares over all its parameters, for the
    displacement to reach the target while every closure holds (H's parameters and
    the intersection's closed chain at once). Followed along the path, as `contains`."""

    def f(Theta, h):
        g, J, r, C = link.evaluate(Theta)
        gi = lie.inverse(g)
        # The body twist's Jacobian to first order, −Ad(g⁻¹)·J, and the closure rows as they are.
        return np.concatenate([lie.log(gi @ h), r]), np.vstack([-lie.adjoint(gi) @ J, C])

    def x0s():
        for _ in range(starts):
            yield far_parameters(link.twists, rng) if far else rng.uniform(-1, 1, link.n)

    return _verdict(f, np.zeros(link.n), path, x0s)


FAR_LENGTH = 20.0  # a far translation: many times the size of the (unit-scale) geometry


def far_parameters(twists: np.ndarray, rng) -> np.ndarray:
    """Parameters of a chain (one per twist, rows) far from the identity: a rotation's or a
    screw's angle anywhere in (−π, π), a translation's length up to ±FAR_LENGTH."""
    turns = np.linalg.norm(twists[:, :3], axis=1) > 1e-12
    return np.where(turns, rng.uniform(-np.pi, np.pi, len(twists)), rng.uniform(-FAR_LENGTH, FAR_LENGTH, len(twists)))


def far_element(t: Term, w: Numbers, rng) -> np.ndarray | None:
    """An element of t far from the identity (`far_parameters`), for an intersection projected
    from there onto its closure (None if that does not converge). A global claim, an identity
    of sets, must hold there too; a far element may lie on a component of the set that does not
    pass through the identity, which is what a local claim ignores."""
    if nested(t) or isinstance(t, Meet):
        link = Linkage(t, w) if nested(t) else closed_chain(t, w)
        Theta = link.project(far_parameters(link.twists, rng))
        return None if Theta is None else link.displacement(Theta)
    C = chain(t, w)
    return lie.product(C, far_parameters(C, rng))
