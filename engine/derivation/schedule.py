"""The engine's search policy, as data."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Schedule:
    """The search policy, as data: which rule families are tried where, in what order.

    - `simplify`: a word is rewritten with these families while that makes it simpler
      (`cost`), the simplest result first, ties by rule id; "lattice" is the products of two
      adjacent subgroups that the lattice says are a subgroup, at every place in the word;
    - `lookahead`: these make a word longer (insertion, eq. 5 of the paper); one is taken
      only where a `simplify` rule then makes the word simpler than it was;
    - `intersect`: for two constraints, the families in order; a later family only where
      no rule of an earlier one applies (common-factor after the intersection rules); in one
      group, the rules in table order, then the lattice's meets (of two subgroups, a set with
      itself, a set inside a subgroup);
    - `present`: one rewrite of the final result, the first rule that applies;
    - `budget`: at most this many rewrites of one word."""

    simplify: tuple[str, ...] = ("relation", "lattice", "absorption", "generation")
    lookahead: tuple[str, ...] = ("insertion",)
    intersect: tuple[tuple[str, ...], ...] = (("intersection", "lattice"), ("common-factor",))
    present: tuple[str, ...] = ("presentation",)
    budget: int = 200


SCHEDULE = Schedule()
