"""The calculator: an expression of Hervé's algebra reduced under given relations, step by step.

`simplify(given)` runs the engine of a hand's derivation on one expression: a product is
rewritten by the rules and the lattice's joins while that makes it simpler; an intersection has
each part simplified, then the parts intersected two at a time (rules first, then the
lattice's meets). The result is what the rules and the lattice prove and no more:

- `proved`: a subgroup, or a product of two subgroups that the lattice proves is not one (its
  dimension is less than that of the subgroup it generates), every step a theorem;
- `unreduced`: a product that no rule shortens, not known to be a subgroup or not;
- `unresolved`: an intersection that no rule reduces is left in the result.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..algebra import instances as lattice
from ..algebra.terms import Meet, Phrase, Product, Sub, Term, has_meet
from ..language.given import Given
from ..rulebook.conditions import Context
from ..rulebook.files import rule_set
from .engine import Engine
from .steps import Derivation, Status, cite


@dataclass
class Simplification:
    """A simplified expression: the steps (a Derivation's, without a hand), the result, its
    dimension where the symbols know it, and what the lattice says of a product of two."""

    given: Given
    derivation: Derivation
    rules: tuple = ()
    subgroup: bool | None = None  # the result is a subgroup (True), a product proved not to be one (False)
    generates: Term | None = None  # for a product of two subgroups: the subgroup they generate
    dims: dict = field(default_factory=dict)  # step number -> dimension, where the symbols give it
    certificate: Any = None  # the numbers' comparison of the expression and the result (set by the API)
    checked: str | None = None  # why the numbers did not compare them, where they did not
    turns: bool | None = None  # for a product left: its left-translated tangent space turns (numbers)

    @property
    def result(self) -> Term:
        r = self.derivation.result
        assert r is not None  # simplify sets it
        return r

    @property
    def status(self) -> str:
        if has_meet(self.result):
            return "unresolved"
        return "proved" if self.subgroup is not None else "unreduced"

    @property
    def dim(self) -> int | None:
        return self.dims.get(self.derivation.steps[-1].number)


def _dim(t: Term, engine: Engine) -> int | None:
    """A term's dimension where the symbols give it: a subgroup's, or a product of two subgroups'
    (dim A + dim B − dim(A ∩ B), by the lattice)."""
    if isinstance(t, Sub):
        return t.dim if t.is_subgroup else 2 if t.kind == "S2" else None
    if isinstance(t, Product) and len(t.factors) == 2 and all(isinstance(f, Sub) and f.is_subgroup for f in t.factors):
        ans = lattice.product(*t.factors, engine.ctx)
        return ans.dim if ans is not None else None
    return None


def simplify(given: Given, rules=None, into=Simplification, positions=None) -> Simplification:
    """Reduce the given expression by the rules and the lattice, recording each step (into an
    instance of `into`, a Simplification or a class derived from it). `positions`: the check of a
    user's rule where a binding puts it at several special positions at once (`Context.positions`);
    without it such a rule is not applied there."""
    engine = Engine(None, rule_set(rules), ctx=Context(geometry=given.geometry, normals={}, positions=positions))
    d = Derivation(hand=None)  # type: ignore[arg-type]  # a bare expression: no hand
    t = given.expression
    parts = t.parts if isinstance(t, Meet) else (t,)
    reduced: list[tuple[str, Term, int | None]] = []
    for k, p in enumerate(parts, 1):
        label = f"E{k}" if len(parts) > 1 else "E"
        last: int | None = d.add(label=label, lhs=p, rhs=p, relation="=", rule="given", note="as given").number
        norm = engine.normalize(p)
        if norm != p:
            last = d.add(label=label, lhs=p, rhs=norm, relation="=", rule="relations", premises=(last,),
                         note="directions written by their parallel class, from the given relations").number
        q, last = engine.simplify(d, label, norm, last)
        reduced.append((label, q, last))
    if len(reduced) > 1:
        engine.parallel_reduce(d, reduced)
    else:
        d.result = reduced[0][1]
        d.status = Status.UNRESOLVED if has_meet(d.result) else Status.PROVED
    out = into(given, d, engine.rules)
    r = d.result
    if isinstance(r, Sub) and r.is_subgroup:
        out.subgroup = True
    elif isinstance(r, Product) and len(r.factors) == 2 and all(isinstance(f, Sub) and f.is_subgroup
                                                                for f in r.factors):
        ans = lattice.product(*r.factors, engine.ctx)
        if ans is not None and ans.term is None:  # the lattice proves it is no subgroup
            out.subgroup, out.generates = False, ans.generated
            last = d.steps[-1].number
            gen = ans.generated if isinstance(ans.generated, Sub) else None
            why = Phrase(f"is not a subgroup: its dimension, {ans.dim}, is less than that of the subgroup it generates",
                         *((", ", gen, f" ({gen.dim})") if gen is not None else ()))
            cite(d, ans.fact).add(label="result", lhs=r, rhs=r, relation="=", rule=ans.fact.id, premises=(last,),
                                   assumptions=ans.assumptions, note=why)
    out.dims = {s.number: _dim(s.rhs, engine) for s in d.steps}
    return out
