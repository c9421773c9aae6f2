"""Step 5 at scale: every actuation scheme of a hand, by its per-finger structure.

A finger's constraint depends only on which of its own axes are locked
(docs: Mathematics, "Step 5, unit by unit"). Beyond serial fingers, "finger" below is
the hand's unit (`hand.units`): a piece of its graph between the palm and the object,
with the pieces a coupling ties to it; its constraint is the engine's reduction of its
graph, its excluded twists its closed chain's (`programme._unit_excluded`). The survey
has two stages.

1. Counting. A scheme controls the object when the fingers' tangent spaces at
   the grasp meet only in 0: first-order rigidity, which implies rigidity when
   each finger's set is a manifold there (checked per finger, see
   `_excluded`). Equivalently the twists the fingers exclude span all six
   directions. These excluded spaces depend finger by finger on the locked
   subset, so a dynamic programme over the fingers carries, for each sum of
   excluded spaces reached so far, how many locked subsets of each size reach
   it. Schemes are counted, never iterated. A state is kept by the few twists
   it does not exclude yet (`_Front`, `_meet`), and dropped as soon as it is
   rigid or no completion can leave it mobile (`_hopeful`).
2. Deriving. The schemes that keep a common tangent direction are read back
   from the programme, not one by one but as products of per-finger options
   (each finger's locked subsets of one size that exclude the same twists),
   and derived by the rules per tuple of finger constraints (memoised in
   `_Rules`, which the surveys of every K share under `--size all` and
   `--minimal`): what escapes them, proved or kept unreduced. A class is such a
   product; its schemes are never materialised (`Survey.failing_schemes`
   streams them).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from itertools import product as cartesian
from math import comb, prod

import numpy as np

from ..algebra.terms import IDENTITY, Meet, Term, has_meet, order
from ..certificate import lie
from ..certificate.certify import certify
from ..certificate.chains import chain
from ..certificate.coupling import fixed_axes
from ..certificate.dims import term_dim
from ..certificate.rulecheck import shown_at
from ..certificate.witness import make_witness
from ..derivation.engine import Engine
from ..derivation.graph import ConstraintGraph
from ..derivation.reduction import graph_reduce
from ..derivation.steps import Scratch, Status
from ..hand.couplings import active_couplings
from ..hand.model import Actuation, Hand
from ..hand.units import units
from ..naming.identify import identify
from ..threads import single_threaded
from .actuators import actuators_of, chosen, held_by_name, held_still, unit_name
from .programme import _excluded, _locked, _options, _order, _paths, _programme, _unit_excluded


@dataclass
class Outcome:
    """What escapes a class of schemes: a term, its dimension and how it is known."""

    term: Term
    dim: int
    # "proved" (by the rules), "bound" (by the rules, from coupled fingers' uncoupled chains:
    # an outer bound, ⊆), "unresolved" (a kept intersection; dim is its tangent space's at the
    # grasp, an upper bound, unless `tangent` says the local analysis replaced it). With
    # `--certify` (`certify_failing`): "certified" (dim 0 or a coupled outer bound's dim, from the
    # local analysis at the grasp), or for a failing unreduced class what the identification
    # found: "identified" (`identification.name`), "unnamed" or "unresolved".
    status: Status
    tangent: int | None = None  # where the local analysis gave dim: the tangent dimension it replaced
    bound: bool = False  # the term is an outer bound (coupled fingers' uncoupled chains), ⊆
    verdict: str | None = None  # with --certify: what the local analysis showed; else why it could not
    identification: object | None = None  # with --certify: dexgroup.identify.Identification, for a failing class

    @property
    def controls(self) -> bool:
        return self.dim == 0


# Schemes rigid at first order at the grasp: the fingers' excluded twists span all
# six directions, and each finger's set is a manifold there, so nothing escapes.
RIGID = Outcome(IDENTITY, 0, Status.RIGID)


@dataclass
class SchemeClass:
    """Schemes whose fingers give the same constraints: one outcome for all of them."""

    outcome: Outcome
    per_finger: tuple[tuple[frozenset[str], ...], ...]  # for each finger, its locked subsets

    @property
    def count(self) -> int:
        return prod(len(s) for s in self.per_finger)

    def schemes(self):
        for choice in cartesian(*self.per_finger):
            yield tuple(sorted(a for part in choice for a in part))

    def example(self) -> tuple[str, ...]:
        return next(self.schemes())


@dataclass
class Survey:
    hand: Hand
    size: int
    total: int
    rigid: int = 0  # schemes counted as controlling by first-order rigidity (stage 1)
    classes: list[SchemeClass] = field(default_factory=list)  # the rest, derived (stage 2)
    complete: bool = True
    rigid_classes: list[SchemeClass] = field(default_factory=list)  # the rigid ones as classes, on request
    among: Actuation | None = None  # the schemes choose among this `actuate` line's actuators, not the axes

    @property
    def derived(self) -> int:
        return sum(c.count for c in self.classes)

    @property
    def controlling(self) -> int:
        return self.rigid + sum(c.count for c in self.classes if c.outcome.controls)

    def failing(self) -> dict[Term, list[SchemeClass]]:
        """The failing classes, by what escapes them (largest first, then by name)."""
        out: dict[Term, list[SchemeClass]] = {}
        for c in self.classes:
            if not c.outcome.controls:
                out.setdefault(c.outcome.term, []).append(c)
        return dict(sorted(out.items(), key=lambda kv: (-sum(c.count for c in kv[1]), order(kv[0]))))

    @property
    def failing_total(self) -> int:
        return sum(c.count for c in self.classes if not c.outcome.controls)

    def controlling_classes(self) -> list[SchemeClass]:
        """With `survey(..., controlling_classes=True)`: every controlling scheme, in classes."""
        return self.rigid_classes + [c for c in self.classes if c.outcome.controls]

    def failing_schemes(self):
        """Every failing scheme and its outcome, one at a time: memory stays that of the classes."""
        for c in self.classes:
            if not c.outcome.controls:
                for x in c.schemes():
                    yield x, c.outcome


# -- stage 2: the derivation of the schemes that keep a tangent direction -----------


class _Rules:
    """The rules' work on one hand's finger constraints, memoised: per finger and locked
    subset its constraint; per tuple of finger constraints their reduction, by the engine's
    own parallel reduction (`Engine.reduce`, which memoises every set of constraints it
    passes through); per reduction its outcome. None of it depends on the size of the
    schemes, so the surveys of every size (`sizes`) share one: the cost follows the
    distinct problems, not the classes."""

    def __init__(self, hand: Hand, rules=None, among: Actuation | None = None):
        self.hand = hand
        self.among = among
        self.engine = Engine(hand, rules, positions=shown_at)  # a user's rule at several special positions at once
        self.finger = lru_cache(maxsize=None)(self._finger)
        self.bound = lru_cache(maxsize=None)(self._bound)
        self.groups = lru_cache(maxsize=None)(self._groups)
        self.reduce = lru_cache(maxsize=None)(self._reduce)
        self.outcome = lru_cache(maxsize=None)(self._outcome)
        self.known: dict[Term, np.ndarray] = {}  # a graph piece's unreduced constraint: its closed chain's rows

    def complement(self, hand: Hand, part: Term) -> np.ndarray:
        """`_complement`, memoised for the run (not the module: it keys on the hand); a graph
        piece's constraint that keeps an intersection has the rows of its own closed chain."""
        rows = self.known.get(part)
        if rows is None:
            rows = self.known[part] = _complement(hand, part)
        return rows

    def _finger(self, i: int, mask: int) -> tuple[Term, ...]:
        """Unit i's constraints with these axes locked, one per piece: a serial finger's by the
        engine's serial reduction, a graph's by its graph reduction (Hervé's, as `analyze`)."""
        held, locked = held_still(self.hand, chosen(actuators_of(self.hand, i, self.among), mask))
        locked = fixed_axes(held, locked)  # (a combined actuator held: the rules derive the uncoupled chain)
        out = []
        for p in units(self.hand)[i].pieces:
            if isinstance(p, Hand):
                d = Scratch(hand=p, graph=ConstraintGraph.written(p))
                graph_reduce(self.engine, d, locked)
                assert d.result is not None  # (the reduction writes its result)
                if has_meet(d.result) and d.result not in self.known:  # its uncoupled chain, as the term is
                    self.known[d.result] = _unit_excluded(p.model_copy({"couplings": ()}), locked,
                                                          make_witness(self.hand, 0), np.random.default_rng(0))
                out.append(d.result)
            else:
                out.append(self.engine.serial_reduce(Scratch(hand=self.hand), p, locked)[1])
        return tuple(out)

    def _groups(self, i: int, c: int, k: int, rigid: bool) -> list[tuple[tuple[Term, ...] | None,
                                                                          tuple[frozenset[str], ...]]]:
        """Unit i's locked subsets of option c and size k, grouped by the constraints they
        leave (one group, constraints None, where the schemes are rigid and none is derived)."""
        names, options = _options(self.hand, i, 0, self.among)
        masks = [m for m in options[c].masks if m.bit_count() == k]
        if rigid:
            return [(None, tuple(_locked(names, m) for m in masks))]
        by_term: dict[tuple[Term, ...], list[frozenset[str]]] = {}
        for m in masks:
            by_term.setdefault(self.finger(i, m), []).append(_locked(names, m))
        return [(t, tuple(x)) for t, x in by_term.items()]

    def _reduce(self, constraints: tuple[Term, ...]) -> Outcome:
        """What escapes fingers with these constraints: the engine's parallel reduction of
        them, as `analyze --actuate` derives it (then the result's presentation)."""
        return self.outcome(self.engine.reduce(constraints))

    def _outcome(self, t: Term) -> Outcome:
        """The reduction t's outcome: its presentation, dimension and status (one per term,
        shared by the classes whose constraints reduce to it)."""
        t = self.engine.present(t)[1]
        if not has_meet(t):
            return Outcome(t, _proved_dim(t, self.engine), Status.PROVED)
        return Outcome(t, tangent_dim(self.hand, t, self.complement), Status.UNRESOLVED)

    def _bound(self, i: int, names: frozenset[str]) -> bool:
        """Is unit i's derived constraint only an outer bound (a coupling still moves, or a
        combined actuator held)?"""
        axes = {a.name for a in units(self.hand)[i].hand.axes()}
        held, locked = held_by_name(self.hand, self.among, names)
        return any(moving & axes for _, moving in active_couplings(held, fixed_axes(held, locked)))


