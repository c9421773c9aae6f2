"""From `.hand` text to a `Hand` model: the Lark grammar and its Transformer.

The parser only knows the language's shape; what the names mean is checked
by `validate.py`, so every error of either kind comes out the same way.
"""

from __future__ import annotations

import dataclasses
import gc
import re
import unicodedata
from contextlib import contextmanager
from functools import cache
from pathlib import Path

from lark import Lark, Token
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken
from lark.lark import PostLex

from ..errors import DexgroupError, Note, Span, did_you_mean, source_lines, unreadable
from ..hand.model import (
    Actuation,
    AxisRef,
    Combined,
    Contact,
    Coupling,
    DirectionName,
    Hand,
    Joint,
    Line,
    RawBodies,
    RawCoordinates,
    RawFinger,
    RawHand,
    Relation,
)
from .grammars import parser
from .validate import validate


class _WholeWords(PostLex):
    """Lex every word whole, so that a keyword never matches the start of a longer word.

    The contextual lexer only tries the terminals the parser accepts next; after
    `revolute A1` that is `along` alone, which then matched the start of
    `alongu1` (read as `along u1`). Accepting NAME everywhere makes such a word
    one NAME token (a keyword written alone is still its keyword), which the
    parser reports as unexpected.
    """

    always_accept = ("NAME",)

    def process(self, stream):
        return stream


@cache
def hand_parser() -> Lark:
    """The `.hand` parser; its callbacks build the models as the parser reduces (no parse tree)."""
    return parser("hand", postlex=_WholeWords(), transformer=_ToModel())


def _span(first: Token | Span, last=None) -> Span:
    """From the start of token (or span) `first` to the end of `last` (default `first`): a token, or a model."""
    b = first if last is None else last if type(last) is Token else last.span
    return Span(line=first.line, column=first.column, end_line=b.end_line, end_column=b.end_column)


