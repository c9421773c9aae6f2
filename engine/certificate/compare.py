"""Two terms compared at numbers for their names, or a term against a hand's displacement set:
dimensions, tangent spaces at the identity, and sampled elements of each found in the other."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..algebra.terms import Meet, Sub, Term, has_meet, meet
from ..hand.model import Hand
from ..threads import single_threaded
from . import lie
from .certify import SEEDS, Certificate, certify, object_term
from .chains import chain
from .numeric import generic_dim, locate, sample_path, tangent_at_identity
from .verdicts import Located, Verdict
from .witness import make_witness


@dataclass
class Comparison:
    """How two terms compare at witnesses: dimensions, tangent spaces, sampled elements."""

    lhs_dim: int
    rhs_dim: int
    same_tangent: bool
    lhs_in_rhs: bool  # sampled elements of lhs are found in rhs
    rhs_in_lhs: bool
    seeds: list[int]
    unstable: bool = False
    definite: bool = False  # a sampled element not found is a definite counterexample (numeric.locate)

    @property
    def equal(self) -> bool:
        return self.lhs_dim == self.rhs_dim and self.same_tangent and self.lhs_in_rhs and self.rhs_in_lhs

    @property
    def verdict(self) -> str:
        """'holds', 'fails' or 'inconclusive'.

        Dimensions and tangent spaces are decided by SVD ranks and are firm. A
        sampled element that least squares does not find in the other set is
        evidence, not proof (the solve can lose its way in an ill-conditioned
        chain), so where it is the only difference the verdict is inconclusive, unless every
        solve settled at a local minimum away from it (`definite`: numeric.locate).
        """
        if self.equal:
            return Verdict.HOLDS
        if self.lhs_dim != self.rhs_dim or not self.same_tangent or self.definite:
            return Verdict.FAILS
        return Verdict.INCONCLUSIVE


def germ(t: Term, w) -> Term:
    """The term as a germ at the identity, which is what its sampled elements are compared as.

    A part of an intersection whose tangent space at the identity is all six directions
    contains a neighbourhood of the identity (inverse function theorem), so near the identity
    it constrains nothing and leaves the intersection (all of them: D; a product that has them
    is D too). Deciding this by the
    rank, not by solving for sampled elements in that part, matters where the part is nearly
    singular: its neighbourhood can then be smaller than the sampling scale, and a true
    equality would be refuted at some random geometries and not at others."""
    if not isinstance(t, Meet):
        return t if has_meet(t) or lie.rank(chain(t, w).T) < 6 else Sub("D")
    keep = [p for p in t.parts if has_meet(p) or lie.rank(chain(p, w).T) < 6]
    if len(keep) == len(t.parts):
        return t
    return meet(*keep) if keep else Sub("D")


@single_threaded()
def compare_at(lhs: Term, rhs: Term, valuations: list, seeds: list[int], samples: int = 4) -> Comparison:
    """Compare two terms at each valuation (a Witness, or a rule's random Valuation)."""
    results = []
    for w, seed in zip(valuations, seeds):
        rng = np.random.default_rng(seed + 2000)
        dl, dr = generic_dim(lhs, w, rng), generic_dim(rhs, w, rng)
        same = lie.same_space(tangent_at_identity(lhs, w), tangent_at_identity(rhs, w))

        ab, ba = _inside(lhs, rhs, w, rng, samples), _inside(rhs, lhs, w, rng, samples)
        results.append((dl, dr, same, ab == Located.IN, ba == Located.IN, Located.OUT in (ab, ba)))
    first = results[0]
    return Comparison(*first[:5], seeds=list(seeds), unstable=any(r[:5] != first[:5] for r in results),
                      definite=any(r[5] for r in results))


def _inside(a: Term, b: Term, w, rng, samples: int) -> Located:
    """Are the sampled elements of a (as a germ at the identity) in b? IN, or the verdict
    (numeric.locate) on the first that is not found: OUT or UNKNOWN."""
    a, b = germ(a, w), germ(b, w)
    for _ in range(samples):
        path = sample_path(a, w, rng)
        if path is not None:
            verdict = locate(b, path, w, rng)
            if verdict != Located.IN:
                return verdict
    return Located.IN


def compare(lhs: Term, rhs: Term, hand: Hand, seeds=SEEDS, samples: int = 4) -> Comparison:
    """Compare two terms over a hand's names, at its witnesses."""
    return compare_at(lhs, rhs, [make_witness(hand, s) for s in seeds], list(seeds), samples)


def verify_claim(hand: Hand, claim: Term, seeds=SEEDS, locked: frozenset[str] = frozenset(),
                 progress=None) -> tuple[Comparison, Certificate]:
    """Does `claim` equal the object's displacement set near the grasp? The comparison, and the
    hand's certificate. `progress(stage)`, if given, is called at each stage."""
    progress = progress or (lambda stage: None)
    progress("certificate")
    cert = certify(hand, seeds, locked)
    progress("comparing the claim with the displacement set")
    return compare(object_term(hand, locked), claim, hand, seeds), cert