@single_threaded()
def survey(hand: Hand, size: int, rules=None, progress=None, controlling_classes: bool = False,
           memo: _Rules | None = None, among: Actuation | None = None) -> Survey:
    """Classify every choice of `size` actuated axes. `progress(done, total)` is
    called as schemes are accounted for: while counting, batch by batch, as they are
    known rigid; then class by class. KeyboardInterrupt returns what is done.
    With `controlling_classes`, the schemes rigid at first order are also read
    back, as classes (`Survey.rigid_classes`): what `--minimal` lists. `memo`:
    the rules' memoised work, to share between surveys of one hand (`sizes`). `among`: the
    schemes are choices of that `actuate` line's actuators (a combined one, `(1 * A2 + 1 * A3)`,
    is one actuator, held still as the line holds it), not of the axes."""
    n = len(actuable_axes(hand, among))
    result = Survey(hand, size, comb(n, size), among=among)
    if size > n:
        return result
    memo = memo if memo is not None else _Rules(hand, rules, among)

    try:
        def settled(n: int) -> None:  # an interrupted count keeps the schemes known rigid so far
            result.rigid = n
            if progress:
                progress(n, result.total)

        order = _order(hand, among)
        layers, options, result.rigid, rigid_state = _programme(hand, size, order, controlling_classes, settled,
                                                                among=among)
        if progress:
            progress(result.rigid, result.total)
        derived = 0  # a running sum: `result.derived` adds up all the classes each time
        last = layers[-1]
        heads: dict = {}
        for state in np.flatnonzero(last.counts[:, size] > 0):
            rigid = bool(state == rigid_state)
            for path in _paths(layers, options, int(state), size, len(layers) - 1, heads):
                # each finger: its locked subsets of this option and size, grouped by the constraint
                groups: list = [None] * len(order)
                for i, (c, k) in zip(order, path):
                    groups[i] = memo.groups(i, c, k, rigid)
                for choice in cartesian(*groups):
                    if rigid:
                        result.rigid_classes.append(SchemeClass(RIGID, tuple(x for _, x in choice)))
                        continue
                    constraints, per_finger = zip(*choice)
                    o = memo.reduce(tuple(t for unit in constraints for t in unit))
                    if o.status == Status.PROVED and hand.couplings and any(
                            memo.bound(i, subsets[0]) for i, subsets in enumerate(per_finger)):
                        o = Outcome(o.term, o.dim, Status.BOUND, bound=True)  # derived from uncoupled chains: ⊆
                    cls = SchemeClass(o, per_finger)
                    result.classes.append(cls)
                    derived += cls.count
                    if progress:
                        progress(result.rigid + derived, result.total)
    except KeyboardInterrupt:
        result.complete = False
    return result