class _ToModel:
    """Lark's callbacks, one per grammar alias: `method(children)` builds the model as the parser
    reduces. The grammar keeps every token (`keep_all_tokens`), keywords and braces too, so a
    model's span runs from its first token to the end of its last child."""

    def start(self, c):
        return c[0]

    def hand(self, c):  # "hand" STRING "{" statement* "}"
        return RawHand(name=str(c[1])[1:-1], statements=c[3:-1], span=_span(c[0], c[-1]))

    def finger(self, c):  # "finger" FINGER_NAME ("from" NAME)? "{" finger_item* "}"
        # The finger's shape (one contact, at the end) is checked by validate.py;
        # here the items are kept in order with their positions.
        based = isinstance(c[2], Token) and c[2].type == "FROM"
        items = c[5:-1] if based else c[3:-1]
        return RawFinger(str(c[1]), items, _span(c[1]), _span(c[0], c[-1]),
                         base=str(c[3]) if based else "palm", base_span=_span(c[3]) if based else _span(c[1]))

    def bodies(self, c):  # "body" NAME+
        return RawBodies([(str(t), _span(t)) for t in c[1:]], _span(c[0], c[-1]))

    def joint_to(self, c):  # joint "to" NAME: a finger's joint that leads to a named body
        j = c[0]
        return dataclasses.replace(j, target=str(c[2]), target_span=_span(c[2]), span=_span(c[0].span, c[2]))

    def joint_between(self, c):  # joint "from" NAME "to" NAME: a joint of the hand
        j = c[0]
        return dataclasses.replace(j, source=str(c[2]), target=str(c[4]), source_span=_span(c[2]),
                                   target_span=_span(c[4]), span=_span(c[0].span, c[4]))

    # joints: the keyword, the point, "along", the directions
    @staticmethod
    def _joint(c, kind, point, directions, pitch=None):
        span = _span(c[0], c[-1])
        return Joint(
            kind=kind,
            point=str(point) if point is not None else None,
            directions=tuple(directions),
            pitch=pitch,
            span=span,
            point_span=_span(point) if point is not None else span,
        )

    def revolute(self, c):
        return self._joint(c, "revolute", c[1], c[3:])

    def prismatic(self, c):  # "prismatic" NAME? "along" axis_dir
        return self._joint(c, "prismatic", c[1] if len(c) == 4 else None, c[-1:])

    def helical(self, c):  # "helical" NAME "along" axis_dir "pitch" pitch
        pitch = c[5]
        return self._joint(c, "helical", c[1], [c[3]], pitch=float(pitch) if pitch.type == "SIGNED_NUMBER" else str(pitch))

    def cylindrical(self, c):
        return self._joint(c, "cylindrical", c[1], c[3:])

    def universal(self, c):  # "universal" NAME "along" axis_dir "," axis_dir
        return self._joint(c, "universal", c[1], c[3::2])

    def spherical(self, c):
        return self._joint(c, "spherical", c[1], [])

    def pitch_number(self, c):  # the token: helical reads it, and its span ends there
        return c[0]

    pitch_symbol = pitch_number

    def contact(self, c):  # "contact" NAME CONTACT_TYPE contact_option*
        name, ctype = c[1], c[2]
        opts = dict(c[3:])
        return Contact(
            name=str(name),
            type=str(ctype),
            normal=opts.get("normal"),
            along=opts.get("along"),
            span=_span(c[0], c[-1][1] if len(c) > 3 else ctype),
            name_span=_span(name),
            type_span=_span(ctype),
        )

    def contact_normal(self, c):  # "normal" axis_dir
        return ("normal", c[1])

    def contact_along(self, c):
        return ("along", c[1])

    # relations
    def parallel(self, c):
        return Relation(kind="parallel", terms=tuple(c[1:]), span=_span(c[0], c[-1]))

    def perpendicular(self, c):
        return Relation(kind="perpendicular", terms=tuple(c[1:]), span=_span(c[0], c[-1]))

    def axis_dir(self, c):
        return DirectionName(name=str(c[0]), span=_span(c[0]))

    direction_name = axis_dir

    def line(self, c):  # "line" "(" NAME "," NAME ")"
        return Line(p=str(c[2]), q=str(c[4]), span=_span(c[0], c[5]))

    # actuation
    def actuation(self, c):  # "actuate" (NAME ":")? actuator+
        named = isinstance(c[1], Token)
        return Actuation(name=str(c[1]) if named else None, axes=tuple(c[3:] if named else c[1:]),
                         span=_span(c[0], c[-1]))

    def combined(self, c):  # "(" coupling_first coupling_more* ")"
        return Combined(terms=tuple(c[1:-1]), span=_span(c[0], c[-1]))

    # couplings
    def coupling(self, c):  # "couple" axis "=" coupling_first coupling_more*
        return Coupling(axis=c[1], terms=tuple(c[3:]), span=_span(c[0], c[-1][1]))

    def coupling_first(self, c):  # SIGNED_NUMBER "*" axis
        return (float(c[0]), c[2])

    def coupling_more(self, c):  # SIGN NUMBER "*" axis
        return ((-1.0 if str(c[0]) == "-" else 1.0) * float(c[1]), c[3])

    def axis_point(self, c):
        return AxisRef(text=str(c[0]), span=_span(c[0]))

    # a model's coordinates
    def coordinates(self, c):  # "coordinates" STRING ("from" STRING)? "{" coordinate* "}"
        source = str(c[3])[1:-1] if str(c[2]) == "from" else ""
        items = c[5:-1] if source or str(c[2]) == "from" else c[3:-1]
        return RawCoordinates(str(c[1])[1:-1], source, [i for i in items if len(i) == 3],
                              [i for i in items if len(i) == 2], _span(c[0], c[-1]))

    def coordinate_vector(self, c):  # NAME "=" "(" x "," y "," z ")"
        return (str(c[0]), (float(c[3]), float(c[5]), float(c[7])), _span(c[0], c[-1]))

    def coordinate_joint(self, c):  # "joint" STRING "=" SIGNED_NUMBER
        return (str(c[1])[1:-1], float(c[3]))

    axis_qualified = axis_point


_WORDS = {
    "NAME": "a name",
    "STRING": 'a quoted hand name, e.g. "2F-2RR"',
    "FINGER_NAME": "a finger name or number",
    "CONTACT_TYPE": "a contact type",
    "AXIS": "an axis such as A1:u1",
    "SIGNED_NUMBER": "a number",
    "NUMBER": "a number",
    "SIGN": "'+' or '-'",
    "STAR": "'*'",
    "EQUAL": "'='",
    "LBRACE": "'{'",
    "RBRACE": "'}'",
    "LPAR": "'('",
    "RPAR": "')'",
    "COMMA": "','",
    "COLON": "':'",
    "$END": "the end of the file",
}


