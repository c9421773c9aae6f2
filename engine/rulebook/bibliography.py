"""The shipped bibliography (`rules/references.bib`): what rules and the lattice's facts cite, by key.

A rule's `cite` clause names keys of this file, each with an optional locator
(`cite herve1978, rojas2016 "eq. (5)"`); the text printers show them as "Hervé (1978);
Rojas & Dollar (2016), eq. (5)", the LaTeX document as `\\cite[eq.~(5)]{rojas2016}` with its
bibliography written from these entries. The reader knows what this file needs of BibTeX:
`@type{key, field = {…} | "…" | number, …}`, braces nested, `%` comments between entries.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from functools import cache

from ..resources import data_file

BIB = "references.bib"


@dataclass(frozen=True)
class Entry:
    key: str
    type: str
    fields: dict

    def field(self, name: str) -> str:
        return self.fields.get(name, "")


def _value(text: str, i: int) -> tuple[str, int]:
    """A field's value starting at text[i]: {…} with nested braces, "…", or a bare word."""
    if text[i] == "{":
        depth, j = 0, i
        while True:
            depth += {"{": 1, "}": -1}.get(text[j], 0)
            j += 1
            if depth == 0:
                return text[i + 1 : j - 1], j
    if text[i] == '"':
        j = text.index('"', i + 1)
        return text[i + 1 : j], j + 1
    j = i
    while j < len(text) and text[j] not in ",}" and not text[j].isspace():
        j += 1
    return text[i:j], j


def parse_bib(text: str) -> dict[str, Entry]:
    """The entries of a BibTeX text, by key, in file order."""
    out: dict[str, Entry] = {}
    for m in re.finditer(r"@(\w+)\s*\{\s*([^,\s]+)\s*,", text):
        kind, key, i = m.group(1).lower(), m.group(2), m.end()
        fields = {}
        while True:
            f = re.compile(r"\s*(\w+)\s*=\s*").match(text, i)
            if f is None:
                break
            value, i = _value(text, f.end())
            fields[f.group(1).lower()] = " ".join(value.split())
            i = len(text) - len(text[i:].lstrip())
            i += text.startswith(",", i)
        out[key] = Entry(key, kind, fields)
    return out


@cache
def entries() -> dict[str, Entry]:
    """The shipped bibliography."""
    return parse_bib(data_file("rules", BIB).read_text(encoding="utf-8"))


# -- TeX to text --------------------------------------------------------------------------

_ACCENTS = {"'": "\u0301", "`": "\u0300", "^": "\u0302", '"': "\u0308", "~": "\u0303", "c": "\u0327"}


def plain(tex: str) -> str:
    """A BibTeX value as text: accents composed ({\\'e} -> é), braces and -- dashes resolved."""
    def accent(m):
        return unicodedata.normalize("NFC", m.group(2) + _ACCENTS[m.group(1)])

    s = re.sub(r"\{?\\([`'^\"~c])\{?([A-Za-z])\}?\}?", accent, tex)
    return s.replace("---", "—").replace("--", "–").replace("{", "").replace("}", "")


def _surnames(entry: Entry) -> list[str]:
    names = [a.strip() for a in entry.field("author").split(" and ") if a.strip()]
    return [plain(n.split(",")[0].strip()) if "," in n else plain(n.split()[-1]) for n in names]


def label(key: str) -> str:
    """How a text cites a key: "Hervé (1978)", "Rojas & Dollar (2016)", "Bruyninckx et al. (1995)"."""
    e = entries()[key]
    s = _surnames(e)
    who = s[0] if len(s) == 1 else " & ".join(s) if len(s) == 2 else f"{s[0]} et al."
    return f"{who} ({e.field('year')})"


def cite_text(refs) -> str:
    """The text of (key, locator) pairs: "Hervé (1978); Rojas & Dollar (2016), eq. (5)"; a pair
    without a key is free text, as written."""
    out = []
    for key, note in refs:
        out.append(note if not key else label(key) + (f", {note}" if note else ""))
    return "; ".join(out)


def refs_of(x) -> tuple:
    """The (key, locator) pairs a rule or a lattice fact cites: a rule's `refs`; a fact's `cite`,
    keys separated by commas (anything that is not a known key is free text)."""
    refs = getattr(x, "refs", None)
    if refs is not None:
        return tuple(refs)
    known = entries()
    return tuple((k, "") if k in known else ("", k) for k in (p.strip() for p in x.cite.split(",")) if k)
