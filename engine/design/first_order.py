"""First-order facts about fingers at the grasp: what lets the search drop candidates early.

The object's set lies in every finger's set, so a finger can belong to a design for a target T
only if its set contains T: at the grasp, only if its tangent space there (the span of its
joints' and contact's twists) contains T's Lie algebra t. A finger that fails is dropped before
any design is put together. For a design, the object's tangent space at the grasp lies in the
intersection of its fingers'; the search takes the designs where that intersection is t (the
object's set is T to first order). With every actuated axis locked, the fingers' tangent spaces
must meet only in 0 for any actuation to control the object (first-order rigidity, as `schemes`
counts it). Two counts follow, per finger: its codimension (6 − dim of its tangent space), and
how many dimensions of t it still excludes when locked; a design needs the first to add up to
6 − dim t and the second to dim t.

Each finger gets its own generic geometry (seeded by its text and its place in the design), as a
witness of the whole hand would: the fingers are related through the palm only. The twists are
the certificate's (`generators` of each joint's subgroup and the contact's equivalent). Spaces
are kept by their orthogonal complements (rows), so that intersecting them is stacking rows.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..certificate import lie
from ..certificate.chains import chain
from ..certificate.witness import Valuation
from ..derivation.hand_terms import contact_term, joint_term
from .space import CLASS_LETTERS, PALM, POINT_LETTERS, FingerSpec

TOL = 1e-7  # a twist lies in a space when its distance to it is below TOL (unit-scale geometry)
FRAME = {p: np.eye(3)[k] for k, p in enumerate(PALM)}


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _draws(text: str, n: int) -> np.ndarray:
    """n random 3-vectors seeded by a text (the same in every process)."""
    g = random.Random(text).gauss
    return np.array([g(0.0, 1.0) for _ in range(3 * n)]).reshape(n, 3)


@lru_cache(maxsize=8192)
def _chain(spec: FingerSpec, i: int) -> tuple[Valuation, list[np.ndarray], list[np.ndarray]]:
    """The chain's numbers (seeded by the chain: every contact on it shares them) and its joints'
    twists, all and passive (a spherical joint's)."""
    names = [p for p in (spec.point(j, i) for j in range(len(spec.joints))) if p] + [f"C{i}"]
    draw = iter(_draws(f"{spec.text}@{i}", len(names) + len(spec.classes) + 1))
    points = {p: next(draw) for p in names}
    dirs = dict(FRAME)
    for k, definition in enumerate(spec.classes):
        word, _, arg = definition.partition(" ")
        v = next(draw)
        if word == "perp":
            v = _cross(dirs[arg], v)
        elif word == "toward":
            v = points[names[-1]] - points[f"{POINT_LETTERS[int(arg) - 1]}{i}"]
        dirs[spec.direction(CLASS_LETTERS[k], i)] = _unit(v)
    last = next(draw)
    pitches = {f"h{i}{CLASS_LETTERS[j]}": 0.2 + 0.8 * abs(float(np.tanh(last[j % 3])))
               for j, (kind, _) in enumerate(spec.joints) if kind == "H"}
    val = Valuation(points, dirs, {}, pitches)
    finger, _ = spec.model(i)
    rows: list[np.ndarray] = []
    passive: list[np.ndarray] = []
    for j in finger.joints:
        g = list(chain(joint_term(j), val))
        rows.extend(g)
        passive.extend(g if j.kind == "spherical" else ())
    return val, rows, passive


def valuation(spec: FingerSpec, i: int) -> Valuation:
    """Generic numbers for the i-th finger of a design: points at unit scale, its directions as
    their definitions say, its contact frame and pitches; the chain's seeded by the chain, the
    contact's by the whole finger."""
    chain_val, _, _ = _chain(spec.chain, i)
    dirs = dict(chain_val.directions)
    draw = iter(_draws(f"{spec.text}@{i}", 3))
    c = f"C{i}"
    for k in range(len(spec.chain.classes), len(spec.classes)):  # the contact's new line direction
        dirs[spec.direction(CLASS_LETTERS[k], i)] = _unit(next(draw))
    n = dirs[spec.direction(spec.normal, i)] if spec.normal else _unit(next(draw))
    if spec.along is not None:
        w = spec.direction(spec.along, i)
        if spec.normal is not None and spec.along not in PALM:  # a contact line lies across the normal
            dirs[w] = _unit(dirs[w] - np.dot(dirs[w], n) * n)
        a = dirs[w]
    else:
        a = _unit(_cross(n, next(draw)))
    return Valuation(chain_val.points, dirs, {c: (a, _cross(n, a))}, chain_val.pitches)


def complements(stacks: list[list[np.ndarray]]) -> list[np.ndarray]:
    """For each list of rows, rows spanning the orthogonal complement of their span (one SVD
    for the lot: a batch of small matrices costs little more than one)."""
    if not stacks:
        return []
    a = np.zeros((len(stacks), max(6, max(map(len, stacks))), 6))
    for k, rows in enumerate(stacks):
        if rows:
            a[k, : len(rows)] = rows
    _, s, vt = np.linalg.svd(a)
    ranks = np.sum(s > lie.RANK_RTOL * np.maximum(s[:, :1], 1.0), axis=1)
    return [vt[k, r:] for k, r in enumerate(ranks)]


@dataclass(frozen=True)
class FingerSpaces:
    """A finger's tangent spaces at the grasp, by their complements: free, and with every
    actuable axis locked (a spherical joint is passive and stays)."""

    free: np.ndarray
    locked: np.ndarray

    @property
    def codim(self) -> int:
        return self.free.shape[0]


def twists(spec: FingerSpec, i: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The finger's twists at the grasp: all, and those left with its actuable axes locked."""
    _, joints, passive = _chain(spec.chain, i)
    val = valuation(spec, i)
    contact = list(chain(contact_term(spec.contact_model(i)), val))
    return joints + contact, passive + contact


def finger_spaces(specs: list[FingerSpec], i: int) -> list[FingerSpaces]:
    rows = [twists(s, i) for s in specs]
    free, locked = complements([r[0] for r in rows]), complements([r[1] for r in rows])
    return [FingerSpaces(a, b) for a, b in zip(free, locked)]


@lru_cache(maxsize=65536)
def spaces(text: str, i: int) -> FingerSpaces:
    return finger_spaces([FingerSpec.parse(text)], i)[0]


def algebra(target) -> np.ndarray:
    """Rows spanning the target's tangent space at the identity (its Lie algebra, for a
    subgroup), for a target written over the palm's directions."""
    rows = chain(target, Valuation({}, dict(FRAME)))
    return lie.span(rows.T).T if rows.size else np.zeros((0, 6))


def contains(f: FingerSpaces, t: np.ndarray) -> bool:
    """Does the finger's tangent space at the grasp contain the rows t?"""
    return f.codim == 0 or t.shape[0] == 0 or float(np.max(np.abs(f.free @ t.T))) < TOL


def excluded(f: FingerSpaces, t: np.ndarray) -> int:
    """How many dimensions of t the finger excludes with its actuable axes locked."""
    return lie.rank(f.locked @ t.T) if t.shape[0] and f.locked.shape[0] else 0


def object_dim(fs: list[FingerSpaces]) -> int:
    """The dimension of the intersection of the fingers' tangent spaces at the grasp."""
    return 6 - lie.rank(np.vstack([f.free for f in fs]))


def lockable(fs: list[FingerSpaces], t: np.ndarray) -> bool:
    """With every actuable axis locked, do the fingers' tangent spaces meet t only in 0?"""
    return t.shape[0] == 0 or lie.rank(np.vstack([f.locked @ t.T for f in fs])) == t.shape[0]
