"""The pipeline of one hand: the derivation (steps 1, 3, 4), each step's dimension, step 2's
mobility, the `actuate` lines (step 5), and the certificate with the guard it keeps over the
derivation; where no rule proves the set, its identification.

`analyze(hand)` returns the `results.Analysis`; `dexgroup.analyze` returns the public one,
with its printers. The certificate, the identification and the property check of a learned
rule are imported where they are used: `analyze --no-certificate` needs none of them.
"""

from __future__ import annotations

from ..algebra.terms import Term
from ..certificate.verdicts import Verdict
from ..derivation.dims import step_dims
from ..derivation.engine import Engine
from ..derivation.steps import Status
from ..errors import DexgroupError
from ..hand.couplings import hold
from ..hand.mobility import mobility
from ..hand.model import AxisRef, Combined, Hand
from ..language.parser import parse_actuator
from ..language.validate import no_axis, resolve_axis
from ..rulebook.files import default_rules
from ..threads import one_thread
from .results import Actuation, Analysis


def _shown_at(rule, *at) -> bool:
    """A user's rule checked numerically where a binding puts its variables at several special
    positions at once; only a user's rule is ever asked (a shipped one is a theorem), so the
    rule check and its numerics load only for one: `analyze --no-certificate` needs neither."""
    from ..certificate.rulecheck import shown_at

    with one_thread():
        return shown_at(rule, *at)


def _fixed_axes(hand: Hand, locked: frozenset[str]) -> frozenset[str]:
    """The axes that locking `locked` holds still: those alone, unless couplings tie others to
    them through their numeric map (`certificate.coupling`, and numpy, loaded only then)."""
    if not hand.couplings or not locked:
        return locked
    from ..certificate.coupling import fixed_axes

    return fixed_axes(hand, locked)


def _measure(hand: Hand, engine: Engine):
    """A term's dimension at the hand's witness: the certificate's numerics (and numpy) load only
    for a line whose dimension the symbols do not give."""

    def numeric(t: Term) -> int:
        from ..certificate.dims import numeric_dim

        with one_thread():
            return numeric_dim(t, hand, engine)

    return numeric


def derived_dim(hand: Hand, rules=None) -> int:
    """`analyze(hand, certificate=False).dim`, the dimension of the derived displacement set,
    without the other steps' dimensions and the analyses of the file's `actuate` lines."""
    engine = Engine(hand, rules if rules is not None else default_rules())
    d = engine.derive(frozenset())
    return step_dims(d, engine, _measure(hand, engine), evidence=False)[d.steps[-1].number][0]


