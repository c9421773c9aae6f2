"""Coupled joints (`couple D1 = 1.0 * B1`): the linear map from free parameters to joint angles.

A coupling (as written: dexgroup.hand.couplings) ties a follower axis to its leaders:
θ_f = Σ r_k θ_k. Every axis is then
θ = C θ_L over the leaders' angles θ_L (C is the identity on leaders). Locking axes
(step 5: an actuator holds its axis) adds the linear conditions θ_a = 0, i.e. θ_L in the
null space N of those rows of C; an axis is then fixed exactly when its row of C·N
vanishes. So actuating a leader also stills its followers: an actuator drives its
coupled group.

The certificate uses the map exactly: the hand's closed chain is parametrised by ψ,
with θ = C·N·ψ on the coupled axes and the other rows (spherical joints, contacts)
free. The symbolic derivation cannot express a coupled pair of rotations (it is not
a subgroup), so it derives the uncoupled chain with the fixed axes locked: an outer
bound of the coupled set, printed `⊆`.
"""

from __future__ import annotations

import numpy as np

from ..derivation.hand_terms import finger_term
from ..hand.model import Hand
from . import lie
from .chains import chain


def _leader_map(hand: Hand) -> tuple[list[str], list[str], np.ndarray]:
    """(all axis names, leader names, C with θ_all = C θ_leaders)."""
    axes = [a.name for a in hand.axes()]
    follow = {c.axis.text: c for c in hand.couplings}
    leaders = [a for a in axes if a not in follow]
    col = {a: i for i, a in enumerate(leaders)}
    C = np.zeros((len(axes), len(leaders)))
    for i, a in enumerate(axes):
        if a in follow:
            for r, ref in follow[a].terms:
                C[i, col[ref.text]] += r
        else:
            C[i, col[a]] = 1.0
    return axes, leaders, C


def fixed_axes(hand: Hand, locked: frozenset[str] = frozenset()) -> frozenset[str]:
    """The axes that locking `locked` holds still, couplings included."""
    if not hand.couplings or not locked:
        return frozenset(locked)
    axes, _, C = _leader_map(hand)
    N = _free(axes, C, locked)
    return frozenset(a for a, row in zip(axes, C @ N) if a in locked or np.allclose(row, 0.0, atol=1e-12))


def _free(axes: list[str], C: np.ndarray, locked) -> np.ndarray:
    rows = [C[i] for i, a in enumerate(axes) if a in locked]
    return lie.null_space(np.array(rows)) if rows else np.eye(C.shape[1])


def parameter_map(hand: Hand, rows: list[list[str | None]], locked: frozenset[str] = frozenset()) -> np.ndarray | None:
    """M with Θ = M ψ for a closed chain whose generator rows carry these axis names (None:
    a row no axis names, e.g. a contact's). None when the hand has no couplings."""
    if not hand.couplings:
        return None
    axes, _, C = _leader_map(hand)
    N = _free(axes, C, locked)
    index = {a: i for i, a in enumerate(axes)}
    CN = C @ N
    flat = [r for chain_rows in rows for r in chain_rows]
    extra = [i for i, r in enumerate(flat) if r is None]
    M = np.zeros((len(flat), CN.shape[1] + len(extra)))
    for i, r in enumerate(flat):
        if r is not None:
            M[i, : CN.shape[1]] = CN[index[r]]
    for k, i in enumerate(extra):
        M[i, CN.shape[1] + k] = 1.0
    return M


def finger_rows(f, locked: frozenset[str], total: int) -> list[str | None]:
    """The axis name of each generator row of `chain(finger_term(f, locked))` (None for a
    spherical joint's and the contact's rows); `total` is the chain's number of rows."""
    out: list[str | None] = []
    for j in f.joints:
        names = [a.name for a in j.axes() if a.name not in locked]
        out += names
        if j.kind == "spherical":
            out += [None] * 3
    return out + [None] * (total - len(out))


def excluded_twists(hand: Hand, f, locked: frozenset[str], w, rng) -> np.ndarray:
    """Orthonormal rows spanning the twists the coupled finger excludes at the grasp, none
    claimed where it is singular there (as `schemes._excluded` for an uncoupled chain)."""
    fixed = fixed_axes(hand, locked)
    J = chain(finger_term(f, fixed), w)
    M = parameter_map(hand, [finger_rows(f, fixed, J.shape[0])], fixed)
    assert M is not None  # (a coupled finger: the hand has couplings)
    M = M[:, np.any(M != 0, axis=0)]
    if M.shape[1] == 0:
        return np.eye(6)
    cols = J.T @ M
    r0 = lie.rank(cols)
    if r0 < min(6, M.shape[1]):
        theta = M @ rng.uniform(-1, 1, M.shape[1])
        if lie.rank(lie.spatial_jacobian(J, theta) @ M) > r0:
            return np.zeros((0, 6))
    return lie.null_space(cols.T).T
