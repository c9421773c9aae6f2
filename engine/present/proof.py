"""The LaTeX proof document of an analysis (`analyze --format latex`): an article a reviewer can
read as a proof appendix.

A Lemma per rule or lattice fact the derivation uses (its statement in the paper's notation,
its conditions, its scope, its proof or a plain mark that it is verified numerically only, and
its citations); the result as a Theorem whose proof follows the derivation step by step, citing
the lemmas; the numeric certificate in a section of its own, apart from the proof; and the
bibliography of the works cited, from the shipped one (rules/references.bib). Directions are
bold, the line through two points a hat over them, and a product inside an intersection is
parenthesised (the document says that `·` binds tighter than `∩`).
"""

from __future__ import annotations

import re
from pathlib import Path

from ..algebra.latex import TEX_SYMBOL, _greek, _kind, _tex_char, tex_code, tex_name, tex_text
from ..algebra.subgroups import KINDS
from ..algebra.terms import Code, Meet, Phrase, Product, Sub
from ..derivation.steps import Status
from ..language.expressions import parse_term
from ..rulebook.bibliography import entries, refs_of
from ..rulebook.ruleset import _variables
from .printers import Content, LatexPrinter, content, status_phrase

PREAMBLE = (r"\documentclass{article}", r"\usepackage[utf8]{inputenc}", r"\usepackage{amsmath,amssymb,amsthm}",
            r"\newtheorem{theorem}{Theorem}", r"\newtheorem{lemma}{Lemma}", r"\theoremstyle{remark}",
            r"\newtheorem*{remark}{Remark}", r"\allowdisplaybreaks", r"\emergencystretch=3em")

LONG_LINE = 8  # characters of two points' names beyond which line(P, Q) is written out, not hatted
CITED_ALWAYS = ("herve1978", "rojas2016")  # the algebra, and the method the derivation follows

# Symbols of proofs' math (between backticks), beyond the prose ones.
_MATH = {**TEX_SYMBOL, "∈": r"\in", "≤": r"\le", "≥": r"\ge", "∠": r"\angle", "→": r"\to", "≈": r"\approx",
         "…": r"\dots", "∘": r"\circ", "⋊": r"\rtimes", "⁻¹": "^{-1}", "¹": "^{1}", "²": "^{2}", "½": r"\tfrac12",
         "∞": r"\infty", "√": r"\sqrt", "±": r"\pm", "∑": r"\sum", "⊇": r"\supseteq", "≅": r"\cong"}


class ProofPrinter(LatexPrinter):
    """The paper's notation: bold directions, a hat for the line through two points."""

    def _print_Dir(self, d) -> str:
        return rf"\boldsymbol{{{tex_name(d.name)}}}"

    def _print_LineDir(self, d) -> str:
        if len(d.p) + len(d.q) > LONG_LINE:  # a hat over long names makes a box no line can break
            return rf"\mathrm{{line}}({tex_name(d.p)},\allowbreak\, {tex_name(d.q)})"
        return rf"\widehat{{{tex_name(d.p)}{tex_name(d.q)}}}"

    def _print_Cross(self, d) -> str:
        return rf"\boldsymbol{{{tex_name(d.u)}}} \times \boldsymbol{{{tex_name(d.v)}}}"

    def _print_Meet(self, t: Meet) -> str:
        # plain parentheses: a line may break inside them, at a `\cdot`
        return self.cap.join(f"({self.doprint(p)})" if isinstance(p, Product) else self.doprint(p) for p in t.parts)

    def pieces(self, t) -> list[tuple[str, int]]:
        """As LatexPrinter's, with a product inside an intersection in parentheses (which a row
        may break inside: plain ones, not \\left … \\right)."""
        if isinstance(t, Meet):
            out: list[tuple[str, int]] = []
            for k, p in enumerate(t.parts):
                ps = self.pieces(p)
                if isinstance(p, Product):
                    ps = [("(" + ps[0][0], ps[0][1] + 1), *ps[1:]]
                    ps[-1] = (ps[-1][0] + ")", ps[-1][1] + 1)
                out += [(self.cap + ps[0][0], ps[0][1] + 3)] + ps[1:] if k else ps
            return out
        return super().pieces(t)


P = ProofPrinter()


# -- prose with math between backticks -------------------------------------------------------

