"""The numeric property check of a rule (docs: Mathematics, "Rules are theorems"): trusted once it holds.

A rule is a theorem: for every geometry meeting its side conditions, both sides
agree near the identity. The check instantiates the rule's variables with
random numbers that meet the conditions (the special positions exactly, the
generic ones with a margin), and compares the two sides with the certificate's
`compare_at`: same generic dimension, same tangent space at the identity, and
sampled elements of each side found in the other (for a `within` rule, only
left in right, and no larger dimension).

A rule whose variables or conditions the instantiator does not know cannot be
checked, and is not trusted: the verdict says so rather than passing it. The
check is seeded by the rule's id, so a rule gets the same verdict every run.
"""

from __future__ import annotations

import time
import zlib
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..algebra.terms import Dir, Sub
from ..errors import DexgroupError, Note
from ..resources import data_dir
from ..rulebook.files import load_rules
from ..rulebook.positions import Position, candidates, special
from ..rulebook.ruleset import Condition, Rule, RuleSet
from . import lie
from .compare import Comparison, compare_at
from .conditions import EXACT, Instance, Uninstantiable, holds, instance, valuation
from .numeric import NumericLimit, contains, far_element, tangent_at_identity
from .verdicts import Verdict
from .witness import Valuation

VALUATIONS = 2  # random geometries per rule
SAMPLES = 1  # sampled elements per side and geometry (least squares over every factor: the cost)
FAR_SAMPLES = 4  # for a global claim: elements far from the identity per side and geometry …
FAR_STARTS = 16  # … each looked for in the other side from this many random far starts



def seed_of(rule: Rule) -> int:
    return zlib.crc32(rule.id.encode())


@dataclass
class Trial:
    """One random geometry of a check: the instance, its valuation and the comparison there."""

    instance: Instance
    valuation: Valuation
    comparison: Comparison


def _samples(inst: Instance) -> int:
    """Sampled elements per side. None where a side is D: a set whose tangent space at the
    identity is all six directions contains a neighbourhood of the identity (inverse function
    theorem), so equal dimensions and tangent spaces already decide, and every element lies
    in D; sampling would only cost the least squares over the most parameters."""
    return 0 if Sub("D") in (inst.lhs, inst.rhs) else SAMPLES


def trials(rule: Rule, conditions=None, transform=None, valuations: int = VALUATIONS) -> list[Trial]:
    """The rule's two sides compared at `valuations` random geometries.

    A rule with term variables draws its terms again for each geometry, so that
    its check covers more than one shape of term. `conditions` replace the
    rule's own and `transform` moves each drawn
    geometry before the conditions are checked: the negative controls."""
    seed = seed_of(rule)
    rng = np.random.default_rng(seed)
    out = []
    for k in range(valuations):
        inst = instance(rule, rng, conditions)
        val = valuation(inst, rng, transform)
        out.append(Trial(inst, val, compare_at(inst.lhs, inst.rhs, [val], [seed + k], samples=_samples(inst))))
    return out


def compare_rule(rule: Rule, conditions=None, transform=None) -> list[tuple[Valuation, Comparison]]:
    """(valuation, comparison) for each geometry of `trials`."""
    return [(t.valuation, t.comparison) for t in trials(rule, conditions, transform)]


def sound(rule: Rule, cmp: Comparison) -> bool:
    """`=`: same dimension, same tangent space, samples of each side in the other;
    `⊆`: samples of the left side in the right one, and no larger dimension."""
    if rule.relation == "=":
        return cmp.equal
    return cmp.lhs_in_rhs and cmp.lhs_dim <= cmp.rhs_dim


# -- verdicts ------------------------------------------------------------------------


@dataclass
class RuleCheck:
    """The verdict on one rule: 'holds', 'fails' or 'cannot-check', with the evidence."""

    rule: Rule
    verdict: Verdict
    evidence: str
    seconds: float
    condition: str | None = None  # for cannot-check: the condition the instantiator does not know
    trials: list[Trial] = field(default_factory=list)
    failed_at: str = ""  # for fails: "" (its conditions' general position), "scope", or a special position
    position: Position | None = None  # the special position it fails at, or cannot be checked at

    @property
    def holds(self) -> bool:
        return self.verdict == Verdict.HOLDS

    def to_json(self) -> dict:
        return {"id": self.rule.id, "file": self.rule.path, "line": self.rule.line, "verdict": self.verdict,
                "evidence": self.evidence, "seconds": round(self.seconds, 3)}


