"""The numeric baseline of the schemes survey: brute force over every scheme.

Object mobility of every scheme at the witness, the plain numeric way, as fast
as numpy makes it: each finger's excluded twists for each locked subset are
cached as a Gram matrix, and every scheme's rank comes from one batched
eigen-decomposition of the sum of its fingers' matrices (the Gram matrix of the
stacked excluded twists: same rank as the batched SVD, three times faster).
It materialises C(J, K) masks, so it runs only where that fits in memory. The
benchmark times the survey against it, and the tests check the survey's counts
against it (they import this file by its path).
"""

from __future__ import annotations

import numpy as np

from dexgroup.certificate import lie
from dexgroup.derivation.hand_terms import finger_term
from dexgroup.hand.model import Hand
from dexgroup.certificate.chains import chain
from dexgroup.actuation.programme import EIG_TOL
from dexgroup.threads import single_threaded
from dexgroup.certificate.witness import make_witness


def scheme_masks(n_axes: int, size: int) -> np.ndarray:
    """Every n_axes-bit mask with `size` bits set, increasing (bit j: the hand's j-th axis)."""
    m = np.arange(1 << n_axes, dtype=np.uint64)
    bits = np.zeros_like(m)
    for j in range(n_axes):
        bits += (m >> np.uint64(j)) & np.uint64(1)
    return m[bits == size]


@single_threaded()
def numeric_baseline(hand: Hand, size: int, chunk: int = 1 << 15) -> np.ndarray:
    """The object's tangent dimension for every scheme, in the order of `scheme_masks`."""
    w = make_witness(hand, 0)
    grams, shift = [], []
    offset = 0
    for f in hand.fingers:
        names = [a.name for a in f.axes()]
        G = np.zeros((1 << len(names), 6, 6))
        for mask in range(1 << len(names)):
            J = chain(finger_term(f, frozenset(n for b, n in enumerate(names) if mask >> b & 1)), w)
            N = lie.null_space(J).T if len(J) else np.eye(6)
            G[mask] = N.T @ N
        grams.append(G)
        shift.append((offset, (1 << len(names)) - 1))
        offset += len(names)
    masks = scheme_masks(offset, size)
    out = np.empty(len(masks), dtype=np.int64)
    for a in range(0, len(masks), chunk):
        m = masks[a : a + chunk]
        total = np.zeros((len(m), 6, 6))
        for G, (o, full) in zip(grams, shift):
            total += G[(m >> np.uint64(o)) & np.uint64(full)]
        out[a : a + chunk] = 6 - np.sum(np.linalg.eigvalsh(total) > EIG_TOL, axis=1)
    return out