def _math_token(tok: str, directions: set[str]) -> str:
    if tok in _MATH:
        return _MATH[tok] + " "
    if tok in KINDS:
        return _kind(tok)
    if re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", tok):
        return rf"\boldsymbol{{{tex_name(tok)}}}" if tok in directions else tex_name(tok)
    if re.fullmatch(r"[0-9]+(?:\.[0-9]*)?", tok):
        return tok
    if tok.isascii():
        return {"{": r"\{", "}": r"\}", "#": r"\#", "%": r"\%", "&": r"\&", "_": r"\_", "$": r"\$"}.get(tok, tok)
    g = _greek(tok)
    return g + " " if g is not None else r"\text{" + _tex_char(tok) + "}"


def math(s: str, directions: set[str] = frozenset()) -> str:  # type: ignore[assignment]
    """Math written in a proof (`(u, A × u)`, `G(u)`, `2|A − B|`) in LaTeX: a whole term in the
    paper's notation; else token by token, `directions` bold, `line(A, B)` with a hat."""
    try:
        t = parse_term(s)
        if not isinstance(t, Sub) or "(" in s:
            return P.doprint(t)
    except Exception:  # not a term: written token by token
        pass
    out = []
    for m in re.finditer(r"line\(\s*(\w+)\s*,\s*(\w+)\s*\)|⁻¹|[A-Za-z][A-Za-z0-9_]*|[0-9]+(?:\.[0-9]*)?|\s+|.", s):
        if m.group(1):
            out.append(rf"\widehat{{{tex_name(m.group(1))}{tex_name(m.group(2))}}}")
        else:
            out.append(" " if m.group(0).isspace() else _math_token(m.group(0), directions))
    return "".join(out)


def prose(s: str, directions: set[str] = frozenset()) -> str:  # type: ignore[assignment]
    """A rule's proof or a note: text, with `math` between backticks; a blank line a paragraph."""
    out = []
    for k, part in enumerate(s.split("`")):
        if k % 2:
            out.append(f"${math(part, directions)}$")
        else:
            text = "$^{-1}$".join(tex_text(x) for x in part.split("⁻¹"))
            out.append(text.replace("\n\n", "\n\n\\par "))
    return "".join(out)


# -- lemmas: the rules and facts used -------------------------------------------------------

def _directions(r) -> set[str]:
    if hasattr(r, "lhs"):
        return {n for n, k in _variables(r.rhs, _variables(r.lhs, {})).items() if k == "direction"}
    return {"u", "v", "w"}  # the lattice's templates


_CONDITION = {"parallel": "{0} \\parallel {1}", "perpendicular": "{0} \\perp {1}", "nonparallel": "{0} \\nparallel {1}",
              "nonperpendicular": "{0} \\not\\perp {1}", "nonzero": "{0} \\neq 0"}


def condition(c) -> str:
    """A rule's condition as a reader reads it."""
    a = [P.doprint(x) for x in c.args]
    if c.name in _CONDITION:
        return "$" + _CONDITION[c.name].format(*a) + "$"
    if c.name == "distinct":
        return f"${' , '.join(a)}$ distinct" if len(a) > 2 else f"${a[0]} \\neq {a[1]}$"
    if c.name == "noncollinear":
        return f"the axes along ${a[0]}$ through ${', '.join(a[1:])}$ not coplanar"
    if c.name == "noncoplanar":
        return f"${', '.join(a)}$ not coplanar"
    if c.name == "off-axis":
        return f"${a[0]}$ not on the axis $({a[1]}, {a[2]})$"
    if c.name == "transversal":
        return f"${a[0]}$ not tangent to the touching surfaces at ${a[1]}$"
    if c.name in ("spanning", "spanning-c"):
        axes = ", ".join(f"$({a[i]}, {a[i + 1]})$" for i in range(1, len(a) - 1, 2))
        return f"the axes {axes} with independent moments about ${a[0]}$"
    if c.name == "subgroup":
        return f"${a[0]}$ one of Herv\\'e's subgroups"
    if c.name == "general":
        return f"${', '.join(a)}$ in general position"
    return tex_code(str(c))


def _statement(r) -> str:
    """The lemma's claim, in math."""
    if hasattr(r, "lhs"):
        rel = "=" if r.relation == "=" else r"\subseteq"
        return f"{P.doprint(r.lhs)} {rel} {P.doprint(r.rhs)}"
    sides = re.split(r" (=|⊆) ", r.statement)
    out = []
    for k, x in enumerate(sides):
        out.append((r"\subseteq" if x == "⊆" else "=") if k % 2 else math(x, _directions(r)))
    return " ".join(out)


