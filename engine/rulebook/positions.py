"""Special positions of a rule: incidences among its pattern's variables that its `when` does not state.

A pattern binds each direction variable to a direction of the hand and each point variable to
a point, and nothing in matching keeps two variables apart: `u` and `v` may be bound to
parallel or perpendicular directions, `A` and `B` to one point, a point `B` onto the axis
`(A, u)` of a factor `R(A, u)`. A rule whose property check drew generic geometry only says
nothing about those bindings (`C(N, u)·P(v) = X(u)` holds unless u ⊥ v). So the check of a
rule (certificate.rulecheck) also draws each single special position here that the `when`
does not exclude, and the engine (derivation.matching) takes a binding that lands on several
at once only where the caller has shown the rule there (`Context.positions`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from itertools import combinations

from ..algebra.terms import Cross, Dir, LineDir, Meet, Product, Pt, Sub, Term, map_args
from .ruleset import Condition, Rule, _variables

AXES = ("R", "H", "C")  # kinds whose first two arguments are an axis: a point and a direction


@dataclass(frozen=True, order=True)
class Position:
    """One incidence: `parallel` (u, v), `perpendicular` (u, v), `same` (A, B: B is A) or
    `on-axis` (B, A, u: B lies on the axis through A along u)."""

    kind: str
    names: tuple[str, ...]

    def __str__(self) -> str:
        n = self.names
        if self.kind == "on-axis":
            return f"{n[0]} on the axis ({n[1]}, {n[2]})"
        return f"{n[0]} {({'parallel': '∥', 'perpendicular': '⊥', 'same': '='})[self.kind]} {n[1]}"


    @property
    def excluded_by(self) -> str:
        """The condition that excludes it, written as a `when` writes it."""
        name = {"parallel": "nonparallel", "perpendicular": "nonperpendicular", "same": "distinct",
                "on-axis": "off-axis"}[self.kind]
        return f"{name}({', '.join(self.names)})"


def _axes(t: Term, out: set) -> set:
    """The (point, direction variable) pairs that are axes of the pattern's factors."""
    if isinstance(t, (Product, Meet)):
        for x in t.factors if isinstance(t, Product) else t.parts:
            _axes(x, out)
    elif isinstance(t, Sub) and t.kind in AXES and isinstance(t.args[1], Dir):
        out.add((t.args[0].name, t.args[1].name))
    return out


def candidates(rule: Rule) -> list[Position]:
    """Every single special position of the rule's pattern, in a fixed order."""
    kinds = _variables(rule.lhs, {})
    dirs = sorted(n for n, k in kinds.items() if k == "direction")
    points = sorted(n for n, k in kinds.items() if k == "point")
    out = [Position(rel, (u, v)) for u, v in combinations(dirs, 2) for rel in ("parallel", "perpendicular")]
    out += [Position("same", (a, b)) for a, b in combinations(points, 2)]
    out += [Position("on-axis", (b, a, u)) for a, u in sorted(_axes(rule.lhs, set())) for b in points if b != a]
    return out


def special(rule: Rule, positions) -> Rule:
    """The rule at the positions: the points of each `same` made one (the second becomes the
    first, in its sides and conditions), each other incidence a condition the check meets."""
    merge = {b: a for p in positions if p.kind == "same" for a, b in [p.names]}

    def name(n: str) -> str:
        while n in merge:
            n = merge[n]
        return n

    def arg(a):
        if isinstance(a, Pt):
            return Pt(name(a.name))
        if isinstance(a, LineDir):
            return LineDir(name(a.p), name(a.q))
        return a

    def cond(c: Condition) -> Condition:
        return Condition(c.name, tuple(arg(a) for a in c.args), c.at)

    extra = []
    for p in positions:
        if p.kind in ("parallel", "perpendicular"):
            extra.append(Condition(p.kind, (Dir(p.names[0]), Dir(p.names[1]))))
        elif p.kind == "on-axis":
            b, a, u = (name(x) for x in p.names)
            extra.append(Condition("parallel", (LineDir(a, b), Dir(u))))
    return dataclasses.replace(rule, lhs=map_args(rule.lhs, arg), rhs=map_args(rule.rhs, arg),
                               conditions=tuple(cond(c) for c in rule.conditions) + tuple(extra))


def stated(rule: Rule) -> set[Position]:
    """The incidences the rule's `when` states (its general position has them)."""
    out = set()
    for c in rule.conditions:
        if c.name in ("parallel", "perpendicular") and all(isinstance(a, Dir) for a in c.args):
            out.add(Position(c.name, tuple(sorted(a.name for a in c.args))))
    return out


def position_at(rule: Rule, b: dict, ctx) -> tuple[Position, ...]:
    """The special positions a binding of the rule's pattern lands on, by the hand's relations
    (a `rulebook.conditions.Context`), but for those its `when` states."""
    out = []
    for p in candidates(rule):
        n = [b.get(x) for x in p.names]
        if any(x is None or isinstance(x, Cross) for x in n):
            continue
        if p.kind == "same":
            hit = n[0] == n[1]
        elif p.kind == "on-axis":
            pb, pa, u = n
            hit = pb != pa and isinstance(pb, Pt) and isinstance(pa, Pt) and ctx.parallel(LineDir(pa.name, pb.name), u)
        else:
            hit = getattr(ctx, p.kind)(n[0], n[1])
        if hit:
            out.append(p)
    known = stated(rule)
    return tuple(p for p in out if p not in known)
