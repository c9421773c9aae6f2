"""Terms and prose in LaTeX, for pdflatex with its default (OT1) fonts: terms in math
(`\\{\\mathbf{R}(C_{1}, u)\\}`), prose in text mode, identifiers in typewriter type."""

from __future__ import annotations

import re
import unicodedata

from .terms import Sub, UnicodePrinter

_TEX_SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&", "%": r"\%", "#": r"\#",
                "_": r"\_\allowbreak{}", "^": r"\^{}", "~": r"\~{}", "<": r"\textless{}", ">": r"\textgreater{}",
                "|": r"\textbar{}", '"': "''"}
_LIGATURE = "-'`!?<>,"  # a character TeX joins with the next one (-- ?` ,,): kept apart when doubled
# Prose symbols, in math.
TEX_SYMBOL = {"·": r"\cdot", "∩": r"\cap", "∦": r"\nparallel", "∥": r"\parallel", "≠": r"\neq", "⊆": r"\subseteq",
               "×": r"\times", "⊥": r"\perp", "−": "-", "≃": r"\simeq", "⊂": r"\subset", "λ": r"\lambda", "ε": r"\varepsilon"}
_ACCENT = {"\u0300": "`", "\u0301": "'", "\u0302": "^", "\u0303": "~", "\u0308": '"', "\u0304": "=", "\u0306": "u",
           "\u0307": ".", "\u030a": "r", "\u030b": "H", "\u030c": "v", "\u0327": "c"}
_LETTER = {"ß": r"\ss{}", "æ": r"\ae{}", "Æ": r"\AE{}", "ø": r"\o{}", "Ø": r"\O{}", "œ": r"\oe{}", "Œ": r"\OE{}",
           "å": r"\aa{}", "Å": r"\AA{}", "ł": r"\l{}", "Ł": r"\L{}", "ı": r"\i{}", "–": "--", "—": "---", "§": r"\S{}"}
_GREEK_CAPITALS = {"Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi", "Psi", "Omega"}


def _greek(c: str) -> str | None:
    """The math command of a Greek letter (ω -> \\omega), or None."""
    name = unicodedata.name(c, "")
    m = re.fullmatch(r"GREEK (SMALL|CAPITAL) LETTER (\w+)", name)
    if not m:
        return None
    word = m.group(2).capitalize() if m.group(1) == "CAPITAL" else m.group(2).lower()
    word = {"lamda": "lambda", "Lamda": "Lambda", "Omicron": "O", "omicron": "o"}.get(word, word)
    if m.group(1) == "CAPITAL" and word not in _GREEK_CAPITALS:
        return None
    return word if len(word) == 1 else "\\" + word


def _tex_char(c: str) -> str:
    """One non-ASCII character in text mode, with the commands of OT1 fonts."""
    if c in _LETTER:
        return _LETTER[c]
    if c in TEX_SYMBOL:
        return f"${TEX_SYMBOL[c]}$"
    g = _greek(c)
    if g is not None:
        return f"${g}$"
    base, *marks = list(unicodedata.normalize("NFD", c))
    if base.isascii() and marks and all(m in _ACCENT for m in marks):
        out = base if base not in "ij" else "\\" + base
        for m in marks:
            out = "\\" + _ACCENT[m] + "{" + out + "}"
        return out
    return rf"\texttt{{[U+{ord(c):04X}]}}"  # no glyph in pdflatex's default fonts


def tex_text(s: str) -> str:
    """Prose in LaTeX text mode, every character as written."""
    out = []
    for k, c in enumerate(s):
        out.append(_TEX_SPECIAL.get(c, c) if c.isascii() else _tex_char(c))
        if c in _LIGATURE and s[k + 1 : k + 2] in _LIGATURE:
            out.append("{}")
    return "".join(out)


def tex_code(s: str) -> str:
    """An identifier in typewriter type: the OT1 typewriter font has a glyph for every
    printable ASCII character, so `$ ^ _ % & # ~ { } \\` print as written."""
    out = []
    for c in s:
        if c.isascii() and (c.isalnum() or c in ".,:;!?()[]@*+=-"):
            out.append(c)
        elif c == " ":
            out.append(r"\ ")
        elif c.isascii() and c.isprintable():
            code = {"'": 13, "`": 18}.get(c, ord(c))
            out.append(f"{{\\char{code}}}")
            if c in "_/":  # a long identifier or path may break after these
                out.append(r"\allowbreak{}")
        else:
            out.append(_tex_char(c))
    return r"\texttt{" + "".join(out) + "}"


def tex_name(n: str) -> str:
    """A point's or direction's name in math: trailing digits as a subscript (A1 -> A_{1}),
    one letter in italic, a longer name in \\mathit, other characters as written."""
    m = re.fullmatch(r"(.*?)(\d+)", n)
    base, digits = (m.group(1), m.group(2)) if m and m.group(1) else (n, "")
    if len(base) == 1 and base.isascii() and base.isalpha():
        out = base
    elif len(base) == 1 and _greek(base):
        out = _greek(base)
    elif base.isascii() and re.fullmatch(r"[A-Za-z0-9_]+", base):
        out = r"\mathit{" + base.replace("_", r"\_") + "}"
    else:
        out = r"\textit{" + tex_text(base) + "}"
    return out + (f"_{{{digits}}}" if digits else "")


def _kind(kind: str) -> str:
    """A subgroup's letter in bold, its digit as a subscript: T3 -> \\mathbf{T}_3."""
    m = re.fullmatch(r"([A-Z]+)(\d*)", kind)
    assert m is not None, kind  # a kind is capitals and digits (terms.SIGNATURES)
    return r"\mathbf{" + m.group(1) + "}" + (f"_{m.group(2)}" if m.group(2) else "")


class LatexPrinter(UnicodePrinter):
    """LaTeX math for terms (`\\{\\mathbf{G}(y)\\} \\cdot \\{\\mathbf{R}(C_{1}, \\mathrm{line}(C_{1}, C_{2}))\\}`),
    text mode for prose, typewriter for identifiers."""

    dot, cap = r" \cdot ", r" \cap "

    def name(self, n: str) -> str:
        return tex_name(n)

    def _print_str(self, s: str) -> str:
        return tex_text(s)

    def _print_Code(self, s: str) -> str:
        return tex_code(s)

    def term(self, t) -> str:
        return f"${self.doprint(t)}$"

    def _print_LineDir(self, d) -> str:
        return rf"\mathrm{{line}}({self.name(d.p)}, {self.name(d.q)})"

    def _print_Cross(self, d) -> str:
        return rf"{self.name(d.u)} \times {self.name(d.v)}"

    def _print_Sub(self, s: Sub) -> str:
        inner = f"({', '.join(self.doprint(x) for x in s.args)})" if s.args else ""
        return r"\{" + _kind(s.kind) + inner + r"\}"