def _describe(terminal: str) -> str:
    if terminal in _WORDS:
        return _WORDS[terminal]
    grammar = hand_parser()
    for t in grammar.terminals:
        if t.name == terminal and t.pattern.type == "str":
            return f"'{t.pattern.value}'"
    return terminal.lower()


def _expected_terminals(exc: UnexpectedInput) -> set[str]:
    return set(getattr(exc, "expected", None) or getattr(exc, "allowed", None) or ())


def _expected(exc: UnexpectedInput) -> str:
    names = sorted({_describe(t) for t in _expected_terminals(exc)})
    if not names:
        return ""
    if len(names) > 6:
        names = names[:6] + ["…"]
    return "; expected " + (names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1])


def _syntax_error(exc: UnexpectedInput, text: str, path: str) -> DexgroupError:
    lines = source_lines(text)
    line, column = exc.line, exc.column
    if isinstance(exc, UnexpectedEOF) or (isinstance(exc, UnexpectedToken) and exc.token.type == "$END"):
        # Point just past the last real character: that is where something is missing.
        line = max(len(lines), 1)
        while line > 1 and not lines[line - 1].strip():
            line -= 1
        column = len(lines[line - 1]) + 1 if lines else 1
        message, label = "unexpected end of file" + _expected(exc), "unexpected-eof"
        notes = []
        # Ask the parser's own expectations, not the message: it shortens long lists.
        if "RBRACE" in _expected_terminals(exc):
            message, label = "missing closing brace '}' at the end of the file", "missing-brace"
            opened = _unclosed_brace(text)
            if opened is not None:
                notes.append(Note("this '{' is never closed", opened))
        end = column + 1
    elif isinstance(exc, UnexpectedCharacters):
        char = text[exc.pos_in_stream] if exc.pos_in_stream < len(text) else ""
        message, label = f"unexpected character {char!r}" + _expected(exc), "syntax"
        notes, end = [], column + 1
    else:
        notes = []
        token = exc.token
        found = _WORDS.get(token.type) if token.type in ("$END",) else f"'{token}'"
        keywords = [d.strip("'") for d in map(_describe, _expected_terminals(exc)) if d.startswith("'")]
        hint = did_you_mean(str(token), [k for k in keywords if k.isalpha()]) if token.type == "NAME" else ""
        message, label = f"unexpected {found}" + _expected(exc) + hint, "syntax"
        end = column + max(len(str(token)), 1)
        if str(token) in _HAND_LEVEL and "RBRACE" in _expected_terminals(exc):  # inside a finger: its '}' is missing
            opened = _unclosed_brace(text[:token.start_pos])
            if opened is not None:
                message += f"; is a '}}' missing before it, to close the '{{' of line {opened.line}?"
                notes.append(Note("this '{' is not closed before it", opened))
    opening = re.match(r"\s*([a-z]+)", lines[line - 1]) if 0 < line <= len(lines) else None
    if opening and opening[1] in FORMS and column > opening.start(1) + 1:  # inside a statement: its form
        ends = _ENDS if opening[1] in _JOINTS else ""
        notes.append(Note(f"{opening[1]} is written `{FORMS[opening[1]]}`{ends}"))
    return DexgroupError(
        message,
        path=path,
        span=Span(line=line, column=column, end_line=line, end_column=end),
        text=text,
        label=label,
        # The grammar's parser cannot resume honestly after a syntax error (skipped tokens
        # would raise errors that are not there), so later errors wait for this one's fix.
        notes=[*notes, Note("reading stops at a syntax error: any errors after it are reported once it is fixed")],
    )


