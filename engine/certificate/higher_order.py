"""Higher-order local analysis at the grasp: which first-order motions are finite.

At a singular grasp the twists reachable to first order outnumber the finite
motions, and sampling nearby configurations cannot tell them apart (a Newton
projection from a random start may land on another part of the closure
variety, far from the grasp). This module decides locally and algebraically,
following Müller ("Higher-order analysis of kinematic singularities of lower
pair linkages and serial manipulators", J. Mech. Robot. 10(1), 2018): along a
curve θ(t) of a serial chain with reference twists X₁ … Xₙ, the spatial
Jacobian's columns obey dJⱼ/dt = [Σ_{i<j} Jᵢ θ̇ᵢ, Jⱼ], so every Taylor
coefficient of the chain's spatial velocity is a polynomial in Lie brackets of
the Xᵢ and the curve's coefficients. The closed chain (each finger a serial
chain from the palm to the object) closes when the fingers' velocities agree at
every order.

Write Θ(t) = t q₁ + t² q₂ + …, J the closure Jacobian at the grasp, K its
kernel (first-order motions) and U a basis of its cokernel. Order p asks
p·J q_p + R_p(q₁ … q_{p−1}) = 0, solvable iff Uᵀ R_p = 0. At order 2,
R₂(q) = Σ_{i<j} [Xᵢ, Xⱼ] qᵢ qⱼ (per finger, differences between fingers): c =
dim U quadratic forms on K. By the Lyapunov–Schmidt reduction the variety near
the grasp is the zero set of a map φ: K → R^c with φ = ½ Uᵀ R₂ + O(3), so:

- K = 0: rigid at first order.
- c = 0: J is onto, the variety is a manifold of dimension dim K (implicit
  function theorem), order 1.
- a combination Σ λᵢ Qᵢ of the forms is definite on K (λ is a self-stress of
  the loops, as in Connelly–Whiteley's prestress stability): no first-order
  motion extends to second order; by the curve selection lemma, rigid.
- c = 1 and the form is indefinite: its zeros away from its kernel are regular,
  and a blow-up plus the implicit function theorem gives real branches of
  dimension dim K − 1 tangent to the form's null cone; the variety has no more
  (its tangent cone lies in that null cone). A form of rank 2 is a product of
  two linear forms: two branches, the two hyperplanes, and a branch point.
- dim K = 1: φ is a map of one variable, so the set is the point or a smooth
  curve (the graph of the reduction). The order-p obstructions are computed in
  turn; the first nonzero one proves rigidity at order p. If none appears up to
  the highest order the numbers can resolve, the reduced equation is solved at
  finite s along the kernel: φ(s) ≈ 0 there shows the curve.
- every form vanishes on K and dim K > 1: the reduced equation is checked along
  a basis of K and their sums the same way.
Anything else is `undecided`, with the reason; the certificate then falls back
to its survey and says why. (Measured over the catalog, the four real hands of
`dexgroup import` and the first 120 hands of `benchmarks/random_hands.py`, under
`analyze`, `verify` and `schemes --certify`: every `undecided` was a finger
singular at the grasp on a submersion, which `finite-image` now decides.)

Fingers whose chain has constant rank near the grasp (rank at the grasp equal
to the rank at random parameters) are first cut to independent generators: a
subchain with as many independent twists is an open part of the same
manifold, so chain motions and object motions correspond one to one. A finger
singular at the grasp keeps all its generators; then (and for coupled joints with
idle motions) the verdict is on the chain's set, and the object's set is its image
under the object's displacement. Where the chain's set is a smooth manifold, that
image has the dimension of the map's rank at generic points of the manifold
(`finite-image`, see `_object_image`); a singular chain set stays `undecided`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..algebra.terms import Dir
from ..language.validate import declared_names
from . import lie
from .chains import ClosedChain
from .solve import nelder_mead
from .verdicts import LocalVerdict

MAX_ORDER = 6
ZERO_TOL = 1e-10  # relative size below which an obstruction is zero at order 2
RESOLVABLE = 1e-5  # the tolerance of order p grows like κ^(p−1); beyond this the numbers cannot decide
EIG_RTOL = 1e-7  # eigenvalues of a form below this fraction of the largest count as zero
REDUCED_RADIUS = (0.02, 0.05)  # where the reduced equation is solved for a curve
REDUCED_TOL = 1e-11
IMAGE_RADIUS = (0.02, 0.05)  # where the object map's rank is read on a chain manifold (finger singular at the grasp)
IMAGE_POINTS = 3  # random points per radius


def bracket(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """[ξ₁, ξ₂] of twists (ω, v): (ω₁ × ω₂, ω₁ × v₂ − ω₂ × v₁), i.e. ad_ξ₁ ξ₂ = d/dt Ad_{exp tξ₁} ξ₂."""
    return np.concatenate([np.cross(a[:3], b[:3]), np.cross(a[:3], b[3:]) - np.cross(b[:3], a[3:])])


def velocity_series(X: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Taylor coefficients (K×6) of a serial chain's spatial velocity V(t) = Σ Jⱼ(t) θ̇ⱼ(t)
    along θ̇(t) = Σ_k d[k] t^k (d: K×n), from the reference twists X (n×6) by brackets only:
    (k+1)·Jⱼ[k+1] = Σ_l [W_{<j}[l], Jⱼ[k−l]], W_{<j} the velocity of the joints before j."""
    K, n = d.shape
    W = np.zeros((K, 6))
    for j in range(n):
        a = np.zeros((K, 6))
        a[0] = X[j]
        for k in range(K - 1):
            a[k + 1] = sum(bracket(W[i], a[k - i]) for i in range(k + 1)) / (k + 1)
        W = W + np.array([sum(a[i] * d[k - i, j] for i in range(k + 1)) for k in range(K)])
    return W


