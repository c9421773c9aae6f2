"""Expressions in the paper's notation read into terms: `{G(y)}·{S(C1)}` (a `--claim`, a rule's
sides, the catalogs' templates), by the grammar `grammar/terms.lark`."""

from __future__ import annotations

from functools import cache
from typing import NoReturn

from lark import Lark, Transformer
from lark.exceptions import UnexpectedInput, VisitError

from ..algebra.terms import SIGNATURES, Cross, Dir, LineDir, Pitch, Pt, Sub, Term, Var, meet, product
from ..errors import DexgroupError, Span
from .grammars import parser


@cache
def _parser() -> Lark:
    return parser("terms", propagate_positions=True)


class _ToTerm(Transformer):
    def __init__(self, fail):
        super().__init__()
        self.fail = fail

    def start(self, c):
        return c[0]

    def meet(self, c):
        return meet(*c)

    def product(self, c):
        return product(*[x for x in c if not isinstance(x, str) or x not in "·*."])

    def subgroup(self, c):
        name, *args = c
        args = [a for a in args if a is not None]
        if str(name).startswith("_") and not args:
            return Var(str(name))
        if name not in SIGNATURES:
            self.fail(f"unknown subgroup '{name}' (known: {', '.join(SIGNATURES)})", name)
        sig, _ = SIGNATURES[name]
        if len(args) != len(sig):
            self.fail(f"{name} takes {len(sig)} argument{'s' if len(sig) != 1 else ''}, not {len(args)}", name)
        out = []
        for want, a in zip(sig, args):
            kind, value = a
            if want == "p" and kind == "name":
                out.append(Pt(value))
            elif want == "d" and kind in ("name", "line", "cross"):
                out.append(Dir(value) if kind == "name" else LineDir(*value) if kind == "line" else Cross(*value))
            elif want == "h" and kind in ("name", "number"):
                out.append(Pitch(value))
            else:
                what = {"p": "a point", "d": "a direction", "h": "a pitch"}[want]
                self.fail(f"argument of {name} should be {what}", name)
        return Sub(str(name), tuple(out))

    def name_arg(self, c):
        return ("name", str(c[0]))

    def line_arg(self, c):
        return ("line", (str(c[0]), str(c[1])))

    def cross_arg(self, c):
        return ("cross", (str(c[0]), str(c[1])))

    def number_arg(self, c):
        return ("number", float(c[0]))


def parse_term(text: str, path: str = "<expression>", line: int = 1, column: int = 1) -> Term:
    """Parse an expression such as `{G(y)}·{S(C1)}`; errors point into `text`."""

    def fail(message, token=None, col=None) -> NoReturn:
        col = token.column if token is not None and getattr(token, "column", None) else (col or 1)
        raise DexgroupError(
            message,
            path=path,
            span=Span(line=line, column=column + col - 1, end_line=line,
                                      end_column=column + col - 1 + (len(str(token)) if token else 1)),
            text="\n" * (line - 1) + " " * (column - 1) + text,
            label="bad-expression",
        )

    try:
        tree = _parser().parse(text)
    except UnexpectedInput as exc:
        fail("cannot read the expression here", col=exc.column)
    try:
        return _ToTerm(fail).transform(tree)
    except VisitError as exc:  # Lark wraps what a Transformer raises
        raise exc.orig_exc from None
    except RecursionError:  # the tree is walked recursively: thousands of nested brackets
        depth = deepest = at = 0
        for i, ch in enumerate(text):
            depth += (ch in "({") - (ch in ")}")
            if depth > deepest:
                deepest, at = depth, i + 1
        fail(f"the expression nests {deepest} brackets deep, too deep to read: write it with fewer", col=at)