def analyze(
    hand: Hand,
    actuate: list[str] | tuple[str, ...] | None = None,
    certificate: bool = True,
    certify_steps: bool = False,
    rules=None,
    progress=None,
    suggest: bool = True,
    make: type[Analysis] = Analysis,
) -> Analysis:
    """Derive the object's displacement set (or, with `actuate`, what escapes those
    actuators), with each step's dimension and, optionally, the numeric certificate.

    Where the certificate disagrees with the derived dimension, the steps are checked in
    order at the witness and the first that fails is `contradicted_at` (the guard: a
    derivation that a certificate refutes is never reported as proved). `progress(stage)`,
    if given, is called as the analysis moves from one stage to the next. With `suggest`, an
    identified set gets the rule that would prove it (dexgroup.learn: a property check); the
    `actuate` lines' rules are made on demand, `Actuation.suggestion()`. `make` is the class
    of the result (and of the `actuate` lines' analyses): a subclass of `Analysis`."""
    progress = progress or (lambda stage: None)
    rules = rules if rules is not None else default_rules()
    locked: frozenset[str] = frozenset()
    if actuate and any(name.lstrip().startswith("(") for name in actuate):  # a combined actuator, held still
        single, combined = _actuators(hand, actuate)
        held, still = hold(hand, combined)  # one more coupling each, as for an `actuate` line
        a = analyze(held, actuate=single + still, certificate=certificate, certify_steps=certify_steps, rules=rules,
                    progress=progress, suggest=suggest, make=make)
        a.held = tuple(c.text for c in combined)
        return a
    if actuate:
        locked = frozenset(_axis_name(hand, name) for name in actuate)

    progress("deriving")
    engine = Engine(hand, rules, positions=_shown_at)
    d = engine.derive(_fixed_axes(hand, locked))  # an actuator drives its coupled group
    # With the certificate, a line the symbols give no dimension is measured, evidence for its
    # step; without, it has that of a line the derivation equates it with, where one has.
    dims = step_dims(d, engine, _measure(hand, engine), evidence=certificate)
    a = make(hand, d, mobility(hand), dims, actuated=tuple(sorted(locked)), rules=engine.rules)
    if actuate is None:  # (an actuate line analysed is given its axes, perhaps none: a held combination)
        for act in hand.actuations:
            axes = [resolve_axis(hand, r)[0].name for r in act.single]
            held, still = hold(hand, act.combined)  # a combined actuator held still: one more coupling
            # With the certificate, each line has its own, and the same guard as the analysis
            # (with `certify_steps`, a step of its derivation that fails contradicts it too).
            sub = analyze(held, actuate=axes + still, certificate=certificate, certify_steps=certify_steps, rules=rules,
                          progress=lambda stage, axes=axes: progress(f"actuate {' '.join(axes)}: {stage}"),
                          suggest=False, make=make)
            named = tuple(sorted(axes)) + tuple(c.text for c in act.combined)
            a.actuation.append(Actuation(act.name, named, sub.result, sub.dim, sub.status, sub.derivation.relation,
                                         sub.identification, sub.contradicted_at, sub.agrees, sub))
    if certificate or certify_steps:
        with one_thread():  # (numpy loads here, or with a line measured above: not for --no-certificate)
            _certify(a, rules, certificate, certify_steps, suggest, progress)
    return a


def _certify(a: Analysis, rules, certificate: bool, certify_steps: bool, suggest: bool, progress) -> None:
    """The certificate, the identification or the membership of the set, and the guard."""
    hand, d, locked = a.hand, a.derivation, frozenset(a.actuated)
    if certificate:
        from ..certificate.certify import certify
        from ..certificate.membership import check_membership

        progress("certificate")
        a.certificate = certify(hand, locked=locked)
        if hand.coordinates is not None:
            from .model import at_model

            progress("the model's own geometry")
            a.model = at_model(hand, locked, a.certificate)
        if d.status != Status.PROVED and d.relation == "=":  # (coupled joints: an outer bound, not named)
            _identify(a, suggest)
        elif d.status == Status.PROVED and a.agrees and d.relation == "=" and not hand.couplings:
            progress("membership")
            a.membership = check_membership(a.result, hand, locked)
    # A step by a rule of the user's or a learned one is certified by default: its rule was checked
    # at generic geometry and at each single special position, not at every binding.
    certify_steps = certify_steps or (certificate and _uses_own_rules(d, rules))
    if certify_steps or a.agrees is False or (a.membership is not None and a.membership[0] != "holds"):
        _guard(a, certify_steps, progress)
    if certificate:
        _check_general(a)


def _axis_name(hand: Hand, name: str) -> str:
    """The full name of the axis that `name` (`A1`, `A1:u1`, a direction's name) names, or why none."""
    axis, candidates = resolve_axis(hand, AxisRef(text=name))
    if axis is None:
        raise DexgroupError(
            (no_axis(hand, name) if not candidates else f"no joint axis is called '{name}'" +
             f"; '{name}' carries {len(candidates)} axes: {', '.join(c.name for c in candidates)}"),
            path="<actuate>", label="unknown-axis")
    return axis.name


