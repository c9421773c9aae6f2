"""The analysis of a hand: derivation, displacement set, mobilities and certificate.

`analyze(hand)` is what the CLI's `analyze` prints and what a notebook shows;
printers here only read the Analysis.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from .algebra.terms import Term
from .certificate.conditions import general_position
from .certificate.dims import term_dim
from .derivation.engine import Engine
from .derivation.steps import Derivation
from .hand.mobility import Mobility, mobility
from .hand.model import Hand
from .rulebook.files import default_rules
from .threads import single_threaded

if TYPE_CHECKING:
    from .certificate.certify import Certificate

# numpy and the certificate are imported where they are used: a derivation whose steps'
# dimensions all follow from the rules, or a `check`, should not pay for them at start-up.


@dataclass(frozen=True)
class Actuation:
    """Step 5 for one of the hand's `actuate` lines: what escapes those actuators, as a term."""

    name: str | None
    actuated: tuple[str, ...]
    result: Term
    dim: int
    status: str
    relation: str = "="  # "⊆" with coupled joints: the result is an outer bound
    identification: object | None = None  # dexgroup.identify's findings, where no rule proved it
    contradicted_at: int | None = None  # the first step of its derivation its own certificate refutes
    agrees: bool | None = None  # the certificate's dimension with those axes locked is the derived one; None without
    analysis: "Analysis | None" = field(default=None, repr=False, compare=False)  # the analysis with those axes locked

    @property
    def ok(self) -> bool:
        """Nothing contradicts this outcome (as `Analysis.ok`)."""
        return self.status != "contradicted" and self.agrees is not False

    def suggestion(self):
        """The rule that would prove an identified outcome (dexgroup.learn, property-checked),
        or None; made on demand (`analyze --suggest-rules`), since nothing else prints it."""
        from .learn import suggest

        return suggest(self.analysis) if self.analysis is not None else None


@dataclass
class Analysis:
    hand: Hand
    derivation: Derivation
    mobility: Mobility
    dims: dict[int, tuple[int, str]]  # step number -> (dimension of its rhs, how it is known)
    certificate: Certificate | None = None
    step_certificates: dict[int, str] = field(default_factory=dict)  # step -> verdict
    actuated: tuple[str, ...] = ()
    actuation: list[Actuation] = field(default_factory=list)  # step 5 for the file's `actuate` lines
    rules: tuple = ()  # the rule set the derivation used (its printers cite the rules by id)
    contradicted_at: int | None = None  # the first step its own certificate refutes, where one does
    identification: object | None = None  # dexgroup.identify.Identification, where no rule proved the set
    membership: tuple[str, str] | None = None  # (verdict, detail) of a proved set's two-way membership check

    def __repr__(self) -> str:
        what = f" with {', '.join(self.actuated)} actuated" if self.actuated else ""
        return (f'<Analysis of "{self.hand.name}"{what}: {self.result} (dim {self.dim}; {self.status};'
                f" {len(self.derivation.steps)} steps)>")

    @property
    def result(self) -> Term:
        return self.derivation.result

    @property
    def dim(self) -> int:
        return self.dims[self.derivation.steps[-1].number][0]

    @property
    def agrees(self) -> bool | None:
        """Whether the certificate's dimension of the set near the grasp is the derived one,
        or within it where the derivation is an outer bound (coupled joints); None without
        a certificate."""
        if self.certificate is None:
            return None
        d = self.certificate.finite_dim
        return d == self.dim if self.derivation.relation == "=" else d <= self.dim

    @property
    def status(self) -> str:
        """'proved', 'unresolved', or 'contradicted': a step fails its own certificate, or the
        certificate contradicts a result the rules proved. A contradicted result is never
        reported as proved. Where no rule proved the set, what the identification found:
        'identified', 'unnamed' or 'unresolved' (see dexgroup.identify)."""
        if self.contradicted_at is not None or (self.agrees is False and self.derivation.status == "proved"):
            return "contradicted"
        if self.membership is not None and self.membership[0] != "holds":
            return "contradicted"
        if self.identification is not None:
            return self.identification.status
        return self.derivation.status

    @property
    def ok(self) -> bool:
        """Nothing contradicts the analysis, nor any of its `actuate` lines: what the CLI's
        exit code 0 means."""
        return self.status != "contradicted" and self.agrees is not False and all(x.ok for x in self.actuation)

    def displacement(self, ascii: bool = False) -> dict:
        out = {"expression": self.result.render(ascii), "dim": self.dim, "status": self.status}
        if self.derivation.relation != "=":  # coupled joints: an outer bound
            out["relation"] = self.derivation.relation
        if self.identification is not None and self.identification.name is not None:
            out["named"] = self.identification.name.render(ascii)
        if self.status == "contradicted":
            out["contradicted_at"] = self.contradicted_at  # the step the certificate refutes, or None
        return out

    # -- printers --------------------------------------------------------
    def text(self, ascii: bool = False) -> str:
        from .printers import text

        return text(self, ascii)

    def markdown(self) -> str:
        from .printers import markdown

        return markdown(self)

    def latex(self, figures: bool = False) -> str:
        """The LaTeX document; with `figures`, the staged graphs of kinematic constraints as TikZ."""
        from .printers import latex

        if not figures:
            return latex(self)
        from . import tikz

        return latex(self, preamble=tikz.PREAMBLE, body=(tikz.figures(self.hand, self.derivation),))

    def to_json(self, ascii: bool = False) -> dict:
        from .printers import to_json

        return to_json(self, ascii)

    def draw(self, actuate: list[str] | None = None, at: dict[str, float] | None = None):
        """The 3-D drawing of the hand and its free motions (a `Drawing`: Jupyter shows it
        inline as SVG; `.figure()` is the matplotlib Figure, `.save(path)` writes a file)."""
        from .drawing import drawing

        axes = actuate if actuate is not None else (list(self.actuated) or None)
        return drawing(self.hand, actuate=axes, at=at, analysis=self)

    def _repr_markdown_(self) -> str:
        return self.markdown()

    def _repr_latex_(self) -> str:
        from .printers import latex_body

        return latex_body(self)


