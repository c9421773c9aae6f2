"""A line's dimension where the symbols know it: a subgroup's by definition, a product of two
subgroups' by the rule that reduces their intersection; and the lines a derivation states equal.

A product of three or more factors has no dimension in the lattice's table: the certificate
measures it at the hand's witness (`certificate.dims`). Without the certificate, such a line
takes the dimension of a line the derivation equates it with, so that the numbers (and numpy)
are needed only where no line of its class has a symbolic one.
"""

from __future__ import annotations

from collections.abc import Callable

from ..algebra.terms import Product, Sub, Term, factors
from .engine import Engine
from .steps import Derivation


def known_dim(t: Term, engine: Engine) -> tuple[int, str] | None:
    """A term's dimension and how it is known, by definition or by a rule; None where neither
    gives it."""
    if isinstance(t, Sub):
        return t.dim, "definition"
    fs = factors(t)
    a, b = fs if len(fs) == 2 else (None, None)
    if isinstance(t, Product) and isinstance(a, Sub) and isinstance(b, Sub) and a.is_subgroup and b.is_subgroup:
        hit = engine.intersect_pair(a, b)
        if hit is not None and isinstance(hit[1], Sub):
            d = a.dim + b.dim - hit[1].dim
            return d, f"dim A·B = dim A + dim B − dim(A ∩ B), A ∩ B = {hit[1]} by {hit[0].id}"
    return None


def equal_lines(d: Derivation) -> dict[int, int]:
    """Each step's number -> the first step of its class: the steps whose right-hand sides the
    derivation states equal, each one rewriting its one premise's right-hand side."""
    first: dict[int, int] = {}
    for s in d.steps:
        p = s.premises[0] if len(s.premises) == 1 else None
        same = p is not None and s.relation == "=" and d.steps[p - 1].rhs == s.lhs
        first[s.number] = first[p] if same and p is not None else s.number
    return first


def step_dims(d: Derivation, engine: Engine, numeric: Callable[[Term], int], evidence: bool) -> dict[int, tuple[int, str]]:
    """Each step's number -> its right-hand side's dimension and how it is known. A line the
    symbols do not give is measured, `numeric(term)`, with `evidence` (the certificate's run:
    numbers that check the step); without, it has the dimension of the first line of its class
    that the symbols give, and is measured only where none does."""
    known = {s.number: known_dim(s.rhs, engine) for s in d.steps}
    first = equal_lines(d)
    given: dict[int, tuple[int, int]] = {}  # a class's first step -> (dimension, the first step that gives it)
    for n, k in known.items():
        if k is not None:
            given.setdefault(first[n], (k[0], n))
    out: dict[int, tuple[int, str]] = {}
    for s in d.steps:
        k = known[s.number]
        if k is None and not evidence and first[s.number] in given:
            dim, twin = given[first[s.number]]
            k = dim, f"as ({twin})"  # a line the derivation equates with it
        out[s.number] = k if k is not None else (numeric(s.rhs), "numeric (certificate)")
    return out