@dataclass
class Branch:
    dim: int
    tangent: np.ndarray  # (6, ≤ dim) orthonormal object twists spanning the branch's tangent space
    smooth: bool = True  # False for a cone's single branch


@dataclass
class Local:
    """What the local analysis decided at the grasp, and the numbers it rests on."""

    verdict: LocalVerdict
    order: int  # the order reached (1: first order; 2: brackets; p: the obstruction's order)
    dim: int | None  # dimension of the object's set near the grasp (None: undecided)
    tangent_dim: int  # object twists at the grasp, to first order
    kernel: int  # dim K, first-order motions of the (reduced) closed chain
    cokernel: int  # c, the loops' self-stresses
    branches: list[Branch] = field(default_factory=list)
    numbers: dict[str, float] = field(default_factory=dict)
    reason: str = ""  # for undecided, why; otherwise the argument
    singular_fingers: list[int] = field(default_factory=list)
    chain_dim: int | None = None  # for finite-image: the closed chain's mobility near the grasp, idle motions included

    @property
    def decided(self) -> bool:
        return self.dim is not None

    def key(self) -> tuple:
        """What must agree between witness seeds: the verdict and the dimensions, not the order the
        expansion reached (rigid at order 2 at one seed and at order 3 at another is one verdict)."""
        return (self.verdict, self.dim, self.tangent_dim, tuple(b.dim for b in self.branches))

    def describe(self) -> str:
        n = self.numbers
        if self.verdict == LocalVerdict.RIGID_FIRST_ORDER:
            return "rigid at first order (no joint motion keeps the loops closed)"
        if self.verdict == LocalVerdict.RIGID:
            size = n.get("obstruction")
            return (f"rigid at order {self.order}: {self.kernel} first-order motion{'s' if self.kernel > 1 else ''}"
                    f" (object twists {self.tangent_dim}), none extends to order {self.order}"
                    + (f" (obstruction {size:.2g})" if size is not None else ""))
        if self.verdict == LocalVerdict.FINITE:
            return f"a finite motion of dimension {self.dim}, a smooth branch ({self.reason})"
        if self.verdict == LocalVerdict.BRANCH_POINT:
            dims = ", ".join(str(b.dim) for b in self.branches)
            return (f"a branch point: {len(self.branches)} branches of dimension {dims} (order 2; tangent space"
                    f" {self.tangent_dim}, the branches' tangent spaces are the zeros of the loops' second-order form)")
        if self.verdict == LocalVerdict.FINITE_IMAGE:
            return (f"a finite motion of dimension {self.dim}, the image of the closed chain's smooth set of dimension"
                    f" {self.kernel} ({self.reason})")
        if self.verdict == LocalVerdict.CONE:
            return f"a finite motion of dimension {self.dim} through a conical singular point (order 2)"
        return f"undecided at order {self.order}: {self.reason}"

    def to_json(self) -> dict:
        return {
            "verdict": self.verdict,
            "order": self.order,
            "dim": self.dim,
            "kernel": self.kernel,
            "cokernel": self.cokernel,
            "branches": [{"dim": b.dim, "smooth": b.smooth, "tangent": np.round(b.tangent.T, 9).tolist()}
                         for b in self.branches],
            "numbers": {k: float(v) for k, v in self.numbers.items()},
            "reason": self.reason,
        }