@single_threaded()
def derived_dim(hand: Hand, rules=None) -> int:
    """`analyze(hand, certificate=False).dim`, the dimension of the derived displacement set,
    without the other steps' dimensions and the analyses of the file's `actuate` lines."""
    from .certificate.coupling import fixed_axes

    engine = Engine(hand, rules if rules is not None else default_rules(), general=general_position)
    d = engine.derive(fixed_axes(hand, frozenset()))
    return term_dim(d.steps[-1].rhs, hand, engine)[0]


@single_threaded()
def analyze(
    hand: Hand,
    actuate: list[str] | tuple[str, ...] | None = None,
    certificate: bool = True,
    certify_steps: bool = False,
    rules=None,
    progress=None,
    suggest: bool = True,
) -> Analysis:
    """Derive the object's displacement set (or, with `actuate`, what escapes those
    actuators), with each step's dimension and, optionally, the numeric certificate.

    Where the certificate disagrees with the derived dimension, the steps are checked in
    order at the witness and the first that fails is `contradicted_at` (the guard: a
    derivation that a certificate refutes is never reported as proved). `progress(stage)`,
    if given, is called as the analysis moves from one stage to the next. With `suggest`, an
    identified set gets the rule that would prove it (dexgroup.learn: a property check); the
    `actuate` lines' rules are made on demand, `Actuation.suggestion()`."""
    progress = progress or (lambda stage: None)
    from .hand.model import AxisRef
    from .language.validate import no_axis, resolve_axis

    rules = rules if rules is not None else default_rules()
    locked = frozenset()
    if actuate:
        names = []
        for a in actuate:
            axis, candidates = resolve_axis(hand, AxisRef(text=a))
            if axis is None:
                from .errors import DexgroupError

                raise DexgroupError(
                    (no_axis(hand, a) if not candidates else f"no joint axis is called '{a}'" +
                    f"; '{a}' carries {len(candidates)} axes: {', '.join(c.name for c in candidates)}"),
                    path="<actuate>", label="unknown-axis")
            names.append(axis.name)
        locked = frozenset(names)
    from .certificate.coupling import fixed_axes

    progress("deriving")
    engine = Engine(hand, rules, general=general_position)
    d = engine.derive(fixed_axes(hand, locked))  # an actuator drives its coupled group
    dims = {s.number: term_dim(s.rhs, hand, engine) for s in d.steps}
    a = Analysis(hand, d, mobility(hand), dims, actuated=tuple(sorted(locked)), rules=engine.rules)
    if not actuate:
        for act in hand.actuations:
            axes = [resolve_axis(hand, r)[0].name for r in act.axes]
            # With the certificate, each line has its own, and the same guard as the analysis
            # (with `certify_steps`, a step of its derivation that fails contradicts it too).
            sub = analyze(hand, actuate=axes, certificate=certificate, certify_steps=certify_steps, rules=rules,
                          progress=lambda stage, axes=axes: progress(f"actuate {' '.join(axes)}: {stage}"),
                          suggest=False)
            a.actuation.append(Actuation(act.name, tuple(sorted(axes)), sub.result, sub.dim, sub.status,
                                       sub.derivation.relation, sub.identification, sub.contradicted_at,
                                       sub.agrees, sub))
    if certificate:
        from .certificate.certify import certify
        from .certificate.membership import check_membership

        progress("certificate")
        a.certificate = certify(hand, locked=locked)
        if d.status != "proved" and d.relation == "=":  # (coupled joints: an outer bound, not named)
            _identify(a, suggest)
        elif d.status == "proved" and a.agrees and d.relation == "=" and not hand.couplings:
            progress("membership")
            a.membership = check_membership(a.result, hand, locked)
    if certify_steps or a.agrees is False or (a.membership is not None and a.membership[0] != "holds"):
        from .certificate.steps import certify_derivation, step_verdicts

    if certify_steps:
        a.step_certificates = certify_derivation(d, progress=progress)
        a.contradicted_at = next((n for n, v in a.step_certificates.items() if v == "fails"), None)
    elif a.agrees is False:
        # The guard: the first step whose two sides the certificate tells apart. A step
        # fails on dimensions or tangent spaces alone (SVD ranks), so no sampling is needed.
        verdicts = step_verdicts(d, samples=0, progress=progress)
        a.contradicted_at = next((n for n, v in verdicts if v == "fails"), None)
    elif a.membership is not None and a.membership[0] != "holds":
        # The set has the right dimension but is not the hand's: the first step whose two sides
        # differ, by ranks or (as the membership did) by sampled elements.
        verdicts = list(step_verdicts(d, progress=progress))
        a.contradicted_at = next((n for n, v in verdicts if v == "fails"),
                                 next((n for n, v in verdicts if v != "holds"), None))
    return a


def _identify(a: Analysis, suggest: bool = True) -> None:
    """Where no rule proved the set: name it from the certificate, or say why not; with
    `suggest`, propose the rule that would prove an identified set."""
    from .certificate.certify import certify
    from .identify import identify

    if a.certificate is None:
        a.certificate = certify(a.hand, locked=frozenset(a.actuated))
    a.identification = identify(a.hand, a.certificate, frozenset(a.actuated))
    if suggest and a.identification.status == "identified":
        from .learn import suggest as propose

        a.identification.suggestion = propose(a)  # the rule that would prove it, property-checked


