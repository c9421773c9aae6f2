"""Printers of a simplification (`dexgroup simplify`): text (Unicode or ASCII), JSON and LaTeX.

A simplification prints like a derivation: numbered steps `lhs = rhs`, each with its rule or
lattice fact, premises, assumptions and dimension; then the result with its status, the
certificate's verdict where it ran, and the rules and facts used with their statements.
"""

from __future__ import annotations

from ..algebra.latex import TEX_SYMBOL, tex_text
from ..algebra.terms import Code, Phrase
from ..certificate.verdicts import Verdict
from ..derivation.steps import Status
from .printers import LATEX_PREAMBLE, TEXT, UNICODE, LatexPrinter, Line, rules_footer, rules_used


def _why(s, step) -> Phrase:
    parts: list = [Code(step.rule)]
    if step.premises:
        parts.append("; from " + ", ".join(f"({p})" for p in step.premises))
    for k, x in enumerate(step.assumptions):
        parts += ["; assuming " if k == 0 else "; ", x]
    d = s.dims.get(step.number)
    if d is not None and step.label != "result":
        parts.append(f"; dim {d}")
    return Phrase(*parts)


def lines(s) -> list[Line]:
    """The steps as the analysis printers' lines: a label opens each part's steps."""
    out, last = [], None
    for step in s.derivation.steps:
        opens = step.label != last
        last = step.label
        one = step.lhs == step.rhs
        lhs = None if one or not opens else step.lhs
        label = step.label if opens and step.label != "result" else None
        out.append(Line(step.number, label, lhs, step.rhs, step.relation, False, _why(s, step)))
    return out


def status_phrase(s) -> Phrase:
    if s.status == Status.PROVED and s.subgroup is False:
        gen = [", which generates ", s.generates, f" (dim {s.generates.dim})"] if s.generates is not None else []
        return Phrase("proved: a product, not a subgroup", *gen)
    return Phrase({"proved": "proved", "unreduced": "unreduced: no rule shortens the product, and whether it is "
                   "a subgroup is not known", "unresolved": "unresolved: no rule reduces the intersection"}[s.status])


def _certificate(s) -> str | None:
    c = s.certificate
    if c is None:
        return None if s.checked is None else f"certificate: {s.checked}"
    seeds = ", ".join(map(str, c.seeds))
    if c.verdict == Verdict.HOLDS:
        return (f"certificate (random geometry meeting the relations, seeds {seeds}): the result agrees with the "
                f"expression, dim {c.lhs_dim}")
    return (f"certificate (seeds {seeds}): the result DISAGREES with the expression ({c.verdict}: dimensions "
            f"{c.lhs_dim} and {c.rhs_dim}, tangent spaces {'equal' if c.same_tangent else 'different'})")


def _turns(s) -> str:
    if s.turns:
        return ("its left-translated tangent space turns along its own motions: certifiably not a subgroup "
                "(a subgroup's stays fixed)")
    return "its left-translated tangent space stays fixed at the sampled motions, as a subgroup's would"


def text(s, ascii: bool = False) -> str:
    p = TEXT if ascii else UNICODE
    head = f"simplify {p.doprint(s.given.expression)}"
    if s.given.texts:
        head += ", given " + "; ".join(s.given.texts)
    out = [head]
    pad = 0
    for ln, step in zip(lines(s), s.derivation.steps):
        num = f"  ({ln.number})"
        if step.label == "result":  # what the lattice proves of the product that is left
            out.append(f"{num}{' ' * (pad - len(num))} {p.doprint(ln.rhs)} {p.doprint(step.note)}    "
                       f"[{p.doprint(ln.why)}]")
        elif ln.label is not None:
            pad = len(num) + 1 + len(ln.label)
            expr = f"= {p.doprint(ln.rhs)}" if ln.lhs is None else f"= {p.doprint(ln.lhs)} = {p.doprint(ln.rhs)}"
            out.append(f"{num} {ln.label} {expr}    [{p.doprint(ln.why)}]")
        else:
            out.append(f"{num}{' ' * (pad - len(num))} = {p.doprint(ln.rhs)}    [{p.doprint(ln.why)}]")
    dim = f"dim {s.dim}; " if s.dim is not None else ""
    out.append(f"result: {p.doprint(s.result)} ({dim}{p.doprint(status_phrase(s))})")
    cert = _certificate(s)
    if cert:
        out.append(cert)
    if s.turns is not None:
        out.append(_turns(s))
    out += rules_footer(rules_used(s, s.derivation.steps), p)
    return "\n".join(out)


