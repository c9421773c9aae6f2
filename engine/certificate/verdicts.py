"""The certificate's answers, as types: a check's verdict, where a sampled element lies, and the
local analysis's. Their values
are the words the JSON and the text print (a `StrEnum` is its value as a string)."""

from __future__ import annotations

from enum import StrEnum


class _Word(StrEnum):
    def __repr__(self) -> str:  # at the REPL, the word the JSON and the text print
        return repr(self.value)


class Verdict(_Word):
    """What a numeric check says: of a comparison, a step, a membership, a rule's property check."""

    HOLDS = "holds"
    FAILS = "fails"
    INCONCLUSIVE = "inconclusive"  # the numbers cannot decide
    CANNOT_CHECK = "cannot-check"  # a rule the property check cannot instantiate or measure


class Located(_Word):
    """Where the solves of `numeric.locate` put a sampled element: found in the set; `OUT`, a
    definite counterexample (every solve settled away from it); `UNKNOWN`, a solve stopped
    before it settled."""

    IN = "in"
    OUT = "out"
    UNKNOWN = "unknown"


class LocalVerdict(_Word):
    """What the local analysis at the grasp finds (`higher_order.Local.verdict`)."""

    RIGID_FIRST_ORDER = "rigid-first-order"
    RIGID = "rigid"
    FINITE = "finite"
    FINITE_IMAGE = "finite-image"
    BRANCH_POINT = "branch-point"
    CONE = "cone"
    UNDECIDED = "undecided"
