"""Terms of the displacement algebra: Hervé's subgroups, products and intersections.

Terms are immutable, hashable and canonical on construction, so equality is
structural: `product()` flattens nested products and drops `{I}`; `meet()`
flattens, sorts and removes repeated parts; `line(P, Q)` and `cross(u, v)` put
their two names in natural order (as directions of lines, `line(Q, P)` and
`cross(v, u)` are the same); a screw of pitch 0 is the rotation it is
(`H(N, u, 0)` is `R(N, u)`, `Y(u, 0)` is `G(u)`), so that no pitch variable of a
rule ever matches a zero pitch. A subgroup's dimension is known by
definition; a product's or an intersection's is established by a derivation
step or by the numeric certificate, never assumed here.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Iterator, Union

from lark import Lark, Transformer
from lark.exceptions import UnexpectedInput, VisitError

from .errors import DexgroupError, Span


class _Kept:
    """A term's hash and text, kept beside its fields once computed: terms key the rules'
    memos and are sorted by their text throughout step 5, and both walk the whole tree."""

    def __hash__(self) -> int:
        h = self.__dict__.get("_hash")
        if h is None:
            h = self.__dict__["_hash"] = hash(tuple(getattr(self, f) for f in self.__dataclass_fields__))
        return h

    def __str__(self) -> str:
        s = self.__dict__.get("_str")
        if s is None:
            s = self.__dict__["_str"] = self.render()
        return s

    def __getstate__(self) -> dict:
        # Not the kept hash: a string's hash differs from one process to the next.
        return {k: v for k, v in self.__dict__.items() if k not in ("_hash", "_str")}


@dataclass(frozen=True, order=True)
class Pt:
    """A named point: a joint's point or a contact point."""

    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True, order=True)
class Dir:
    """A named direction (`u1`, `y`)."""

    name: str

    def __str__(self) -> str:
        return self.name


def natural(name: str) -> tuple:
    """Sort key of a name with its numbers compared as numbers (u2 < u10, C5 < T1)."""
    return tuple((0, int(p), "") if p.isdigit() else (1, 0, p) for p in re.split(r"(\d+)", name) if p)


def _ordered(obj, a: str, b: str) -> None:
    """Put the two names of a symmetric argument in natural order (on construction)."""
    x, y = getattr(obj, a), getattr(obj, b)
    if natural(y) < natural(x):
        object.__setattr__(obj, a, y)
        object.__setattr__(obj, b, x)


@dataclass(frozen=True, order=True)
class LineDir:
    """`line(P, Q)`: the direction of the line through two points; `line(Q, P)` is the same."""

    p: str
    q: str

    def __post_init__(self):
        _ordered(self, "p", "q")

    def __str__(self) -> str:
        return f"line({self.p},{self.q})"


@dataclass(frozen=True, order=True)
class Cross:
    """`cross(u, v)`: the direction of u × v, normal to two non-parallel directions;
    as the direction of a line, `cross(v, u)` is the same."""

    u: str
    v: str

    def __post_init__(self):
        _ordered(self, "u", "v")

    def __str__(self) -> str:
        return f"cross({self.u},{self.v})"


@dataclass(frozen=True, order=True)
class Pitch:
    """A screw's pitch: a number, or a name (a hand's symbolic pitch, or a rule's variable)."""

    value: float | str

    @property
    def zero(self) -> bool:
        return not isinstance(self.value, str) and self.value == 0

    def __str__(self) -> str:
        v = self.value
        return f"{v:g}" if isinstance(v, float) else str(v)


Arg = Union[Pt, Dir, LineDir, Cross, Pitch]

# name: (argument kinds, dimension). P(u) is the planar translation ⊥ u (the
# paper's name); S2(N) is the named non-subgroup factor of two rotations about
# tangent axes through the contact point N (a soft finger).
SIGNATURES: dict[str, tuple[str, int]] = {
    "I": ("", 0),
    "R": ("pd", 1),
    "T": ("d", 1),
    "H": ("pdh", 1),
    "C": ("pd", 2),
    "P": ("d", 2),
    "T3": ("", 3),
    "S": ("p", 3),
    "G": ("d", 3),
    "Y": ("dh", 3),
    "X": ("d", 4),
    "D": ("", 6),
    "S2": ("p", 2),
}
SUBGROUPS = tuple(k for k in SIGNATURES if k != "S2")


@dataclass(frozen=True, order=True)
class Sub(_Kept):
    """One of Hervé's 12 subgroups, or the named factor S2(N)."""

    kind: str
    args: tuple = ()

    def __post_init__(self):
        # A screw of pitch 0 is a rotation: H(N, u, 0) = R(N, u), Y(u, 0) = G(u).
        if self.kind == "H" and len(self.args) == 3 and isinstance(self.args[2], Pitch) and self.args[2].zero:
            object.__setattr__(self, "kind", "R")
            object.__setattr__(self, "args", self.args[:2])
        elif self.kind == "Y" and len(self.args) == 2 and isinstance(self.args[1], Pitch) and self.args[1].zero:
            object.__setattr__(self, "kind", "G")
            object.__setattr__(self, "args", self.args[:1])

    @property
    def dim(self) -> int:
        return SIGNATURES[self.kind][1]

    @property
    def is_subgroup(self) -> bool:
        return self.kind != "S2"

    def render(self, ascii: bool = False) -> str:
        return render(self, ascii)

    __hash__ = _Kept.__hash__  # said here, or the dataclass would write its own

    def __repr__(self) -> str:  # at the REPL a term shows itself in the paper's notation
        return str(self)