def _statement(r) -> str:
    return getattr(r, "statement", None) or f"{r.lhs} {r.relation} {r.rhs}"


def to_json(s, ascii: bool = False) -> dict:
    p = TEXT if ascii else UNICODE
    c = s.certificate
    return {
        "given": {"expression": p.doprint(s.given.expression), "relations": list(s.given.texts)},
        "expression": p.doprint(s.result),
        "dim": s.dim,
        "status": s.status,
        "subgroup": s.subgroup,
        **({"generates": p.doprint(s.generates)} if s.generates is not None else {}),
        "steps": [{"number": st.number, "label": st.label, "lhs": p.doprint(st.lhs), "rhs": p.doprint(st.rhs),
                   "relation": st.relation, "rule": st.rule, "premises": list(st.premises),
                   "assumptions": [p.doprint(a) for a in st.assumptions], "dim": s.dims.get(st.number),
                   "note": p.doprint(st.note)} for st in s.derivation.steps],
        "rules_used": [{"id": r.id, "title": r.name, "statement": _statement(r), "cite": r.cite,
                        **({"scope": r.scope} if hasattr(r, "scope") else {})}
                       for r in rules_used(s, s.derivation.steps)],
        "certificate": None if c is None else {"verdict": c.verdict, "dims": [c.lhs_dim, c.rhs_dim],
                                               "same_tangent": c.same_tangent, "seeds": list(c.seeds),
                                               **({"turns": s.turns} if s.turns is not None else {})},
    }


def latex(s) -> str:
    """A LaTeX document: the steps as an align block, their justifications, the result."""
    printer = LatexPrinter()
    rows = []
    for ln, step in zip(lines(s), s.derivation.steps):
        head = (printer.label(ln.label) + " ") if ln.label is not None else ""
        rel = TEX_SYMBOL.get(ln.relation, ln.relation)
        if step.label == "result":
            rows.append(rf"&{printer.doprint(ln.rhs)} \text{{ is not a subgroup}} \tag{{{ln.number}}}")
            continue
        body = printer.doprint(ln.rhs)
        if ln.lhs is not None:
            body = f"{printer.doprint(ln.lhs)} {rel} {body}"
        rows.append(f"{head}&{rel} {body} \\tag{{{ln.number}}}")
    out = [*LATEX_PREAMBLE, r"\begin{document}", r"\section*{Simplification}",
           "Given " + printer.term(s.given.expression) + (
               ", with " + "; ".join(rf"\texttt{{{tex_text(t)}}}" for t in s.given.texts) if s.given.texts else "")
           + ".", "", "\\begin{align}\n" + " \\\\\n".join(rows) + "\n\\end{align}",
           r"\paragraph{Justifications.}", r"\begin{enumerate}"]
    out += [rf"\item[({ln.number})] {printer.doprint(ln.why)}"
            + (f": {printer.doprint(step.note)}" if step.label == "result" else "")
            for ln, step in zip(lines(s), s.derivation.steps)]
    dim = f"dim {s.dim}; " if s.dim is not None else ""
    out += [r"\end{enumerate}", r"\paragraph{Result.} " + printer.term(s.result) + " ("
            + tex_text(dim) + printer.doprint(status_phrase(s)) + ")."]
    used = rules_used(s, s.derivation.steps)
    if used:
        out += [r"\paragraph{Rules used.}", r"\begin{description}"]
        out += [rf"\item[{printer.doprint(Code(r.id))}] {printer.doprint(r.name)} --- {printer.doprint(r.cite)}"
                for r in used]
        out.append(r"\end{description}")
    out += [r"\end{document}", ""]
    return "\n".join(out)