def rigid_at_model(hand: Hand, size: int, among: Actuation | None = None) -> int | None:
    """How many schemes of `size` axes are rigid at first order at the hand's own coordinates (a
    model's geometry in its posture), counted as the survey counts them at its witness; None for
    a hand without coordinates. The survey's count less this one is the schemes that control
    the object generically and are degenerate at the model's posture."""
    if hand.coordinates is None or size > len(actuable_axes(hand, among)):
        return None
    return _programme(hand, size, _order(hand, among), seed=-1, among=among)[2]


def sizes(hand: Hand, rules=None, progress=None, among: Actuation | None = None) -> list[Survey]:
    """The survey for every K from 0 to J (`schemes --size all`); `among` as for `survey`."""
    out, memo = [], _Rules(hand, rules, among)
    for k in range(len(actuable_axes(hand, among)) + 1):
        out.append(survey(hand, k, rules, progress, memo=memo, among=among))
        if not out[-1].complete:
            break
    return out


def minimal(hand: Hand, rules=None, progress=None, among: Actuation | None = None) -> Survey | None:
    """The survey at the least K for which some scheme controls the object, with its
    controlling schemes in classes; None when no K does (the object is never controlled).
    `among`: the fewest of that `actuate` line's actuators (`survey`)."""
    memo = _Rules(hand, rules, among)
    for k in range(len(actuable_axes(hand, among)) + 1):
        s = survey(hand, k, rules, progress, controlling_classes=True, memo=memo, among=among)
        if s.controlling or not s.complete:
            return s
    return None


