"""Numeric rigid-body displacements: twists, exponentials and logarithms in SE(3).

A twist is ξ = (ω, v) ∈ R⁶ in the palm frame: a rotation about the line
through p along the unit vector w is (w, p × w); a translation along u is
(0, u); a screw of pitch h is (w, p × w + h w). A displacement is a 4×4
homogeneous matrix. These are the textbook formulas (Murray–Li–Sastry,
Lynch–Park), used only by the numeric certificate, never by the symbolic engine.
"""

from __future__ import annotations

import math

import numpy as np


def hat(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _cross(p, w) -> list[float]:
    # np.cross costs ~10 µs on 3-vectors (axis handling); the twists need thousands
    return [p[1] * w[2] - p[2] * w[1], p[2] * w[0] - p[0] * w[2], p[0] * w[1] - p[1] * w[0]]


def rotation_twist(p, w) -> np.ndarray:
    w = np.asarray(w, float)
    return np.array([w[0], w[1], w[2], *_cross(p, w)])


def translation_twist(u) -> np.ndarray:
    return np.concatenate([np.zeros(3), np.asarray(u, float)])


def screw_twist(p, w, h: float) -> np.ndarray:
    w = np.asarray(w, float)
    m = _cross(p, w)
    return np.array([w[0], w[1], w[2], m[0] + h * w[0], m[1] + h * w[1], m[2] + h * w[2]])


_I3, _I4 = np.eye(3), np.eye(4)  # read only: exp runs tens of thousands of times per analysis


def exp(xi: np.ndarray, theta: float = 1.0) -> np.ndarray:
    """exp(θ ξ̂) by Rodrigues' formula."""
    w, v = np.asarray(xi[:3], float) * theta, np.asarray(xi[3:], float) * theta
    t = math.sqrt(w.dot(w))  # what np.linalg.norm computes, without its dispatch
    g = _I4.copy()
    W = hat(w)
    if t < 1e-12:
        g[:3, :3] = _I3 + W
        g[:3, 3] = v + 0.5 * W @ v
        return g
    a, b = np.sin(t) / t, (1 - np.cos(t)) / t**2
    c = (t - np.sin(t)) / t**3
    g[:3, :3] = _I3 + a * W + b * W @ W
    g[:3, 3] = (_I3 + b * W + c * W @ W) @ v
    return g


def log(g: np.ndarray) -> np.ndarray:
    """The twist ξ with exp(ξ) = g, for rotations by less than π.

    The angle comes from atan2 and the small-angle coefficients from their series,
    so that log stays accurate (and smooth) near the identity, where the
    certificate's least squares work.
    """
    R, p = g[:3, :3], g[:3, 3]
    s_vec = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    sin, cos = np.linalg.norm(s_vec), (np.trace(R) - 1) / 2
    t = np.arctan2(sin, cos)
    if t < 1e-4:
        w = s_vec * (1 + t * t / 6)
        c2 = 1 / 12 + t * t / 720
    else:
        w = s_vec * (t / sin) if sin > 1e-12 else _axis_at_pi(R) * t
        c2 = (1 - (t / 2) / np.tan(t / 2)) / t**2
    W = hat(w)
    return np.concatenate([w, (np.eye(3) - 0.5 * W + c2 * W @ W) @ p])


def _axis_at_pi(R: np.ndarray) -> np.ndarray:
    B = (R + np.eye(3)) / 2
    k = int(np.argmax(np.diag(B)))
    return B[:, k] / np.linalg.norm(B[:, k])


def inverse(g: np.ndarray) -> np.ndarray:
    """g⁻¹ of a displacement, (Rᵀ, −Rᵀp): exact, and cheaper than a general inverse."""
    R, p = g[:3, :3], g[:3, 3]
    h = _I4.copy()
    h[:3, :3] = R.T
    h[:3, 3] = -R.T @ p
    return h


def adjoint(g: np.ndarray) -> np.ndarray:
    """Ad_g, acting on twists (ω, v): (Rω, p × Rω + Rv)."""
    R, p = g[:3, :3], g[:3, 3]
    A = np.zeros((6, 6))
    A[:3, :3] = R
    A[3:, 3:] = R
    A[3:, :3] = hat(p) @ R
    return A


def exps(twists: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """exp(θᵢ ξ̂ᵢ) for every row of a chain at once (n×4×4): Rodrigues' formula as in `exp`,
    on arrays. A chain is evaluated thousands of times per analysis, and one call per joint
    cost more in numpy's dispatch than in arithmetic."""
    X = np.asarray(twists, float).reshape(-1, 6) * np.asarray(theta, float).reshape(-1, 1)
    n = X.shape[0]
    w, v = X[:, :3], X[:, 3:]
    t = np.sqrt(np.einsum("ij,ij->i", w, w))
    W = np.zeros((n, 3, 3))
    W[:, 0, 1], W[:, 0, 2], W[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    W[:, 1, 0], W[:, 2, 0], W[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    WW = W @ W
    sin, cos = np.sin(t), np.cos(t)
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b, c = sin / t, (1 - cos) / t**2, (t - sin) / t**3
    bp = b.copy()
    small = t < 1e-12  # exp's first-order branch: R = I + W, p = v + W v / 2
    if small.any():
        a[small], b[small], bp[small], c[small] = 1.0, 0.0, 0.5, 0.0
    g = np.zeros((n, 4, 4))
    g[:, :3, :3] = _I3 + a[:, None, None] * W + b[:, None, None] * WW
    g[:, :3, 3] = v + np.einsum("nij,nj->ni", bp[:, None, None] * W + c[:, None, None] * WW, v)
    g[:, 3, 3] = 1.0
    return g


def forward(twists: np.ndarray, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A serial chain's displacement exp(θ₁ξ₁)·exp(θ₂ξ₂)··· and its spatial Jacobian (6×n,
    columns Ad_{exp(θ₁ξ₁)···exp(θᵢ₋₁ξᵢ₋₁)} ξᵢ), from one set of exponentials."""
    twists = np.asarray(twists, float).reshape(-1, 6)
    if twists.shape[0] == 0:
        return _I4.copy(), np.zeros((6, 0))
    return forward_from(twists, exps(twists, theta))


def forward_from(twists: np.ndarray, E: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`forward` from the chain's exponentials E = exps(twists, θ) (n×4×4), for callers that
    compute the exponentials of several chains in one call: exps is row by row, so a slice of
    one call's rows is what a call on that slice gives, to the bit."""
    n = twists.shape[0]
    if n == 0:
        return _I4.copy(), np.zeros((6, 0))
    prefix = np.empty((n, 4, 4))  # exp(θ₁ξ₁)···exp(θᵢ₋₁ξᵢ₋₁)
    g = _I4
    for i in range(n):
        prefix[i] = g
        g = g @ E[i]
    R, p = prefix[:, :3, :3], prefix[:, :3, 3]
    Rw, Rv = np.einsum("nij,nkj->kin", R, twists.reshape(n, 2, 3))  # Rω and Rv, a row per coordinate
    J = np.empty((6, n))  # (Rω, p × Rω + Rv), written in place: a tiny chain's stacking cost more
    J[:3] = Rw
    J[3] = p[:, 1] * Rw[2] - p[:, 2] * Rw[1] + Rv[0]
    J[4] = p[:, 2] * Rw[0] - p[:, 0] * Rw[2] + Rv[1]
    J[5] = p[:, 0] * Rw[1] - p[:, 1] * Rw[0] + Rv[2]
    return g, J


def product(twists: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """exp(θ₁ξ₁)·exp(θ₂ξ₂)···, the forward map of a serial chain."""
    g = _I4
    for E in exps(twists, theta):
        g = g @ E
    return g


def spatial_jacobian(twists: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Columns Ad_{exp(θ₁ξ₁)···exp(θᵢ₋₁ξᵢ₋₁)} ξᵢ: d/dθ of the chain's displacement, in the palm frame."""
    return forward(twists, theta)[1]


RANK_RTOL = 1e-8  # singular values below RANK_RTOL × the largest count as zero


def rank(A: np.ndarray, rtol: float = RANK_RTOL) -> int:
    if A.size == 0:
        return 0
    s = np.linalg.svd(A, compute_uv=False)
    return int(np.sum(s > rtol * max(s[0], 1.0)))


def span(A: np.ndarray, rtol: float = RANK_RTOL) -> np.ndarray:
    """An orthonormal basis (columns) of the column space of A."""
    if A.size == 0:
        return np.zeros((A.shape[0], 0))
    U, s, _ = np.linalg.svd(A, full_matrices=False)
    return U[:, : int(np.sum(s > rtol * max(s[0] if s.size else 0, 1.0)))]


def null_space(A: np.ndarray, rtol: float = RANK_RTOL) -> np.ndarray:
    if A.shape[1] == 0:
        return np.zeros((0, 0))
    _, s, Vt = np.linalg.svd(A)
    r = int(np.sum(s > rtol * max(s[0] if s.size else 0, 1.0)))
    return Vt[r:].T


def intersect(*spaces: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the intersection of column spaces (via null spaces of [A −B])."""
    basis = spaces[0]
    for B in spaces[1:]:
        if basis.shape[1] == 0 or B.shape[1] == 0:
            return np.zeros((6, 0))
        N = null_space(np.hstack([basis, -B]))
        basis = span(basis @ N[: basis.shape[1]]) if N.size else np.zeros((6, 0))
    return basis


def same_space(A: np.ndarray, B: np.ndarray, rtol: float = 1e-6) -> bool:
    ra, rb = rank(A), rank(B)
    return ra == rb and rank(np.hstack([A, B])) == ra
