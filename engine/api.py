"""The public Python API: load a hand, and ask what it can do.

    >>> import dexgroup
    >>> hand = dexgroup.load("2F-2RR")          # a catalog hand by name, or a path
    >>> dexgroup.mobility(hand).M
    4

Errors are `DexgroupError`s that name the argument at fault (`<claim>`, `<actuate>`),
not a command-line option.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import cast

from .algebra.terms import Cross, Dir, LineDir, Product, Pt, args_of, has_meet
from .analysis import results
from .derivation import simplify as simplification
from .errors import DexgroupError, Span, did_you_mean
from .hand.mobility import Mobility, mobility
from .hand.model import DirectionName, Hand
from .language.expressions import parse_term
from .language.parser import parse_text
from .language.validate import declared_names, geometry
from .present import analysis_json, printers, proof, simplify as simplify_printers, tikz
from .present.hand import summary_json, summary_text
from .present.report import report_parts
from .present.schemes import minimal_text, schemes_text
from .render.page import Page, page
from .sources import MODEL_SUFFIXES, catalog, load, loads

__all__ = ["Analysis", "Mobility", "Simplification", "analyze", "catalog", "load", "loads", "mobility", "parse_text",
           "report", "simplify", "summary_json", "summary_text", "verify"]


class Simplification(simplification.Simplification):
    """An expression reduced under given relations, as `simplify` returns it: the steps (a
    `Derivation`), the result, its status and dimension, the certificate's comparison, and
    its printers. Jupyter shows its steps as LaTeX."""

    def text(self, ascii: bool = False) -> str:
        return simplify_printers.text(self, ascii)

    def to_json(self, ascii: bool = False) -> dict:
        return simplify_printers.to_json(self, ascii)

    def latex(self) -> str:
        return simplify_printers.latex(self)

    def _repr_markdown_(self) -> str:
        return "```\n" + self.text() + "\n```"


def simplify(expression: str, given=(), rules=None, certificate: bool = True) -> Simplification:
    """Reduce an expression of Hervé's algebra under relations between its directions, step by step.

        >>> s = dexgroup.simplify("G(u) ∩ G(v)")
        >>> str(s.result), s.status, s.dim
        ('{T(cross(u,v))}', 'proved', 1)

    `given`: relations written as in a `.hand` file (`"perpendicular v u"`, `"parallel line(A, B) u"`
    for B on the axis through A along u); x, y, z are the palm's orthonormal frame, every other
    name is generic where the relations do not relate it. With `certificate`, the result is
    compared with the expression at random geometry meeting the relations (numpy)."""
    from .language.given import given as read

    s = cast(Simplification, simplification.simplify(read(expression, tuple(given)), rules, into=Simplification,
                                                     positions=_shown_at))
    if certificate:
        from .certificate.given import check, turns  # numpy: only here

        s.certificate = check(s.given.expression, s.result, s.given.relations)
        if s.certificate is None:
            s.checked = "not compared: no random geometry met the relations"
        if isinstance(s.result, Product) and not has_meet(s.result):
            s.turns = turns(s.result, s.given.relations)
    return s


def _shown_at(rule, *at) -> bool:
    """A user's rule checked numerically where a binding puts it at several special positions at
    once (only a user's rule is asked, so numpy loads only for one)."""
    from .certificate.rulecheck import shown_at

    return shown_at(rule, *at)


class Analysis(results.Analysis):
    """The analysis of a hand, as `analyze` returns it: what `analysis.results.Analysis` holds
    (the derivation, the dimensions, the certificate, step 5 …) and its printers. Jupyter shows
    it as Markdown, or its steps as LaTeX."""

    def text(self, ascii: bool = False) -> str:
        return printers.text(self, ascii)

    def markdown(self) -> str:
        return printers.markdown(self)

    def latex(self, figures: bool = False) -> str:
        """The LaTeX document; with `figures`, the staged graphs of kinematic constraints as TikZ."""
        if not figures:
            return proof.latex(self)
        return proof.latex(self, preamble=tikz.PREAMBLE, body=(tikz.figures(self.hand, self.derivation),))

    def to_json(self, ascii: bool = False) -> dict:
        return analysis_json.to_json(self, ascii)

    def draw(self, actuate: list[str] | None = None, at: dict[str, float] | None = None):
        """The 3-D drawing of the hand and its free motions (a `Drawing`: Jupyter shows it
        inline as SVG; `.figure()` is the matplotlib Figure, `.save(path)` writes a file)."""
        from .render.drawing import drawing  # numpy and the witness: not for `check`

        axes = actuate if actuate is not None else (list(self.actuators) or None)
        return drawing(self.hand, actuate=axes, at=at, analysis=self)

    def report(self, actuate: list[str] | None = None):
        """The report page (`dexgroup report`): Jupyter shows it inline, its 3-D view to turn, with
        a slider per screw; `.save(path)` writes the HTML file. An analysis of an actuation
        reports the hand with those axes actuated."""
        axes = actuate if actuate is not None else (list(self.actuators) or None)
        return report(self.hand, actuate=axes, analysis=self)

    def _repr_markdown_(self) -> str:
        return self.markdown()

    def _repr_latex_(self) -> str:
        return printers.latex_body(self)


def analyze(
    hand: Hand | str | Path,
    actuate: list[str] | tuple[str, ...] | None = None,
    certificate: bool = True,
    certify_steps: bool = False,
    rules=None,
    progress=None,
    suggest: bool = True,
    posture: str | None = None,
) -> Analysis:
    """Derive the object's displacement set (or, with `actuate`, what escapes those
    actuators), with each step's dimension and, optionally, the numeric certificate.

    Where the certificate disagrees with the derived dimension, the steps are checked in
    order at the witness and the first that fails is `contradicted_at` (the guard: a
    derivation that a certificate refutes is never reported as proved). `progress(stage)`,
    if given, is called as the analysis moves from one stage to the next. With `suggest`, an
    identified set gets the rule that would prove it (dexgroup.learn: a property check); the
    `actuate` lines' rules are made on demand, `Actuation.suggestion()`.

    `hand` may be a path (`load`'s): a URDF or MJCF model's geometry is taken at `posture`, and the
    certificate is evaluated there too (`Analysis.model`)."""
    if not isinstance(hand, Hand):
        hand = load(hand, posture=posture)
    elif posture is not None:
        raise DexgroupError("posture= re-reads a model: give its path (dexgroup.analyze('hand.urdf', posture=…)), or"
                            " dexgroup.load(path, posture=…)", path="<posture>", label="bad-posture")
    return _analyze(hand, actuate, certificate, certify_steps, rules, progress, suggest)


def _analyze(hand: Hand, actuate, certificate: bool, certify_steps: bool, rules, progress, suggest: bool) -> Analysis:
    from .analysis.pipeline import analyze as run  # numpy: not for `check`

    return cast(Analysis, run(hand, actuate, certificate, certify_steps, rules, progress, suggest, make=Analysis))


def verify(hand: Hand, claim: str | None = None, seeds=(0, 1, 2), progress=None):
    """The hand's numeric certificate and, given a claim (an expression in the
    paper's notation), how the claim compares with the object's displacement set.
    Returns (certificate, claim term or None, comparison or None). `progress(stage)`,
    if given, is called at each stage."""
    from .certificate.certify import certify  # numpy: not for `check`
    from .certificate.compare import verify_claim
    from .certificate.numeric import NumericLimit

    progress = progress or (lambda stage: None)
    if claim is None:
        progress("certificate")
        return certify(hand, seeds), None, None
    term = parse_term(claim, path="<claim>")
    _check_claim_names(hand, term, claim)
    try:
        comparison, cert = verify_claim(hand, term, seeds, progress=progress)
    except NumericLimit as exc:  # e.g. a claim with an intersection inside a product, singular at the grasp
        raise DexgroupError(f"the certificate cannot compare this claim honestly: {exc}", path="<claim>",
                            label="numeric-limit") from None
    return cert, term, comparison


def _check_claim_names(hand: Hand, term, text: str) -> None:
    """Every point, direction and named pitch a claim names must be the hand's, and a cross product's
    directions not parallel."""
    points, directions = declared_names(hand)
    pitches = {j.pitch for j in hand.all_joints() if isinstance(j.pitch, str)}  # the named ones

    known: dict | set
    for a in args_of(term):
        if isinstance(a, (Pt, LineDir)):
            names, known, kind = [a.name] if isinstance(a, Pt) else [a.p, a.q], points, "point"
        elif isinstance(a, (Dir, Cross)):
            names, known, kind = [a.name] if isinstance(a, Dir) else [a.u, a.v], directions, "direction"
        else:  # a pitch: a number, or one of the hand's named pitches
            names, known, kind = [a.value] if isinstance(a.value, str) else [], pitches, "named pitch"
        for n in names:
            if n not in known:
                # The name as a whole word: in `{S(C1)}·{S(C)}`, the C after `S(`, not C1's.
                m = re.search(rf"(?<![\w]){re.escape(n)}(?![\w]|\s*\()", text)  # not a subgroup S(…)
                col = (m.start() if m else text.find(n)) + 1
                raise DexgroupError(
                    f"the claim names '{n}', which is not a {kind}"
                    f" of hand \"{hand.name}\"{did_you_mean(n, known)}",
                    path="<claim>",
                    span=Span(line=1, column=col, end_line=1, end_column=col + len(n)),
                    text=text,
                    label="bad-expression",
                )
        if isinstance(a, LineDir) and a.p == a.q:
            col = text.find("line") + 1
            raise DexgroupError(f"line({a.p}, {a.q}) has no direction: its two points are the same", path="<claim>",
                                span=Span(line=1, column=col, end_line=1, end_column=col + 4), text=text,
                                label="degenerate-line")  # as in a .hand file
        if isinstance(a, Cross):  # u × v names a direction only where u ∦ v
            if geometry(hand).parallel(DirectionName(name=a.u), DirectionName(name=a.v)):
                col = text.find("cross") + 1
                raise DexgroupError(f"{a} names no direction: {a.u} and {a.v} are parallel in hand \"{hand.name}\"",
                                    path="<claim>", span=Span(line=1, column=col, end_line=1, end_column=col + 5),
                                    text=text, label="bad-expression")



def report(source, actuate: list[str] | None = None, options=None, analysis=None):
    """The report page of a hand (a `Hand`, a `.hand` file or catalog name, or a URDF or MJCF
    model, imported with `options`, an `importer.Options`, and drawn at its real geometry):
    the 3-D view with its screws and sliders, the derivation, the staged graphs, the
    actuation schemes. Returns a `render.page.Page` (`.html`, `.save(path)`; Jupyter shows it)."""
    from .actuation.schemes import minimal, survey  # numpy: not for `check`
    from .render.drawing import drawing
    from .render.scene import scene

    geometry = where = None
    if isinstance(source, Hand):
        hand = source
    elif Path(source).suffix.lower() in MODEL_SUFFIXES:  # a robot model: drawn at its real geometry
        from .models.importer import Options, import_model  # numpy

        imp = import_model(str(source), options or Options())
        hand, geometry = imp.hand, imp.witness
        where = f"the real geometry of {source} at its grasp configuration"
    else:
        hand = load(source)
    a = analysis if analysis is not None and not analysis.actuators else analyze(hand)
    u = analyze(hand, actuate=actuate) if actuate else None
    d = drawing(hand, actuate=actuate, geometry=geometry, analysis=a, where=where)
    m = mobility(hand)
    schemes = schemes_text(hand, survey(hand, m.M), m, a.dim, limit=10)
    fewest = minimal_text(hand, minimal(hand), m, a.dim, limit=10)
    header, sections = report_parts(a, u, d.geometry, d.notes, schemes, fewest)
    from importlib.metadata import version  # costs `check` a tenth of its start-up: only here

    footer = (f"Written by dexgroup {version('dexgroup')}. The page fetches nothing: three.js r187 (MIT licence, in "
              "its script's first comment) and the page's own script and style are inlined, the mathematics is MathML.")
    title = f"dexgroup report: {hand.name}"
    view = scene(d)
    return Page(page(title, header, sections, view, footer), title, analysis=a, scene=view)
