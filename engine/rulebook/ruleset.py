"""Rule tables: theorems about displacement sets, kept as data in `rules/*.rules`.

A rule says `lhs = rhs` (or `lhs ⊆ rhs`) for every geometry meeting its side
conditions. The engine only ever rewrites with rules; each rule has a numeric
property test (dexgroup.certificate.rulecheck) that instantiates random geometry
meeting its conditions and checks both sides agree. Rules and their conditions keep
where they stand in their file, so that a check can point at them. Reading rule files
is `files.py`; what a condition means is `conditions.py`.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

from ..algebra.terms import Cross, Dir, LineDir, Meet, Pitch, Product, Pt, Sub, Term, Var, map_args, note_names
from ..errors import NOWHERE, Span

SCOPES = ("global", "local")  # an identity of sets; equal near the identity (the grasp)
FAMILIES = ("relation", "absorption", "insertion", "generation", "intersection", "common-factor", "presentation")


def _arg_text(a) -> str:
    if isinstance(a, LineDir):
        return f"line({a.p}, {a.q})"
    if isinstance(a, Cross):
        return f"cross({a.u}, {a.v})"
    return str(a)


@dataclass(frozen=True)
class Condition:
    """A side condition as the rule states it: a registered name (engine/conditions.py)
    and typed arguments over the rule's variables (Pt, Dir, LineDir, Cross, Pitch, Var)."""

    name: str
    args: tuple
    at: tuple = field(default=(0, 0, 0, 0), compare=False)  # where it stands in its `when` clause

    @property
    def span(self) -> Span:
        return _span_from(self.at)

    def __str__(self) -> str:
        return f"{self.name}({', '.join(map(_arg_text, self.args))})"


@dataclass(frozen=True)
class Rule:
    id: str
    name: str
    family: str
    lhs: Term
    rhs: Term
    relation: str  # "=" or "⊆"
    conditions: tuple[Condition, ...]
    cite: str  # the citations as text ("Hervé (1978); Rojas & Dollar (2016), eq. (5)")
    refs: tuple = ()  # the citations: (key of the shipped bibliography, locator), or ("", free text)
    scope: str = "local"  # "global": the sides are equal as sets; "local": near the identity
    proof: str = ""  # its proof, as the rule file gives it; "" where it is checked numerically only
    path: str = ""
    line: int = 0
    # Where the rule's id and clauses stand: (("rule", (line, column, end line, end column)), …).
    spans: tuple = field(default=(), compare=False)

    def span(self, what: str = "rule") -> Span:
        """The span of the rule's id ("rule") or of a clause's expression ("match", "gives", …)."""
        spans = dict(self.spans)
        at = spans.get(what, spans.get("rule"))
        return NOWHERE if at is None else _span_from(at)

    @property
    def statement(self) -> str:
        """What the rule states: its two sides, their relation, its conditions and its scope."""
        when = f" if {', '.join(map(str, self.conditions))}" if self.conditions else ""
        near = " (near the identity)" if self.scope == "local" and self.relation == "=" else ""
        return f"{self.lhs} {self.relation} {self.rhs}{near}{when}"

    def __str__(self) -> str:
        when = f"  if {', '.join(map(str, self.conditions))}" if self.conditions else ""
        return f"[{self.id}] {self.lhs} {self.relation} {self.rhs}{when}"


def _variables(t: Term, out: dict[str, str]) -> dict[str, str]:
    """Variable names of a pattern with their kind: point, direction, pitch, term."""

    def arg(a):
        note_names(a, out)
        return a

    def var(v):
        out[v.name] = "term"
        return v

    map_args(t, arg, var)
    return out