def reduce_fingers(chains: list[np.ndarray], rng=None) -> tuple[list[np.ndarray], list[int], list[int]]:
    """Each finger cut to independent generators where its rank is constant near the grasp.
    Returns the chains, the idle motions dropped per finger, and the fingers singular at the grasp."""
    rng = rng if rng is not None else np.random.default_rng(0)
    out, idle, singular = [], [], []
    for i, C in enumerate(chains):
        r0 = lie.rank(C.T)
        if r0 == C.shape[0]:
            out.append(C)
            idle.append(0)
            continue
        generic = max(lie.rank(lie.spatial_jacobian(C, rng.uniform(-1, 1, len(C)))) for _ in range(2))
        if generic > r0:
            singular.append(i)
            out.append(C)
            idle.append(0)
            continue
        keep: list[int] = []
        for j in range(len(C)):
            if lie.rank(C[keep + [j]].T) > len(keep):
                keep.append(j)
        out.append(C[keep])
        idle.append(C.shape[0] - len(keep))
    return out, idle, singular


class _Loops:
    """The closed chain at the grasp: closure Jacobian, its kernel and cokernel, brackets."""

    def __init__(self, chains: list[np.ndarray], params: np.ndarray | None = None):
        self.cc = ClosedChain(chains, params)
        self.n = self.cc.n
        self.P = params if params is not None else np.eye(self.n)  # joint angles θ = P ψ
        J = self.cc.constraint_matrix(np.zeros(self.n))
        self.J = J
        if J.shape[0] == 0:
            self.K, self.U, self.R = np.eye(self.n), np.zeros((0, 0)), np.zeros((0, 0))
            self.rowspace, self.kappa = np.zeros((self.n, 0)), 1.0
            return
        U, s, Vt = np.linalg.svd(J)
        r = int(np.sum(s > lie.RANK_RTOL * max(s[0], 1.0)))
        self.K, self.rowspace = Vt[r:].T, Vt[:r].T
        self.R, self.U = U[:, :r], U[:, r:]  # range, cokernel
        self.kappa = s[0] / s[r - 1] if r else 1.0
        self.pinv = self.rowspace @ np.diag(1 / s[:r]) @ self.R.T

    def closure_series(self, q: np.ndarray) -> np.ndarray:
        """q: (K, n), q[k] the coefficient of t^(k+1) of Θ(t). Returns the coefficients of the
        loops' velocity mismatch V₁ − Vᵢ (i > 1), (K, 6·(fingers − 1))."""
        K = q.shape[0]
        d = (q @ self.P.T) * np.arange(1, K + 1)[:, None]  # θ̇(t) = Σ (k+1) P q[k] t^k
        Vs = [velocity_series(C, d[:, a:b]) for C, a, b in zip(self.cc.chains, self.cc.offsets, self.cc.offsets[1:])]
        return np.hstack([Vs[0] - V for V in Vs[1:]]) if len(Vs) > 1 else np.zeros((K, 0))

    def object_twist(self, q: np.ndarray) -> np.ndarray:
        return self.cc.chains[0].T @ (self.P @ q)[: self.cc.sizes[0]]

    def forms(self) -> np.ndarray:
        """The second-order forms on K, (c, m, m): Qₗ(x) = Uₗᵀ R₂(K x)."""
        m, c = self.K.shape[1], self.U.shape[1]
        def R2(x):
            q = np.zeros((2, self.n))
            q[0] = self.K @ x
            return self.U.T @ self.closure_series(q)[1]
        E = np.eye(m)
        diag = [R2(E[i]) for i in range(m)]
        A = np.zeros((c, m, m))
        for i in range(m):
            A[:, i, i] = diag[i]
            for j in range(i + 1, m):
                A[:, i, j] = A[:, j, i] = (R2(E[i] + E[j]) - diag[i] - diag[j]) / 2
        return A

    def reduced(self, x: np.ndarray, iterations: int = 40) -> tuple[float, float]:
        """The Lyapunov–Schmidt reduction at Θ = K x + (row space): solve the range part of the
        closure for the row-space part, return |cokernel part| (φ(x)) and |range part|."""
        return self.solve(x)[1:]

    def solve(self, x: np.ndarray, iterations: int = 40) -> tuple[np.ndarray, float, float]:
        """As `reduced`, with the configuration Θ it reached."""
        Theta = self.K @ x
        for _ in range(iterations):
            F = self.cc.residual(Theta)
            g = self.R.T @ F
            if np.linalg.norm(g) < 1e-15:
                break
            A = self.R.T @ self.cc.constraint_matrix(Theta) @ self.rowspace
            Theta = Theta - self.rowspace @ np.linalg.solve(A, g)
        F = self.cc.residual(Theta)
        return Theta, float(np.linalg.norm(self.U.T @ F)), float(np.linalg.norm(self.R.T @ F))


