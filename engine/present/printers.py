"""Printers of an Analysis: plain text (ASCII), Unicode text, Markdown and LaTeX (JSON: `analysis_json`).

One printer class per format, each extending the printer of terms and prose of its notation
(`algebra.terms`, `algebra.latex`: dispatch over classes as SymPy's `Printer` does) with the
analysis's `Content`. No format is made from another format's output.

Every format prints the same content, gathered once by `content(a)`: the steps with their
justifications, the result and its status, the mobilities and the certificate, the step-5
lines of the hand's `actuate` declarations, and the rules the derivation used (id, title
and citation). The printers only read the Analysis.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..algebra import latex as latex_terms, terms
from ..algebra.latex import TEX_SYMBOL, tex_text
from ..algebra.terms import Code, Meet, Phrase, Product
from ..certificate.verdicts import Verdict
from ..derivation.steps import Status
from ..language.degenerate import degenerate_contacts

# -- statuses ------------------------------------------------------------------------------
# How a status reads, by status: a phrase, or a function giving one of what has the status
# (an Analysis, or a step-5 Actuation: both have `.status` and `.result`). A new status
# (identified, unnamed …) is one entry here; one that has none prints as its own name.


def _contradicted(x) -> str:
    at = getattr(x, "contradicted_at", None)
    # An `actuate` line's steps are those of `analyze --actuate` with its axes, not printed here.
    of = "" if hasattr(x, "derivation") else f" of `analyze --actuate {','.join(x.actuated)}`"
    why = getattr(x, "failed_assumptions", {}).get(at)  # a `general(…)` the witness puts in special position
    return "CONTRADICTED: " + (f"the certificate refutes step ({at}){of}" + (f"'s assumption: {why}" if why else "")
                               if at is not None else
                               "the certificate disagrees, though no single step fails its own check at the witness")


STATUS: dict = {
    "proved": "proved",
    "unresolved": lambda x: "unresolved: no rule reduces the " + (
        "last intersection" if isinstance(x.result, Meet) else "intersection inside it"),
    "contradicted": _contradicted,
    "identified": lambda x: f"identified as {x.identification.name} by the certificate: numeric evidence, not a proof",
    "unnamed": lambda x: "unnamed: no rule reduces the " + (
        "last intersection" if isinstance(x.result, Meet) else "intersection inside it")
        + ", and no named product has its tangent space and finite membership",
}


SCOPE = {"local": "; near the grasp", "global": "; globally"}  # what "=" means: germs at the grasp, or sets


def status_phrase(x) -> str:
    v = STATUS.get(x.status, x.status)
    return v(x) if callable(v) else v


# -- the content every format prints -------------------------------------------------------


@dataclass(frozen=True)
class Line:
    """One step as printed: its number, the label it opens (None on a continuation), the
    expression (lhs and rhs, or one term) and its justification."""

    number: int
    label: str | None
    lhs: object | None  # None when the step states one term (lhs = rhs)
    rhs: object
    relation: str
    contact: bool
    why: Phrase


@dataclass(frozen=True)
class Content:
    """What every format prints of an analysis, in order: the steps, the result, the mobility,
    the actuation, the rules used."""

    hand: str
    file: str
    lines: tuple[Line, ...]
    headline: Phrase
    mobility: tuple[Phrase, ...]
    actuation: tuple[Phrase, ...]
    rules: tuple  # the rules the derivation used, in order of first use
    identification: tuple[Phrase, ...] = ()  # where no rule proved the set: dexgroup.identify's findings


def _why(a, s) -> Phrase:
    if s.rule == "contact":
        return Phrase(s.note)
    parts: list = [Code(s.rule)]
    if s.premises:
        parts += ["; from " + ", ".join(f"({p})" for p in s.premises)]
    for k, x in enumerate(s.assumptions):
        parts += ["; assuming " if k == 0 else "; ", x]
    d, how = a.dims[s.number]
    parts += [f"; dim {d}" + (" (numeric)" if how.startswith("numeric") else f" ({how})" if how.startswith("as ") else "")]
    if a.step_certificates:
        v = a.step_certificates.get(s.number)
        parts += ["; certified" if v == Verdict.HOLDS else f"; NOT CERTIFIED ({v})"]
    return Phrase(*parts)


def _headline(a) -> Phrase:
    what = ("uncontrollable displacement set with " + ", ".join(a.actuators) + " actuated"
            if a.actuators else "displacement set of the object")
    verdict = status_phrase(a) + (SCOPE[a.scope] if a.status != Status.CONTRADICTED else "")
    if a.derivation.relation == "⊆":  # coupled joints, or a graph that is not series-parallel
        why = ("the derivation is of the uncoupled chains, and coupled joints move less" if a.hand.couplings else
               "the graph is not series-parallel, and each of its paths from the palm to the object carries it")
        if a.certificate is not None:  # the certificate's own dimension first, the bound second
            return Phrase(f"{what}: dim {a.certificate.finite_dim} by the certificate, "
                          + ("inside" if a.agrees else "OUTSIDE") + " the outer bound ", a.result,
                          f" (dim {a.dim}, {verdict}: {why})")
        return Phrase(f"{what} ⊆ ", a.result, f" (an outer bound, dim {a.dim}, {verdict}: {why})")
    return Phrase(f"{what}: ", a.result, f" (dim {a.dim}; {verdict})")


def _mobility(a) -> tuple[Phrase, ...]:
    m = a.mobility
    out = [Phrase(f"structural mobility, eq. (2): {m}" + (" (c: coupling constraints)" if m.couplings else ""))]
    if a.certificate is not None:
        c = a.certificate
        out.append(Phrase(f"chain mobility {c.chain_mobility}; object mobility {c.finite_dim}"
                          + (f" (tangent space at the grasp: {c.tangent_dim}, a branch point)" if c.branch_point else "")))
        out += [Phrase(line) for line in c.local_lines()]
        eps = c.finite_dim - m.M
        if eps and not a.actuators:
            out.append(Phrase(f"ε = object mobility − M = {eps:+d}"))
        out.append(Phrase(f"certificate (seeds {', '.join(str(s.seed) for s in c.seeds)}){agreement(a)}"
                          + (f"; UNSTABLE: {', '.join(c.unstable)}" if c.unstable else "")))
        if a.model is not None:  # the certificate at the model's own geometry in its posture
            out += [Phrase(line) for line in a.model.lines("uncontrolled" if a.actuators else "free")]
        if a.membership is not None:  # a proved set: is it the hand's, beyond its dimension?
            verdict, detail = a.membership
            out.append(Phrase(f"membership: the derived set passes {detail}" if verdict == Verdict.HOLDS else
                              f"membership: the derived set FAILS ({detail})"))
    return tuple(out)


def agreement(a) -> str:
    """How the certificate compares with the derivation: ': agrees with dim 4', or, for an outer
    bound (coupled joints), its own dimension first: ' finds dim 3, inside the outer bound of dim 4'."""
    if a.derivation.relation == "=":
        return f": {'agrees' if a.agrees else 'DISAGREES'} with dim {a.dim}"
    return (f" finds dim {a.certificate.finite_dim}, " + ("inside" if a.agrees else "OUTSIDE")
            + f" the outer bound of dim {a.dim}")


def _actuation(a) -> tuple[Phrase, ...]:
    out = []
    for x in a.actuation:
        head = ["actuate "] + ([f"{x.name}: "] if x.name else [])
        for k, axis in enumerate(x.actuated):
            head += [" "] * (k > 0) + [Code(axis)]
        if x.dim == 0 and x.status != Status.CONTRADICTED:  # a refuted {I} claims no control
            tail = ([": controls the object"] if x.status == Status.PROVED else
                    [": controls the object (", status_phrase(x), "; no rule reduces ", x.result, ")"]
                    if x.status == Status.IDENTIFIED else
                    [": controls the object by the certificate only (no rule reduces ", x.result,
                     "; its dimension near the grasp is 0)"])
        elif x.relation == "⊆" and getattr(x.analysis, "certificate", None) is not None:  # coupled joints
            k = x.analysis.certificate.finite_dim
            tail = [f": the certificate finds dim {k} uncontrolled" if k else ": the certificate finds it controls"
                    " the object", ", inside the outer bound ", x.result, f" (dim {x.dim}, {status_phrase(x)})"]
        elif x.relation == "⊆":  # coupled joints: an outer bound
            tail = [": leaves at most ", x.result, f" uncontrolled (an outer bound, dim {x.dim},"
                    f" {status_phrase(x)})"]
        else:
            near = SCOPE["local"] if x.analysis is not None and x.analysis.scope == "local" and \
                x.status != "contradicted" else ""
            tail = [": leaves ", x.result, f" uncontrolled (dim {x.dim}, {status_phrase(x)}{near})"]
        out.append(Phrase(*head, *tail))
        if x.analysis is not None and x.analysis.model is not None:
            out += [Phrase("  " + line) for line in x.analysis.model.lines("uncontrolled")]
    return tuple(out)


def rules_used(a, steps=None) -> tuple:
    """The rules of `a.rules` that the steps (default: those of `a.derivation`) name, in order
    of first use; the contact, serial and relations steps are not rules of the rule set."""
    by_id: dict = {}
    for r in a.rules or ():
        by_id.setdefault(r.id, r)  # the first rule of an id is the one the engine takes
    by_id.update(getattr(getattr(a, "derivation", a), "facts", {}))  # the lattice's facts the steps cite
    out: dict = {}
    for s in a.derivation.steps if steps is None else steps:
        if s.rule in by_id:
            out.setdefault(s.rule, by_id[s.rule])
    return tuple(out.values())


def rules_footer(rules, printer, indent: str = "  ") -> list[str]:
    """The text lines that end a derivation: `rules used:`, then id, title — citation."""
    if not rules:
        return []
    w = max(len(r.id) for r in rules)
    return [f"{indent[:-2]}rules used:"] + [
        f"{indent}{printer.doprint(Code(r.id)):<{w}}  {printer.doprint(r.name)}{printer.doprint(' — ')}{printer.doprint(r.cite)}"
        for r in rules]


def content(a) -> Content:
    lines, last = [], None
    for s in a.derivation.steps:
        opens = s.label != last
        last = s.label
        contact = s.rule == "contact"
        one = contact or (opens and s.lhs == s.rhs)
        lines.append(Line(s.number, s.label if opens else None, None if one or not opens else s.lhs, s.rhs,
                          s.relation, contact, _why(a, s)))
    ident: tuple[Phrase, ...] = ()
    if a.identification is not None:
        from ..naming.identify import status_text

        ident = tuple(Phrase(x) for x in status_text(a.identification))
    warned = tuple(Phrase(f"warning: {w}") for w in degenerate_contacts(a.hand))  # the file's own, every time
    return Content(a.hand.name, a.hand.path, tuple(lines), _headline(a), warned + _mobility(a), _actuation(a),
                   rules_used(a), ident)


# -- printers ------------------------------------------------------------------------------


class UnicodePrinter(terms.UnicodePrinter):
    """The analysis in the paper's notation."""

    # -- the analysis --------------------------------------------------------------------
    def _print_Content(self, c: Content) -> str:
        out = [f'hand "{self.doprint(c.hand)}" ({self.doprint(c.file)}): gross-motion analysis']
        pad = 0
        for ln in c.lines:
            num, rel = f"  ({ln.number})", self.doprint(ln.relation)
            label = self.doprint(ln.label) if ln.label is not None else None
            if ln.contact:
                out.append(f"{num} {label}: {self.doprint(ln.rhs)}    [{self.doprint(ln.why)}]")
                continue
            if label is not None:
                pad = len(num) + 1 + len(label)
                if ln.lhs is None:
                    expr = f"{rel} {self.doprint(ln.rhs)}"
                else:
                    expr = f"= {self.doprint(ln.lhs)} {rel} {self.doprint(ln.rhs)}"
                out.append(f"{num} {label} {expr}    [{self.doprint(ln.why)}]")
            else:
                out.append(f"{num}{' ' * (pad - len(num))} {rel} {self.doprint(ln.rhs)}    [{self.doprint(ln.why)}]")
        out.append(self.doprint(c.headline))
        out += [self.doprint(x) for x in c.identification + c.mobility + c.actuation]
        out += rules_footer(c.rules, self)
        return "\n".join(out)