def _evidence(rule: Rule, trial: Trial, k: int, where: str = "") -> str:
    """What the numbers say at a geometry where the rule does not hold."""
    inst, val, cmp = trial.instance, trial.valuation, trial.comparison
    assert inst.lhs is not None and inst.rhs is not None  # an instance of a rule has its sides
    tl, tr = tangent_at_identity(inst.lhs, val), tangent_at_identity(inst.rhs, val)
    common = lie.intersect(tl, tr).shape[1] if tl.shape[1] and tr.shape[1] else 0
    out = [f"at {where} meeting its conditions there)" if where else
           f"at random geometry {k + 1} of {VALUATIONS} meeting its conditions"]
    if inst.terms:
        out[0] += " (" + ", ".join(f"{n} = {t}" for n, t in sorted(inst.terms.items())) + ")"
    out.append(f"the left side has dimension {cmp.lhs_dim}, the right side {cmp.rhs_dim}")
    if cmp.same_tangent:
        out.append(f"their tangent spaces at the identity agree ({tl.shape[1]}-dimensional)")
    else:
        out.append(f"their tangent spaces at the identity differ: {tl.shape[1]} and {tr.shape[1]} dimensions, "
                   f"{common} in common")
    if not cmp.lhs_in_rhs:
        out.append("a sampled element of the left side is not in the right side")
    if rule.relation == "=" and not cmp.rhs_in_lhs:
        out.append("a sampled element of the right side is not in the left side")
    return "; ".join(out)


POSITION_VALUATIONS = 1  # random geometries per special position


def _forced(p: Position, val: Valuation) -> bool:
    """Does the incidence hold at a geometry drawn for the rule's own conditions (they force it)?"""
    n = p.names
    if p.kind == "same":
        return bool(np.linalg.norm(val.points[n[0]] - val.points[n[1]]) < EXACT)
    if p.kind == "on-axis":
        return bool(np.linalg.norm(np.cross(_unit_or_zero(val.points[n[0]] - val.points[n[1]]),
                                            val.direction(Dir(n[2])))) < EXACT)
    return holds(Condition(p.kind, (Dir(n[0]), Dir(n[1]))), val)


def _unit_or_zero(v: np.ndarray) -> np.ndarray:
    size = float(np.linalg.norm(v))
    return v / size if size > EXACT else np.zeros(3)


def positions(rule: Rule, done: list[Trial]):
    """(position, trial) for each single special position of the rule (rulebook.positions) that
    its `when` does not exclude (no geometry meets the conditions there) nor force (the generic
    draws have it already): the rule compared at random geometry with that incidence. The trial
    is None where the numbers cannot decide. `general(…)`, a learned rule's condition, excludes
    every incidence its other conditions do not force."""
    if any(c.name == "general" for c in rule.conditions):
        return
    for p in candidates(rule):
        if any(_forced(p, t.valuation) for t in done):
            continue
        try:
            with np.errstate(invalid="ignore", divide="ignore"):  # a line through two points made one
                [t] = trials(special(rule, (p,)), valuations=POSITION_VALUATIONS)
        except Uninstantiable:
            continue  # the `when` excludes it
        except (NumericLimit, np.linalg.LinAlgError):
            yield p, None
            continue
        yield p, t


@lru_cache(maxsize=256)
def shown_at(rule: Rule, *at: Position) -> bool:
    """Does the rule hold where a binding puts its variables at several special positions at
    once (the engine's `Context.positions`)? Checked as the single ones are, at random geometry
    meeting its conditions and those incidences; not where no such geometry is found or the
    numbers cannot decide."""
    try:
        [t] = trials(special(rule, at), valuations=POSITION_VALUATIONS)
    except (Uninstantiable, NumericLimit, np.linalg.LinAlgError):
        return False
    return sound(rule, t.comparison)


def far_evidence(rule: Rule, trial: Trial, k: int) -> str | None:
    """A global rule claims an identity of sets: elements of each side far from the identity
    (numeric.far_element) must lie in the other. The evidence where one is not found, else None.
    A solve that does not find a far element is evidence, not proof; a rule it catches may still
    hold near the identity, and `scope local` claims only that."""
    inst, val = trial.instance, trial.valuation
    if inst.lhs is None or inst.rhs is None:
        return None
    rng = np.random.default_rng(seed_of(rule) + 7919 * (k + 1))
    sides = [(inst.lhs, inst.rhs, "left", "right")]
    if rule.relation == "=":
        sides.append((inst.rhs, inst.lhs, "right", "left"))
    for a, b, na, nb in sides:
        if b == Sub("D"):
            continue  # every displacement is in D
        for _ in range(FAR_SAMPLES):
            g = far_element(a, val, rng)
            if g is not None and not contains(b, [g], val, rng, starts=FAR_STARTS, far=True):
                return (f"it claims `scope global`, but at random geometry {k + 1} of {VALUATIONS} an element of the "
                        f"{na} side far from the identity (|log g| = {np.linalg.norm(lie.log(g)):.2f}) is not found in "
                        f"the {nb} side; where it holds near the identity, state `scope local`")
    return None