def _actuators(hand: Hand, actuate) -> tuple[list[str], list[Combined]]:
    """`actuate`'s axes (full names) and its combined actuators (`(1 * A2 + 1 * A3)`, their terms by
    full names), each axis actuated once."""
    single: list[str] = []
    combined: list[Combined] = []
    for text in actuate:
        item = parse_actuator(text)
        if isinstance(item, AxisRef):
            single.append(_axis_name(hand, item.text))
        else:
            combined.append(item.model_copy(update={"terms": tuple(
                (r, AxisRef(text=_axis_name(hand, ref.text))) for r, ref in item.terms)}))
    named = single + [ref.text for c in combined for _, ref in c.terms]
    twice = sorted({n for n in named if named.count(n) > 1})
    if twice:
        raise DexgroupError(f"axis {twice[0]} is actuated twice", path="<actuate>", label="duplicate-axis")
    return single, combined


def _check_general(a: Analysis) -> None:
    """The guard over the `general(…)` assumptions the derivation recorded: each is checked at
    the certificate's witnesses; a step whose assumption fails at one is not certified, and refutes."""
    from ..certificate.conditions import general_position
    from ..rulebook.conditions import GeneralAssumption

    seeds = [r.seed for r in a.certificate.seeds] if a.certificate is not None else [0]
    for s in a.derivation.steps:
        for x in s.assumptions:
            if isinstance(x, GeneralAssumption) and not all(
                    general_position(a.hand, x.args, x.condition, x.rule, seed)[0] for seed in seeds):
                a.failed_assumptions.setdefault(s.number, x)
                a.step_certificates[s.number] = Verdict.FAILS
    if a.failed_assumptions:
        first = min(a.failed_assumptions)
        a.contradicted_at = first if a.contradicted_at is None else min(first, a.contradicted_at)


def _uses_own_rules(d, rules) -> bool:
    """Does a step of the derivation use a rule that is not one of the shipped tables'?"""
    mine = {r.id for r in rules} - {r.id for r in default_rules()}
    return any(s.rule in mine for s in d.steps)


def _guard(a: Analysis, certify_steps: bool, progress) -> None:
    """With `certify_steps`, every step's verdict at the witness; else, where the certificate
    disagrees with the derivation, the first step whose two sides it tells apart."""
    from ..certificate.steps import certify_derivation, step_verdicts

    d = a.derivation
    if certify_steps:
        a.step_certificates = certify_derivation(d, progress=progress)
        refuted = a.agrees is False or (a.membership is not None and a.membership[0] != "holds")
        a.contradicted_at = next((n for n, v in a.step_certificates.items() if v == Verdict.FAILS),
                                 next((n for n, v in a.step_certificates.items() if v != Verdict.HOLDS), None)
                                 if refuted else None)
    elif a.agrees is False:
        # The guard: the first step whose two sides the certificate tells apart. A step
        # fails on dimensions or tangent spaces alone (SVD ranks), so no sampling is needed.
        verdicts = step_verdicts(d, samples=0, progress=progress)
        a.contradicted_at = next((n for n, v in verdicts if v == Verdict.FAILS), None)
    else:
        # The set has the right dimension but is not the hand's: the first step whose two sides
        # differ, by ranks or (as the membership did) by sampled elements.
        verdicts = list(step_verdicts(d, progress=progress))
        a.contradicted_at = next((n for n, v in verdicts if v == Verdict.FAILS),
                                 next((n for n, v in verdicts if v != Verdict.HOLDS), None))


def _identify(a: Analysis, suggest: bool = True) -> None:
    """Where no rule proved the set: name it from the certificate, or say why not; with
    `suggest`, propose the rule that would prove an identified set."""
    from ..certificate.certify import certify
    from ..naming.identify import identify

    if a.certificate is None:
        a.certificate = certify(a.hand, locked=frozenset(a.actuated))
    a.identification = identify(a.hand, a.certificate, frozenset(a.actuated))
    if suggest and a.identification.status == Status.IDENTIFIED:
        from ..naming.learn import suggest as propose

        a.identification.suggestion = propose(a)  # the rule that would prove it, property-checked