class TextPrinter(terms.TextPrinter, UnicodePrinter):
    """The analysis in plain ASCII, for terminals without Unicode."""


UNICODE, TEXT = UnicodePrinter(), TextPrinter()


def _fence(s: str) -> str:
    """Markdown inline code that shows s literally, whatever backticks it holds."""
    n = max((len(m) for m in re.findall("`+", s)), default=0) + 1
    pad = " " if s.startswith("`") or s.endswith("`") else ""
    return "`" * n + pad + s + pad + "`" * n


class MarkdownPrinter(UnicodePrinter):
    """A Markdown table of the steps; terms and identifiers in code spans."""

    def _print_str(self, s: str) -> str:
        return re.sub(r"([\\`*_{}\[\]<>|#~$])", r"\\\1", s)

    def _print_Code(self, s: str) -> str:
        return _fence(str(s)).replace("|", r"\|")

    def term(self, t) -> str:
        return _fence(self.doprint(t)).replace("|", r"\|")

    def _print_Content(self, c: Content) -> str:
        out = [f"### Gross-motion analysis of {self.doprint(Code(c.hand))}", "",
               f"File: {self.doprint(Code(c.file))}", "",
               "| # | | expression | justification |", "|---|---|---|---|"]
        for ln in c.lines:
            expr = f"{ln.relation} {self.term(ln.rhs)}"
            if ln.lhs is not None:
                expr = f"{self.term(ln.lhs)} {expr}"
            elif ln.label is not None and (ln.contact or ln.relation == "="):
                expr = self.term(ln.rhs)
            out.append(f"| ({ln.number}) | {self.doprint(ln.label or '')} | {expr} | {self.doprint(ln.why)} |")
        out += ["", "**" + self.doprint(c.headline) + "**", ""]
        out += [f"- {self.doprint(x)}" for x in c.identification + c.mobility + c.actuation]
        if c.rules:
            out += ["", "Rules used:", "", "| rule | title | citation |", "|---|---|---|"]
            out += [f"| {self.doprint(Code(r.id))} | {self.doprint(r.name)} | {self.doprint(r.cite)} |" for r in c.rules]
        return "\n".join(out) + "\n"


