"""Step 5 at scale: every actuation scheme of a hand, by its per-finger structure.

A finger's constraint depends only on which of its own axes are locked
(ENGINE.md §6). So each finger's locked subsets are reduced once, grouped by
the constraint they give; a scheme is a choice of one group per finger with
the right total count, and the parallel reduction is memoised on the tuple of
finger constraints. The number of schemes is counted, never iterated.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from itertools import combinations, product as cartesian
from math import comb, prod

import numpy as np

from . import lie
from .derive import Derivation, context, intersect_pair, serial_reduce, simplify
from .model import Hand
from .numeric import chain
from .ruleset import default_rules
from .terms import Meet, Term, meet


@dataclass
class Outcome:
    """What escapes a class of schemes: a term, its dimension and how it is known."""

    term: Term
    dim: int
    status: str  # "proved", "unresolved" (a kept intersection, dimension numeric)

    @property
    def controls(self) -> bool:
        return self.dim == 0


@dataclass
class SchemeClass:
    """Schemes whose fingers give the same constraints: one outcome for all of them."""

    outcome: Outcome
    per_finger: tuple[tuple[frozenset[str], ...], ...]  # for each finger, its locked subsets

    @property
    def count(self) -> int:
        return prod(len(s) for s in self.per_finger)

    def schemes(self):
        for choice in cartesian(*self.per_finger):
            yield tuple(sorted(a for part in choice for a in part))


@dataclass
class Survey:
    hand: Hand
    size: int
    total: int
    classes: list[SchemeClass] = field(default_factory=list)
    complete: bool = True

    @property
    def controlling(self) -> int:
        return sum(c.count for c in self.classes if c.outcome.controls)

    def failing(self) -> dict[Term, list[SchemeClass]]:
        out: dict[Term, list[SchemeClass]] = {}
        for c in self.classes:
            if not c.outcome.controls:
                out.setdefault(c.outcome.term, []).append(c)
        return out


class _Scratch(Derivation):
    """A derivation whose steps are not kept: schemes need only results."""

    def add(self, **kw):
        from .derive import Step

        return Step(number=0, **kw)


def finger_groups(hand: Hand, rules=None) -> list[dict[int, dict[Term, list[frozenset[str]]]]]:
    """For each finger: lock count -> constraint -> the locked subsets that give it."""
    rules = rules or default_rules()
    ctx = context(hand)
    out = []
    for f in hand.fingers:
        names = [a.name for a in f.axes()]
        groups: dict[int, dict[Term, list[frozenset[str]]]] = {}
        for k in range(len(names) + 1):
            for subset in combinations(names, k):
                locked = frozenset(subset)
                _, t, _ = serial_reduce(_Scratch(hand=hand), f, locked, rules, ctx)
                groups.setdefault(k, {}).setdefault(t, []).append(locked)
        out.append(groups)
    return out


def _compositions(caps: list[int], total: int):
    if not caps:
        if total == 0:
            yield ()
        return
    for k in range(min(caps[0], total) + 1):
        for rest in _compositions(caps[1:], total - k):
            yield (k, *rest)


def survey(hand: Hand, size: int, rules=None, progress=None) -> Survey:
    """Classify every choice of `size` actuated axes. `progress(done, total)` is
    called as schemes are accounted for; KeyboardInterrupt returns what is done."""
    rules = rules or default_rules()
    ctx = context(hand)
    groups = finger_groups(hand, rules)
    caps = [max(g) for g in groups]
    result = Survey(hand, size, comb(sum(caps), size))

    @lru_cache(maxsize=None)
    def add(parts: tuple[Term, ...], t: Term) -> tuple[Term, ...]:
        """Intersect t into a set of parts no rule reduces further: the parallel
        reduction, one finger at a time, memoised on (parts so far, next finger)."""
        for i, p in enumerate(parts):
            hit = intersect_pair(p, t, rules, ctx)
            if hit is not None:
                d = _Scratch(hand=hand)
                reduced, _ = simplify(d, "P", hit[1], rules, ctx, None)
                rest = parts[:i] + parts[i + 1 :]
                return add(rest, reduced) if rest else (reduced,)
        return tuple(sorted(parts + (t,), key=str))

    @lru_cache(maxsize=None)
    def outcome(parts: tuple[Term, ...]) -> Outcome:
        if len(parts) == 1:
            return Outcome(parts[0], _proved_dim(parts[0], hand), "proved")
        t = meet(*parts)
        return Outcome(t, tangent_dim(hand, t), "unresolved")

    done = 0
    try:
        for ks in _compositions(caps, size):
            options = [list(groups[i][k].items()) for i, k in enumerate(ks)]
            for choice in cartesian(*options):
                parts: tuple[Term, ...] = ()
                for t, _ in choice:
                    parts = add(parts, t) if parts else (t,)
                cls = SchemeClass(outcome(parts), tuple(tuple(subsets) for _, subsets in choice))
                result.classes.append(cls)
                done += cls.count
                if progress:
                    progress(done, result.total)
    except KeyboardInterrupt:
        result.complete = False
    return result


def _proved_dim(t: Term, hand: Hand) -> int:
    from .analysis import term_dim

    return term_dim(t, hand, default_rules(), context(hand))[0]


@lru_cache(maxsize=None)
def _complement(hand: Hand, part: Term) -> np.ndarray:
    """Rows spanning the twists that a part's tangent space at the grasp excludes."""
    from .witness import make_witness

    U = lie.span(chain(part, make_witness(hand, 0)).T)
    return lie.null_space(U.T).T if U.shape[1] else np.eye(6)


