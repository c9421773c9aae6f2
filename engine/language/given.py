"""What a `simplify` is given: an expression of Hervé's algebra and relations between its
directions, written as a `.hand` file writes them (`parallel u v`, `perpendicular v u w`,
`parallel line(A, B) u` for B on the axis through A along u).

`given(expression, relations)` reads both and closes the relations into the knowledge base the
engine decides by. The palm's x, y, z are orthonormal, as in every hand; any other name the
relations do not relate is generic. Errors point into the text as given: the expression, or the
relation (the `<given>` argument, counted from 1).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from lark.exceptions import UnexpectedInput

from ..algebra.geometry import Contradiction, Geometry
from ..algebra.terms import Cross, Dir, LineDir, Pt, Term, args_of
from ..errors import DexgroupError, Span, did_you_mean
from ..hand.model import DirectionName, Line, Relation
from .expressions import parse_term
from .parser import _syntax_error, hand_parser
from .validate import add_relations

# A relation is read inside a hand: the grammar has no other place for it.
_OPEN = 'hand "given" {\n'


@dataclass(frozen=True)
class Given:
    """The expression, the relations as written, and their closed knowledge base."""

    expression: Term
    relations: tuple[Relation, ...]
    texts: tuple[str, ...]
    geometry: Geometry


def _fail(message: str, path: str, text: str, column: int = 1, width: int = 0, label: str = "bad-relation"):
    """An error on the relation's one line, under `width` characters from `column` (all, if 0)."""
    end = column + (width or max(len(text) - column + 1, 1))
    return DexgroupError(message, path=path, span=Span(line=1, column=column, end_line=1, end_column=end),
                         text=text, label=label)


def relation(text: str, path: str = "<given>") -> Relation:
    """One relation, as a line of a `.hand` file writes it."""
    wrapped = _OPEN + text + "\n}"
    try:
        raw: Any = hand_parser().parse(wrapped)  # the parser's transformer makes it a hand
    except UnexpectedInput as exc:
        word = text.split()[0] if text.split() else ""
        if getattr(exc, "line", 2) == 2 and getattr(exc, "column", 1) == 1 + len(text) - len(text.lstrip()):
            raise _fail("a relation begins with `parallel` or `perpendicular`"
                        + did_you_mean(word, ("parallel", "perpendicular")), path, text, exc.column, len(word),
                        "syntax") from None
        err = _syntax_error(exc, wrapped, path)
        if err.span.line != 2:  # at the wrapper's brace: the relation ends too soon
            message = err.message.split(";", 1)
            raise _fail("the relation ends too soon" + (f";{message[1]}" if len(message) > 1 else ""), path, text,
                        len(text) + 1, 1, "syntax") from None
        err.span = Span(line=1, column=err.span.column, end_line=1, end_column=err.span.end_column)
        err.message = err.message.replace("'}' or ", "").replace(", '}'", "").replace(" or '}'", "")  # the wrapper's
        err.text, err.notes = text, []
        raise err from None
    if len(raw.statements) != 1 or not isinstance(raw.statements[0], Relation):
        raise _fail("a given relation is one `parallel a b …` or `perpendicular a b …` line", path, text)
    return raw.statements[0]


def _model(d):
    return DirectionName(name=d.name) if isinstance(d, Dir) else Line(p=d.p, q=d.q)


def given(expression: str, relations=(), path: str = "<expression>") -> Given:
    """Read the expression and its relations, and close the relations into a knowledge base."""
    term = parse_term(expression, path=path)
    points = {a.name for a in args_of(term) if isinstance(a, Pt)}
    rels = []
    for k, text in enumerate(relations, 1):
        where = f"<given {k}>" if len(relations) > 1 else "<given>"
        r = relation(text, where)
        for d in r.terms:
            if isinstance(d, DirectionName) and d.name in points:
                raise _fail(f"{d.name} is a point of the expression; a relation is between directions "
                            f"(B on the axis through A along u: `parallel line(A, B) u`)", where, text,
                            text.find(d.name) + 1, len(d.name))
        rels.append(r)
    g = Geometry.palm()
    for a in args_of(term):
        if isinstance(a, (Dir, LineDir)):
            g.add_term(_model(a))
        elif isinstance(a, Cross):
            g.add_term(DirectionName(name=a.u))
            g.add_term(DirectionName(name=a.v))
    add_relations(g, rels)
    try:
        g.close()
    except Contradiction as c:
        why = "; ".join(sorted(n.message for n in c.reasons))
        raise DexgroupError(f"contradictory relations: {c.a} would be both parallel and perpendicular to {c.b} "
                            f"({why})", path="<given>", label="contradiction") from None
    return Given(term, tuple(rels), tuple(relations), g.freeze())