def _conditions(r) -> list[str]:
    if hasattr(r, "lhs"):
        return [condition(c) for c in r.conditions if c.name != "ordered"]  # `ordered`: a naming convention
    return [f"${math(c, _directions(r))}$" for c in r.conditions]


def _cite(refs) -> str:
    keys = [(k, n) for k, n in refs if k in entries()]
    out = "".join(rf"\cite[{tex_text(n)}]{{{k}}}" if n else rf"\cite{{{k}}}" for k, n in keys)
    free = [n for k, n in refs if not k and n]
    return out + (" (" + tex_text("; ".join(free)) + ")" if free else "")


def _label(r) -> str:
    return "lem:" + re.sub(r"[^A-Za-z0-9.-]", "-", r.id)


def lemma(r) -> str:
    """One rule or lattice fact as a Lemma with its proof."""
    when = _conditions(r)
    near = " near the identity (as germs)" if r.scope == "local" else " as sets"
    title = f"{tex_code(r.id)}: {tex_text(r.name)}" if hasattr(r, "lhs") else f"{tex_code(r.id)}, of the lattice"
    body = [rf"\begin{{lemma}}[{title}]"
            rf"\label{{{_label(r)}}} {_cite(refs_of(r))}",
            ("For every geometry with " + "; ".join(when) + "," if when else "For every geometry,")
            + f" {'the two sides are equal' if getattr(r, 'relation', '=') == '=' else 'the inclusion holds'}{near}:",
            rf"\[ {_statement(r)}. \]", r"\end{lemma}"]
    proof = r.proof if isinstance(r.proof, str) else "\n\n".join(r.proof)
    if proof:
        body += [r"\begin{proof}", prose(proof, _directions(r)), r"\end{proof}"]
    else:
        body += [r"\begin{remark}", r"\emph{Verified numerically only}, not proved: its property check compares "
                 r"the two sides at random geometry meeting its conditions.", r"\end{remark}"]
    return "\n".join(body)


# -- the theorem --------------------------------------------------------------------------

def _reason(a, s, lemmas: dict, rules: dict) -> str:
    """Why step s holds, in the proof: the lemma it applies, the steps it comes from, the assumptions."""
    if s.rule == "contact":
        return tex_text(s.note)
    if s.rule in lemmas:
        out = rf"by Lemma~\ref{{{lemmas[s.rule]}}}"
        paper = [n for k, n in refs_of(rules[s.rule]) if k == "rojas2016" and n]
        if paper:  # the paper's equation this step stands beside
            out += rf" (the paper's {tex_text(paper[0])}~\cite{{rojas2016}})"
    elif s.rule == "serial":
        out = r"the finger's joints and its contact in series: the product of their subgroups~\cite{herve1978}"
    else:
        out = tex_text(s.note or s.rule)
    if s.premises:
        out += (" applied to " if s.rule in lemmas else "; from ") + ", ".join(rf"\eqref{{eq:{p}}}" for p in s.premises)
    if s.assumptions:
        out += "; assuming " + "; ".join(P.doprint(x) if isinstance(x, Phrase) else tex_text(str(x))
                                         for x in s.assumptions)
    return out


def _equations(c: Content) -> str:
    """The derivation as an align block, tagged by step number, each tag a label."""
    tex = P.equations(c)
    return re.sub(r"\\tag\{(\d+)\}", r"\\tag{\1}\\label{eq:\1}", tex)


def _result(a) -> str:
    rows = P.rows("&", P.pieces(a.result), P.width)
    return "\\begin{align*}\n" + " \\\\\n".join(rows) + "\n\\end{align*}"