class RuleSet:
    """A compiled rule table: frozen, equal and hashed by content (the rules, in table
    order, which decides which rule is taken first), owning its index.

    It behaves as the tuple of its rules (iteration, `len`, `+`, `in`)."""

    __slots__ = ("_hash", "_indexes", "digest", "rules")
    rules: tuple[Rule, ...]
    digest: str
    _hash: int
    _indexes: dict

    def __init__(self, rules=()):
        rules = tuple(rules)
        h = hashlib.sha256()
        for r in rules:  # what a rule says, not where it stands
            h.update(repr((r.id, r.name, r.family, _term_data(r.lhs), r.relation, _term_data(r.rhs),
                           [(c.name, [_arg_data(a) for a in c.args]) for c in r.conditions], r.cite, r.refs,
                           r.scope, r.proof)).encode())
        object.__setattr__(self, "rules", rules)
        object.__setattr__(self, "digest", h.hexdigest())
        object.__setattr__(self, "_hash", hash(self.digest))
        object.__setattr__(self, "_indexes", {})

    @classmethod
    def of(cls, rules) -> RuleSet:
        """`rules` as a RuleSet (itself, if it is one); `files.rule_set` reads None as the
        shipped tables."""
        return rules if isinstance(rules, RuleSet) else cls(rules)

    def __setattr__(self, name, value):
        raise AttributeError("a RuleSet is frozen")

    def __eq__(self, other) -> bool:
        return isinstance(other, RuleSet) and other.digest == self.digest

    def __hash__(self) -> int:
        return self._hash

    def __iter__(self):
        return iter(self.rules)

    def __len__(self) -> int:
        return len(self.rules)

    def __getitem__(self, i):
        return self.rules[i]

    def __add__(self, other) -> RuleSet:
        return RuleSet(self.rules + tuple(other))

    def __radd__(self, other) -> RuleSet:
        return RuleSet(tuple(other) + self.rules)

    def __repr__(self) -> str:
        return f"<RuleSet of {len(self.rules)} rules, {self.digest[:12]}>"

    def by_id(self, rid: str) -> Rule:
        for r in self.rules:
            if r.id == rid:
                return r
        raise KeyError(rid)

    def index(self, what: str, families: tuple[str, ...]) -> dict[str | None, list]:
        """The `=` rules of `families` whose pattern is a product (`what="product"`) or an
        intersection ("meet"), keyed by the kind of their pattern's first factor (None for a
        term variable), as (position in the table, rule): a word can match a rule only at a
        factor of that kind."""
        key = (what, families)
        hit = self._indexes.get(key)
        if hit is None:
            hit = {}
            for n, r in enumerate(self.rules):
                if r.family not in families or r.relation != "=" or isinstance(r.lhs, Meet) != (what == "meet"):
                    continue
                heads = {_head(p) for p in r.lhs.parts} if isinstance(r.lhs, Meet) else {_head(r.lhs)}
                for h in heads:
                    hit.setdefault(h, []).append((n, r))
            self._indexes[key] = hit
        return hit


def _head(t: Term) -> str | None:
    """What a pattern's first factor needs of a term's: its kind (None for a term variable)."""
    f = t.factors[0] if isinstance(t, Product) else t
    return f.kind if isinstance(f, Sub) else None


# -- rules as data: what a rule set's digest hashes, and what the cache of a rule file keeps --

def _term_data(t):
    if isinstance(t, Product):
        return ["*", [_term_data(f) for f in t.factors]]
    if isinstance(t, Meet):
        return ["&", [_term_data(p) for p in t.parts]]
    if isinstance(t, Var):
        return ["v", t.name]
    return ["S", t.kind, [_arg_data(a) for a in t.args]]


def _arg_data(a):
    if isinstance(a, Pt):
        return ["p", a.name]
    if isinstance(a, Dir):
        return ["d", a.name]
    if isinstance(a, LineDir):
        return ["l", a.p, a.q]
    if isinstance(a, Cross):
        return ["x", a.u, a.v]
    if isinstance(a, Pitch):
        return ["h", a.value]
    if isinstance(a, Var):
        return ["v", a.name]
    raise TypeError(a)


ARGS = {"p": Pt, "d": Dir, "l": LineDir, "x": Cross, "h": Pitch, "v": Var}


def _term_from(x):
    tag = x[0]
    if tag == "*":
        return Product(tuple(_term_from(f) for f in x[1]))
    if tag == "&":
        return Meet(tuple(_term_from(p) for p in x[1]))
    if tag == "v":
        return Var(x[1])
    return Sub(x[1], tuple(ARGS[a[0]](*a[1:]) for a in x[2]))


def _span_from(x) -> Span:
    return Span(line=x[0], column=x[1], end_line=x[2], end_column=x[3])
