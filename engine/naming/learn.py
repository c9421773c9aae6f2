"""From an identified set to the rule that would prove it (docs: Mathematics, "Naming a set no rule reduces").

Where the last step of a derivation is an intersection `X ∩ Y` (or `X ∩ Y ∩ W` …) of finger
constraints that no rule reduces, and the certificate's search identified the set as Z, the
instance `X ∩ Y = Z` is generalised: every point and direction name becomes a variable, and the
conditions pin the rule to configurations like the hand's: its special relations among the names
the rule uses, stated (`perpendicular(d1, d2)`, `parallel(line(N1, N2), d1)` where the relations
imply them), and `general(N1, …, d1, …)`: no other incidence among them (coincident points,
parallel or perpendicular directions, lines and cross products, coplanar triples of them).
A hand whose relations give the names a special position that the rule does not state does not
match it, the source hand included: where the stated conditions cannot say all the hand has,
nothing is proposed.
The proposal is then property-checked by `rulecheck` at fresh random geometry meeting its
conditions. A rule that holds is printed in the rule language, ready to paste into a `.rules`
file, with a note that it is checked, not proved: a conjecture until someone proves it.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

import numpy as np

from ..algebra.terms import Cross, Dir, LineDir, Meet, Pitch, Product, Pt, Term, has_meet
from ..certificate.conditions import Instance, Uninstantiable, holds, valuation
from ..certificate.rulecheck import check_rule
from ..certificate.verdicts import Verdict
from ..derivation.matching import conditions_hold, hand_context as context
from ..derivation.steps import Status
from ..errors import DexgroupError
from ..rulebook.files import parse_rules
from ..rulebook.ruleset import Condition


@dataclass
class Suggestion:
    """A proposed rule, its text in the rule language and the property check's verdict."""

    rule_id: str
    text: str
    verdict: str  # "holds", "fails" or "cannot-check" (rulecheck's verdicts), or "dropped": it does not read
    evidence: str

    @property
    def holds(self) -> bool:
        return self.verdict == Verdict.HOLDS


def _names(t: Term, points: list, dirs: list) -> None:
    if isinstance(t, (Product, Meet)):
        for p in (t.factors if isinstance(t, Product) else t.parts):
            _names(p, points, dirs)
        return
    for a in t.args:
        if isinstance(a, Pt) and a.name not in points:
            points.append(a.name)
        elif isinstance(a, Dir) and a.name not in dirs:
            dirs.append(a.name)
        elif isinstance(a, LineDir):
            for p in (a.p, a.q):
                if p not in points:
                    points.append(p)
        elif isinstance(a, Cross):
            for d in (a.u, a.v):
                if d not in dirs:
                    dirs.append(d)


def _pitches(t: Term, out: list) -> list:
    """The nonzero numeric pitches of t's screws, in order of appearance, each once."""
    if isinstance(t, (Product, Meet)):
        for p in (t.factors if isinstance(t, Product) else t.parts):
            _pitches(p, out)
        return out
    for a in t.args:
        if isinstance(a, Pitch) and not isinstance(a.value, str) and not a.zero and a.value not in out:
            out.append(a.value)
    return out


def _rename(t: Term, pv: dict, dv: dict, hv: dict | None = None) -> str:
    """The term in the rule language, names replaced by variables (`G(u) · S(A)`), and each pitch
    of `hv` by its pitch variable: a rule learned at pitch 0.3 is not about 0.3."""
    hv = hv or {}
    if isinstance(t, Product):
        return " · ".join(_rename(f, pv, dv, hv) for f in t.factors)
    if isinstance(t, Meet):
        return " ∩ ".join(_rename(p, pv, dv, hv) for p in t.parts)

    def arg(a):
        if isinstance(a, Pt):
            return pv[a.name]
        if isinstance(a, Dir):
            return dv[a.name]
        if isinstance(a, LineDir):
            return f"line({pv[a.p]}, {pv[a.q]})"
        if isinstance(a, Cross):
            return f"cross({dv[a.u]}, {dv[a.v]})"
        if isinstance(a, Pitch):
            return hv.get(a.value, str(a))
        return str(a)

    return t.kind + (f"({', '.join(arg(a) for a in t.args)})" if t.args else "")


def propose(lhs: Meet, name: Term, hand, source: str) -> str | None:
    """The rule text generalising `lhs = name`, or None when it cannot be written (an
    intersection inside a part or inside the name) or its conditions do not hold at the hand."""
    if not isinstance(lhs, Meet) or any(has_meet(p) for p in lhs.parts) or has_meet(name):
        return None
    points: list[str] = []
    dirs: list[str] = []
    for t in (*lhs.parts, name):
        _names(t, points, dirs)
    pv = {p: f"N{k + 1}" for k, p in enumerate(points)}
    dv = {d: f"d{k + 1}" for k, d in enumerate(dirs)}
    ctx = context(hand)
    when = _stated(points, dirs, pv, dv, ctx)
    when.append(f"general({', '.join([*(pv[p] for p in points), *(dv[d] for d in dirs)])})")
    pitches: list = []
    for t in (*lhs.parts, name):
        _pitches(t, pitches)
    hv = {h: f"p{k + 1}" for k, h in enumerate(pitches)}
    when += [f"nonzero({v})" for v in hv.values()]  # a pitch variable matches every pitch but 0
    match = " ∩ ".join(_rename(p, pv, dv, hv) for p in lhs.parts)
    result = _rename(name, pv, dv, hv)
    digest = hashlib.sha1(f"{match} = {result}; {when}".encode()).hexdigest()[:6]
    rule_id = f"learned-{digest}"
    lines = [f'rule {rule_id} "learned from {source}: checked at random geometry, not proved" {{',
             "    family intersection",
             f"    match  {match}",
             f"    gives  {result}"]
    if when:
        lines.append(f"    when   {', '.join(dict.fromkeys(when))}")
    lines += [f'    cite   "proposed by dexgroup from the identified set of {source}; property-checked, not proved"',
              "}"]
    text = "\n".join(lines) + "\n"
    return text if _applies_to_source(text, pv, dv, ctx, hv) else None