def tangent_dim(hand: Hand, t: Term) -> int:
    """Dimension of an unreduced intersection's tangent space at the grasp, at the
    witness: 6 minus the rank of the parts' excluded twists. Zero means first-order
    rigid, hence rigid: the scheme controls the object although no rule reduced the
    intersection to {I}. A positive value is an upper bound at a branch point; the
    finite survey (`--certify`) says what the set does nearby."""
    parts = t.parts if isinstance(t, Meet) else (t,)
    return 6 - lie.rank(np.vstack([_complement(hand, p) for p in parts]))


def numeric_baseline(hand: Hand, size: int, chunk: int = 40000) -> np.ndarray:
    """Object mobility of every scheme at the witness, the plain numeric way: each
    finger's span with each locked subset removed is cached, then one batched SVD
    per chunk of schemes. Returns the dimensions in the order of itertools.combinations."""
    from .hand_terms import finger_term
    from .witness import make_witness

    w = make_witness(hand, 0)
    names = [a.name for a in hand.axes()]
    owner = {a.name: i for i, f in enumerate(hand.fingers) for a in f.axes()}
    complements: dict[tuple[int, frozenset], np.ndarray] = {}

    def complement(i: int, locked: frozenset) -> np.ndarray:
        key = (i, locked)
        if key not in complements:
            J = chain(finger_term(hand.fingers[i], locked), w).T
            U = lie.span(J)
            N = lie.null_space(U.T).T if U.shape[1] < 6 else np.zeros((0, 6))
            complements[key] = np.vstack([N, np.zeros((6 - N.shape[0], 6))])  # pad to 6 rows
        return complements[key]

    n = len(hand.fingers)
    out = []
    batch = []
    for scheme in combinations(names, size):
        parts = [set() for _ in range(n)]
        for a in scheme:
            parts[owner[a]].add(a)
        batch.append(np.vstack([complement(i, frozenset(p)) for i, p in enumerate(parts)]))
        if len(batch) == chunk:
            out.append(6 - np.linalg.matrix_rank(np.array(batch), tol=1e-8))
            batch = []
    if batch:
        out.append(6 - np.linalg.matrix_rank(np.array(batch), tol=1e-8))
    return np.concatenate(out) if out else np.zeros(0, dtype=int)