# Each statement's form, for a syntax error inside one (the grammar is grammar/hand.lark).
# A joint's ends, where the file names its bodies.
_ENDS = "; in a finger it may lead `to BODY`, and a joint of the hand is written `… from BODY to BODY`"
FORMS = {
    "hand": 'hand "NAME" { fingers, bodies, joints between bodies, relations, actuate and couple lines }',
    "finger": "finger NAME [from BODY] { joints, each [to BODY], then one contact }",
    "body": "body B1 B2 …",
    "revolute": "revolute P along u",
    "prismatic": "prismatic [P] along u",
    "helical": "helical P along u pitch h",
    "cylindrical": "cylindrical P along u",
    "universal": "universal P along u, v",
    "spherical": "spherical P",
    "contact": "contact C TYPE [normal n] [along w]",
    "parallel": "parallel a b …, over directions and line(P, Q)",
    "perpendicular": "perpendicular a b …, over directions and line(P, Q)",
    "actuate": "actuate A1 B1 …, or actuate NAME: A1 B1 … (axes separated by spaces), an actuator on several"
               " axes in brackets: (1 * A1 + 1 * B1)",
    "couple": "couple D1 = 1.0 * B1, or couple D1 = 0.5 * B1 - 0.2 * C1",
}
_JOINTS = {"revolute", "prismatic", "helical", "cylindrical", "universal", "spherical"}
_HAND_LEVEL = {"finger", "parallel", "perpendicular", "actuate", "couple", "body"}  # what only a hand's block holds


def _unclosed_brace(text: str) -> Span | None:
    """The innermost '{' left open, skipping comments and quoted names."""
    stack = []
    for number, line in enumerate(source_lines(text), 1):
        quoted = False
        for col, ch in enumerate(line, 1):
            if ch == '"':
                quoted = not quoted
            elif quoted:
                continue
            elif ch == "#":
                break
            elif ch == "{":
                stack.append(Span(line=number, column=col, end_line=number, end_column=col + 1))
            elif ch == "}" and stack:
                stack.pop()
    return stack[-1] if stack else None


def parse_text(text: str, path: str = "<string>") -> Hand:
    """Parse and validate a `.hand` text; raises DexgroupError on any mistake.

    A byte-order mark at the start is skipped, and the text is read in Unicode's composed
    form (NFC), so that a name is one name however its accents were typed."""
    text = unicodedata.normalize("NFC", text.removeprefix("\ufeff"))
    with _collector_paused():
        try:
            raw = hand_parser().parse(text)
        except UnexpectedInput as exc:
            raise _syntax_error(exc, text, path) from None
        return validate(raw, text, path)


def parse_actuator(text: str) -> AxisRef | Combined:
    """One actuator as an `actuate` line writes it: an axis (`A1`, `A1:u1`) or a combination in
    brackets (`(1 * A2 + 1 * A3)`), its names as written (`analyze --actuate`)."""
    try:
        (act,) = hand_parser().parse(f'hand "_" {{\nactuate {text}\n}}').statements
        (item,) = act.axes
    except (UnexpectedInput, ValueError):
        raise DexgroupError(f"'{text}' is not an actuator: write an axis (A1, A1:u1) or a combination of axes in"
                            " brackets, (1 * A2 + 1 * A3)", path="<actuate>", label="bad-actuator") from None
    return item


@contextmanager
def _collector_paused():
    """Python's cyclic garbage collector off while a text is read. Reading makes a tree and
    models, many small objects that are kept and none in cycles, and each pass of the collector
    walks all of them: a third of the time of a 1 MB file went to it. Freeing by reference
    counting goes on, so nothing is kept longer."""
    if not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


def load(path: str | Path) -> Hand:
    """Read, parse and validate the `.hand` file at `path`."""
    if str(path) == "":  # not Path(""), the current folder
        raise unreadable(path)
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:  # no such file, a directory, no permission, a name too long …
        raise unreadable(path, exc) from None
    text = decode(data, str(path))
    return parse_text(text.replace("\r\n", "\n").replace("\r", "\n"), str(path))  # newlines as text mode reads them


def decode(data: bytes, path: str) -> str:
    """UTF-8 text, or an error at the first byte that is not UTF-8: its offset, line and column,
    the line shown with each bad byte as U+FFFD."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        start = exc.start
        line = data.count(b"\n", 0, start) + 1
        column = len(data[data.rfind(b"\n", 0, start) + 1 : start].decode("utf-8")) + 1  # valid up to the bad byte
        bad = " ".join(f"0x{b:02x}" for b in data[start : exc.end])
        raise DexgroupError(
            f"cannot read {path}: byte {bad} at offset {start} is not UTF-8 ({exc.reason}); save the file as UTF-8",
            path=path,
            span=Span(line=line, column=column, end_line=line, end_column=column + 1),
            text=data.decode("utf-8", errors="replace"),
            label="not-utf8",
        ) from None
