"""A derivation as data: its numbered steps, each with its rule, premises and assumptions, and
what each rule was tried on."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING, Protocol

from ..algebra.terms import Term, factors, product
from ..hand.model import Hand
from ..rulebook.ruleset import Rule

if TYPE_CHECKING:
    from .graph import ConstraintGraph


@dataclass(frozen=True)
class Step:
    number: int
    label: str  # what the step is about: "S1", "P1", "contact C1" …
    lhs: Term
    rhs: Term
    relation: str  # "=" or "⊆"
    rule: str  # rule id, or "contact", "relations", "serial", "unreduced"
    premises: tuple[int, ...] = ()
    assumptions: tuple[str, ...] = ()
    dim: int | None = None  # where a step knows it (a contact's first-order step)
    dim_how: str = ""
    note: str = ""
    # A rewrite inside a product: the factors `window` the rule replaced by `replaced`.
    window: Term | None = None
    replaced: Term | None = None

    def local(self) -> tuple[Term, Term] | None:
        """(window, replaced) when the step is a rewrite of consecutive factors of its lhs and
        its rhs is exactly the lhs with them replaced (checked here, by the terms): then the
        step holds wherever window = replaced holds, since A·W·B = A·W'·B when W = W'."""
        if self.window is None or self.replaced is None:
            return None
        fs, ws = factors(self.lhs), factors(self.window)
        k = len(ws)
        for i in range(len(fs) - k + 1):
            if fs[i : i + k] == ws and product(*fs[:i], self.replaced, *fs[i + k :]) == self.rhs:
                return self.window, self.replaced
        return None


@dataclass
class RuleCount:
    """How often a rule was tried (its pattern put against a word or a pair), matched
    (the pattern fitted) and failed a condition (matched, but a side condition failed)."""

    tried: int = 0
    matched: int = 0
    failed: int = 0
    failed_on: dict = field(default_factory=dict)  # condition -> how often it was the one that failed

    def to_json(self) -> dict:
        return {"tried": self.tried, "matched": self.matched, "failed_condition": self.failed,
                "failed_on": dict(sorted(self.failed_on.items()))}


class Status(StrEnum):
    """How a result is known (JSON `status`): by the rules (`proved`; `bound`, an outer bound
    from coupled fingers' uncoupled chains; `unresolved`, an intersection no rule reduces), or
    where they stop, what the certificate finds (`rigid` at first order, `certified` by the local
    analysis, `identified` or `unnamed` by the identification, `contradicted` by the numbers)."""

    PROVED = "proved"
    BOUND = "bound"
    UNRESOLVED = "unresolved"
    RIGID = "rigid"
    CERTIFIED = "certified"
    IDENTIFIED = "identified"
    UNNAMED = "unnamed"
    CONTRADICTED = "contradicted"

    def __repr__(self) -> str:  # at the REPL, the word the JSON and the text print
        return repr(self.value)


@dataclass
class Derivation:
    hand: Hand
    steps: list[Step] = field(default_factory=list)
    fingers: dict[str, Term] = field(default_factory=dict)  # finger -> its reduced constraint
    result: Term | None = None
    status: Status = Status.PROVED  # or UNRESOLVED
    locked: frozenset[str] = frozenset()
    # "⊆" when a finger has coupled joints: its uncoupled chain, derived here, is only an
    # outer bound of its set (a coupled pair of rotations is not a subgroup)
    relation: str = "="
    rule_counts: dict[str, RuleCount] = field(default_factory=dict)  # rule id -> counts, this derivation's work
    facts: dict = field(default_factory=dict)  # id -> the lattice's facts its steps cite (algebra.lattice.Fact)
    # the graph of kinematic constraints and the reductions that derive the set (step 3 and 4's
    # record: derivation.graph.ConstraintGraph); None in a scratch derivation (step 5's)
    graph: ConstraintGraph | None = None

    def add(self, **kw) -> Step:
        # a constraint that took no step of its own (a graph's bare fingertip) is no premise
        kw["premises"] = tuple(p for p in kw.get("premises", ()) if p is not None)
        s = Step(number=len(self.steps) + 1, **kw)
        self.steps.append(s)
        return s

    def scope(self, rules) -> str:
        """'global' where every rule and lattice fact its steps use is an identity of sets, else
        'local': the derived set equals the object's near the grasp (rules/*.rules, `scope`)."""
        by_id: dict = {}
        for r in rules or ():
            by_id.setdefault(r.id, r)
        by_id.update(self.facts)
        used = [by_id[s.rule] for s in self.steps if s.rule in by_id]
        return "global" if all(getattr(r, "scope", "local") == "global" for r in used) else "local"

    def explain_rules(self, rules, always=()) -> list[dict]:
        """Per rule of `rules`, in table order, what this derivation did with it: those it
        tried, and those of `always` (a user's rules) even if never tried."""
        used = {s.rule for s in self.steps}
        out = []
        for r in rules:
            c = self.rule_counts.get(r.id)
            if (c is None or not c.tried) and r.id not in always:
                continue
            c = c or RuleCount()
            out.append({"id": r.id, "file": r.path, "line": r.line, "used": r.id in used, **c.to_json()})
        return out


class Steps(Protocol):
    """What records steps: a `Derivation`, or a contact type's (derivation.contacts)."""

    def add(self, **kw) -> Step: ...


class Unkept:
    """Steps that are not kept: for the work whose result alone is asked (step 5)."""

    def add(self, **kw) -> Step:
        return Step(number=0, **kw)


class Scratch(Unkept, Derivation):
    """A derivation whose steps are not kept."""


def cite(d, rule):
    """The derivation, with the lattice fact a step rests on kept beside the rules (printers list
    both under "rules used")."""
    if not isinstance(rule, Rule) and hasattr(d, "facts"):
        d.facts.setdefault(rule.id, rule)
    return d