@dataclass(frozen=True, order=True)
class Product(_Kept):
    """A kinematic constraint A·B·…: the set of products of elements, in order."""

    factors: tuple

    def render(self, ascii: bool = False) -> str:
        return render(self, ascii)

    __hash__ = _Kept.__hash__  # said here, or the dataclass would write its own

    def __repr__(self) -> str:  # at the REPL a term shows itself in the paper's notation
        return str(self)


@dataclass(frozen=True, order=True)
class Meet(_Kept):
    """An intersection A ∩ B that no rule has reduced: kept, never guessed."""

    parts: tuple

    def render(self, ascii: bool = False) -> str:
        return render(self, ascii)

    __hash__ = _Kept.__hash__  # said here, or the dataclass would write its own

    def __repr__(self) -> str:  # at the REPL a term shows itself in the paper's notation
        return str(self)


@dataclass(frozen=True, order=True)
class Var:
    """A rule's variable that stands for a whole term (written `_X` in rules)."""

    name: str
    kind: str = "var"

    @property
    def args(self) -> tuple:
        return ()

    def render(self, ascii: bool = False) -> str:
        return self.name

    def __str__(self) -> str:
        return self.name


Term = Union[Sub, Product, Meet]


class Phrase(str):
    """A sentence about terms: prose with terms or their arguments inside, e.g. the
    assumption `Phrase(LineDir("C1", "C2"), " ∦ ", Dir("y"))`. It is the string of its
    Unicode rendering (it joins, compares and serialises as that text) and keeps its pieces,
    so that each printer writes the terms in its own notation (LaTeX: `C_{1}`)."""

    pieces: tuple

    def __new__(cls, *pieces):
        self = super().__new__(cls, "".join(p if isinstance(p, str) else str(p) for p in pieces))
        self.pieces = pieces
        return self


def render(t, ascii: bool = False) -> str:
    """The paper's notation (`{G(y)}·{S(C1)}`), or plain ASCII (`{G(y)}*{S(C1)}`): the
    printers of engine/printers.py, which dispatch on the term's class."""
    from .printers import TEXT, UNICODE

    return (TEXT if ascii else UNICODE).doprint(t)
IDENTITY = Sub("I")


def product(*terms: Term) -> Term:
    flat: list[Term] = []
    for t in terms:
        if isinstance(t, Product):
            flat.extend(t.factors)
        elif t != IDENTITY:
            flat.append(t)
    if not flat:
        return IDENTITY
    return flat[0] if len(flat) == 1 else Product(tuple(flat))


def meet(*terms: Term) -> Term:
    parts: set[Term] = set()
    for t in terms:
        parts.update(t.parts if isinstance(t, Meet) else (t,))
    if len(parts) == 1:
        return parts.pop()
    return Meet(tuple(sorted(parts, key=str)))


def has_meet(t: Term) -> bool:
    """Is there an intersection anywhere in t (at its top, or inside a product)?"""
    return isinstance(t, Meet) or (isinstance(t, Product) and any(has_meet(f) for f in t.factors))


def factors(t: Term) -> tuple[Term, ...]:
    return t.factors if isinstance(t, Product) else (t,)


def map_args(t: Term, f: Callable[[Arg], Arg], var: Callable[[Var], Term] | None = None) -> Term:
    """t with every argument a of every subgroup replaced by f(a) (and every term
    variable v by var(v), if given), rebuilt through the canonical constructors."""
    if isinstance(t, Product):
        return product(*(map_args(x, f, var) for x in t.factors))
    if isinstance(t, Meet):
        return meet(*(map_args(x, f, var) for x in t.parts))
    if isinstance(t, Var):
        return var(t) if var is not None else t
    return Sub(t.kind, tuple(f(a) for a in t.args))


def note_names(a: Arg, out: dict[str, str]) -> None:
    """Record the names an argument uses with their kind (point, direction, pitch) in `out`."""
    if isinstance(a, Pt):
        out[a.name] = "point"
    elif isinstance(a, Dir):
        out[a.name] = "direction"
    elif isinstance(a, LineDir):
        out[a.p] = out[a.q] = "point"
    elif isinstance(a, Cross):
        out[a.u] = out[a.v] = "direction"
    elif isinstance(a, Pitch) and isinstance(a.value, str):
        out[a.value] = "pitch"


def args_of(t: Term) -> Iterator[Arg]:
    """Every argument of every subgroup in t, left to right."""
    if isinstance(t, (Product, Meet)):
        for x in t.factors if isinstance(t, Product) else t.parts:
            yield from args_of(x)
    elif isinstance(t, Sub):
        yield from t.args


def sub(kind: str, *args) -> Sub:
    """`sub("R", "A1", "u1")`: strings become points or directions by the signature."""
    sig, _ = SIGNATURES[kind]
    out = []
    for want, a in zip(sig, args):
        if isinstance(a, (Pt, Dir, LineDir, Cross, Pitch)):
            out.append(a)
        elif want == "p":
            out.append(Pt(a))
        elif want == "h":
            out.append(Pitch(a))
        else:
            out.append(Dir(a))
    return Sub(kind, tuple(out))


# -- parsing -----------------------------------------------------------------


@lru_cache(maxsize=None)
def _parser() -> Lark:
    from .grammars import parser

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
        return product(*[x for x in c if not isinstance(x, str) or not x in "·*."])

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

    def fail(message, token=None, col=None):
        col = token.column if token is not None and getattr(token, "column", None) else (col or 1)
        raise DexgroupError(
            message,
            path=path,
            span=Span(line=line, column=column + col - 1, end_line=line, end_column=column + col - 1 + (len(str(token)) if token else 1)),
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
