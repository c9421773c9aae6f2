"""HTML with MathML: the analysis as the report page prints it.

`HtmlPrinter` prints `printers.content(a)` (the steps, result, mobilities, actuation, rules
used) as HTML: prose escaped, identifiers in `<code>`, terms as MathML (`MathMLPrinter`),
which the browser typesets itself, so the page needs no font and no script for its
mathematics. Every name the hand or model file brings (the hand's name, points, directions,
fingers, the file's path) reaches the page through `esc`, so it is shown as text and never
read as markup.
"""

from __future__ import annotations

import html
import re

from ..algebra.terms import Meet, Product, Sub
from .printers import Code, Content, UnicodePrinter


def esc(s: str) -> str:
    """Text for HTML (and XML): &, <, > and both quotes as references."""
    return html.escape(str(s), quote=True)


def _mi(base: str) -> str:
    return f"<mi>{esc(base)}</mi>"


class MathMLPrinter(UnicodePrinter):
    """Terms as MathML (presentation markup, the elements of MathML Core): `{G(y)}` is an
    upright G with its arguments; a name's trailing digits are a subscript (C1 -> C₁)."""

    def name(self, n: str) -> str:
        m = re.fullmatch(r"(.*?)(\d+)", n)
        if m and m.group(1):
            return f"<msub>{_mi(m.group(1))}<mn>{m.group(2)}</mn></msub>"
        return _mi(n)

    @staticmethod
    def mo(op: str) -> str:
        if op in "(){}":  # the paper sets its brackets tight, as a function's
            return f'<mo lspace="0" rspace="0" stretchy="false">{op}</mo>'
        return f"<mo>{esc(op)}</mo>"

    def _print_str(self, s: str) -> str:
        return f"<mtext>{esc(s)}</mtext>"

    def _print_Code(self, s: str) -> str:
        return f"<mtext>{esc(s)}</mtext>"

    def _args(self, args) -> str:
        inner = self.mo(",").join(self.doprint(x) for x in args)
        return self.mo("(") + inner + self.mo(")")

    def _print_LineDir(self, d) -> str:
        return f"<mrow><mi>line</mi>{self.mo('(')}{self.name(d.p)}{self.mo(',')}{self.name(d.q)}{self.mo(')')}</mrow>"

    def _print_Cross(self, d) -> str:
        return f"<mrow>{self.name(d.u)}{self.mo('×')}{self.name(d.v)}</mrow>"

    def _print_Pitch(self, h) -> str:
        return f"<mn>{h.value:g}</mn>" if isinstance(h.value, float) else self.name(h.value)

    def _print_Var(self, v) -> str:
        return self.name(v.name)

    def _print_Sub(self, s: Sub) -> str:
        m = re.fullmatch(r"([A-Z]+)(\d*)", s.kind)
        assert m is not None, s.kind  # a kind is capitals and digits (terms.SIGNATURES)
        letter = f'<mi mathvariant="normal">{esc(m.group(1))}</mi>'
        kind = f"<msub>{letter}<mn>{m.group(2)}</mn></msub>" if m.group(2) else letter
        return f"<mrow>{self.mo('{')}{kind}{self._args(s.args) if s.args else ''}{self.mo('}')}</mrow>"

    def _print_Product(self, t: Product) -> str:
        parts = [f"<mrow>{self.mo('(')}{self.doprint(f)}{self.mo(')')}</mrow>" if isinstance(f, Meet) else
                 self.doprint(f) for f in t.factors]
        return "<mrow>" + self.mo("·").join(parts) + "</mrow>"

    def _print_Meet(self, t: Meet) -> str:
        return "<mrow>" + self.mo("∩").join(self.doprint(p) for p in t.parts) + "</mrow>"

    def label(self, label: str) -> str:
        """A step's label: S1 -> S with the finger's name as a subscript; 'contact C1' in words."""
        if label[0] in "SP" and label[1:]:
            return f"<msub><mi>{label[0]}</mi><mtext>{esc(label[1:])}</mtext></msub>"
        if label.startswith("contact "):
            return f"<mtext>contact\u00a0</mtext>{self.name(label[len('contact '):])}"
        return f"<mtext>{esc(label)}</mtext>"


MATHML = MathMLPrinter()


def math(inner: str) -> str:
    return f"<math>{inner}</math>"


class HtmlPrinter(UnicodePrinter):
    """Prose as escaped HTML, identifiers in code, terms in MathML."""

    def _print_str(self, s: str) -> str:
        return esc(s)

    def _print_Code(self, s: str) -> str:
        return f"<code>{esc(s)}</code>"

    def term(self, t) -> str:
        return math(MATHML.doprint(t))

    def _print_Content(self, c: Content) -> str:
        rows = []
        for ln in c.lines:
            head = MATHML.label(ln.label) if ln.label is not None else ""
            rel = MATHML.mo(ln.relation)
            if ln.contact:
                expr = MATHML.doprint(ln.rhs)
            elif ln.lhs is not None:
                expr = MATHML.mo("=") + MATHML.doprint(ln.lhs) + rel + MATHML.doprint(ln.rhs)
            else:
                expr = rel + MATHML.doprint(ln.rhs)
            rows.append(f'<tr id="step-{ln.number}"><td class="n">({ln.number})</td>'
                        f'<td>{math(head) if head else ""}</td><td class="expr">{math(expr)}</td>'
                        f'<td class="why">{self.doprint(ln.why)}</td></tr>')
        out = ['<table class="steps"><thead><tr><th>#</th><th></th><th>expression</th><th>justification</th></tr>'
               "</thead><tbody>", *rows, "</tbody></table>",
               f'<p class="result">{self.doprint(c.headline)}</p>', '<ul class="facts">']
        out += [f"<li>{self.doprint(x)}</li>" for x in c.identification + c.mobility + c.actuation]
        out.append("</ul>")
        if c.rules:
            out += ['<h3>Rules used</h3><table class="rules"><tbody>']
            out += [f"<tr><td>{self.doprint(Code(r.id))}</td><td>{self.doprint(r.name)}</td>"
                    f"<td>{self.doprint(r.cite)}</td></tr>" for r in c.rules]
            out.append("</tbody></table>")
        return "\n".join(out)


HTML = HtmlPrinter()
