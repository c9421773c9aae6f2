"""Matching a rule's pattern against terms, binding its variables, deciding its side
conditions, and the normal form of directions: what the engine does with one rule."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from ..algebra.terms import Cross, Dir, LineDir, Pitch, Pt, Sub, Term, Var, factors, map_args, product
from ..hand.model import DirectionName, Hand, Line
from ..language.validate import geometry
from ..resources import data_dir
from ..rulebook.conditions import CONDITIONS, Context, Positions
from ..rulebook.positions import position_at
from ..rulebook.ruleset import Rule
from .steps import RuleCount


def _bind_dir(pat, arg, b: dict, ctx: Context) -> dict | None:
    if isinstance(pat, Dir):
        if pat.name in b:
            return b if ctx.parallel(b[pat.name], arg) else None
        return {**b, pat.name: arg}
    if isinstance(pat, LineDir) and isinstance(arg, LineDir):
        for p, q in ((arg.p, arg.q), (arg.q, arg.p)):
            nb = _bind_pt(Pt(pat.p), Pt(p), b)
            nb = nb and _bind_pt(Pt(pat.q), Pt(q), nb)
            if nb is not None:
                return nb
    return None


def _bind_pt(pat: Pt, arg, b: dict) -> dict | None:
    if not isinstance(arg, Pt):
        return None
    if pat.name in b:
        return b if b[pat.name] == arg else None
    return {**b, pat.name: arg}


def match_sub(pat, t, b: dict, ctx: Context) -> dict | None:
    if isinstance(pat, Var):
        if pat.name in b:
            return b if b[pat.name] == t else None
        return {**b, pat.name: t}
    if not isinstance(t, Sub) or pat.kind != t.kind:
        return None
    for pa, ta in zip(pat.args, t.args):
        nb: dict | None
        if isinstance(pa, Pt):
            nb = _bind_pt(pa, ta, b)
        elif isinstance(pa, Pitch):
            if isinstance(pa.value, str):  # a pitch variable never matches a zero pitch
                nb = {**b, pa.value: ta} if b.get(pa.value, ta) == ta and not ta.zero else None
            else:
                nb = b if pa == ta else None
        else:
            nb = _bind_dir(pa, ta, b, ctx)
        if nb is None:
            return None
        b = nb
    return b


def match_word(pats, ts, b: dict, ctx: Context) -> dict | None:
    for p, t in zip(pats, ts):
        nb = match_sub(p, t, b, ctx)
        if nb is None:
            return None
        b = nb
    return b


def match_whole(pat: Term, t: Term, b: dict, ctx: Context) -> dict | None:
    """Match a pattern against a whole term: a term variable, or a word of the same length.
    A term variable that ends a product pattern stands for the rest of the word (one
    factor or more), so `_H · _A` matches any word of two factors or more."""
    if isinstance(pat, Var):
        return match_sub(pat, t, b, ctx)
    pats, fs = factors(pat), factors(t)
    if len(pats) > 1 and isinstance(pats[-1], Var) and len(fs) >= len(pats):
        k = len(pats) - 1
        nb = match_word(pats[:k], fs[:k], b, ctx)
        return nb if nb is None else match_sub(pats[-1], product(*fs[k:]), nb, ctx)
    if len(pats) != len(fs):
        return None
    return match_word(pats, fs, b, ctx)


class _NotApplicable(Exception):
    pass


def bind(a, b: dict):
    """A rule's argument (in a result or a condition) under the bindings b."""
    if isinstance(a, (Pt, Dir, Var)):
        return b[a.name]
    if isinstance(a, LineDir):
        return LineDir(b[a.p].name, b[a.q].name)
    if isinstance(a, Cross):
        u, v = b[a.u], b[a.v]
        if not (isinstance(u, Dir) and isinstance(v, Dir)):
            raise _NotApplicable  # cross(…) of a bound line(P, Q): not written
        return Cross(u.name, v.name)
    if isinstance(a, Pitch) and isinstance(a.value, str):
        return b[a.value]
    return a


def instantiate(t: Term, b: dict) -> Term:
    return map_args(t, lambda a: bind(a, b), lambda v: b[v.name])


def conditions_hold(rule: Rule, b: dict, ctx: Context, count: RuleCount | None = None) -> tuple[str, ...] | None:
    """The assumptions the rule needs under bindings b, or None if a condition fails."""
    out = []
    for c in rule.conditions:
        spec = CONDITIONS[c.name]
        whole = {"condition": c, "rule": rule} if spec.whole else {}
        try:
            ok, assumption = spec.decide(ctx, *(bind(a, b) for a in c.args), **whole)
        except _NotApplicable:
            ok, assumption = False, None
        if not ok:
            if count is not None:
                count.failed += 1
                count.failed_on[str(c)] = count.failed_on.get(str(c), 0) + 1
            return None
        if assumption:
            out.append(assumption)
    if not shown(rule, b, ctx):
        if count is not None:
            count.failed += 1
            count.failed_on["special position"] = count.failed_on.get("special position", 0) + 1
        return None
    return tuple(out)


def shown(rule: Rule, b: dict, ctx: Context) -> bool:
    """Has the rule been shown to hold at the special positions the binding puts its variables in
    (rulebook.positions)? A shipped rule is a theorem whose proof covers every position its `when`
    allows (and the test-suite checks each single one); a user's rule is checked at each single
    one when it is loaded, and at several at once only where the caller checks it there
    (`Context.positions`)."""
    if shipped(rule.path):
        return True
    at = position_at(rule, b, ctx)
    return len(at) <= 1 or (ctx.positions is not None and ctx.positions(rule, *at))


@cache
def shipped(path: str) -> bool:
    """Is this rule file one of the shipped tables (rules/*.rules)?"""
    return bool(path) and Path(path).parent == data_dir("rules")


# -- normal form of directions ---------------------------------------------

def normalize(t: Term, ctx: Context) -> Term:
    """Write every direction as its parallel class's representative (a palm
    direction where there is one), as the paper writes R(A1, y) for u1 ∥ y;
    cross(u, v) becomes a direction known to be perpendicular to both."""
    g = ctx.geometry

    def arg(a):
        if isinstance(a, Dir):
            r = g.representative(DirectionName(name=a.name))
            return Dir(r.name) if hasattr(r, "name") else LineDir(r.p, r.q)
        if isinstance(a, LineDir):
            r = g.representative(Line(p=a.p, q=a.q))
            return Dir(r.name) if hasattr(r, "name") else a
        if isinstance(a, Cross):
            for probe in ctx.directions():
                if ctx.perpendicular(probe, Dir(a.u)) and ctx.perpendicular(probe, Dir(a.v)):
                    return arg(probe)
            return a
        return a

    return map_args(t, arg)


def cost(t: Term) -> tuple:
    """Lower is simpler: fewer non-subgroup factors, fewer factors, fewer parameters."""
    fs = factors(t)
    return (sum(1 for f in fs if isinstance(f, Sub) and not f.is_subgroup), len(fs), sum(f.dim for f in fs if isinstance(f, Sub)))


def hand_context(hand: Hand, positions: Positions | None = None) -> Context:
    """What the rules' conditions may ask of the hand: its knowledge base, its contacts' normals,
    and `positions`, its check of a rule at several special positions at once."""
    normals = {f.contact.name: f.contact.normal.name for f in hand.fingers if f.contact.normal is not None}
    return Context(geometry=geometry(hand), normals=normals, hand=hand, positions=positions)