class LatexPrinter(latex_terms.LatexPrinter, UnicodePrinter):
    """The analysis in LaTeX: its steps as an align block, justifications, result and rules."""

    # Width of one line of an equation, labels included, in characters of the Unicode
    # rendering: longer products and intersections are broken over lines (article, 10 pt).
    width = 58

    def label(self, label: str) -> str:
        """A step's label: S1 -> \\mathcal{S}_{\\text{1}}, the finger's name upright."""
        if label[0] in "SP" and label[1:]:
            return r"\mathcal{" + label[0] + r"}_{\text{" + tex_text(label[1:]) + "}}"
        if label.startswith("contact "):
            return r"\text{contact } " + self.name(label[len("contact "):])
        return r"\text{" + tex_text(label) + "}"

    def pieces(self, t) -> list[tuple[str, int]]:
        """A term cut where a long line may break: (LaTeX, width) for each factor of a
        product or part of an intersection, each after the first led by its operator.
        The width is that of the Unicode rendering, in characters."""
        u = UNICODE
        if isinstance(t, Meet):
            out = []
            for k, p in enumerate(t.parts):
                ps = self.pieces(p)
                out += [(self.cap + ps[0][0], ps[0][1] + 3)] + ps[1:] if k else ps
            return out
        if isinstance(t, Product):
            out = []
            for k, f in enumerate(t.factors):
                tex = rf"\left({self.doprint(f)}\right)" if isinstance(f, Meet) else self.doprint(f)
                out.append(((self.dot if k else "") + tex, len(u.doprint(f)) + 2 * isinstance(f, Meet) + (k > 0)))
            return out
        return [(self.doprint(t), len(u.doprint(t)))]

    def rows(self, lead: str, pieces: list[tuple[str, int]], budget: float, used: float = 2) -> list[str]:
        """Fill rows of at most `budget` characters, the `lead` (label and relation) taking
        `used` of them; a continuation row starts indented with the operator it breaks at
        (`{}` keeps that operator binary)."""
        rows, cur, empty = [], lead, True
        for tex, w in pieces:
            if used + w > budget and not empty:
                rows.append(cur)
                cur, used = r"&\quad {}", 4
            cur, used, empty = cur + tex, used + w, False
        rows.append(cur)
        return rows

    @staticmethod
    def label_width(label: str) -> float:
        """A label's printed width in characters (a subscript is about 0.7 of a character)."""
        if label[0] in "SP" and label[1:]:
            return 1 + 0.7 * len(label[1:])
        return len(label)

    def equations(self, c: Content) -> str:
        """The steps as one align block, tagged by their numbers, which the justifications cite.
        The labels make the left column; the right one gets what is left of the line."""
        rows = []
        budget = self.width - max((self.label_width(ln.label) for ln in c.lines if ln.label and not ln.contact), default=0)
        for ln in c.lines:
            head = (self.label(ln.label) + " ") if ln.label is not None else ""
            rel = TEX_SYMBOL.get(ln.relation, ln.relation)
            if ln.contact:  # in the right column, so that the contact's name does not widen the left one
                step = self.rows(rf"&{head}\colon ", self.pieces(ln.rhs), budget, 2 + len(ln.label or ""))
            elif ln.lhs is not None:
                step = self.rows(f"{head}&= ", self.pieces(ln.lhs), budget)
                step += self.rows(rf"&{rel} ", self.pieces(ln.rhs), budget)
            else:
                step = self.rows(f"{head}&{rel} ", self.pieces(ln.rhs), budget)
            rows += [r + r" \notag" for r in step[:-1]] + [step[-1] + rf" \tag{{{ln.number}}}"]
        return "\\begin{align}\n" + " \\\\\n".join(rows) + "\n\\end{align}"

    def _print_Content(self, c: Content) -> str:
        return self.body(c)

    def body(self, c: Content) -> str:
        out = [rf"\section*{{Gross-motion analysis of {self.doprint(Code(c.hand))}}}",
               rf"File: {self.doprint(Code(c.file))}", "", self.equations(c), r"\paragraph{Justifications.}",
               r"\begin{enumerate}"]
        out += [rf"\item[({ln.number})] {self.doprint(ln.why)}" for ln in c.lines]
        out += [r"\end{enumerate}", r"\paragraph{Result.} " + self.doprint(c.headline), "",
                r"\begin{itemize}"]
        out += [rf"\item {self.doprint(x)}" for x in c.identification + c.mobility + c.actuation]
        out.append(r"\end{itemize}")
        if c.rules:
            out += [r"\paragraph{Rules used.}", r"\begin{description}"]
            out += [rf"\item[{self.doprint(Code(r.id))}] {self.doprint(r.name)} --- {self.doprint(r.cite)}" for r in c.rules]
            out.append(r"\end{description}")
        return "\n".join(out)


LATEX_PREAMBLE = (r"\documentclass{article}", r"\usepackage[utf8]{inputenc}", r"\usepackage{amsmath,amssymb}",
                  r"\allowdisplaybreaks", r"\emergencystretch=3em")


def latex_body(a) -> str:
    """The steps as an align block: what a notebook shows (`_repr_latex_`)."""
    return LatexPrinter().equations(content(a))


def text(a, ascii: bool = False) -> str:
    return (TEXT if ascii else UNICODE).doprint(content(a))


def markdown(a) -> str:
    return MarkdownPrinter().doprint(content(a))