def theorem(a, c: Content, lemmas: dict) -> list[str]:
    rel = "is contained in" if a.derivation.relation == "⊆" else "is"
    # The derivation's scope: an identification is numeric, and stays in the certificate's section.
    near = (", near the grasp (as germs at the grasp: the sets are equal for displacements near the identity),"
            if a.derivation.scope(a.rules) == "local" else ", as a set of displacements,")
    assumptions: list[str] = []
    for s in a.derivation.steps:
        for x in s.assumptions:
            t = P.doprint(x) if isinstance(x, Phrase) else tex_text(str(x))
            if t not in assumptions:
                assumptions.append(t)
    out = []
    if a.status == Status.CONTRADICTED:
        out += [r"\paragraph{This derivation is not a proof.} The numeric certificate contradicts it: "
                + tex_text(status_phrase(a)) + "."]
    out += [r"\begin{theorem}\label{thm:result}",
            f"The set of displacements of the object relative to the palm, for the hand {tex_code(a.hand.name)}, "
            f"{rel}{near}",
            _result(a),
            (r"where the geometry is generic: " + "; ".join(assumptions) + "." if assumptions else ""),
            r"\end{theorem}", r"\begin{proof}",
            r"Each line equals the one before it, or is built from the lines it names (the closed chains of "
            r"the fingers meet: their sets intersect~\cite{rojas2016}). In a term, $\cdot$ binds tighter "
            r"than $\cap$.", _equations(c), r"\begin{enumerate}"]
    rules = {r.id: r for r in c.rules}
    out += [rf"\item[\eqref{{eq:{s.number}}}] {_reason(a, s, lemmas, rules)}." for s in a.derivation.steps]
    out += [r"\end{enumerate}"]
    if a.status not in (Status.PROVED, Status.CONTRADICTED):
        out += [tex_text(f"The last line is {status_phrase(a)}.")]
    out += [r"\end{proof}"]
    return out


# -- the numeric certificate, apart from the proof -------------------------------------------

def certificate(a, c: Content) -> list[str]:
    out = [r"\section*{Numeric certificate}",
           "Evidence from numbers, independent of the proof above: it checks the theorem, it is no part of it.",
           r"\begin{itemize}"]
    numeric = [f"({s.number}) {d}" for s in a.derivation.steps for d, how in [a.dims[s.number]]]
    out.append(r"\item " + tex_text("dimensions of the lines: " + ", ".join(numeric)))
    out += [rf"\item {P.doprint(x)}" for x in c.identification + c.mobility + c.actuation]
    out.append(r"\end{itemize}")
    return out


# -- the bibliography -------------------------------------------------------------------------

def _author(name: str) -> str:
    """"Hervé, Jacques M." -> "Jacques M. Hervé"."""
    last, _, first = name.partition(",")
    return f"{first.strip()} {last.strip()}" if first else name.strip()


def bibitem(key: str) -> str:
    e = entries()[key]
    authors = [_author(n) for n in e.field("author").split(" and ")]
    who = ", ".join(authors[:-1]) + " and " + authors[-1] if len(authors) > 1 else authors[0]
    where = e.field("journal") or e.field("booktitle") or e.field("publisher")
    vol = e.field("volume") + (f"({e.field('number')})" if e.field("number") else "")
    pages = e.field("pages")
    tail = ", ".join(x for x in [rf"\emph{{{where}}}" if where else "", vol + (f":{pages}" if pages else ""),
                                 e.field("year")] if x)
    return rf"\bibitem{{{key}}} {who}. {e.field('title')}. {tail}."


def latex(a, preamble=(), body=()) -> str:
    """The article: the lemmas, the theorem and its proof, the certificate, the bibliography.

    `preamble`: extra preamble lines, after the standard packages (e.g. `\\usepackage{tikz}`).
    `body`: extra blocks (strings of LaTeX) placed after the certificate, before the bibliography
    (e.g. TikZ figures of the hand). The caller escapes what it puts there (`tex_text`,
    `tex_code`, `tex_name` help)."""
    c = content(a)
    lemmas = {r.id: _label(r) for r in c.rules}
    cited = dict.fromkeys(CITED_ALWAYS)
    for r in c.rules:
        cited.update(dict.fromkeys(k for k, _ in refs_of(r) if k in entries()))
    out = [*PREAMBLE, *preamble, r"\begin{document}",
           rf"\section*{{Gross-motion analysis of {P.doprint(Code(c.hand))}}}",
           rf"The hand is declared in the file {tex_code(Path(c.file).name)}. Its displacement set is derived in "
           r"Herv\'e's algebra of displacement subgroups~\cite{herve1978} by the method of Rojas and "
           r"Dollar~\cite{rojas2016}: each finger's set is the product of its joints' subgroups and its contact's, "
           r"and the object's is their intersection. Each step applies one of the lemmas below.",
           r"\sloppy",  # after the title: long names (imported hands') break a line only between them
           r"\subsection*{Lemmas}"]
    out += [lemma(r) for r in c.rules] or ["No lemma is used."]
    out += [r"\subsection*{Result}", *theorem(a, c, lemmas), *certificate(a, c), *body,
            r"\begin{thebibliography}{9}", *(bibitem(k) for k in cited), r"\end{thebibliography}",
            r"\end{document}", ""]
    return "\n".join(x for x in out if x != "")