def _object_span(loops: _Loops, S: np.ndarray) -> np.ndarray:
    """Orthonormal object twists of the chain motions K·S (S: columns in K's coordinates)."""
    return lie.span(np.column_stack([loops.object_twist(loops.K @ s) for s in S.T])) if S.size else np.zeros((6, 0))


def _stress(A: np.ndarray) -> tuple[np.ndarray, float]:
    """A combination λ (|λ| = 1) of the forms maximising the least eigenvalue of Σ λₗ Aₗ:
    positive means definite, a certificate that no first-order motion extends.
    min-eig of a linear pencil is concave, so a local search from a few starts suffices."""
    c, m = A.shape[0], A.shape[1]
    if m == 1:
        a = A[:, 0, 0]
        size = float(np.linalg.norm(a))
        return (a / size if size else np.eye(c)[0]), size

    def least(lam):
        return np.linalg.eigvalsh(np.tensordot(lam / np.linalg.norm(lam), A, 1))[0]

    starts = [s * e for e in np.eye(c) for s in (1, -1)]
    best = max(starts, key=least)
    if c > 1 and least(best) <= 0:
        for x0 in starts:
            x = nelder_mead(lambda lam: -least(lam) if np.linalg.norm(lam) > 1e-12 else 0.0, x0)
            if least(x) > least(best):
                best = x
    best = best / np.linalg.norm(best)
    return best, least(best)


def analyze_chains(chains: list[np.ndarray], params: np.ndarray | None = None) -> Local:
    """The local analysis of a closed chain (serial chains from the palm to a common
    object, as rows of reference twists) at the configuration Θ = 0. With couplings the
    joint angles are `params` @ ψ, and the chains are kept whole."""
    if params is None:
        chains, idle, singular = reduce_fingers(chains)
    else:
        idle, singular = [], []
    loops = _Loops(chains, params)
    local = _chain_verdict(loops, singular)
    if local.singular_fingers and local.dim:
        return _object_image(loops, local, sum(idle))
    return local


