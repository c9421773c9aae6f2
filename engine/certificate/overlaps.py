"""Critical pairs of a rule table (`check-rules --overlaps`): two rules whose left sides overlap.

A word of Hervé's algebra that two rules can both rewrite, one inside or across the other's
pattern, is a critical pair: the derivation's result depends on which fires first unless what
the table makes of the two rewrites is the same. For each pair of product rules here the word is
built from the first rule's pattern (its variables read as names, its stated relations as the
word's) and the second's pattern matched on a window of it, or on its end with the second's
remaining factors appended (their variables kept apart); two intersection rules overlap where
one's pattern matches the other's whole. Both rewrites are simplified by the table as `simplify`
does. Results that differ are compared at random geometry meeting the relations (certificate.given):
equal there, the table only lacks the rule that rejoins them; unequal, one of the two rules is
false there, whatever the property check of each at its own geometry said.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..algebra.terms import Cross, Dir, LineDir, Meet, Pitch, Product, Pt, Term, args_of, product
from ..derivation.matching import conditions_hold, instantiate, match_whole, match_word
from ..derivation.simplify import simplify
from ..errors import DexgroupError
from ..language.given import given
from ..rulebook.conditions import Context
from ..rulebook.ruleset import Rule, _variables
from .given import check
from .verdicts import Verdict


@dataclass(frozen=True)
class Overlap:
    """Two rules that rewrite one word, and what the table makes of each rewrite."""

    first: Rule
    second: Rule
    word: Term
    relations: tuple[str, ...]
    results: tuple[Term, Term]
    verdict: str  # "joins", or where the results differ: "holds" (equal numerically), "fails", "inconclusive",
    # "cannot-check"

    def to_json(self) -> dict:
        return {"rules": [self.first.id, self.second.id], "word": str(self.word), "relations": list(self.relations),
                "results": [str(t) for t in self.results], "verdict": self.verdict}

    @property
    def rejoins(self) -> bool:
        return self.verdict == "joins"

    def __str__(self) -> str:
        given = f" with {', '.join(self.relations)}" if self.relations else ""
        a, b = self.results
        head = f"{self.first.id} and {self.second.id} overlap at {self.word}{given}: "
        if self.rejoins:
            return head + f"both give {a}"
        what = {"holds": "equal at random geometry: the table lacks the rule that rejoins them",
                "fails": "NOT EQUAL at random geometry: one of the two rules is false there",
                "inconclusive": "the numbers do not decide whether they are equal",
                "cannot-check": "not compared: no random geometry met the relations"}[self.verdict]
        return head + f"{self.first.id} first gives {a}, {self.second.id} first gives {b}; {what}"


def _factors(t: Term) -> tuple[Term, ...]:
    return t.factors if isinstance(t, Product) else (t,)


def _names(rule: Rule) -> dict:
    """The identity binding of a rule's variables: each read as a name of its own."""
    out: dict = {}
    for name, kind in _variables(rule.lhs, {}).items():
        out[name] = Pt(name) if kind == "point" else Dir(name) if kind == "direction" else Pitch(name)
    return out


def _apart(rule: Rule, b: dict, taken: set[str]) -> dict:
    """b completed with the rule's unbound variables, renamed apart from the names taken."""
    out = dict(b)
    for name, value in _names(rule).items():
        if name in out:
            continue
        new = name
        while new in taken:
            new += "2"
        taken.add(new)
        out[name] = Pt(new) if isinstance(value, Pt) else Dir(new) if isinstance(value, Dir) else Pitch(new)
    return out


def _relation(c, b: dict) -> str | None:
    """A stated parallel or perpendicular condition under the binding, as a `.hand` relation."""
    if c.name not in ("parallel", "perpendicular"):
        return None

    def text(a) -> str | None:
        if isinstance(a, Dir):
            d = b.get(a.name, a)
            return d.name if isinstance(d, Dir) else None if isinstance(d, Cross) else f"line({d.p}, {d.q})"
        if isinstance(a, LineDir):
            return f"line({b[a.p].name}, {b[a.q].name})"
        return None

    u, v = text(c.args[0]), text(c.args[1])
    return None if u is None or v is None or u == v else f"{c.name} {u} {v}"


def _windows(first: Rule, second: Rule):
    """(word, binding of the second, the first's rewrite, the second's) for each overlap."""
    a, p = _factors(first.lhs), _factors(second.lhs)
    ctx0 = Context(geometry=given("I").geometry, normals={})
    if isinstance(first.lhs, Meet) or isinstance(second.lhs, Meet):
        if isinstance(first.lhs, Meet) and isinstance(second.lhs, Meet) and first.id < second.id:
            b = match_whole(second.lhs, first.lhs, {}, ctx0)
            if b is not None:
                yield first.lhs, b, first.rhs, None
        return
    taken = {x.name if not isinstance(x, Pitch) else str(x.value) for x in _names(first).values()}
    for i in range(len(a) - len(p) + 1):  # the second inside the first
        if len(p) == len(a) and first.id >= second.id:
            break  # the same pattern: once per pair
        b = match_word(p, a[i:i + len(p)], {}, ctx0)
        if b is not None:
            yield first.lhs, b, first.rhs, (a[:i], a[i + len(p):])
    for k in range(1, min(len(a), len(p))):  # the first's end is the second's start
        b = match_word(p[:k], a[len(a) - k:], {}, ctx0)
        if b is not None:
            b = _apart(second, b, set(taken))
            rest = tuple(instantiate(f, b) for f in p[k:])
            yield product(*a, *rest), b, product(first.rhs, *rest), (a[:len(a) - k], ())


def overlaps(first: Rule, second: Rule, table) -> list[Overlap]:
    """The critical pairs of two rules (the first's pattern with the second's over it)."""
    if any(k == "term" for r in (first, second) for k in _variables(r.lhs, {}).values()):
        return []  # a term variable (`_H`) matches any word: no finite word stands for its overlaps
    out = []
    for word, b, by_first, around in _windows(first, second):
        b = _apart(second, b, {a.name for a in args_of(word) if isinstance(a, (Pt, Dir))})
        ident = _names(first)
        rels = [r for c in first.conditions if (r := _relation(c, ident)) is not None]
        rels += [r for c in second.conditions if (r := _relation(c, b)) is not None]
        rels = list(dict.fromkeys(rels))
        try:
            g = given(str(word), rels)
        except DexgroupError:
            continue  # the two rules' relations cannot hold together
        ctx = Context(geometry=g.geometry, normals={})
        if conditions_hold(first, ident, ctx) is None or conditions_hold(second, b, ctx) is None:
            continue
        by_second = instantiate(second.rhs, b) if around is None else product(*around[0], instantiate(second.rhs, b),
                                                                                *around[1])
        results = tuple(simplify(given(str(t), rels), table).result for t in (by_first, by_second))
        ra, rb = results
        if ra == rb:
            verdict = "joins"
        else:
            cmp = check(ra, rb, g.relations)
            verdict = Verdict.CANNOT_CHECK if cmp is None else cmp.verdict
        out.append(Overlap(first, second, word, tuple(rels), (ra, rb), str(verdict)))
    return out


def table_overlaps(mine, table) -> list[Overlap]:
    """Every critical pair of a rule of `mine` with a rule of the table (itself included), each once."""
    out = []
    seen = set()
    for r in mine:
        for s in table:
            for first, second in ((r, s), (s, r)):
                if (first.id, second.id) in seen:
                    continue
                seen.add((first.id, second.id))
                out += overlaps(first, second, table)
    return out
