"""Terms evaluated at a witness: generators, tangent spaces, dimensions, samples, membership.

A subgroup's elements near the identity are products of exponentials of a
basis of its Lie algebra (coordinates of the second kind), so every product
term is a serial chain of one-parameter generators. An intersection is the
closed chain of its parts: tuples of parameters whose displacements agree.
"""

from __future__ import annotations

import numpy as np

from . import lie
from .terms import Meet, Product, Sub, Term
from .witness import Witness

# Sampled elements stay near the grasp, as gross motion means "equal near the
# grasp"; small enough that Gauss–Newton from the identity reaches them, large
# enough that second-order terms (~1e-4) dwarf the membership tolerance.
SAMPLE_SCALE = 0.02
SURVEY_SCALE = 0.3  # perturbations of the closure variety's survey
MEMBER_TOL = 1e-7


def _perp_pair(u: np.ndarray, rng_vec: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing u to an orthonormal frame (any pair: the subgroups
    they generate with u do not depend on the choice)."""
    helper = np.eye(3)[np.argmin(np.abs(u))]
    a = np.cross(u, helper)
    a /= np.linalg.norm(a)
    return a, np.cross(u, a)


def generators(s: Sub, w: Witness) -> list[np.ndarray]:
    """One-parameter generators of a subgroup (or S2) at the witness."""
    k, a = s.kind, s.args
    origin = np.zeros(3)
    if k == "I":
        return []
    if k == "D":
        return [lie.rotation_twist(origin, e) for e in np.eye(3)] + [lie.translation_twist(e) for e in np.eye(3)]
    if k == "T3":
        return [lie.translation_twist(e) for e in np.eye(3)]
    if k == "S":
        p = w.point(a[0])
        return [lie.rotation_twist(p, e) for e in np.eye(3)]
    if k == "S2":
        p = w.point(a[0])
        t1, t2 = w.tangents[a[0].name]
        return [lie.rotation_twist(p, t1), lie.rotation_twist(p, t2)]
    u = w.direction(a[-1] if k in ("T", "P", "G", "X") else a[1] if k in ("R", "H", "C") else a[0])
    if k == "R":
        return [lie.rotation_twist(w.point(a[0]), u)]
    if k == "T":
        return [lie.translation_twist(u)]
    if k == "H":
        return [lie.screw_twist(w.point(a[0]), u, _pitch(a[2], w))]
    if k == "C":
        return [lie.rotation_twist(w.point(a[0]), u), lie.translation_twist(u)]
    p1, p2 = _perp_pair(u)
    planar = [lie.translation_twist(p1), lie.translation_twist(p2)]
    if k == "P":
        return planar
    if k == "G":
        return planar + [lie.rotation_twist(origin, u)]
    if k == "Y":
        return planar + [lie.screw_twist(origin, u, _pitch(a[1], w))]
    if k == "X":
        return [lie.translation_twist(e) for e in np.eye(3)] + [lie.rotation_twist(origin, u)]
    raise ValueError(f"no generators for {s}")


def _pitch(p, w: Witness) -> float:
    return p.value if isinstance(p.value, float) else w.pitches[p.value]


def chain(t: Term, w: Witness) -> np.ndarray:
    """The generators of a product term, in order, as rows."""
    if isinstance(t, Meet):
        raise TypeError("an intersection is not a serial chain")
    fs = t.factors if isinstance(t, Product) else (t,)
    rows = [g for f in fs for g in (generators(f, w) if isinstance(f, Sub) else chain(f, w))]
    return np.array(rows).reshape(-1, 6)


class ClosedChain:
    """Serial chains from a common base to a common end: the parts of an intersection.

    Configurations are tuples Θ = (θ₁, …, θₙ) with f₁(θ₁) = … = fₙ(θₙ); the base
    configuration Θ = 0 is the grasp.
    """

    def __init__(self, chains: list[np.ndarray]):
        self.chains = chains
        self.sizes = [c.shape[0] for c in chains]
        self.offsets = np.cumsum([0] + self.sizes)

    def split(self, Theta: np.ndarray) -> list[np.ndarray]:
        return [Theta[a:b] for a, b in zip(self.offsets, self.offsets[1:])]

    def displacement(self, Theta: np.ndarray) -> np.ndarray:
        return lie.product(self.chains[0], self.split(Theta)[0])

    def residual(self, Theta: np.ndarray) -> np.ndarray:
        parts = self.split(Theta)
        g1 = lie.product(self.chains[0], parts[0])
        out = [lie.log(g1 @ np.linalg.inv(lie.product(c, t))) for c, t in zip(self.chains[1:], parts[1:])]
        return np.concatenate(out) if out else np.zeros(0)

    def jacobians(self, Theta: np.ndarray) -> list[np.ndarray]:
        return [lie.spatial_jacobian(c, t) for c, t in zip(self.chains, self.split(Theta))]

    def constraint_matrix(self, Theta: np.ndarray) -> np.ndarray:
        """Linearised closure: J₁ dθ₁ = Jᵢ dθᵢ for every i > 1."""
        Js = self.jacobians(Theta)
        n = sum(self.sizes)
        rows = []
        for i in range(1, len(Js)):
            block = np.zeros((6, n))
            block[:, self.offsets[0] : self.offsets[1]] = Js[0]
            block[:, self.offsets[i] : self.offsets[i + 1]] = -Js[i]
            rows.append(block)
        return np.vstack(rows) if rows else np.zeros((0, n))

    def object_tangent(self, Theta: np.ndarray) -> np.ndarray:
        """Twists of the common end reachable to first order at Θ: ∩ of the chains' spans."""
        return lie.intersect(*[lie.span(J) for J in self.jacobians(Theta)])

    def chain_mobility(self, Theta: np.ndarray) -> int:
        return sum(self.sizes) - lie.rank(self.constraint_matrix(Theta))

    def project(self, Theta: np.ndarray, iterations: int = 60) -> np.ndarray | None:
        """Gauss–Newton onto the closure variety; None if it does not converge."""
        for _ in range(iterations):
            r = self.residual(Theta)
            if r.size == 0 or np.linalg.norm(r) < 1e-13:
                return Theta
            A = self.constraint_matrix(Theta)
            Theta = Theta - np.linalg.lstsq(A, r, rcond=None)[0]
        return Theta if np.linalg.norm(self.residual(Theta)) < 1e-10 else None

    def sample(self, rng, scale: float = SAMPLE_SCALE) -> np.ndarray | None:
        return self.project(rng.uniform(-scale, scale, size=sum(self.sizes)))


def parts(t: Term) -> list[Term]:
    return list(t.parts) if isinstance(t, Meet) else [t]


def closed_chain(t: Term, w: Witness) -> ClosedChain:
    return ClosedChain([chain(p, w) for p in parts(t)])


def tangent_at_identity(t: Term, w: Witness) -> np.ndarray:
    return closed_chain(t, w).object_tangent(np.zeros(sum(closed_chain(t, w).sizes)))


def generic_dim(t: Term, w: Witness, rng, samples: int = 4) -> int:
    """Dimension of the term's set at generic points near the identity."""
    cc = closed_chain(t, w)
    if len(cc.chains) == 1:
        return max(lie.rank(lie.spatial_jacobian(cc.chains[0], rng.uniform(-1, 1, cc.sizes[0]))) for _ in range(samples))
    dims = []
    for _ in range(samples * 3):
        Theta = cc.sample(rng, SURVEY_SCALE)
        if Theta is not None:
            dims.append(cc.object_tangent(Theta).shape[1])
        if len(dims) >= samples:
            break
    return max(dims) if dims else cc.object_tangent(np.zeros(sum(cc.sizes))).shape[1]


PATH_STEPS = 16


def sample_path(t: Term, w: Witness, rng, steps: int = PATH_STEPS) -> list[np.ndarray] | None:
    """Elements of t along a path from near the identity to a sampled element.

    Membership is decided by following this path (`contains`), warm-starting each
    solve from the last: an ill-conditioned chain has a small basin around the
    identity, and the path keeps every solve inside one.
    """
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


def sample_element(t: Term, w: Witness, rng) -> np.ndarray | None:
    path = sample_path(t, w, rng)
    return None if path is None else path[-1]


def contains(t: Term, g, w: Witness, rng, starts: int = 4) -> bool:
    """Is g (or the end of a path of elements, see `sample_path`) in the term's set
    near the identity? Least squares over each part's parameters."""
    from scipy.optimize import least_squares  # only the certificate needs scipy

    path = g if isinstance(g, list) else [g]
    target = path[-1]
    for p in parts(t):
        C = chain(p, w)
        if C.shape[0] == 0:
            if np.linalg.norm(lie.log(target)) > MEMBER_TOL:
                return False
            continue

        def solve(h, x0):
            r = lambda theta: lie.log(np.linalg.inv(lie.product(C, theta)) @ h)
            sol = least_squares(r, x0, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=400)
            return sol.x, np.linalg.norm(r(sol.x))

        theta = np.zeros(C.shape[0])
        for h in path:
            theta, best = solve(h, theta)
        for _ in range(starts):
            if best < MEMBER_TOL:
                break
            best = min(best, solve(target, rng.uniform(-1, 1, C.shape[0]))[1])
        if best >= MEMBER_TOL:
            return False
    return True