def _chain_verdict(loops: _Loops, singular: list[int]) -> Local:
    """The verdict on the (reduced) closed chain's own motions."""
    m, c = loops.K.shape[1], loops.U.shape[1]
    T = _object_span(loops, np.eye(m))
    base = dict(tangent_dim=T.shape[1], kernel=m, cokernel=c, singular_fingers=singular)
    if m == 0:
        return Local(LocalVerdict.RIGID_FIRST_ORDER, 1, 0, **base)
    if T.shape[1] < m and not singular:
        base["singular_fingers"] = [-1]  # coupled joints that move no contact: idle, not object motion
    if c == 0:
        return Local(LocalVerdict.FINITE, 1, m, branches=[Branch(m, T)], reason="order 1: the loop closure is a submersion",
                     **base)
    A = loops.forms()
    scale = max(1.0, float(np.max(np.abs(A))) if A.size else 0.0)
    _, least = _stress(A)
    numbers = {"stress_eigenvalue": least, "kappa": loops.kappa}
    if least > ZERO_TOL * scale * (1 + loops.kappa):  # rounding in K and U grows with the conditioning
        if m == 1:
            numbers["obstruction"] = float(np.linalg.norm(A[:, 0, 0]))
        return Local(LocalVerdict.RIGID, 2, 0, numbers=numbers, reason="a self-stress makes the second-order form definite",
                     **base)
    zero = float(np.max(np.abs(A))) < ZERO_TOL * (1 + loops.kappa) if A.size else True
    if m == 1 and zero:
        return _along_one(loops, T, numbers, base)
    if zero:
        return _all_extend(loops, T, numbers, base)
    if c == 1:
        return _one_form(loops, A[0], numbers, base)
    return Local(LocalVerdict.UNDECIDED, 2, None, numbers=numbers,
                 reason=f"{c} second-order forms on {m} first-order motions, no definite combination; their"
                        f" common real zeros are not classified", **base)


def _object_image(loops: _Loops, local: Local, dropped: int) -> Local:
    """A finger singular at the grasp (or coupled joints with idle motions): the chain's
    motions are decided, and the object's set is their image under the object's displacement.

    Where the chain's set is a smooth manifold M (`finite`), the object's set near the grasp
    is the image of a connected analytic manifold under an analytic map f; its dimension is
    the rank of df at generic points of M (the points of lower rank are a proper analytic
    subset, so the largest rank is the same in every neighbourhood of the grasp: the constant
    rank theorem gives a submanifold of that dimension in the image, Sard's theorem nothing
    more). The rank is read at random points of M near the grasp, reached by the Lyapunov–
    Schmidt solve and checked regular (dim ker J(Θ) = dim M, so ker J(Θ) is M's tangent space
    there); a branch point or cone of the chain, or ranks that differ, stay undecided."""
    where = ("its coupled joints have idle motions" if local.singular_fingers == [-1] else
             f"finger(s) {', '.join(str(i + 1) for i in local.singular_fingers)} are singular at the grasp")
    m = loops.K.shape[1]
    ranks, worst, regular = [], 0.0, local.verdict == LocalVerdict.FINITE
    if regular:
        rng = np.random.default_rng(0)
        for rho in IMAGE_RADIUS:
            for _ in range(IMAGE_POINTS):
                x = rng.standard_normal(m)
                Theta, phi, rest = loops.solve(rho * x / np.linalg.norm(x))
                worst = max(worst, phi, rest)
                regular = regular and loops.cc.chain_mobility(Theta) == m
                ranks.append(loops.cc.object_tangent(Theta).shape[1])
    if regular and worst < REDUCED_TOL and len(set(ranks)) == 1:
        numbers = {**local.numbers, "image_residual": worst}
        return Local(LocalVerdict.FINITE_IMAGE, local.order, ranks[0], local.tangent_dim, local.kernel, local.cokernel,
                     numbers=numbers, singular_fingers=local.singular_fingers, chain_dim=m + dropped,
                     reason=f"{local.reason}; {where}, and the object's displacement has rank {ranks[0]} on the"
                            f" chain's set near the grasp ({len(ranks)} points, |s| ≤ {max(IMAGE_RADIUS)}),"
                            f" {local.tangent_dim} at it")
    why = ("the ranks of the object's displacement differ between points nearby " + str(sorted(set(ranks)))
           if regular and worst < REDUCED_TOL else
           "the chain's set is not a manifold there" if local.verdict != LocalVerdict.FINITE else
           f"the points reached nearby are not regular points of it (residual {worst:.2g})")
    return Local(LocalVerdict.UNDECIDED, local.order, None, local.tangent_dim, local.kernel, local.cokernel,
                 numbers=local.numbers, singular_fingers=local.singular_fingers,
                 reason=f"the closed chain has {local.describe()}, but {where}, so the object's motions are not in"
                        f" one-to-one correspondence with it, and {why}")