@single_threaded()
def certify_failing(s: Survey, progress=None) -> None:
    """Settle each unreduced failing class by the certificate's local analysis at the grasp
    of one of its schemes (every scheme of a class has the same finger constraints, so one
    stands for all). A class rigid at second order controls the object after all: its
    first-order motions do not extend; it becomes "certified". Only an analysis that decides
    at every seed, and agrees, settles a dimension. A class that still fails is named by the
    identification (dexgroup.identify) on the same certificate: "identified", "unnamed" or
    "unresolved", as `analyze` reports a set no rule reduces. A coupled class (an outer bound,
    ⊆) is not named, as in `analyze`: it is "certified" where the analysis decides. Classes
    with the same parts have the same set: one certificate and one identification for them."""
    todo = [c for c in s.classes if c.outcome.status in (Status.UNRESOLVED, Status.BOUND) and not c.outcome.controls]
    done: dict[int, Outcome] = {}  # by the unreduced outcome, shared by classes with the same parts
    for n, c in enumerate(todo):
        o = c.outcome
        if id(o) in done:
            c.outcome = done[id(o)]
            continue
        hand, locked = held_by_name(s.hand, s.among, frozenset(c.example()))
        cert = certify(hand, locked=locked)
        decided = not cert.unstable and all(r.local.decided for r in cert.seeds)
        why = cert.local.describe() if decided else ("; ".join(cert.explain().values()) or cert.local.describe())
        if decided and (cert.finite_dim == 0 or o.bound):
            new = Outcome(o.term, cert.finite_dim, Status.CERTIFIED, tangent=o.dim, bound=o.bound, verdict=why)
        elif o.bound:
            new = Outcome(o.term, o.dim, o.status, bound=True, verdict=why)
        else:
            ident = identify(hand, cert, locked)
            known = decided or ident.status != Status.UNRESOLVED  # a name, or the search, rests on the finite dim
            new = Outcome(o.term, cert.finite_dim if known else o.dim, ident.status,
                          tangent=o.dim if known and cert.finite_dim != o.dim else None, verdict=why,
                          identification=ident)
        done[id(o)] = c.outcome = new
        if progress:
            progress(n + 1, len(todo))


def actuable_axes(hand: Hand, among: Actuation | None = None) -> list[str]:
    """The axes an actuator can drive, unit by unit: with couplings, a follower moves with its
    leaders. With `among`, that `actuate` line's actuators instead (by name, a combined one as one)."""
    if among is not None:
        return [unit_name(x) for i in range(len(units(hand))) for x in actuators_of(hand, i, among)]
    return [a for u in units(hand) for a in u.axes]


def _proved_dim(t: Term, engine: Engine) -> int:
    """The dimension by the survey's own rules (the engine's), or numerically."""
    assert engine.hand is not None  # the survey's engine is over its hand
    return term_dim(t, engine.hand, engine)[0]


def _complement(hand: Hand, part: Term) -> np.ndarray:
    """Rows spanning the twists that a part's tangent space at the grasp excludes
    (none claimed where the part is singular at the grasp, or is a product with
    an intersection inside, whose tangent cone the spans do not bound)."""
    if has_meet(part):
        return np.zeros((0, 6))
    return _excluded(chain(part, make_witness(hand, 0)), np.random.default_rng(0))


def tangent_dim(hand: Hand, t: Term, complement=_complement) -> int:
    """Dimension of an unreduced intersection's tangent space at the grasp, at the
    witness: 6 minus the rank of the parts' excluded twists. Zero means first-order
    rigid, hence rigid: the scheme controls the object although no rule reduced the
    intersection to {I}. A positive value is an upper bound at a branch point; the
    finite survey (`verify`) says what the set does nearby. `complement`: `_complement`,
    or a run's memo of it (`_Rules.complement`)."""
    parts = t.parts if isinstance(t, Meet) else (t,)
    return 6 - lie.rank(np.vstack([complement(hand, p) for p in parts]))