def _stated(points, dirs, pv, dv, ctx) -> list[str]:
    """The hand's special relations among the rule's names, as the conditions that state them:
    `parallel` and `perpendicular` between two directions, or between line(P, Q) and a direction,
    where the relations imply them (the forms the property check can draw), each only where the
    ones before do not already force it. What they do not state, `general` excludes."""
    out: list = []
    pairs: list[tuple[tuple[Dir | LineDir, Dir | LineDir], tuple[Dir, Dir]]]
    pairs = [((Dir(a), Dir(dv[a])), (Dir(b), Dir(dv[b]))) for a, b in combinations(dirs, 2)]
    pairs += [((LineDir(p, q), LineDir(pv[p], pv[q])), (Dir(d), Dir(dv[d])))
              for p, q in combinations(points, 2) for d in dirs]
    for (a, va), (b, vb) in pairs:
        for relation in ("parallel", "perpendicular"):
            if getattr(ctx, relation)(a, b):
                c = Condition(relation, (va, vb))
                try:
                    if not _forced_by(out, c):
                        out.append(c)
                except Uninstantiable:
                    pass  # not drawn with the others: left out, so `general` will not hold at the hand
    return [str(c) for c in out]


def _forced_by(stated: list, c) -> bool:
    """Does the condition c hold at every random geometry meeting `stated` (two, seeded)?"""
    kinds = {}
    for x in (*stated, c):
        for a in x.args:
            if isinstance(a, Dir):
                kinds[a.name] = "direction"
            else:
                kinds[a.p] = kinds[a.q] = "point"
    inst = Instance(None, None, kinds, list(stated))
    rng = np.random.default_rng(0)
    return all(holds(c, valuation(inst, rng)) for _ in range(2))


def _applies_to_source(text: str, pv: dict, dv: dict, ctx, hv: dict) -> bool:
    """Do the rule's conditions hold at the hand it was learned from? Where they do not, the hand
    has a special relation among the names that they do not state, and the rule is not proposed."""
    try:
        (rule,) = parse_rules(text, "<learned>")
    except DexgroupError:
        return True  # `suggest` reads it again, and drops it with the note
    binding = {v: Pt(p) for p, v in pv.items()} | {v: Dir(d) for d, v in dv.items()} | {
        v: Pitch(h) for h, v in hv.items()}
    return conditions_hold(rule, binding, ctx) is not None


def _last_pair(d) -> Term | None:
    """The intersection of two finger constraints the last reduction started from: the result
    itself, or, where the common factor came out around an inner intersection, the pair before."""
    if isinstance(d.result, Meet):
        return d.result
    last = d.steps[-1].label
    for s in d.steps:
        if s.label == last and isinstance(s.lhs, Meet):
            return s.lhs
    return None


def suggest(analysis) -> Suggestion | None:
    """Propose and property-check the rule for an identified set whose last step is an
    unreduced intersection (of two parts or more); None where there is nothing to propose."""
    ident = analysis.identification
    if ident is None or ident.status != Status.IDENTIFIED or ident.name is None:
        return None
    pair = _last_pair(analysis.derivation)
    text = propose(pair, ident.name, analysis.hand, f"hand {analysis.hand.name}") if isinstance(pair, Meet) else None
    if text is None:
        return None
    try:
        (rule,) = parse_rules(text, "<suggested>")
    except DexgroupError as exc:  # the learner wrote a rule the language refuses: dropped, with a note
        return Suggestion(text.split()[1], text, "dropped", f"the proposal does not read as a rule: {exc.message}")
    check = check_rule(rule)
    return Suggestion(rule.id, text, check.verdict, check.evidence)


def write_suggestions(path: str | Path, suggestions: list[Suggestion]) -> list[str]:
    """Append the rules that hold to the file (created if missing), never overwriting what is
    there; a rule whose id the file already has is not written again. Returns the ids written."""
    path = Path(path)
    old = path.read_text(encoding="utf-8") if path.exists() else ""
    new = [s for s in suggestions if s.holds and f"rule {s.rule_id} " not in old]
    if not new:
        return []
    body = "".join(f"\n# checked at random geometry, not proved: {s.evidence}\n{s.text}" for s in new)
    with path.open("a", encoding="utf-8") as f:
        f.write(("" if not old or old.endswith("\n") else "\n") + body)
    return [s.rule_id for s in new]
