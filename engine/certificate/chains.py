"""Terms as mechanisms at numbers for their names: generators, serial chains, closed chains, linkages.

A subgroup's elements near the identity are products of exponentials of a
basis of its Lie algebra (coordinates of the second kind), so every product
term is a serial chain of one-parameter generators. An intersection is the
closed chain of its parts: tuples of parameters whose displacements agree.
An intersection inside a product, such as H·(X ∩ Y) from the common-factor
rule, is a `Linkage`: serial chains and closure conditions in one parameter
vector.

Dimensions, tangent spaces, samples and membership of a term are numeric.py.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from ..algebra.terms import Meet, Product, Sub, Term, has_meet
from . import lie
from .solve import project

# Sampled elements stay near the grasp, as gross motion means "equal near the
# grasp"; small enough that Gauss–Newton from the identity reaches them, large
# enough that second-order terms (~1e-4) dwarf the membership tolerance.
SAMPLE_SCALE = 0.02


class Numbers(Protocol):
    """What a term's generators read of the numbers for its names: a `Witness` (a hand's
    geometry), a rule's `Valuation`, or a drawing's pose."""

    tangents: dict
    pitches: dict

    def point(self, p) -> np.ndarray: ...

    def direction(self, d) -> np.ndarray: ...


def _perp_pair(u: np.ndarray, rng_vec: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing u to an orthonormal frame (any pair: the subgroups
    they generate with u do not depend on the choice)."""
    helper = np.eye(3)[np.argmin(np.abs(u))]
    a = np.cross(u, helper)
    a /= np.linalg.norm(a)
    return a, np.cross(u, a)


def generators(s: Sub, w: Numbers) -> list[np.ndarray]:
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


def _pitch(p, w: Numbers) -> float:
    return p.value if isinstance(p.value, float) else w.pitches[p.value]


def chain(t: Term, w: Numbers) -> np.ndarray:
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
        self._rows = self.twists

    @property
    def twists(self) -> np.ndarray:
        """The chains' twists, one row per parameter (without couplings)."""
        return np.vstack(self.chains) if self.chains else np.zeros((0, 6))

    def angles(self, Theta: np.ndarray) -> np.ndarray:
        """Every chain's joint angles, in the chains' order (Θ itself without couplings)."""
        return Theta if self.params is None else self.params @ Theta

    def split(self, Theta: np.ndarray) -> list[np.ndarray]:
        Theta = self.angles(Theta)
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

    def _closure_and_matrix(self, Theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # One `exps` for every chain's joints (row by row: each chain's slice is its own call's).
        E = lie.exps(self._rows, self.angles(Theta))
        gs, Js = zip(*(lie.forward_from(c, E[a:b]) for c, a, b in zip(self.chains, self.offsets, self.offsets[1:])))
        return self._closure(gs), self._matrix(Js)

    def project(self, Theta: np.ndarray, iterations: int = 60) -> np.ndarray | None:
        """Gauss–Newton onto the closure variety (`solve.project`); None if it does not converge."""
        return project(self._closure_and_matrix, self.residual, Theta, iterations)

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

    def __init__(self, t: Term, w: Numbers):
        self.term, self.w, self.n = t, w, 0
        self.meets: list[Meet] = []
        self.root = self._compile(t)
        self._rows = self.twists  # every factor's generators in Θ's order: one `exps` per evaluation

    @property
    def twists(self) -> np.ndarray:
        """Every subgroup factor's generators, one row per parameter, in Θ's order."""
        rows = []

        def walk(node):
            if node[0] == "sub":
                rows.append(node[1])
            else:
                for c in node[1]:
                    walk(c)

        walk(self.root)
        return np.vstack(rows) if rows else np.zeros((0, 6))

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

    def _eval(self, node, E):
        """(displacement, its spatial Jacobian in Θ, closure residuals, their Jacobian rows), from
        the exponentials E of every factor's generators at Θ."""
        if node[0] == "sub":
            _, C, off = node
            J = np.zeros((6, self.n))
            g, J[:, off : off + C.shape[0]] = lie.forward_from(C, E[off : off + C.shape[0]])
            return g, J, [], []
        evals = [self._eval(c, E) for c in node[1]]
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
        g, J, res, rows = self._eval(self.root, lie.exps(self._rows, Theta))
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
        """Gauss–Newton onto the closure variety (`solve.project`); None if it does not converge."""
        return project(lambda T: self.evaluate(T)[2:], self.residual, Theta, iterations)

    def sample(self, rng, scale: float = SAMPLE_SCALE):
        return self.project(rng.uniform(-scale, scale, size=self.n))



def parts(t: Term) -> list[Term]:
    return list(t.parts) if isinstance(t, Meet) else [t]


def closed_chain(t: Term, w: Numbers) -> ClosedChain:
    return ClosedChain([chain(p, w) for p in parts(t)])
