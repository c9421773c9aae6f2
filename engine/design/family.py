"""A family of designs for `dexgroup sweep`: a `.hand` template with slots and their alternatives.

The template is a `.hand` file in which

- `{name: A | B | C}` is a slot (on one line): each member of the family takes one of its alternatives (text,
  trimmed; an empty alternative leaves the place empty, which drops a relation or an option);
  `{name}` elsewhere (before or after) is the same slot, with the same value;
- `repeat {name: 2 | 3} { … }` repeats its body once per finger: the slot's alternatives are
  finger counts, and `{i}` in the body is the finger's number (1, 2, …);
- `{each: …}` outside the block writes its body once per finger, `{i}` numbering them, joined
  by spaces: `parallel z {each: u{i} v{i}}`, `actuate {each: A{i}}`.

Comments (`#` to the end of the line) are copied, not read. The members are every choice of
one alternative per slot, in the order the slots first appear (the last varying fastest).
A template error is located (file, line, column, caret) as a `.hand` error is.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import product

from ..errors import DexgroupError, Span

SLOT = re.compile(r"\{\s*([A-Za-z_]\w*)\s*([:}])")
REPEAT = re.compile(r"repeat\s+(?=\{)")


@dataclass(frozen=True)
class Text:
    text: str


@dataclass(frozen=True)
class Ref:
    name: str  # a slot, or "i": the finger's number
    at: int


@dataclass(frozen=True)
class Each:
    """A body written once per finger: `{each: …}` (joined by spaces) or the repeat block."""

    body: tuple
    at: int
    block: bool = False


@dataclass(frozen=True)
class Family:
    path: str
    source: str
    slots: dict[str, tuple[str, ...]]  # name -> its alternatives, in order of first appearance
    nodes: tuple
    repeat: str | None = None  # the slot of the finger count

    def members(self):
        """Every member: (its slot values, its .hand text)."""
        names = list(self.slots)
        for choice in product(*(self.slots[n] for n in names)):
            values = dict(zip(names, choice))
            yield values, self._render(self.nodes, values, None)

    def __len__(self) -> int:
        n = 1
        for alts in self.slots.values():
            n *= len(alts)
        return n

    def _render(self, nodes, values: dict[str, str], i: int | None) -> str:
        out = []
        for node in nodes:
            if isinstance(node, Text):
                out.append(node.text)
            elif isinstance(node, Ref):
                out.append(str(i) if node.name == "i" else values[node.name])
            else:
                each = [self._render(node.body, values, k) for k in range(1, self._count(values) + 1)]
                out.append("".join(each) if node.block else " ".join(x.strip() for x in each))
        return "".join(out)

    def _count(self, values: dict[str, str]) -> int:
        return int(values[self.repeat]) if self.repeat else 0


class _Parser:
    def __init__(self, text: str, path: str):
        self.s, self.path, self.pos = text, path, 0
        self.slots: dict[str, tuple[str, ...]] = {}
        self.repeat: str | None = None
        self.refs: list[tuple[str, int, int]] = []

    def error(self, message: str, at: int, length: int = 1) -> DexgroupError:
        line = self.s.count("\n", 0, at) + 1
        col = at - (self.s.rfind("\n", 0, at) + 1) + 1
        return DexgroupError(message, path=self.path, span=Span(line=line, column=col, end_line=line,
                                                                 end_column=col + length), text=self.s,
                             label="bad-family")

    def sequence(self, inside: str) -> tuple:
        """Nodes up to the end (inside ""), the `|` or `}` that ends an alternative ("slot"), or
        the `}` that closes a block ("block"; the hand's own braces nest inside)."""
        nodes: list = []
        text: list[str] = []
        depth = 0

        def flush():
            if text:
                nodes.append(Text("".join(text)))
                text.clear()

        while self.pos < len(self.s):
            c, at = self.s[self.pos], self.pos
            if c == "#":
                end = self.s.find("\n", at)
                end = len(self.s) if end < 0 else end
                text.append(self.s[at:end])
                self.pos = end
                continue
            m = SLOT.match(self.s, at)
            r = REPEAT.match(self.s, at) if inside == "" and (at == 0 or not self.s[at - 1].isalnum()) else None
            if r:
                flush()
                nodes.append(self._repeat(r))
            elif m:
                flush()
                nodes.append(self._slot(m))
            elif inside == "slot" and c in "|}\n":  # a slot closes on its own line
                break
            elif inside == "block" and c == "}" and depth == 0:
                break
            else:
                depth += (c == "{") - (c == "}")
                text.append(c)
                self.pos += 1
        flush()
        return tuple(nodes)

    def _slot(self, m: re.Match):
        name, kind, at = m[1], m[2], m.start()
        self.pos = m.end()
        if name == "i" and kind == "}":
            return Ref(name, at)
        if name == "each" and kind == ":":
            body = self.sequence("slot")
            self._close(at, "{each: …}")
            return Each(body, at)
        if kind == "}":
            self.refs.append((name, at, m.end() - at))  # its alternatives may come later
            return Ref(name, at)
        if name in self.slots or name in ("i", "each"):
            raise self.error(f"slot {name!r} is given alternatives twice; write {{{name}}} to use it again"
                             if name in self.slots else f"{name!r} is reserved ({{i}}, {{each: …}})", at,
                             m.end() - at)
        alternatives: list[str] = []
        while True:
            start = self.pos
            nodes = self.sequence("slot")
            if any(not isinstance(n, Text) for n in nodes):
                raise self.error("an alternative is plain text (no slot inside it)", start, max(1, self.pos - start))
            alternatives.append("".join(n.text for n in nodes).strip())
            if self.pos >= len(self.s) or self.s[self.pos] == "\n":
                raise self.error(f"slot {name!r} is not closed with '}}' on its line", at, m.end() - at)
            if self.s[self.pos] == "}":
                self.pos += 1
                break
            self.pos += 1  # '|'
        self.slots[name] = tuple(alternatives)
        return Ref(name, at)

    def _repeat(self, r: re.Match):
        at = r.start()
        if self.repeat is not None:
            raise self.error("a family has one repeat block (the fingers)", at, 6)
        self.pos = r.end()
        m = SLOT.match(self.s, self.pos)
        if not m or m[2] != ":":
            raise self.error("repeat takes a slot of finger counts: repeat {fingers: 2 | 3} { … }", at, 6)
        ref = self._slot(m)
        bad = [a for a in self.slots[ref.name] if not a.isdigit() or int(a) < 1]
        if bad:
            raise self.error(f"repeat's alternatives are finger counts (1, 2, …), not {bad[0]!r}", m.start(),
                             self.pos - m.start())
        self.repeat = ref.name
        while self.pos < len(self.s) and self.s[self.pos].isspace():
            self.pos += 1
        if self.pos >= len(self.s) or self.s[self.pos] != "{":
            raise self.error("repeat's slot is followed by the block to repeat: { … }", self.pos)
        self.pos += 1
        body = self.sequence("block")
        self._close(at, "repeat's block")
        return Each(body, at, block=True)

    def _close(self, at: int, what: str) -> None:
        if self.pos >= len(self.s) or self.s[self.pos] != "}":
            raise self.error(f"{what} is not closed with '}}'" + (" on its line" if what.startswith("{") else ""), at)
        self.pos += 1


def parse_family(text: str, path: str = "<family>") -> Family:
    p = _Parser(text, path)
    nodes = p.sequence("")
    for name, at, length in p.refs:
        if name not in p.slots:
            raise p.error(f"slot {{{name}}} has no alternatives anywhere: give them once, {{{name}: A | B}}", at, length)
    family = Family(path, text, p.slots, nodes, p.repeat)
    if p.repeat is None:
        where = next((n.at for n in _walk(nodes) if isinstance(n, Each) or (isinstance(n, Ref) and n.name == "i")),
                     None)
        if where is not None:
            raise p.error("{i} and {each: …} number the fingers of a repeat block; this family has none", where)
    if not p.slots:
        raise p.error("a family has at least one slot ({name: A | B}); this is a single hand: analyse it", 0)
    return family


def _walk(nodes):
    for n in nodes:
        yield n
        if isinstance(n, Each):
            yield from _walk(n.body)
