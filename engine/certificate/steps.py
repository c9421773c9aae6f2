"""A derivation's steps at numbers: each step's two sides compared at the witness, in order, the
guard that finds the first step a contradicted derivation gets wrong."""

from __future__ import annotations

import numpy as np

from ..algebra.terms import Term
from ..derivation.steps import Derivation
from ..hand.model import Hand
from .chains import chain
from .compare import compare
from .numeric import NumericLimit
from .verdicts import Verdict
from .witness import make_witness

RETRIES = 2  # further witnesses for a step whose membership solve was inconclusive


def _same_chain(lhs: Term, rhs: Term, hand: Hand, seeds) -> bool:
    """Do both sides have the same generators, factor by factor (each up to its sign), at
    every witness? Then they are the same set exactly; e.g. a `relations` step, which
    writes a direction by a parallel one that the witness gives the same vector."""
    try:
        for seed in seeds:
            w = make_witness(hand, seed)
            a, b = chain(lhs, w), chain(rhs, w)
            if a.shape != b.shape or any(min(np.linalg.norm(x - y), np.linalg.norm(x + y)) > 1e-12
                                         for x, y in zip(a, b)):
                return False
        return True
    except (TypeError, KeyError):  # an intersection inside, or a name the witness does not know
        return False


def step_verdicts(d: Derivation, seeds=(0,), samples: int = 2, progress=None):
    """Each step's lhs against its rhs at the witness, in order: (number, 'holds', 'fails'
    or 'inconclusive'), the last also where the numbers cannot decide (e.g. an
    intersection inside a product whose part is singular at the grasp)."""
    for s in d.steps:
        if progress is not None:
            progress(f"checking step {s.number} of {len(d.steps)}")
        if s.lhs == s.rhs:
            yield s.number, Verdict.HOLDS
            continue
        # A rewrite inside a product holds where its window does: compare the few factors
        # the rule replaced, not the whole word (the same statement, far fewer parameters).
        lhs, rhs = s.local() or (s.lhs, s.rhs)
        if _same_chain(lhs, rhs, d.hand, seeds):
            yield s.number, Verdict.HOLDS  # the very same one-parameter subgroups, in the same order
            continue
        try:
            verdict = compare(lhs, rhs, d.hand, seeds, samples).verdict
            # Where only a membership solve lost its way (same dimension and tangent space),
            # ask again at the next witnesses: another generic geometry, not a looser test.
            for retry in range(1, RETRIES + 1):
                if verdict != Verdict.INCONCLUSIVE:
                    break
                verdict = compare(lhs, rhs, d.hand, tuple(x + retry for x in seeds), samples).verdict
            yield s.number, verdict
        except NumericLimit:
            yield s.number, Verdict.INCONCLUSIVE


def certify_derivation(d: Derivation, seeds=(0,), samples: int = 2, progress=None) -> dict[int, str]:
    """Every step's verdict at the witness (see `step_verdicts`)."""
    return dict(step_verdicts(d, seeds, samples, progress))
