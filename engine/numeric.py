"""Terms evaluated at a witness: generators, tangent spaces, dimensions, samples, membership.

A subgroup's elements near the identity are products of exponentials of a
basis of its Lie algebra (coordinates of the second kind), so every product
term is a serial chain of one-parameter generators. An intersection is the
closed chain of its parts: tuples of parameters whose displacements agree.
An intersection inside a product, such as H·(X ∩ Y) from the common-factor
rule, is a `Linkage`: serial chains and closure conditions in one parameter
vector.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import lie
from .algebra.terms import Meet, Product, Sub, Term, has_meet

if TYPE_CHECKING:  # annotations only: witness imports numeric
    from .witness import Witness

# Sampled elements stay near the grasp, as gross motion means "equal near the
# grasp"; small enough that Gauss–Newton from the identity reaches them, large
# enough that second-order terms (~1e-4) dwarf the membership tolerance.
SAMPLE_SCALE = 0.02
SURVEY_SCALE = 0.3  # perturbations of the closure variety's survey
MEMBER_TOL = 1e-7


class NumericLimit(ValueError):
    """The numbers cannot answer honestly, e.g. a tangent space that would only be a guess."""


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
    if isinstance(t, Meet) or has_meet(t):
        raise TypeError(f"{t} is not a serial chain (it has an intersection); see Linkage")
    fs = t.factors if isinstance(t, Product) else (t,)
    rows = [g for f in fs for g in (generators(f, w) if isinstance(f, Sub) else chain(f, w))]
    return np.array(rows).reshape(-1, 6)


class ClosedChain:
    """Serial chains from a common base to a common end: the parts of an intersection.

    Configurations are tuples Θ = (θ₁, …, θₙ) with f₁(θ₁) = … = fₙ(θₙ); the base
    configuration Θ = 0 is the grasp.
    """

    def __init__(self, chains: list[np.ndarray], params: np.ndarray | None = None):
        self.chains = chains
        self.sizes = [c.shape[0] for c in chains]
        self.offsets = np.cumsum([0] + self.sizes)
        # Coupled joints (coupling.parameter_map): the chains' angles are params @ ψ, and
        # every method takes ψ; without couplings ψ is Θ itself.
        self.params = params
        self.n = sum(self.sizes) if params is None else params.shape[1]

    def split(self, Theta: np.ndarray) -> list[np.ndarray]:
        if self.params is not None:
            Theta = self.params @ Theta
        return [Theta[a:b] for a, b in zip(self.offsets, self.offsets[1:])]

    def displacement(self, Theta: np.ndarray) -> np.ndarray:
        return lie.product(self.chains[0], self.split(Theta)[0])

    def residual(self, Theta: np.ndarray) -> np.ndarray:
        return self._closure([lie.product(c, t) for c, t in zip(self.chains, self.split(Theta))])

    @staticmethod
    def _closure(gs: list[np.ndarray]) -> np.ndarray:
        out = [lie.log(gs[0] @ lie.inverse(g)) for g in gs[1:]]
        return np.concatenate(out) if out else np.zeros(0)

    def jacobians(self, Theta: np.ndarray) -> list[np.ndarray]:
        return [lie.spatial_jacobian(c, t) for c, t in zip(self.chains, self.split(Theta))]

    def constraint_matrix(self, Theta: np.ndarray) -> np.ndarray:
        """Linearised closure: J₁ dθ₁ = Jᵢ dθᵢ for every i > 1."""
        return self._matrix(self.jacobians(Theta))

    def _matrix(self, Js: list[np.ndarray]) -> np.ndarray:
        n = sum(self.sizes)
        rows = []
        for i in range(1, len(Js)):
            block = np.zeros((6, n))
            block[:, self.offsets[0] : self.offsets[1]] = Js[0]
            block[:, self.offsets[i] : self.offsets[i + 1]] = -Js[i]
            rows.append(block)
        A = np.vstack(rows) if rows else np.zeros((0, n))
        return A if self.params is None else A @ self.params

    def object_tangent(self, Theta: np.ndarray) -> np.ndarray:
        """Twists of the common end reachable to first order at Θ: ∩ of the chains' spans
        (with couplings, the first chain's twists over the closure's null space)."""
        if self.params is None:
            return lie.intersect(*[lie.span(J) for J in self.jacobians(Theta)])
        J1 = self.jacobians(Theta)[0] @ self.params[: self.offsets[1]]
        A = self.constraint_matrix(Theta)
        N = lie.null_space(A) if A.shape[0] else np.eye(self.n)
        return lie.span(J1 @ N) if N.size else np.zeros((6, 0))

    def chain_mobility(self, Theta: np.ndarray) -> int:
        return self.n - lie.rank(self.constraint_matrix(Theta))

    def project(self, Theta: np.ndarray, iterations: int = 60) -> np.ndarray | None:
        """Gauss–Newton onto the closure variety; None if it does not converge."""
        for _ in range(iterations):
            gs, Js = zip(*(lie.forward(c, t) for c, t in zip(self.chains, self.split(Theta))))
            r = self._closure(gs)
            if r.size == 0 or np.linalg.norm(r) < 1e-13:
                return Theta
            Theta = Theta - np.linalg.lstsq(self._matrix(Js), r, rcond=None)[0]
        return Theta if np.linalg.norm(self.residual(Theta)) < 1e-10 else None

    def sample(self, rng, scale: float = SAMPLE_SCALE) -> np.ndarray | None:
        return self.project(rng.uniform(-scale, scale, size=self.n))


def nested(t: Term) -> bool:
    """Does t have an intersection below its top, e.g. H·(X ∩ Y)? Then neither a serial
    chain nor a ClosedChain of serial chains describes it, and a Linkage does."""
    return any(has_meet(p) for p in t.parts) if isinstance(t, Meet) else has_meet(t)


class Linkage:
    """A term with intersections inside products, e.g. H·(X ∩ Y), as one mechanism.

    Every subgroup factor anywhere in the term adds its generators' parameters to
    one vector Θ. A product's displacement is the product of its factors', an
    intersection's that of its first part; each intersection adds the closure
    condition that its parts' displacements agree (residual log(g₁ gᵢ⁻¹), rows
    J₁ − Jᵢ, as in ClosedChain). Near Θ = 0 the term's set is the image of the
    closure variety; for a Meet of serial chains this is the ClosedChain again.
    """

    def __init__(self, t: Term, w: Witness):
        self.term, self.w, self.n = t, w, 0
        self.meets: list[Meet] = []
        self.root = self._compile(t)

    def _compile(self, t: Term):
        if isinstance(t, Sub):
            C = np.array(generators(t, self.w)).reshape(-1, 6)
            node = ("sub", C, self.n)
            self.n += C.shape[0]
            return node
        if isinstance(t, Product):
            return ("product", [self._compile(f) for f in t.factors])
        if isinstance(t, Meet):
            self.meets.append(t)
            return ("meet", [self._compile(p) for p in t.parts])
        raise TypeError(f"no numeric model of {t}")

    def _eval(self, node, Theta):
        """(displacement, its spatial Jacobian in Θ, closure residuals, their Jacobian rows)."""
        if node[0] == "sub":
            _, C, off = node
            theta = Theta[off : off + C.shape[0]]
            J = np.zeros((6, self.n))
            g, J[:, off : off + C.shape[0]] = lie.forward(C, theta)
            return g, J, [], []
        evals = [self._eval(c, Theta) for c in node[1]]
        res = [r for e in evals for r in e[2]]
        rows = [r for e in evals for r in e[3]]
        if node[0] == "product":
            g, J = np.eye(4), np.zeros((6, self.n))
            for gc, Jc, _, _ in evals:
                J = J + lie.adjoint(g) @ Jc
                g = g @ gc
            return g, J, res, rows
        g1, J1 = evals[0][0], evals[0][1]
        for g, J, _, _ in evals[1:]:  # a closure inside a product is the same wherever the product puts it
            res.append(lie.log(g1 @ lie.inverse(g)))
            rows.append(J1 - J)
        return g1, J1, res, rows

    def evaluate(self, Theta):
        g, J, res, rows = self._eval(self.root, Theta)
        r = np.concatenate(res) if res else np.zeros(0)
        C = np.vstack(rows) if rows else np.zeros((0, self.n))
        return g, J, r, C

    def displacement(self, Theta) -> np.ndarray:
        return self.evaluate(Theta)[0]

    def residual(self, Theta) -> np.ndarray:
        return self.evaluate(Theta)[2]

    def tangent(self, Theta) -> np.ndarray:
        """Twists reachable to first order at Θ: the displacement's Jacobian on the
        null space of the linearised closure."""
        _, J, _, C = self.evaluate(Theta)
        N = lie.null_space(C) if C.shape[0] else np.eye(self.n)
        return lie.span(J @ N) if N.size else np.zeros((6, 0))

    def project(self, Theta, iterations: int = 60):
        """Gauss–Newton onto the closure variety; None if it does not converge."""
        for _ in range(iterations):
            _, _, r, C = self.evaluate(Theta)
            if r.size == 0 or np.linalg.norm(r) < 1e-13:
                return Theta
            Theta = Theta - np.linalg.lstsq(C, r, rcond=None)[0]
        return Theta if np.linalg.norm(self.residual(Theta)) < 1e-10 else None

    def sample(self, rng, scale: float = SAMPLE_SCALE):
        return self.project(rng.uniform(-scale, scale, size=self.n))

    def honest_tangent(self) -> np.ndarray:
        """The tangent space at the identity, where it is an honest upper bound.

        An intersection's tangent cone lies in each part's tangent space, hence in
        their intersection, when every part is a manifold at the identity: its
        chain's rank there is its generic rank. A part that is singular there may
        have tangent directions its differential misses, and then the
        intersection of differentials bounds nothing: NumericLimit."""
        rng = np.random.default_rng(0)
        for m in self.meets:
            for p in m.parts:
                at_identity = tangent_at_identity(p, self.w).shape[1]
                if at_identity < generic_dim(p, self.w, rng):
                    raise NumericLimit(f"{p} is singular at the identity (rank {at_identity} there), so the "
                                       f"tangent space of {m} is not bounded by its parts'")
        return self.tangent(np.zeros(self.n))


def parts(t: Term) -> list[Term]:
    return list(t.parts) if isinstance(t, Meet) else [t]


def closed_chain(t: Term, w: Witness) -> ClosedChain:
    return ClosedChain([chain(p, w) for p in parts(t)])


def tangent_at_identity(t: Term, w: Witness) -> np.ndarray:
    if nested(t):
        return Linkage(t, w).honest_tangent()
    return closed_chain(t, w).object_tangent(np.zeros(sum(closed_chain(t, w).sizes)))


def generic_dim(t: Term, w: Witness, rng, samples: int = 4) -> int:
    """Dimension of the term's set at generic points near the identity.

    For an intersection of serial chains, the higher-order local analysis at the
    identity decides it without sampling (`higher_order`); only where it cannot
    is the closure variety surveyed, which near a singular point may land on
    parts of the variety that do not pass through the identity."""
    if nested(t):
        link = Linkage(t, w)
        tangent, size = link.tangent, link.n
    else:
        cc = closed_chain(t, w)
        if len(cc.chains) == 1:
            return max(lie.rank(lie.spatial_jacobian(cc.chains[0], rng.uniform(-1, 1, cc.sizes[0]))) for _ in range(samples))
        from .higher_order import analyze_chains

        local = analyze_chains(cc.chains)
        if local.decided:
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


def sample_path(t: Term, w: Witness, rng, steps: int = PATH_STEPS) -> list[np.ndarray] | None:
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


def follows_path(t: Term, w: Witness) -> bool:
    """Does `contains(t, path)` follow the path, or read only its end? Only a part with
    parameters is solved for along the path; a set without them, such as {I}, is decided
    by the end alone, so its callers need not draw the rest."""
    return any(has_meet(p) or chain(p, w).shape[0] for p in parts(t))


def contains(t: Term, g, w: Witness, rng, starts: int = 4) -> bool:
    """Is g (or the end of a path of elements, see `sample_path`) in the term's set
    near the identity? Least squares over each part's parameters: g is in it when the
    solve finds parameters whose displacement is g within MEMBER_TOL, a checkable witness
    of membership whatever the solver (a solve that does not is evidence, not proof)."""
    path = g if isinstance(g, list) else [g]
    target = path[-1]
    for p in parts(t):
        if has_meet(p):
            if not _in_linkage(Linkage(p, w), path, rng, starts):
                return False
            continue
        C = chain(p, w)
        if C.shape[0] == 0:
            if np.linalg.norm(lie.log(target)) > MEMBER_TOL:
                return False
            continue

        def solve(h, x0):
            def f(theta):
                g, J = lie.forward(C, theta)
                gi = lie.inverse(g)
                # The Jacobian to first order in the residual, −Ad(g⁻¹)·J (exact at a solution).
                return lie.log(gi @ h), -lie.adjoint(gi) @ J

            return least_squares(f, x0)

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


def _in_linkage(link: Linkage, path: list[np.ndarray], rng, starts: int) -> bool:
    """Membership in a Linkage's set: least squares over all its parameters, for the
    displacement to reach the target while every closure holds (H's parameters and
    the intersection's closed chain at once). Followed along the path, as `contains`."""

    def solve(h, x0):
        def f(Theta):
            g, J, r, C = link.evaluate(Theta)
            gi = lie.inverse(g)
            # The body twist's Jacobian to first order, −Ad(g⁻¹)·J, and the closure rows as they are.
            return np.concatenate([lie.log(gi @ h), r]), np.vstack([-lie.adjoint(gi) @ J, C])

        return least_squares(f, x0)

    theta = np.zeros(link.n)
    for h in path:
        theta, best = solve(h, theta)
    target = path[-1]
    for _ in range(starts):
        if best < MEMBER_TOL:
            break
        best = min(best, solve(target, rng.uniform(-1, 1, link.n))[1])
    return best < MEMBER_TOL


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