def check_rule(rule: Rule) -> RuleCheck:
    """Property-check one rule: seeded by its id, VALUATIONS geometries."""
    start = time.perf_counter()
    try:
        done = trials(rule)
    except Uninstantiable as exc:
        return RuleCheck(rule, Verdict.CANNOT_CHECK, str(exc), time.perf_counter() - start, exc.condition)
    except (NumericLimit, np.linalg.LinAlgError) as exc:
        return RuleCheck(rule, Verdict.CANNOT_CHECK, f"the numbers cannot decide: {exc}", time.perf_counter() - start)
    for k, t in enumerate(done):
        if not sound(rule, t.comparison):
            return RuleCheck(rule, Verdict.FAILS, _evidence(rule, t, k), time.perf_counter() - start, trials=done)
    special_positions = 0
    for p, t in positions(rule, done):
        special_positions += 1
        if t is None:
            return RuleCheck(rule, Verdict.CANNOT_CHECK, f"at {p}, the numbers cannot decide", time.perf_counter() - start,
                             trials=done, failed_at=str(p), position=p)
        if not sound(rule, t.comparison):
            return RuleCheck(rule, Verdict.FAILS, _evidence(rule, t, 0, f"{p} (a random geometry"),
                             time.perf_counter() - start, trials=done, failed_at=str(p), position=p)
    if rule.scope == "global":
        for k, t in enumerate(done):
            far = far_evidence(rule, t, k)
            if far is not None:
                return RuleCheck(rule, Verdict.FAILS, far, time.perf_counter() - start, trials=done, failed_at="scope")
    c = done[0].comparison
    how = f"dimension {c.lhs_dim}" + (f" ⊆ {c.rhs_dim}" if rule.relation == "⊆" and c.rhs_dim != c.lhs_dim else "")
    far = ", and far from the identity (global)" if rule.scope == "global" else ""
    special_text = (f", and at each of the {special_positions} special positions its conditions allow"
                    if special_positions > 1 else ", and at the special position its conditions allow"
                    if special_positions else "")
    return RuleCheck(rule, Verdict.HOLDS, f"{how}, at {VALUATIONS} random geometries{special_text}{far}",
                     time.perf_counter() - start,
                     trials=done)


def refusal(check: RuleCheck, text: str | None = None) -> DexgroupError:
    """A located error for a rule that does not hold or cannot be checked: it points at the
    rule's id on its line, with a note at the clause concerned."""
    rule = check.rule
    if text is None and rule.path and Path(rule.path).is_file():
        text = Path(rule.path).read_text(encoding="utf-8")
    notes = []
    if check.verdict == Verdict.FAILS and check.failed_at == "scope":
        message = f"rule {rule.id} does not hold as an identity of sets, so it is not used: {check.evidence}"
        notes.append(Note("the rule claims the two sides are equal as sets, far from the identity too",
                          rule.span("scope")))
        label = "rule-fails"
    elif check.verdict == Verdict.FAILS and check.position is not None:
        message = f"rule {rule.id} does not hold at a special position, so it is not used: {check.evidence}"
        notes.append(Note(f"the rule's conditions do not exclude {check.position}, where a match may bind it; "
                          f"`{check.position.excluded_by}` would", rule.span("when" if rule.conditions else "match")))
        label = "rule-fails"
    elif check.verdict == Verdict.FAILS:
        result = "gives" if rule.relation == "=" else "within"
        message = f"rule {rule.id} does not hold, so it is not used: {check.evidence}"
        notes.append(Note(f"the rule claims {rule.lhs} {rule.relation} {rule.rhs}"
                          + (f" when {', '.join(map(str, rule.conditions))}" if rule.conditions else ""),
                          rule.span(result)))
        label = "rule-fails"
    else:
        message = f"rule {rule.id} cannot be checked numerically, so it is not used: {check.evidence}"
        named = [c for c in rule.conditions if check.condition and c.name == check.condition]
        if named:
            notes.append(Note(f"the property check does not know how to meet {named[0]}", named[0].span))
        elif check.condition == "" and rule.conditions:
            notes.append(Note("no geometry met these conditions", rule.span("when")))
        label = "rule-unchecked"
    return DexgroupError(message, path=rule.path or "<rules>", span=rule.span("rule"), text=text, label=label,
                         notes=notes)


def trusted_rules(paths) -> RuleSet:
    """The shipped tables and the rules of `paths`, once every rule of `paths` holds.

    The shipped rules are checked by the test-suite; a user's rules are checked
    here, every run (nothing is cached), and the first that does not hold is a
    located error."""
    paths = [Path(p) for p in paths]
    rules = load_rules(sorted(data_dir("rules").glob("*.rules")) + paths)
    mine = {str(p) for p in paths}
    for r in rules:
        if r.path in mine:
            check = check_rule(r)
            if not check.holds:
                raise refusal(check)
    return rules
