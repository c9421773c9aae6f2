"""Is a proved displacement set the hand's, beyond its dimension? Two-way membership by sampling."""

from __future__ import annotations

import numpy as np

from ..algebra.terms import Term
from ..hand.model import Hand
from . import lie
from .certify import object_tangent, object_term
from .compare import germ
from .numeric import PATH_STEPS, NumericLimit, follows_path, locate, sample_path, tangent_at_identity
from .verdicts import Located, Verdict
from .witness import make_witness

MEMBERSHIP_SEEDS = (0, 1, 2)  # a witness, and the next ones where least squares lost their way


MEMBERSHIP_SAMPLES = 2  # sampled elements each way


def check_membership(t: Term, hand: Hand, locked: frozenset[str] = frozenset()) -> tuple[str, str]:
    """Is the proved set t the hand's, beyond its dimension? Two sets of one dimension can differ
    (a rule with too weak conditions can rewrite to a wrong one), so: the tangent spaces at the
    identity (ranks: firm, 'fails'), then, as dexgroup.identify checks a candidate, sampled
    finite motions of the hand's closure must lie in t and sampled elements of t must keep
    every contact, both compared as germs at the identity (`certificate.germ`). A sampled
    element not found where every solve settled away from it (numeric.locate) is a definite
    counterexample, at whichever seed: 'fails'. One the solver did not settle is asked again at
    the next witness, another generic geometry ('inconclusive' where none settles it).
    Returns (verdict, detail)."""
    obj = object_term(hand, locked)
    try:
        w = make_witness(hand, MEMBERSHIP_SEEDS[0])
        if not lie.same_space(object_tangent(hand, w, locked), tangent_at_identity(t, w)):
            return Verdict.FAILS, f"another tangent space at the identity than the hand's, at seed {MEMBERSHIP_SEEDS[0]}"
        for seed in MEMBERSHIP_SEEDS:
            w = make_witness(hand, seed)
            rng = np.random.default_rng(seed + 2000)
            mine, hands = germ(t, w), germ(obj, w)
            why = None
            for _ in range(MEMBERSHIP_SAMPLES):
                path = sample_path(mine, w, rng)
                verdict = Located.IN if path is None else locate(hands, path, w, rng)
                if verdict != Located.IN:
                    why = f"a sampled element breaks a contact at seed {seed}"
                    break
                path = sample_path(hands, w, rng, PATH_STEPS if follows_path(mine, w) else 1)
                verdict = Located.IN if path is None else locate(mine, path, w, rng)
                if verdict != Located.IN:
                    why = f"a finite motion of the hand is not in it at seed {seed}"
                    break
            if why is None:
                return Verdict.HOLDS, f"two-way membership at seed {seed}, {MEMBERSHIP_SAMPLES} samples each way"
            if verdict == Located.OUT:  # every solve settled away from it: no other seed can undo it
                return Verdict.FAILS, why + " (every solve settled away from it)"
    except (NumericLimit, np.linalg.LinAlgError) as exc:
        return Verdict.INCONCLUSIVE, f"the numbers cannot decide: {exc}"
    return Verdict.INCONCLUSIVE, f"{why} (and at the seeds before it)"
