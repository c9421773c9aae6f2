"""A term's dimension, and how it is known: by definition (a subgroup), by a rule (the product of
two subgroups whose intersection a rule reduces: `derivation.dims`), or numerically at the
hand's witness."""

from __future__ import annotations

import numpy as np

from ..algebra.terms import Term
from ..derivation.dims import known_dim
from ..derivation.engine import Engine
from ..hand.model import Hand
from .numeric import generic_dim
from .witness import make_witness


def term_dim(t: Term, hand: Hand, engine: Engine) -> tuple[int, str]:
    """A term's dimension and how it is known: by definition, by a rule, or numerically."""
    known = known_dim(t, engine)
    return known if known is not None else (numeric_dim(t, hand, engine), "numeric (certificate)")


def numeric_dim(t: Term, hand: Hand, engine: Engine) -> int:
    """At the hand's witness; memoised in the run's engine (a module's cache would keep every
    hand analysed)."""
    key = ("numeric dim", t, hand)
    d = engine.memo.get(key)
    if d is None:
        d = engine.memo[key] = generic_dim(t, make_witness(hand, 0), np.random.default_rng(7))
    return d
