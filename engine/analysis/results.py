"""What an analysis found, as data: the derivation, each step's dimension and how it is known,
the mobilities, the certificate, the `actuate` lines' step 5, the identification of a set no
rule reduces, and the verdicts these make together (`status`, `ok`).

The analysis itself is `pipeline.analyze`; the public object, with its printers
(`text()`, `markdown()`, `latex()`, `to_json()`, `draw()`), is `dexgroup.api.Analysis`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..algebra.terms import Term
from ..derivation.steps import Derivation, Status
from ..hand.mobility import Mobility
from ..hand.model import Hand

if TYPE_CHECKING:
    from ..certificate.certify import Certificate
    from ..naming.identify import Identification
    from ..rulebook.ruleset import RuleSet
    from .model import AtModel


@dataclass(frozen=True)
class Actuation:
    """Step 5 for one of the hand's `actuate` lines: what escapes those actuators, as a term."""

    name: str | None
    actuated: tuple[str, ...]
    result: Term
    dim: int
    status: str
    relation: str = "="  # "⊆" with coupled joints: the result is an outer bound
    identification: Identification | None = None  # naming.identify's findings, where no rule proved it
    contradicted_at: int | None = None  # the first step of its derivation its own certificate refutes
    agrees: bool | None = None  # the certificate's dimension with those axes locked is the derived one; None without
    analysis: Analysis | None = field(default=None, repr=False, compare=False)  # the analysis with those axes locked

    @property
    def ok(self) -> bool:
        """Nothing contradicts this outcome (as `Analysis.ok`)."""
        return self.status != Status.CONTRADICTED and self.agrees is not False

    def suggestion(self):
        """The rule that would prove an identified outcome (dexgroup.learn, property-checked),
        or None; made on demand (`analyze --suggest-rules`), since nothing else prints it."""
        from ..naming.learn import suggest  # here: it needs numpy, which `check` does not load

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
    held: tuple[str, ...] = ()  # the combined actuators held still (`(1 * A2 + 1 * A3)`): couplings in `hand`
    actuation: list[Actuation] = field(default_factory=list)  # step 5 for the file's `actuate` lines
    rules: RuleSet | tuple = ()  # the rule set the derivation used (its printers cite the rules by id)
    contradicted_at: int | None = None  # the first step its own certificate refutes, where one does
    failed_assumptions: dict[int, str] = field(default_factory=dict)  # step -> its general(…) the witness refutes
    identification: Identification | None = None  # where no rule proved the set
    membership: tuple[str, str] | None = None  # (verdict, detail) of a proved set's two-way membership check
    model: AtModel | None = None  # the certificate at the model's own geometry, where the hand has it

    def __repr__(self) -> str:
        what = f" with {', '.join(self.actuators)} actuated" if self.actuators else ""
        return (f'<Analysis of "{self.hand.name}"{what}: {self.result} (dim {self.dim}; {self.status};'
                f" {len(self.derivation.steps)} steps)>")

    @property
    def actuators(self) -> tuple[str, ...]:
        """What the actuators hold, as `--actuate` names them: the axes locked, then the combined ones."""
        return self.actuated + self.held

    @property
    def result(self) -> Term:
        assert self.derivation.result is not None  # a derivation ends with its result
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
        if self.contradicted_at is not None or (self.agrees is False and self.derivation.status == Status.PROVED):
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
        return self.status != Status.CONTRADICTED and self.agrees is not False and all(x.ok for x in self.actuation)

    @property
    def scope(self) -> str:
        """'global' where every rule and fact the derivation used is an identity of sets, 'local'
        (equal near the grasp) otherwise, and for a set the certificate identified."""
        if self.identification is not None:
            return "local"
        return self.derivation.scope(self.rules)

    def displacement(self, ascii: bool = False) -> dict:
        out = {"expression": self.result.render(ascii), "dim": self.dim, "status": self.status, "scope": self.scope}
        if self.derivation.relation != "=":  # coupled joints: an outer bound
            out["relation"] = self.derivation.relation
        if self.identification is not None and self.identification.name is not None:
            out["named"] = self.identification.name.render(ascii)
        if self.status == Status.CONTRADICTED:
            out["contradicted_at"] = self.contradicted_at  # the step the certificate refutes, or None
        return out