def _along_one(loops: _Loops, T: np.ndarray, numbers: dict, base: dict) -> Local:
    """dim K = 1 and the second-order obstruction vanishes: higher orders, then the reduced equation."""
    q = np.zeros((MAX_ORDER, loops.n))
    q[0] = loops.K[:, 0]
    for p in range(2, MAX_ORDER + 1):
        tol = ZERO_TOL * loops.kappa ** (p - 1)
        if tol > RESOLVABLE:
            break
        Rp = loops.closure_series(q[:p])[p - 1]
        obstruction = float(np.linalg.norm(loops.U.T @ Rp))
        if obstruction > tol * (1 + np.linalg.norm(Rp)):
            numbers["obstruction"] = obstruction
            return Local(LocalVerdict.RIGID, p, 0, numbers=numbers,
                         reason=f"the first-order motion extends to order {p - 1}, not to order {p}", **base)
        q[p - 1] = -(loops.pinv @ Rp) / p
    reached = p - 1 if tol > RESOLVABLE else MAX_ORDER
    numbers["order_checked"] = reached
    return _reduced_check(loops, T, np.eye(1), numbers, base, f"extends to order {reached}", reached)


def _all_extend(loops: _Loops, T: np.ndarray, numbers: dict, base: dict) -> Local:
    return _reduced_check(loops, T, np.eye(loops.K.shape[1]), numbers, base, "every second-order form vanishes", 2)


def _reduced_check(loops: _Loops, T, S, numbers, base, what: str, order: int) -> Local:
    """φ ≈ 0 along the kernel directions S (and their sums), at the radii of REDUCED_RADIUS."""
    m = S.shape[1]
    dirs = [S[:, i] for i in range(m)] + ([S.sum(axis=1) / np.sqrt(m)] if m > 1 else [])
    worst, solved = 0.0, 0.0
    for rho in REDUCED_RADIUS:
        for x in dirs:
            for sign in (1, -1):
                phi, rng_part = loops.reduced(sign * rho * x)
                worst, solved = max(worst, phi), max(solved, rng_part)
    numbers.update(reduced_residual=worst, reduced_solve=solved)
    if worst < REDUCED_TOL and solved < REDUCED_TOL:
        return Local(LocalVerdict.FINITE, order, loops.K.shape[1], branches=[Branch(loops.K.shape[1], T)], numbers=numbers,
                     reason=f"{what}, and the reduced closure equation holds to {worst:.1g} at |s| ≤ "
                            f"{max(REDUCED_RADIUS)} along the kernel", **base)
    return Local(LocalVerdict.UNDECIDED, order, None, numbers=numbers,
                 reason=f"{what}, but the reduced closure equation leaves {worst:.2g} at |s| ≤ {max(REDUCED_RADIUS)}:"
                        f" an obstruction beyond the orders the numbers resolve", **base)


