"""Naming a set that no rule reduces: `identified`, `unnamed`, `unresolved` (docs: Mathematics).

Where the rules leave the object's displacement set unreduced, the certificate still
knows its tangent space T at the grasp (as twists) and its dimension nearby. This module

1. lists the hand's named geometry: its joint and contact points, its directions (one per
   parallel class), `line(P, Q)` for every two points, `cross(u, v)` for every two named
   directions, and the hand's symbolic pitches;
2. keeps the subgroups over that geometry whose Lie algebra lies in T (rotations about
   named lines, translations along named directions, screws of named pitch, and the larger
   subgroups of Hervé's list: C, P, G, S, T3, X, Y);
3. searches products of up to `MAX_FACTORS` of them whose tangent space at the identity is T
   and whose dimension is the set's, in increasing number of factors, all orders of the
   factors, up to `BUDGET` candidates;
4. decides each candidate by finite two-way membership at every witness seed (samples of the
   candidate keep every contact, sampled finite motions of the hand lie in the candidate).

A confirmed candidate is `identified`: numeric evidence at the witnesses, not a proof. When the
search ends without one it is `unnamed`, with how far it went and, where it can be certified,
that the set is not a subgroup: for a subgroup X, g⁻¹·T_gX = T_eX at every g ∈ X, so a
left-translated tangent space that turns along the set's own finite motions proves it is not
one. Everything else (a branch point at the grasp, unstable seeds, a candidate that matches
to first order but whose membership the least squares cannot settle) is `unresolved`.

The extremes need no search: a set of dimension 0 near the grasp is `{I}`, one of dimension 6
is `{D}`, locally; both still pass the finite membership check.

For any result that is not `proved`, `first_order_picture` describes T as screws: pitch and
axis, named where the axis is a named line, in coordinates at the witness otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from itertools import combinations, permutations
from typing import TYPE_CHECKING

import numpy as np

from ..algebra.terms import Term, order, product, sub
from ..certificate import lie
from ..certificate.certify import closed_chain, object_tangent, object_term
from ..certificate.compare import germ
from ..certificate.numeric import (
    PATH_STEPS,
    NumericLimit,
    follows_path,
    generic_dim,
    locate,
    sample_path,
    tangent_at_identity,
)
from ..certificate.verdicts import Located, Verdict
from ..certificate.witness import Witness, make_witness
from ..derivation.steps import Status
from ..hand.catalog import contact_names, load_contacts
from ..hand.model import Hand
from ..language.validate import geometry
from .picture import Screw, _contained, algebra, first_order_picture, subgroups_in

if TYPE_CHECKING:
    from .learn import Suggestion

MAX_FACTORS = 3  # products of at most this many subgroups
BUDGET = 24  # candidates decided by finite membership, at most
SEEDS = (0, 1, 2)
SAMPLES = 3  # sampled elements each way, per seed
DRIFT_TOL = 1e-5  # a left-translated tangent space has turned when it moves by more
DRIFT_SCALE = 0.15  # size of the finite motions along which the drift is measured


# -- the hand's named geometry -------------------------------------------------


# -- the first-order picture -----------------------------------------------------------


# -- the search -------------------------------------------------------------------


@dataclass
class Identification:
    """What the search found for a set that no rule reduces."""

    status: Status  # IDENTIFIED, UNNAMED or UNRESOLVED
    name: Term | None
    picture: list[Screw]
    searched: str  # how far the search went
    reason: str  # what is certified, or why nothing is
    drift: str | None = None  # the certified "not a subgroup", with its numbers
    tried: list[str] = field(default_factory=list)  # candidates decided by membership, and how
    suggestion: Suggestion | None = None  # a learned rule, when one holds
    moved: list[Screw] | None = None  # the picture moved back from a finite motion, where it drifts

    def to_json(self) -> dict:
        return {"status": self.status, "name": str(self.name) if self.name is not None else None,
                "first_order": [s.to_json() for s in self.picture], "searched": self.searched,
                "reason": self.reason, "drift": self.drift, "tried": self.tried,
                **({"first_order_moved": [s.to_json() for s in self.moved]} if self.moved else {}),
                **({"suggested_rule": {"id": self.suggestion.rule_id, "text": self.suggestion.text,
                                       "verdict": self.suggestion.verdict, "evidence": self.suggestion.evidence}}
                   if self.suggestion is not None else {})}


def candidates(T: np.ndarray, dim: int, hand: Hand, w: Witness, rng):
    """Products of subgroups in T whose tangent space at the identity is T and whose generic
    dimension is `dim`: by number of factors, then by parameters, all orders of each set of
    factors. Yields (term, how many sets of factors were looked at)."""
    subs = subgroups_in(T, hand, w)
    alg = {s: algebra(s, w) for s in subs}
    n = T.shape[1]
    looked = 0
    for k in range(1, MAX_FACTORS + 1):
        found = []
        for combo in combinations(subs, k):
            looked += 1
            if sum(alg[s].shape[1] for s in combo) < dim:
                continue
            if any(_contained(alg[a], lie.span(alg[b])) for a, b in permutations(combo, 2)):
                continue  # a factor inside another: the smaller product says the same
            S = lie.span(np.hstack([alg[s] for s in combo]))
            if S.shape[1] != n:
                continue
            found.append(combo)
        found.sort(key=lambda c: (sum(s.dim for s in c), [order(s) for s in c]))
        for combo in found:
            for factors in _orders(combo):
                t = product(*factors)
                if generic_dim(t, w, rng) == dim:
                    yield t, looked


def _orders(combo):
    """Every order of the factors, the largest subgroups first (the paper's G(u)·R(…))."""
    first = tuple(sorted(combo, key=lambda s: (-s.dim, order(s))))
    yield first
    for p in permutations(combo):
        if p != first:
            yield p


def _membership(t: Term, hand: Hand, locked: frozenset[str], seeds=SEEDS, samples: int = SAMPLES):
    """Finite two-way membership of t and the object's set at every seed: (verdict, detail).

    Cheapest refutations first: at each seed, the tangent spaces at the identity and t's
    dimension (ranks, firm: 'fails'); then, seed by seed, sampled elements of t must keep every
    contact and sampled finite motions of the hand must lie in t, both compared as germs at the
    identity (`certificate.germ`: a finger with six independent twists there reaches a
    neighbourhood of the identity, however small where it is nearly singular, and constrains
    nothing near it). An element not found where every solve settled away from it (numeric.locate)
    is a definite counterexample, at whichever seed: 'fails'. One the solver did not settle is
    'inconclusive' (least squares can lose their way); a membership that holds everywhere is 'holds'."""
    obj = object_term(hand, locked)
    try:
        for seed in seeds:
            w = make_witness(hand, seed)
            if not lie.same_space(object_tangent(hand, w, locked), tangent_at_identity(t, w)):
                return Verdict.FAILS, f"another tangent space at seed {seed}"
            want = object_tangent(hand, w, locked).shape[1]
            got = generic_dim(t, w, np.random.default_rng(seed + 2000))
            if got != want:
                return Verdict.FAILS, f"dimension {got}, not {want}, at seed {seed}"
        for seed in seeds:
            w = make_witness(hand, seed)
            rng = np.random.default_rng(seed + 2000)
            mine, hands = germ(t, w), germ(obj, w)
            for _ in range(samples):
                path = sample_path(mine, w, rng)
                verdict = Located.IN if path is None else locate(hands, path, w, rng)
                if verdict != Located.IN:
                    return _missed(verdict, f"a sampled element breaks a contact at seed {seed}")
                # a path's end is its sampled element: the steps before it only guide solves
                path = sample_path(hands, w, rng, PATH_STEPS if follows_path(mine, w) else 1)
                verdict = Located.IN if path is None else locate(mine, path, w, rng)
                if verdict != Located.IN:
                    return _missed(verdict, f"a finite motion of the hand is not in it at seed {seed}")
    except (NumericLimit, np.linalg.LinAlgError) as exc:
        return Verdict.INCONCLUSIVE, f"the numbers cannot decide: {exc}"
    return Verdict.HOLDS, f"two-way membership at seeds {', '.join(map(str, seeds))}, {samples} samples each way"


def _missed(verdict: Located, why: str) -> tuple[Verdict, str]:
    """A sampled element not found: a definite counterexample (OUT) refutes, else inconclusive."""
    if verdict == Located.OUT:
        return Verdict.FAILS, why + " (every solve settled away from it)"
    return Verdict.INCONCLUSIVE, why


@lru_cache(maxsize=32)
def _finite_motions(hand: Hand, locked: frozenset[str], seed: int):
    """The tangent space at the grasp, and sampled finite motions g of the hand with the tangent
    space T_g there (where it has the grasp's dimension: a generic point of the set); shared by
    `drift` and `moved_picture`, which look at the same motions."""
    w = make_witness(hand, seed)
    cc = closed_chain(hand, w, locked)
    Te = cc.object_tangent(np.zeros(cc.n))
    rng = np.random.default_rng(seed + 3000)
    motions = []
    for _ in range(6):
        Theta = cc.sample(rng, DRIFT_SCALE)
        if Theta is None:
            continue
        Tg = cc.object_tangent(Theta)
        if Tg.shape[1] == Te.shape[1]:  # else not a generic point of the set: no comparison
            motions.append((cc.displacement(Theta), Tg))
    return Te, motions


def drift(hand: Hand, locked: frozenset[str], seeds=SEEDS) -> str | None:
    """Certify, where the numbers allow, that the set is not a subgroup: at sampled finite
    motions g of the hand, the tangent space moved back to the identity, g⁻¹·T_g, is not T_e.
    Returns the statement with its numbers, or None when it does not turn at some seed."""
    worst = []
    for seed in seeds:
        Te, motions = _finite_motions(hand, locked, seed)
        best = None
        for g, Tg in motions:
            body = lie.span(lie.adjoint(lie.inverse(g)) @ Tg)
            angle = _largest_angle(Te, body)
            size = float(np.linalg.norm(lie.log(g)))
            if best is None or angle > best[0]:
                best = (angle, size, g, body)
        if best is None or best[0] < DRIFT_TOL:
            return None
        worst.append((seed, *best))
    seed, angle, size, g, body = min(worst, key=lambda x: x[1])
    return (f"not a subgroup: at a finite motion of the hand (size {size:.2f}, seed {seed}), its tangent space "
            f"moved back to the identity turns by {angle:.2g} rad from the tangent space at the grasp "
            f"(at every seed {', '.join(map(str, seeds))}); a subgroup's would not turn")


def moved_picture(hand: Hand, locked: frozenset[str], seed: int = 0) -> list[Screw] | None:
    """The first-order picture after a finite motion, moved back to the identity: where the set
    is not a subgroup this shows what drifts (the rotation axis of eq. (20))."""
    _, motions = _finite_motions(hand, locked, seed)
    if not motions:
        return None
    g, Tg = motions[0]
    return first_order_picture(lie.span(lie.adjoint(lie.inverse(g)) @ Tg), hand, make_witness(hand, seed))


def _largest_angle(A: np.ndarray, B: np.ndarray) -> float:
    """The largest principal angle between two subspaces of equal dimension (orthonormal bases)."""
    if A.shape[1] == 0:
        return 0.0
    s = np.linalg.svd(A.T @ B, compute_uv=False)
    return float(np.arccos(np.clip(s.min(), -1.0, 1.0)))


def identify(hand: Hand, certificate, locked: frozenset[str] = frozenset(), budget: int = BUDGET) -> Identification:
    """Name the object's set (or, with `locked`, what escapes the actuators) where no rule did."""
    w = make_witness(hand, 0)
    T = object_tangent(hand, w, locked)
    picture = first_order_picture(T, hand, w)
    c = certificate
    dim, tangent = c.finite_dim, c.tangent_dim
    singular = singular_contact(hand, locked)
    if singular is not None:
        return Identification(Status.UNRESOLVED, None, picture, "no search", singular)
    if c.unstable:
        return Identification(Status.UNRESOLVED, None, picture, "no search",
                              f"the certificate's seeds disagree ({', '.join(c.unstable)})")
    if dim == 6 and tangent == 6:
        # Every finger's span is all six directions at the grasp, so each finger's set, and their
        # intersection, contain a neighbourhood of the identity (each chain is a submersion there).
        return Identification(Status.IDENTIFIED, sub("D"), picture, "none needed: the set is 6-dimensional near the grasp",
                              "locally {D}: the object's tangent space at the grasp is all six directions at every seed, "
                              "so every finger reaches a neighbourhood of the grasp (numeric ranks, not a proof)")
    if dim in (0, 6):
        t = sub("I") if dim == 0 else sub("D")
        verdict, detail = _membership(t, hand, locked)
        if verdict == Verdict.HOLDS:
            return Identification(Status.IDENTIFIED, t, picture, f"none needed: the set is {dim}-dimensional near the grasp",
                                  f"locally {t}: its dimension near the grasp is {dim} at every seed; {detail} "
                                  "(numeric evidence, not a proof)", tried=[f"{t}: {detail}"])
        return Identification(Status.UNRESOLVED, None, picture, "none needed", f"{t} does not pass the finite check: {detail}")
    if tangent != dim:
        why = ("the grasp is a branch point" if tangent > dim else
               "the set is singular at the grasp (as where a frictionless fingertip slides in its tangent plane)")
        return Identification(Status.UNRESOLVED, None, picture, "no search",
                              f"{why}: tangent space {tangent}-dimensional, the set {dim}-dimensional nearby, so the "
                              "tangent space at the grasp does not name the set")
    rng = np.random.default_rng(11)
    tried: list[str] = []
    inconclusive: list[str] = []
    looked, decided = 0, 0
    for t, looked in candidates(T, dim, hand, w, rng):
        if decided >= budget:
            return Identification(Status.UNRESOLVED, None, picture,
                                  f"budget spent: {decided} candidates decided by finite membership (budget {budget})",
                                  "the search ran out of budget before it finished", tried=tried)
        decided += 1
        verdict, detail = _membership(t, hand, locked)
        tried.append(f"{t}: {verdict}" + (f" ({detail})" if detail else ""))
        if verdict == Verdict.HOLDS:
            return Identification(Status.IDENTIFIED, t, picture, _how_far(looked, decided),
                                  f"{t} has the set's tangent space and dimension, and passes {detail} "
                                  "(numeric evidence, not a proof)", tried=tried)
        if verdict == Verdict.INCONCLUSIVE:
            inconclusive.append(str(t))
    searched = _how_far(None, decided)
    if inconclusive:
        return Identification(Status.UNRESOLVED, None, picture, searched,
                              f"{', '.join(inconclusive)} agree{'s' if len(inconclusive) == 1 else ''} with the set to first "
                              "order, but finite membership did not settle it", tried=tried)
    d = drift(hand, locked)
    moved = moved_picture(hand, locked) if d else None
    reason = ("no product of Hervé's subgroups over the hand's named geometry, up to "
              f"{MAX_FACTORS} factors, has the set's tangent space and finite membership")
    return Identification(Status.UNNAMED, None, picture, searched, reason + (f"; {d}" if d else ""), drift=d, tried=tried,
                          moved=moved)


def singular_contact(hand: Hand, locked: frozenset[str] = frozenset()) -> str | None:
    """Why the set's dimension may depend on the geometry, or None: a contact whose model is
    first-order (a frictionless point) with its normal parallel, by the relations, to a free
    rotation axis of its own finger. There the model is singular at the grasp: that joint turns
    the fingertip about a circle in the contact's tangent plane while the object stays put, and
    from there the object may move. Whether it can is an inequality of the geometry (the seeds'
    generic geometries can all fall on one side of it), so no dimension of the certificate
    names the set. An actuated (`locked`) axis does not turn."""
    kinds = contact_names(load_contacts())
    kb = geometry(hand)
    for f in hand.fingers:
        c = f.contact
        entry = kinds.get(c.type)
        if entry is None or entry.equality != "first-order" or c.normal is None:
            continue
        for axis in f.axes():
            if axis.motion in ("R", "H") and axis.name not in locked and kb.parallel(axis.direction, c.normal):
                return (f"the set's dimension depends on the geometry: the {c.type} contact {c.name}'s normal "
                        f"{c.normal.name} is parallel to the free axis {axis.name} of finger {f.name}, where the "
                        "contact's first-order model is singular at the grasp (that joint slides the fingertip "
                        "about a circle in the contact's tangent plane while the object stays put); an inequality "
                        "of the geometry decides whether the object can move from there")
    return None


def _how_far(looked, decided: int) -> str:
    return (f"products of up to {MAX_FACTORS} of Hervé's subgroups over the named geometry (points, palm and axis "
            f"directions, line(P, Q), cross(u, v), named pitches), every order; {decided} decided by finite membership")


def status_text(ident: Identification) -> list[str]:
    """Lines for the text printer: status, reason, first-order picture."""
    out = []
    if ident.status == Status.IDENTIFIED:
        out.append(f"identified: {ident.name} ({ident.reason})")
    elif ident.status == Status.UNNAMED:
        out.append(f"unnamed: {ident.reason}")
        out.append(f"  searched: {ident.searched}")
    else:
        out.append(f"unresolved: {ident.reason}")
    out.append("first-order picture at the grasp (tangent space as screws):" if ident.picture else
               "first-order picture at the grasp: no motion")
    out += [f"  {s.describe()}" for s in ident.picture]
    sug = ident.suggestion
    if sug is not None and sug.holds:
        out.append("suggested rule (property-checked at random geometry, not proved; paste into a .rules file):")
        out += [f"  {line}" for line in sug.text.rstrip().splitlines()]
    elif sug is not None and sug.verdict == "dropped":
        out.append(f"the rule that would prove it was dropped: {sug.evidence}")
    elif sug is not None:
        out.append(f"the rule that would prove it does not pass the property check ({sug.verdict}: {sug.evidence})")
    if ident.moved:
        out.append(f"moved back to the identity from a finite motion of the hand (seed 0, size about {DRIFT_SCALE}),"
                   " it drifts to:")
        out += [f"  {s.describe()}" for s in ident.moved]
    return out
