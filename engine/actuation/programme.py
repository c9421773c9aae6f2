"""Step 5 at scale, stage 1: the counting programme over the fingers (see schemes.py).

Each finger's options (which of its axes an actuator holds) exclude a space of object twists
at the grasp; the programme walks the fingers in order, keeping the distinct spans of twists
still free as states (projectors, hashed), and counts the schemes of each size that reach each
state. A scheme controls the object where its state is the zero space.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from math import comb

import numpy as np

from ..certificate import lie
from ..certificate.certify import closed_chain
from ..certificate.chains import chain
from ..certificate.coupling import excluded_twists, fixed_axes
from ..certificate.witness import make_witness, model_witness
from ..derivation.hand_terms import finger_term
from ..hand.model import Actuation, Hand
from ..hand.units import units
from .actuators import actuators_of, chosen, held_still, unit_name

# -- stage 1: the counting programme ---------------------------------------------


def _excluded(J: np.ndarray, rng) -> np.ndarray:
    """Orthonormal rows spanning the twists a chain's tangent space at the grasp
    excludes. When the chain is singular there (its rank at the grasp is below
    its rank at random parameters) its set may have more tangent directions than
    the span shows, so no constraint is claimed: zero rows."""
    if J.shape[0] == 0:
        return np.eye(6)
    r0 = lie.rank(J.T)
    if r0 < min(6, J.shape[0]) and lie.rank(lie.spatial_jacobian(J, rng.uniform(-1, 1, len(J)))) > r0:
        return np.zeros((0, 6))
    return lie.null_space(J).T


def _unit_excluded(unit: Hand, locked: frozenset[str], w, rng) -> np.ndarray:
    """As `_excluded`, for a unit that is not one serial finger (a graph of bodies, fingers
    coupled): the twists its closed chain's tangent space at the grasp excludes, with its
    couplings. None are claimed where the grasp is special on the unit's closure variety: where
    the closure's rank or the object's tangent dimension there is below that at a point of the
    variety nearby (the constant rank that makes the unit's set a manifold with that tangent)."""
    cc = closed_chain(unit, w, fixed_axes(unit, locked))
    zero = np.zeros(cc.n)
    T = cc.object_tangent(zero)
    A = cc.constraint_matrix(zero)
    rank = lie.rank(A) if A.size else 0
    # Ranks as high as they can be stay so nearby, with no point of the variety to compare:
    # a closure of full row rank, and an object tangent of all six directions or of the whole
    # kernel's dimension.
    if not (rank == A.shape[0] and T.shape[1] in (6, cc.n - rank)):
        near = cc.sample(rng)
        if near is None or lie.rank(cc.constraint_matrix(near)) > rank or cc.object_tangent(near).shape[1] > T.shape[1]:
            return np.zeros((0, 6))
    return lie.null_space(T.T).T if T.shape[1] else np.eye(6)


EIG_TOL = 1e-12  # eigenvalues of a sum of projectors below this count as zero (σ ≲ 1e-6)


def _key(P: np.ndarray) -> np.ndarray:
    """Spaces by their projectors (m, 6, 6), rounded to integers of 1e-6: equal spaces
    give equal keys (up to rounding at a boundary, which only costs a duplicate
    state or option, never a wrong count)."""
    return np.round(P.reshape(len(P), 36) * 1e6).astype(np.int64)


def _locked(names: list[str], mask: int) -> frozenset[str]:
    """The axes a mask locks: bit b stands for the finger's b-th axis."""
    return frozenset(n for b, n in enumerate(names) if mask >> b & 1)


@dataclass
class _Option:
    """Locked subsets of one finger that exclude the same twists."""

    P: np.ndarray  # (6, 6): the projector onto the excluded twists
    rank: int
    masks: list[int] = field(default_factory=list)  # bit b set: the finger's b-th axis is locked
    sizes: np.ndarray | None = None  # sizes[k]: how many of the masks lock k axes


@lru_cache(maxsize=64)
def _options(hand: Hand, i: int, seed: int = 0, among: Actuation | None = None) -> tuple[list[str], list[_Option]]:
    """Unit i's options at the witness of `seed`, or (seed −1) at the hand's own coordinates; its
    actuators (`actuators_of`) by name."""
    w = make_witness(hand, seed) if seed >= 0 else model_witness(hand)
    assert w is not None  # (seed −1 only for a hand with coordinates)
    seed = max(seed, 0)
    rng = np.random.default_rng(seed)
    u = units(hand)[i]
    f = u.finger  # a serial finger from the palm, or None: a unit of the graph (or of fingers coupled)

    xs = actuators_of(hand, i, among)  # with couplings, an actuator drives its coupled group
    names = [unit_name(x) for x in xs]
    by_key: dict[bytes, _Option] = {}
    for mask in range(1 << len(names)):
        held, locked = held_still(hand if f is not None else u.hand, chosen(xs, mask))
        rows = (_unit_excluded(held, locked, w, rng) if f is None
                else excluded_twists(held, f, locked, w, rng) if held.couplings
                else _excluded(chain(finger_term(f, locked), w), rng))
        P = rows.T @ rows
        by_key.setdefault(_key(P[None]).tobytes(), _Option(P, len(rows))).masks.append(mask)
    for opt in by_key.values():
        opt.sizes = np.bincount([m.bit_count() for m in opt.masks], minlength=len(names) + 1)
    return names, list(by_key.values())


@dataclass
class _Layer:
    """The programme after one more finger, over the states that are not yet
    rigid: transitions (state before, option, state after) and, per state after,
    how many locked subsets of each size reach it."""

    parent: np.ndarray
    option: np.ndarray
    child: np.ndarray
    counts: np.ndarray  # (states, size + 1)

    def __post_init__(self):
        self._by_child = np.argsort(self.child, kind="stable")
        self._starts = np.searchsorted(self.child[self._by_child], np.arange(len(self.counts) + 1))

    def into(self, state: int) -> np.ndarray:
        """The transitions that reach `state`."""
        return self._by_child[self._starts[state] : self._starts[state + 1]]


def _convolve(counts: np.ndarray, sizes: np.ndarray, low: int = 0) -> np.ndarray:
    """Row by row: subsets of the fingers so far, by size, times one finger's subsets;
    only sizes from `low` on (the others are left 0)."""
    out = np.zeros_like(counts)
    L = counts.shape[1]
    for k in range(min(sizes.shape[1], L)):
        j = max(low, k)
        if j < L:
            out[:, j:] += counts[:, j - k : L - k] * sizes[:, k : k + 1]
    return out


def _order(hand: Hand, among: Actuation | None = None) -> list[int]:
    """The fingers in the programme's order: fewest distinct options first, so
    that the states multiply as late as possible (measured: thumb last is faster)."""
    return sorted(range(len(units(hand))), key=lambda i: len(_options(hand, i, 0, among)[1]))


CHUNK = 1 << 16  # pairs (state, option) per batch: the programme's memory is that of its states, not of S × C
# Two independent 64-bit hashes of a key (wrapping sums): the first numbers the states, the second
# checks that no two different keys share the first.
_HASH = np.random.default_rng(1).integers(1, 1 << 62, (21, 2))
_UPPER = np.flatnonzero(np.triu(np.ones((6, 6), dtype=bool)))  # a projector is symmetric: 21 entries say it


def _hashes(N: np.ndarray) -> np.ndarray:
    """(m, 2): the hashes of the spaces that orthonormal bases N (m, 6, d) span, by their projectors."""
    P = (N @ N.transpose(0, 2, 1)).reshape(len(N), 36)[:, _UPPER]
    return np.round(P * 1e6).astype(np.int64) @ _HASH


@dataclass
class _Front:
    """The states after some fingers. A state is the sum of the fingers' excluded twists; it is
    kept by its complement, the twists not yet excluded, of dimension d = 6 − rank (small where
    the states are many). States start[d] to start[d + 1] − 1 have orthonormal bases N[d] of shape
    (·, 6, d); `hashes` number them; counts[s, k]: how many locked subsets of k axes reach s.
    Without `keep_rigid` a rigid state (d = 0) is never kept; with it, all rigid ones are one."""

    start: np.ndarray
    N: list[np.ndarray]
    hashes: np.ndarray
    counts: np.ndarray

    @classmethod
    def initial(cls, L: int) -> _Front:
        counts = np.zeros((1, L), dtype=np.int64)
        counts[0, 0] = 1  # nothing excluded yet, no axis locked
        N = [np.zeros((0, 6, d)) for d in range(6)] + [np.eye(6)[None]]
        return cls(np.array([0] * 7 + [1]), N, _hashes(N[6]), counts)

    @classmethod
    def merge(cls, hashes, dim, row, pools, reach) -> tuple[_Front, np.ndarray]:
        """The states reached by transitions (their hashes, dimensions d, rows in pools[d] of
        bases, counts), equal spaces made one; and each transition's state."""
        uh, first, inv = np.unique(hashes[:, 0], return_index=True, return_inverse=True)
        if not np.array_equal(hashes[first[inv], 1], hashes[:, 1]):  # 2⁻⁶⁴ a pair: never seen
            raise AssertionError("two different spaces share a 64-bit hash")
        by_dim = np.lexsort((first, dim[first]))  # by dimension, then in the order found: gathers in order
        number = np.empty(len(uh), dtype=np.int64)
        number[by_dim] = np.arange(len(uh))
        child = number[inv.reshape(-1)]
        reps = first[by_dim]
        start = np.searchsorted(dim[reps], np.arange(8))
        N = [np.concatenate(pools[d])[row[reps[start[d] : start[d + 1]]]] for d in range(7)]
        counts = reach[reps]  # most states are reached once: add the others' counts
        others = np.ones(len(child), dtype=bool)
        others[reps] = False
        np.add.at(counts, child[others], reach[others])
        return cls(start, N, hashes[reps], counts), child


def _grams(N: np.ndarray, OP: np.ndarray) -> np.ndarray:
    """G[s, c] = N[s]ᵀ OP[c] N[s], (m, C, d, d): option c's projector on state s's complement,
    as one matrix product over all pairs."""
    m, _, d = N.shape
    if d == 1:  # nᵀ P n over the 21 entries of a symmetric P: the others twice
        n = N[:, :, 0]
        X = (n[:, :, None] * n[:, None, :]).reshape(m, 36)[:, _UPPER]
        return (X @ (OP.reshape(len(OP), 36)[:, _UPPER] * _TWICE).T).reshape(m, len(OP), 1, 1)
    X = np.einsum("mia,mjb->mabij", N, N).reshape(m * d * d, 36)
    return (X @ OP.reshape(len(OP), 36).T).reshape(m, d, d, len(OP)).transpose(0, 3, 1, 2)


_TWICE = np.where(np.eye(6, dtype=bool).reshape(36)[_UPPER], 1.0, 2.0)  # off the diagonal, P[i, j] + P[j, i]


def _eigh2(G: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """np.linalg.eigh of symmetric 2 × 2 matrices (n, 2, 2) in closed form, five times faster:
    ascending eigenvalues, the small one as det / the large one (no cancellation, error
    ~1e-16 ‖G‖ as LAPACK's), and unit eigenvectors, the first from the row of G − λ₁ I of
    larger norm."""
    a, b, c = G[:, 0, 0], G[:, 0, 1], G[:, 1, 1]
    big = (a + c) / 2 + np.hypot((a - c) / 2, b)
    small = np.where(big > 0, (a * c - b * b) / np.where(big > 0, big, 1), 0.0)
    r1 = np.stack([b, small - a], axis=1)  # (G − small·I) v = 0 from the first row
    r2 = np.stack([small - c, b], axis=1)  # or from the second
    v = np.where((np.einsum("ij,ij->i", r1, r1) >= np.einsum("ij,ij->i", r2, r2))[:, None], r1, r2)
    norm = np.linalg.norm(v, axis=1)
    v = np.where(norm[:, None] > 0, v / np.where(norm > 0, norm, 1)[:, None], [1.0, 0.0])
    V = np.stack([v, np.stack([-v[:, 1], v[:, 0]], axis=1)], axis=2)
    return np.stack([small, big], axis=1), V


GRAY = 3 * EIG_TOL  # where the complement's test and the sum's may differ: see `_meet`


def _meet(N: np.ndarray, OP: np.ndarray, OR: np.ndarray, last: bool):
    """States (orthonormal bases N (m, 6, d) of the twists they do not exclude) meet every
    option (projectors OP, ranks OR): for each pair, the dimension of the complement after,
    (m, C); the pairs (flat indices s·C + c, increasing) whose state changes and stays mobile;
    and for those, bases (·, 6, d) whose first columns span the new complement (none at the
    last finger, where only whether the complement vanishes matters).

    What is excluded after is the range of M = P + OP (P = I − N Nᵀ, the state's projector);
    a twist counts as excluded as its eigenvalue of M is above EIG_TOL, as in the numeric
    baseline. Cheaper: G = Nᵀ OP N, d × d, has the same count of eigenvalues ≤ EIG_TOL
    unless one lies in (EIG_TOL, GRAY]. For λ_k(M) ≤ λ_k(G) (Courant–Fischer on the span of
    N), and M ⪰ (1 − t)(P + N G Nᵀ) with t² + t = 1 (write x = N y + z, z ⊥ N:
    xᵀ OP x ≥ (1 − t) yᵀ G y − (1/t − 1)|z|², as ‖OP‖ ≤ 1), so λ_k(M) ≥ 0.38 λ_k(G). The few
    pairs with an eigenvalue of G in that window get M's own eigen-decomposition."""
    m, _, d = N.shape
    C = len(OP)
    after = np.full(m * C, d)
    none = np.zeros(0, dtype=np.int64)
    if d == 0:  # rigid already
        return after.reshape(m, C), none, np.zeros((0, 6, 0))
    G = _grams(N, OP).reshape(m * C, d, d)
    if d == 1:  # one quadratic form; an option that excludes nothing gives exactly 0
        todo, lam, V = None, G.reshape(m * C, 1), None
    else:
        # an option that excludes nothing leaves the state as it is; at the last finger only
        # whether nothing remains matters, and that needs rank ≥ d
        todo = np.flatnonzero(np.tile(OR >= (d if last else 1), m))
        lam, V = _eigh2(G[todo]) if d == 2 else (np.linalg.eigvalsh(G[todo]), None) if last \
            else np.linalg.eigh(G[todo])
    at = todo if todo is not None else slice(None)
    after[at] = (lam <= EIG_TOL).sum(axis=1)
    doubt = ((lam > EIG_TOL) & (lam <= GRAY)).any(axis=1)
    gray = np.flatnonzero(doubt) if todo is None else todo[doubt]
    new: list = []
    basis: list = []
    if len(gray):
        Nd = N[gray // C]
        lam_M, V_M = np.linalg.eigh(np.eye(6) - Nd @ Nd.transpose(0, 2, 1) + OP[gray % C])
        after[gray] = (lam_M <= EIG_TOL).sum(axis=1)
        new, basis = [gray[after[gray] > 0]], [V_M[after[gray] > 0][:, :, :d]]
    if last or (d == 1 and not len(gray)):
        return after.reshape(m, C), none, np.zeros((0, 6, d))
    if d > 1:
        assert todo is not None and V is not None  # (d > 1, not the last finger: the states to do, their eigenvectors)
        shrink = ~doubt & (after[todo] > 0) & (after[todo] < d)
        new.append(todo[shrink])
        basis.append(N[todo[shrink] // C] @ V[shrink])
    if not new:
        return after.reshape(m, C), none, np.zeros((0, 6, d))
    states, bases = np.concatenate(new), np.concatenate(basis)
    order = np.argsort(states)
    return after.reshape(m, C), states[order], bases[order]


def _weights(size: int, L: int, rem: int) -> np.ndarray:
    """w[j]: the ways to complete j locked axes to `size` with the `rem` axes still to come."""
    return np.array([comb(rem, size - j) for j in range(L)], dtype=np.int64)


def _programme(hand: Hand, size: int, order: list[int], keep_rigid: bool = False, settled=None, seed: int = 0,
               among: Actuation | None = None):
    """The layers over the fingers in `order`, how many schemes are rigid at first order,
    and (with `keep_rigid`) the final state that stands for all of them, else None.

    A state of complement d meets an option of projector P in G = Nᵀ P N (d × d, N the
    state's complement basis, `_meet`): the complement of the sum is N times G's
    eigenvectors of eigenvalue ≤ EIG_TOL. So d = 1 (most states) is settled by one quadratic
    form, d = 2 by a 2 × 2 eigen-decomposition; an option that excludes nothing leaves the
    state as it is. Without `keep_rigid` a rigid state is dropped at once, and the rigid
    schemes are counted as all schemes less those in the states that are not. `settled(n)`
    is told, batch by batch, how many schemes are known rigid so far: all of them, less
    those that still pass through a mobile state (each with all its completions by the
    fingers to come). `seed` −1: at the hand's own coordinates (a model's posture) instead.
    `among`: the actuators are that `actuate` line's (`actuators_of`)."""
    options = [_options(hand, i, seed, among)[1] for i in order]
    caps = [len(_options(hand, i, seed, among)[0]) for i in order]
    L = size + 1
    front = _Front.initial(L)
    layers: list[_Layer] = []
    n_rigid = 0
    for i, opts in enumerate(options):
        sizes = np.array([o.sizes for o in opts])
        OP, OR = np.array([o.P for o in opts]), np.array([o.rank for o in opts])
        C = len(opts)
        last = i == len(options) - 1
        rem = sum(caps[i + 1 :])
        low = max(0, size - rem)  # fewer locks than this cannot reach `size`
        before, after_w = _weights(size, L, rem + caps[i]), _weights(size, L, rem)  # completions
        pools = [[front.N[d]] for d in range(7)]  # bases of the states after: old rows, then new ones
        n_pool = [len(front.N[d]) for d in range(7)]
        none = np.zeros(0, dtype=np.int64)
        kept: tuple[list, ...] = ([none], [none], [np.zeros((0, L), dtype=np.int64)],  # parent, option, reach,
                [np.zeros((0, 2), dtype=np.int64)] if not last else [none.astype(bool)], [none], [none])
        # then hashes, dim and row of the state after; at the last finger, whether it is rigid
        for d in range(7):
            a, b = int(front.start[d]), int(front.start[d + 1])
            step = max(1, CHUNK // C)
            for s0 in range(a, b, step):
                s1 = min(b, s0 + step)
                Nc = front.N[d][s0 - a : s1 - a]
                after, new, basis = _meet(Nc, OP, OR, last)
                p, option = np.nonzero(after > 0 if not keep_rigid else np.ones(after.shape, dtype=bool))
                parent, after, flat = p + s0, after[p, option], p * C + option
                if last:  # only the schemes of exactly `size` axes matter now
                    k = np.arange(min(caps[i], size) + 1)
                    reach = np.zeros((len(parent), L), dtype=np.int64)
                    reach[:, size] = (front.counts[parent][:, size - k] * sizes[option][:, k]).sum(axis=1)
                else:
                    reach = _convolve(front.counts[parent], sizes[option], low)
                used = reach.any(axis=1)
                parent, option, after, flat, reach = parent[used], option[used], after[used], flat[used], reach[used]
                at = np.searchsorted(new, flat)  # the pairs with a new state: their rows in `basis`
                changed = np.zeros(len(flat), dtype=bool) if not len(new) else new[np.minimum(at, len(new) - 1)] == flat
                one = np.flatnonzero(after == 1)
                if len(one) and not keep_rigid and not last:  # rank 5 after: rigid now if no completion is mobile
                    n1 = np.empty((len(one), 6, 1))
                    n1[changed[one]] = basis[at[one[changed[one]]], :, :1]
                    n1[~changed[one]] = Nc[parent[one[~changed[one]]] - s0][:, :, :1]  # unchanged: d = 1
                    keep = np.ones(len(parent), dtype=bool)
                    keep[one[~_hopeful(n1, reach[one], options[i + 1 :], size)]] = False
                    parent, option, after, reach, at, changed = (x[keep] for x in (parent, option, after, reach, at,
                                                                                   changed))
                if d:  # what these states carried, less what goes on mobile, is rigid now
                    n_rigid += int((front.counts[s0:s1] @ before).sum() - (reach[after > 0] @ after_w).sum())
                if settled:
                    settled(n_rigid)
                if last:
                    for store, x in zip(kept, (parent, option, reach, after == 0)):
                        store.append(x)
                    continue
                hashes = front.hashes[parent]  # by default the state stays as it is
                row = parent - a
                for e in range(d + 1):  # the new states, by the dimension e of their complement
                    sel = np.flatnonzero((after == e) & (changed | (e == 0) & (d > 0)))
                    if not len(sel):
                        continue
                    Nn = basis[at[sel], :, :e] if e else np.zeros((len(sel), 6, 0))
                    hashes[sel] = _hashes(Nn)
                    row[sel] = n_pool[e] + np.arange(len(sel))
                    pools[e].append(Nn)
                    n_pool[e] += len(sel)
                for store, x in zip(kept, (parent, option, reach, hashes, after, row)):
                    store.append(x)
        if last:
            parent, option, reach, is_rigid = (np.concatenate(x) for x in kept[:4])
            if keep_rigid:  # every rigid transition goes to one state, numbered after the others
                live_ids = np.cumsum(~is_rigid) - 1
                final_rigid = int((~is_rigid).sum())
                child = np.where(is_rigid, final_rigid, live_ids)
                cts = np.zeros((final_rigid + 1, L), dtype=np.int64)
                np.add.at(cts, child, reach)
                layers.append(_Layer(parent.astype(np.int32), option.astype(np.int32), child.astype(np.int32), cts))
                return layers, options, int(cts[final_rigid, size]), final_rigid
            child = np.arange(len(parent), dtype=np.int32)
            layers.append(_Layer(parent.astype(np.int32), option.astype(np.int32), child, reach))
            return layers, options, comb(sum(caps), size) - int(reach[:, size].sum()), None
        parent, option, reach, hashes, dim, row = (np.concatenate(x) for x in kept)
        del kept, front  # their memory is the next layer's
        front, child = _Front.merge(hashes, dim, row, pools, reach)
        del pools, reach
        layers.append(_Layer(parent.astype(np.int32), option.astype(np.int32), child.astype(np.int32), front.counts))
    raise ValueError("a hand has at least one finger")


def _hopeful(N: np.ndarray, counts: np.ndarray, later: list[list[_Option]], size: int) -> np.ndarray:
    """States of rank 5 (their free directions n, (m, 6, 1), and counts): False where every
    completion by the fingers to come makes the state rigid. It keeps n exactly through the
    options with nᵀ P n ≤ EIG_TOL and becomes rigid at the others (`_meet`), unless a form lies
    in the window of doubt, (EIG_TOL, GRAY], where a new n may come out: a state with a form
    near that window (widened for rounding) is kept."""
    alive = np.ones(len(N), dtype=bool)
    if not later:
        return alive
    OP = np.concatenate([[o.P for o in opts] for opts in later])
    ends = np.cumsum([len(opts) for opts in later])
    step = max(1, CHUNK // len(OP))
    for s0 in range(0, len(N), step):
        s1 = min(len(N), s0 + step)
        c = _grams(N[s0:s1], OP).reshape(s1 - s0, len(OP))
        doubt = ((c > EIG_TOL / 2) & (c <= 2 * GRAY)).any(axis=1)
        F = counts[s0:s1]
        for opts, lo, hi in zip(later, ends - [len(o) for o in later], ends):
            keep = (c[:, lo:hi] <= EIG_TOL).astype(np.int64)  # the options that leave it as it is
            F = _convolve(F, keep @ np.array([o.sizes for o in opts]))
        alive[s0:s1] = (F[:, size] > 0) | doubt
    return alive


def _paths(layers: list[_Layer], options, state: int, need: int, i: int, heads: dict | None = None):
    """Tuples ((option, size) per finger ≤ i) that reach `state` with `need` locked axes:
    streamed at the last finger; below it, each (finger, state, need)'s are listed once in
    `heads` (one per survey), since many states after share the states they came from."""
    if heads is None:
        heads = {}
    lay = layers[i]
    before = layers[i - 1].counts if i else np.eye(1, lay.counts.shape[1], dtype=np.int64)
    for t in lay.into(state):
        s, c = int(lay.parent[t]), int(lay.option[t])
        for k, n in enumerate(options[i][c].sizes[: need + 1]):
            if n and before[s, need - k]:
                for head in _heads(layers, options, s, need - k, i - 1, heads):
                    yield head + ((c, k),)


def _heads(layers, options, state: int, need: int, i: int, heads: dict) -> list[tuple]:
    key = (i, state, need)
    if key not in heads:
        heads[key] = ([()] if need == 0 else []) if i < 0 else list(_paths(layers, options, state, need, i, heads))
    return heads[key]