def _one_form(loops: _Loops, A: np.ndarray, numbers: dict, base: dict) -> Local:
    """One second-order form, neither definite nor zero: classify by its eigenvalues."""
    ev, E = np.linalg.eigh(A)
    big = np.max(np.abs(ev))
    pos, neg = ev > EIG_RTOL * big, ev < -EIG_RTOL * big
    m = len(ev)
    for i, e in enumerate(ev):
        numbers[f"form_eigenvalue_{i + 1}"] = float(e)
    if not (pos.any() and neg.any()):
        return Local(LocalVerdict.UNDECIDED, 2, None, numbers=numbers,
                     reason="the second-order form is semidefinite and singular: its zeros are degenerate,"
                            " a third-order analysis would be needed", **base)
    if pos.sum() + neg.sum() == 2:
        # λ₊(e₊·x)² + λ₋(e₋·x)² = (a·x)(b·x): two hyperplanes of K
        ip, ineg = int(np.flatnonzero(pos)[0]), int(np.flatnonzero(neg)[0])
        branches = []
        for sgn in (1, -1):
            normal = np.sqrt(ev[ip]) * E[:, ip] + sgn * np.sqrt(-ev[ineg]) * E[:, ineg]
            S = lie.null_space(normal[None, :])
            branches.append(Branch(m - 1, _object_span(loops, S)))
        return Local(LocalVerdict.BRANCH_POINT, 2, m - 1, branches=branches, numbers=numbers,
                     reason="the second-order form is a product of two linear forms", **base)
    T = _object_span(loops, np.eye(m))
    return Local(LocalVerdict.CONE, 2, m - 1, branches=[Branch(m - 1, T, smooth=False)], numbers=numbers,
                 reason="an indefinite second-order form of rank ≥ 3: one branch, its tangent cone a quadric", **base)


def name_span(T: np.ndarray, w) -> tuple[list[str], int]:
    """Name a space of object twists by the hand's geometry: translations along named
    directions, rotations about named directions through named points, rotations about
    lines through two named points. Returns a spanning choice of names (as few and as
    simple as the greedy order finds) and how many dimensions stay unnamed."""
    if T.shape[1] == 0:
        return [], 0
    points, directions = declared_names(w.hand)
    dirs: list[tuple[str, np.ndarray]] = []
    for d in directions:
        try:
            v = w.direction(Dir(d))
        except KeyError:
            continue
        if all(np.linalg.norm(np.cross(v, u)) > 1e-9 for _, u in dirs):
            dirs.append((d, v))
    candidates = [(f"T({d})", lie.translation_twist(v)) for d, v in dirs]
    candidates += [(f"R({p}, {d})", lie.rotation_twist(w.point(p), v)) for p in points for d, v in dirs]
    names = list(points)
    for i, p in enumerate(names):
        for q in names[i + 1:]:
            axis = w.point(q) - w.point(p)
            if np.linalg.norm(axis) > 1e-9:
                candidates.append((f"R({p}, line({p},{q}))", lie.rotation_twist(w.point(p), axis / np.linalg.norm(axis))))
    chosen: list[str] = []
    basis = np.zeros((6, 0))
    for label, xi in candidates:
        xi = xi / np.linalg.norm(xi)
        if np.linalg.norm(xi - T @ (T.T @ xi)) < 1e-7 and lie.rank(np.column_stack([basis, xi])) > basis.shape[1]:
            chosen.append(label)
            basis = np.column_stack([basis, xi])
            if basis.shape[1] == T.shape[1]:
                break
    return chosen, T.shape[1] - basis.shape[1]


def describe_span(T: np.ndarray, w) -> str:
    names, unnamed = name_span(T, w)
    parts = names + ([f"{unnamed} twist{'s' if unnamed > 1 else ''} the hand's names do not name"] if unnamed else [])
    return "{" + ", ".join(parts) + "}"
