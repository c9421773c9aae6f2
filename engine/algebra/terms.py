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
import unicodedata
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar


class _Kept:
    """A term's hash, order key and text, kept beside its fields once computed: terms key
    the rules' memos and are sorted throughout step 5, and each walks the whole tree."""

    __dataclass_fields__: ClassVar[dict]

    def render(self, ascii: bool = False) -> str:
        raise NotImplementedError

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

    @cached_property
    def key(self) -> tuple:
        """The term's place in the canonical order (`order`), by its structure alone."""
        if isinstance(self, Meet):
            return _joined(self.parts)
        return tuple(_factor_key(f) for f in (self.factors if isinstance(self, Product) else (self,)))

    def __getstate__(self) -> dict:
        # Not the kept hash: a string's hash differs from one process to the next.
        return {k: v for k, v in self.__dict__.items() if k not in ("_hash", "_str", "key")}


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


Arg = Pt | Dir | LineDir | Cross | Pitch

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

    @property
    def key(self) -> tuple:
        return ((1, self.name),)


Term = Sub | Product | Meet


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
    printers at the end of this module, which dispatch on the term's class."""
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
    return Meet(tuple(sorted(parts, key=order)))


def order(t: Term | Var) -> tuple:
    """The canonical order of terms (a meet's parts, step 4's constraints), by structure, not
    by any printer: a term is the sequence of its factors, compared factor by factor (a term
    before the products it begins), an intersection the sequence of its parts; a factor is an
    intersection, a rule's term variable or a subgroup, in that order; subgroups by kind, then
    arguments (names as strings, `line(P, Q)`
    and `cross(u, v)` tagged to fall among the names where their text would, numeric pitches
    by value, before named ones). It agrees with the order of their text in the paper's
    notation, which it replaces, wherever the engine compared terms: no printed result moved."""
    return t.key


_BETWEEN, _END = (-2,), (-1,)  # a meet's parts: before any factor, as " ∩ " and ")" are in its text


def _joined(parts: tuple) -> tuple:
    """A meet's parts in sequence, each followed by `_BETWEEN` but the last."""
    out: tuple = ()
    for i, p in enumerate(parts):
        out += ((_BETWEEN,) if i else ()) + order(p)
    return out


def _factor_key(f) -> tuple:
    if isinstance(f, Meet):  # written (A ∩ B) inside a product
        return (0, _joined(f.parts) + (_END,))
    if isinstance(f, Var):
        return (1, f.name)
    return (2, f.kind, tuple(_arg_key(a) for a in f.args))


def _arg_key(a: Arg) -> tuple:
    if isinstance(a, (Pt, Dir)):
        return (a.name,)
    if isinstance(a, LineDir):
        return ("line(", a.p, a.q)
    if isinstance(a, Cross):
        return ("cross(", a.u, a.v)
    return ("", 0, a.value, "") if isinstance(a.value, float) else ("", 1, 0.0, a.value)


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


# -- notation: the printers of terms and prose ---------------------------------------------
# One printer class per notation, by dispatch over classes as SymPy's `Printer` does:
# `printer.doprint(x)` calls `_print_<Class>` for the first class in `type(x).__mro__` that the
# printer defines. Terms, their arguments, prose (`str`), identifiers (`Code`) and sentences
# that mix them (`Phrase`) are printed that way; a new term class is one `_print_<Class>` method
# on `UnicodePrinter` (and on `latex.LatexPrinter` where its LaTeX differs). The printers of an
# analysis (dexgroup.present) extend these.

# Prose symbols in plain ASCII (the --ascii text and JSON).
ASCII = str.maketrans({"·": "*", "∩": "&", "∦": "not||", "∥": "||", "≠": "!=", "⊆": "<=", "λ": "lambda",
                       "ε": "eps", "−": "-", "×": "x", "–": "-", "—": "-", "⊥": "_|_", "⊂": "<", "≃": "~=",
                       "§": "sec.", "←": "<-", "…": "..."})


def ascii_text(s: str) -> str:
    """Prose in plain ASCII: the symbols above, letters without their accents, any other
    character by its code point."""
    s = unicodedata.normalize("NFKD", s.translate(ASCII))
    return "".join(c if c.isascii() else "" if unicodedata.combining(c) else f"<U+{ord(c):04X}>" for c in s)


class Code(str):
    """An identifier printed literally: a rule id, an axis (`A1:u1`), a hand or file name."""


_METHODS: dict = {}  # (printer class, class printed) -> the method that prints it


class Printer:
    """Dispatch by class: `doprint(x)` calls `self._print_<Class>(x)` for the first class
    of x's method resolution order that this printer defines."""

    def doprint(self, x) -> str:
        method = _METHODS.get((type(self), type(x)))
        if method is None:
            method = _METHODS[type(self), type(x)] = self._method(type(x))
        return method(self, x)

    @classmethod
    def _method(cls, kind: type):
        for c in kind.__mro__:
            method = getattr(cls, "_print_" + c.__name__, None)
            if method is not None:
                return method
        raise TypeError(f"{cls.__name__} cannot print a {kind.__name__}")

    def _print_Phrase(self, p: Phrase) -> str:
        return "".join(self.doprint(x) if isinstance(x, str) else self.term(x) for x in p.pieces)

    def term(self, t) -> str:
        """A term inside prose (Markdown puts it in code, LaTeX in math)."""
        return self.doprint(t)


class UnicodePrinter(Printer):
    """The paper's notation: `{G(y)}·{R(C1, line(C1,C2))}`."""

    dot, cap = "·", " ∩ "

    def _print_str(self, s: str) -> str:
        return s

    def _print_Code(self, s: str) -> str:
        return str(s)

    def name(self, n: str) -> str:
        return n

    def _print_Pt(self, p) -> str:
        return self.name(p.name)

    def _print_Dir(self, d) -> str:
        return self.name(d.name)

    def _print_LineDir(self, d) -> str:
        return f"line({self.name(d.p)},{self.name(d.q)})"

    def _print_Cross(self, d) -> str:
        return f"cross({self.name(d.u)},{self.name(d.v)})"

    def _print_Pitch(self, h) -> str:
        return f"{h.value:g}" if isinstance(h.value, float) else self.name(h.value)

    def _print_Var(self, v) -> str:
        return v.name

    def _print_Sub(self, s: Sub) -> str:
        inner = f"({', '.join(self.doprint(x) for x in s.args)})" if s.args else ""
        return "{" + s.kind + inner + "}"

    def _print_Product(self, t: Product) -> str:
        return self.dot.join(f"({self.doprint(f)})" if isinstance(f, Meet) else self.doprint(f) for f in t.factors)

    def _print_Meet(self, t: Meet) -> str:
        return self.cap.join(self.doprint(p) for p in t.parts)


class TextPrinter(UnicodePrinter):
    """Plain ASCII, for terminals without Unicode: `{G(y)}*{R(C1, line(C1,C2))}`."""

    dot, cap = "*", " & "

    def _print_str(self, s: str) -> str:
        return ascii_text(s)

    def _print_Code(self, s: str) -> str:
        return ascii_text(s)


UNICODE, TEXT = UnicodePrinter(), TextPrinter()
