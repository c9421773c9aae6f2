"""What the search's workers do, one batch of texts at a time.

Every function here takes and returns plain data (specification texts, numbers, term texts):
a Dask worker receives design specifications as text, never live objects, and the answer is the
same whichever process computes it, since every number is seeded by the text it belongs to.
Each worker process keeps what it derived (a finger's set, per text and place) for the next
batches: the finger sets are derived once and shared by every design that has that finger.

- `survey_fingers`: per finger, whether its tangent space at the grasp contains the target's
  algebra, and then its two first-order counts (`first_order`);
- `finger_sets`: per finger, its set by the rules (serial reduction), and whether an
  intersection rule could ever take it: a finger set that no intersection rule's part matches
  (and that is not D, the target, or a product that starts with a subgroup over the palm's
  directions, which another finger could share) stays in every intersection it is part of, so
  no design with that finger reduces to the target;
- `evaluate`: per design, the first-order checks, then its set by the rules (the shared finger
  sets, intersected by the engine) and, where that is the target, the fewest actuators that
  control the object (`schemes --minimal`'s programme) with one such scheme;
- `certify`: one design's analysis with that scheme as its `actuate` line, certificate included.
"""

from __future__ import annotations

from functools import lru_cache

from ..algebra.terms import Cross, Dir, LineDir, Pt, Sub, Term, Var, factors
from ..derivation.engine import Engine
from ..derivation.steps import Derivation, Status, Step
from ..hand.model import Hand
from ..language.expressions import parse_term
from ..rulebook.files import default_rules
from . import first_order as fo
from .space import PALM, DesignSpec, FingerSpec


class Scratch(Derivation):
    """A derivation whose steps are not kept: the search needs results only."""

    def add(self, **kw):
        return Step(number=0, **kw)


@lru_cache(maxsize=64)
def target_term(text: str) -> Term:
    return parse_term(text, path="<target>")


@lru_cache(maxsize=64)
def target_algebra(text: str):
    return fo.algebra(target_term(text))


def survey_fingers(texts: list[str], target: str) -> list[tuple[int, int] | None]:
    """Per finger: None where it cannot contain the target, else (codim, excluded when locked)."""
    t = target_algebra(target)
    spaces = fo.finger_spaces([FingerSpec.parse(x) for x in texts], 1)
    return [(s.codim, fo.excluded(s, t)) if fo.contains(s, t) else None for s in spaces]


@lru_cache(maxsize=1)
def _rules():
    return default_rules()


@lru_cache(maxsize=1)
def _meet_parts() -> tuple[Term, ...]:
    """The parts of the intersection rules' patterns that are not a bare term variable."""
    from ..derivation.schedule import SCHEDULE
    from ..rulebook.files import rule_set

    families = tuple(f for fs in SCHEDULE.intersect for f in fs if f != "common-factor")
    out: list[Term] = []
    for entries in rule_set(_rules()).index("meet", families).values():
        out.extend(p for _, r in entries for p in r.lhs.parts if not isinstance(p, Var))
    return tuple(dict.fromkeys(out))


def _palm_only(f: Term) -> bool:
    """A subgroup over the palm's directions only (no point, no finger's own direction)."""
    def palm(a):
        if isinstance(a, Dir):
            return a.name in PALM
        if isinstance(a, Cross):
            return a.u in PALM and a.v in PALM
        return not isinstance(a, (Pt, LineDir))

    return isinstance(f, Sub) and all(palm(a) for a in f.args)


@lru_cache(maxsize=65536)
def finger_set(text: str, i: int) -> tuple[Term, Engine]:
    """The i-th finger's set by the rules (its serial reduction), in a hand of that finger alone."""
    finger, relations = FingerSpec.parse(text).model(i)
    hand = Hand(name="finger", fingers=(finger,), relations=relations)
    engine = Engine(hand, _rules())
    return engine.serial_reduce(Scratch(hand=hand), finger, frozenset())[1], engine


