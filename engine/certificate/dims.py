"""A term's dimension, and how it is known: by definition (a subgroup), by a rule (the product of
two subgroups whose intersection a rule reduces), or numerically at the hand's witness."""

from __future__ import annotations

import numpy as np

from ..algebra.terms import Product, Sub, Term, factors
from ..derivation.engine import Engine
from ..hand.model import Hand
from .numeric import generic_dim
from .witness import make_witness


def term_dim(t: Term, hand: Hand, engine: Engine) -> tuple[int, str]:
    """A term's dimension and how it is known: by definition, by a rule, or numerically."""
    if isinstance(t, Sub):
        return t.dim, "definition"
    fs = factors(t)
    a, b = fs if len(fs) == 2 else (None, None)
    if isinstance(t, Product) and isinstance(a, Sub) and isinstance(b, Sub) and a.is_subgroup and b.is_subgroup:
        hit = engine.intersect_pair(a, b)
        if hit is not None and isinstance(hit[1], Sub):
            d = a.dim + b.dim - hit[1].dim
            return d, f"dim A·B = dim A + dim B − dim(A ∩ B), A ∩ B = {hit[1]} by {hit[0].id}"
    return _numeric_dim(t, hand, engine), "numeric (certificate)"


def _numeric_dim(t: Term, hand: Hand, engine: Engine) -> int:
    """At the hand's witness; memoised in the run's engine (a module's cache would keep every
    hand analysed)."""
    key = ("numeric dim", t, hand)
    d = engine.memo.get(key)
    if d is None:
        d = engine.memo[key] = generic_dim(t, make_witness(hand, 0), np.random.default_rng(7))
    return d