def takeable(t: Term, engine: Engine, target: Term) -> bool:
    """Could an intersection rule ever take the finger set t (see the module's docstring)?"""
    if t == target or (isinstance(t, Sub) and t.kind in ("D", "I")) or _palm_only(factors(t)[0]):
        return True
    from ..derivation.matching import match_whole

    return any(match_whole(p, t, {}, engine.ctx) is not None for p in _meet_parts())


def finger_sets(texts: list[str], target: str) -> list[str | None]:
    """Per finger: its set by the rules (as text), or None where no intersection rule could take it."""
    goal = target_term(target)
    out = []
    for text in texts:
        t, engine = finger_set(text, 1)
        out.append(str(t) if takeable(t, engine, engine.normalize(goal)) else None)
    return out


def design_set(design: DesignSpec, hand) -> tuple[Term, str, Engine]:
    """The object's set by the rules: the shared finger sets, intersected by the engine as
    `derive` does (parallel reduction, then the presentation rule). (set, status, engine)."""
    engine = Engine(hand, _rules())
    d = Scratch(hand=hand)
    reduced: list[tuple[str, Term, int | None]] = [(f"S{i}", finger_set(f.text, i)[0], 0)
                                                    for i, f in enumerate(design.fingers, 1)]
    engine.parallel_reduce(d, reduced)
    result = d.result
    assert result is not None
    for rw in engine.product_rewrites(result, engine.schedule.present):
        result = rw.result
        break
    return result, d.status, engine


def evaluate(texts: list[str], target: str, controllable: bool) -> list[tuple]:
    """Per design: ("first-order", dim) where its fingers' tangent spaces do not meet in the
    target's algebra; ("uncontrollable",) where, locked, they still keep a motion of it (checked
    only with `controllable`); ("other", set, status) where the rules give another set or do not
    reduce it; ("target", K or None, scheme) where the rules give the target."""
    from ..actuation.schemes import minimal
    from ..language.parser import parse_text

    t = target_algebra(target)
    goal = target_term(target)
    out: list[tuple] = []
    for text in texts:
        design = DesignSpec.parse(text)
        spaces = [fo.spaces(f.text, i) for i, f in enumerate(design.fingers, 1)]
        dim = fo.object_dim(spaces)
        if dim != t.shape[0]:
            out.append(("first-order", dim))
            continue
        if controllable and not fo.lockable(spaces, t):
            out.append(("uncontrollable",))
            continue
        from .hands import hand_text

        hand = parse_text(hand_text(design.hand()), path=f"<design {design.hash}>")
        result, status, engine = design_set(design, hand)
        if status != Status.PROVED or result != engine.normalize(goal):
            out.append(("other", str(result), status))
            continue
        survey = minimal(hand)
        if survey is None or not survey.controlling:
            out.append(("target", None, ()))
            continue
        out.append(("target", survey.size, survey.controlling_classes()[0].example()))
    return out


def certify(text: str, target: str, scheme: tuple[str, ...], describe=None) -> dict:
    """One design's analysis with `scheme` as its `actuate` line: the set, its status and the
    certificate's dimension, what the scheme leaves uncontrolled and how that is known; with
    `describe` (a printer of analyses, given by a layer above), the analysis as it prints."""
    from ..analysis.pipeline import analyze
    from ..language.parser import parse_text
    from .hands import hand_text

    design = DesignSpec.parse(text)
    source = hand_text(design.hand(actuate=scheme))
    hand = parse_text(source, path=f"<design {design.hash}>")
    a = analyze(hand, suggest=False)  # no rule proposals: not asked for here
    goal = Engine(hand, _rules()).normalize(target_term(target))
    act = a.actuation[0] if a.actuation else None
    return {
        "hand": source,
        "set": str(a.result), "dim": a.dim, "status": a.status, "target": a.result == goal,
        "certificate": a.certificate.finite_dim if a.certificate is not None else None,
        "escapes": None if act is None else {"set": str(act.result), "dim": act.dim, "status": act.status,
                                             "ok": act.ok},
        "analysis": describe(a) if describe is not None else None,
    }
