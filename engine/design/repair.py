"""`dexgroup repair FILE`: the smallest edits after which the hand does what is asked.

The goal is that the file's `actuate` lines leave nothing uncontrolled or, with a target, that
the object's set is the target. An edit is one change a designer makes: a contact's type, a
joint added, removed or retyped, a relation added or dropped (or one of its terms), an actuator
added to an `actuate` line or moved to another axis. Edits are tried by number, fewest first;
the search stops at the first number of edits that repairs the hand.

Each edited hand is written as `.hand` text and parsed again (an edit that makes the file
invalid is no repair), then screened: with a target, its set by the rules; otherwise each
`actuate` line at first order (with its axes locked, the object's tangent space at the grasp is
0). What passes is analysed, certificate included, and reported only if the analysis confirms
it. Like the design search, the batches run on the executor (`cluster`), as texts.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Literal

from ..derivation.steps import Status
from ..hand.catalog import contact_names, load_contacts
from ..hand.model import Actuation, AxisRef, DirectionName, Hand, Joint, Line, Relation
from .cluster import Executor
from .hands import canonical_hash, hand_text, short_names

JointKind = Literal["revolute", "prismatic", "helical", "cylindrical", "universal", "spherical"]
KINDS: tuple[JointKind, ...] = ("revolute", "prismatic", "helical", "cylindrical", "universal", "spherical")
RELATIONS: tuple[Literal["parallel", "perpendicular"], ...] = ("parallel", "perpendicular")
TASK = 16  # edited hands per task


@dataclass
class Repair:
    edits: tuple[str, ...]  # each edit, as a designer would say it
    text: str  # the repaired .hand
    order: int
    check: dict = field(default_factory=dict)  # verify()'s report

    @property
    def verified(self) -> bool:
        return bool(self.check) and self.check["repaired"]


@dataclass
class RepairResult:
    hand: Hand
    target: str | None
    before: dict  # the original hand's analysis (verify()'s report)
    repairs: list[Repair]
    edits: int = 0  # the number of edits of the repairs found (0: none found)
    tried: int = 0  # edited hands written
    valid: int = 0  # … that parse
    screened: int = 0  # … that pass the screen
    seconds: float = 0.0
    complete: bool = True
    where: str = "in this process"


# -- edits --------------------------------------------------------------------------------

def _resolved(hand: Hand) -> list[list[str]]:
    """Each actuate line's axes by their full names (`A1:u1`)."""
    from ..language.validate import resolve_axis

    out = []
    for act in hand.actuations:
        axes = [resolve_axis(hand, r)[0] for r in act.single]  # (a combined actuator is no one axis)
        out.append([a.name for a in axes if a is not None])
    return out


def _rebuilt(hand: Hand, fingers=None, relations=None, lines=None) -> Hand:
    lines = _resolved(hand) if lines is None else lines
    acts = tuple(Actuation(name=a.name, axes=tuple(AxisRef(text=x) for x in axes))
                 for a, axes in zip(hand.actuations, lines))
    return hand.model_copy({"fingers": hand.fingers if fingers is None else tuple(fingers),
                            "relations": hand.relations if relations is None else tuple(relations),
                            "actuations": acts})


def _fresh(taken: set[str], stem: str) -> str:
    k = 1
    while f"{stem}{k}" in taken:
        k += 1
    taken.add(f"{stem}{k}")
    return f"{stem}{k}"


def edits(hand: Hand) -> Iterator[tuple[str, Hand]]:
    """Every single edit of the hand, as (what it does, the edited hand), in a fixed order."""
    from ..language.validate import declared_names

    points, dirs = declared_names(hand)
    names = list(dict.fromkeys(["x", "y", "z", *dirs]))
    taken = set(points) | set(dirs) | {j.pitch for f in hand.fingers for j in f.joints if isinstance(j.pitch, str)}
    new_dir, new_point, new_pitch = _fresh(set(taken), "w"), _fresh(set(taken), "E"), _fresh(set(taken), "h")
    lines = _resolved(hand)
    fingers = list(hand.fingers)
    catalog = contact_names(load_contacts())

    # a contact's type
    for i, f in enumerate(fingers):
        c = f.contact
        for entry in dict.fromkeys(catalog.values()):
            if entry.name == catalog[c.type].name:
                continue
            normals = [*names, new_dir] if "normal" in entry.needs else [None]
            for nm in normals:
                alongs = [*names, new_dir] if "along" in entry.needs else [None]
                for a in alongs:
                    if a is not None and a == nm:
                        continue
                    new = c.model_copy({"type": entry.name, "normal": nm and DirectionName(name=nm),
                                        "along": a and DirectionName(name=a)})
                    opts = "".join(f" {k} {v}" for k, v in (("normal", nm), ("along", a)) if v)
                    yield (f"finger {f.name}: contact {c.name} {c.type} → {entry.name}{opts}",
                           _rebuilt(hand, fingers[:i] + [f.model_copy({"contact": new})] + fingers[i + 1:]))

    def joint(kind: JointKind, point: str | None, first: str) -> Joint:
        directions: tuple[DirectionName, ...] = () if kind == "spherical" else (DirectionName(name=first),)
        if kind == "universal":
            directions += (DirectionName(name=new_dir if first != new_dir else _fresh(set(taken) | {new_dir}, "w")),)
        return Joint(kind=kind, point=point, directions=directions, pitch=new_pitch if kind == "helical" else None)

    def without_axes(old: Joint) -> list[list[str]]:
        gone = {a.name for a in old.axes()}
        return [[x for x in axes if x not in gone] for axes in lines]

    # a joint removed, or retyped (its actuators move to its new first axis, or go)
    for i, f in enumerate(fingers):
        for k, old in enumerate(f.joints):
            rest = f.joints[:k] + f.joints[k + 1:]
            kept = without_axes(old)
            yield (f"finger {f.name}: {old.kind} {old.label} removed",
                   _rebuilt(hand, fingers[:i] + [f.model_copy({"joints": rest})] + fingers[i + 1:],
                            _without_names(hand, old), kept))
            for kind in KINDS:
                if kind == old.kind:
                    continue
                point = old.point or new_point
                new = joint(kind, point, old.directions[0].name if old.directions else new_dir)
                moved = {a.name for a in old.axes()}
                first = new.axes()[0].name if new.axes() else None
                acts = [[first if x in moved else x for x in axes if x not in moved or first] for axes in lines]
                acts = [list(dict.fromkeys(a)) for a in acts]
                joints = f.joints[:k] + (new,) + f.joints[k + 1:]
                yield (f"finger {f.name}: {old.kind} {old.label} → {kind}",
                       _rebuilt(hand, fingers[:i] + [f.model_copy({"joints": joints})] + fingers[i + 1:], None, acts))
    # a joint added (not actuated: that is an edit of its own)
    for i, f in enumerate(fingers):
        for k in range(len(f.joints) + 1):
            for kind in KINDS:
                for d in ([new_dir] if kind == "spherical" else [*names, new_dir]):
                    new = joint(kind, new_point, d)
                    joints = f.joints[:k] + (new,) + f.joints[k:]
                    where = f"before {f.joints[k].label}" if k < len(f.joints) else f"before contact {f.contact.name}"
                    along = f" along {', '.join(map(str, new.directions))}" if new.directions else ""
                    yield (f"finger {f.name}: {kind} {new_point}{along} added {where}",
                           _rebuilt(hand, fingers[:i] + [f.model_copy({"joints": joints})] + fingers[i + 1:]))
    # a relation dropped, or one of its terms
    for r_i, r in enumerate(hand.relations):
        others = list(hand.relations[:r_i]) + list(hand.relations[r_i + 1:])
        yield f"`{r}` dropped", _rebuilt(hand, relations=others)
        if len(r.terms) > 2:
            for t in r.terms:
                fewer = r.model_copy({"terms": tuple(x for x in r.terms if x != t)})
                yield (f"{t} dropped from `{r}`",
                       _rebuilt(hand, relations=others[:r_i] + [fewer] + others[r_i:]))
    # a relation added: between two directions, or a line between contacts and a direction
    contacts = [f.contact.name for f in fingers]
    terms: list = [DirectionName(name=n) for n in names]
    terms += [Line(p=p, q=q) for k, p in enumerate(contacts) for q in contacts[k + 1:]]
    for k, s in enumerate(terms):
        for t in terms[k + 1:]:
            if isinstance(s, DirectionName) and isinstance(t, DirectionName) and {s.name, t.name} <= {"x", "y", "z"}:
                continue
            for rk in RELATIONS:
                rel = Relation(kind=rk, terms=(s, t))
                yield f"`{rel}` added", _rebuilt(hand, relations=[*hand.relations, rel])
    # an actuator added to a line, or moved to another axis (said by the axes' short names)
    axes = [a.name for a in hand.axes()]
    short = short_names(hand)
    for li, line in enumerate(lines):
        label = f"actuate {' '.join(short.get(y, y) for y in line)}"
        for x in axes:
            if x in line:
                continue
            yield f"`{label}`: {short[x]} added", _rebuilt(hand, lines=lines[:li] + [[*line, x]] + lines[li + 1:])
            for was in line:
                shifted = [x if y == was else y for y in line]
                yield (f"`{label}`: {short.get(was, was)} → {short[x]}",
                       _rebuilt(hand, lines=lines[:li] + [shifted] + lines[li + 1:]))


def _without_names(hand: Hand, old: Joint) -> list[Relation]:
    """The relations without the joint's directions and point, where no one else declares them."""
    rest = [j for f in hand.fingers for j in f.joints if j is not old]
    used = {d.name for j in rest for d in j.directions} | {
        d.name for f in hand.fingers for d in (f.contact.normal, f.contact.along) if d is not None} | {"x", "y", "z"}
    points = {j.point for j in rest} | {f.contact.name for f in hand.fingers}
    out = []
    for r in hand.relations:
        terms = tuple(t for t in r.terms if (t.name in used if isinstance(t, DirectionName) else
                                             t.p in points and t.q in points))
        if len(terms) >= 2:
            out.append(r.model_copy({"terms": terms}))
    return out


# -- the work on each edited hand (on the workers, as text) ---------------------------------

def screen(texts: list[str], target: str | None) -> list[bool | None]:
    """Per edited hand: None where it is not a valid hand; else whether it passes the screen."""
    from ..errors import DexgroupError
    from ..language.parser import parse_text

    out: list[bool | None] = []
    for text in texts:
        try:
            hand = parse_text(text, path="<repair>")
            out.append(_passes(hand, target))
        except DexgroupError:
            out.append(None)
    return out


def _passes(hand: Hand, target: str | None) -> bool:
    if target is not None:
        from ..derivation.engine import Engine
        from .work import target_term

        engine = Engine(hand, None)
        d = engine.derive()
        return d.status == Status.PROVED and d.result == engine.normalize(target_term(target))
    from ..certificate import lie
    from ..certificate.certify import object_tangent
    from ..certificate.witness import make_witness

    if not hand.actuations:
        return False
    w = make_witness(hand, 0)
    return all(lie.rank(object_tangent(hand, w, frozenset(axes))) == 0 for axes in _resolved(hand))


def verify(text: str, target: str | None, describe=None) -> dict:
    """The hand's analysis, certificate included: its set, and what each `actuate` line leaves
    uncontrolled; `repaired` where it meets the goal."""
    from ..analysis.pipeline import analyze
    from ..derivation.engine import Engine
    from ..language.parser import parse_text
    from .work import target_term

    hand = parse_text(text, path="<repair>")
    a = analyze(hand, suggest=False)  # no rule proposals: not asked for here
    short = short_names(hand)
    acts = [{"axes": [short.get(a, a) for a in x.actuated], "set": str(x.result), "dim": x.dim, "status": x.status, "ok": x.ok}
            for x in a.actuation]
    if target is not None:
        met = a.status == Status.PROVED and a.result == Engine(hand, None).normalize(target_term(target))
    else:
        met = bool(acts) and all(x["dim"] == 0 and x["ok"] for x in acts)
    return {"set": str(a.result), "dim": a.dim, "status": a.status, "actuations": acts, "repaired": met and a.ok,
            "analysis": describe(a) if describe is not None else None}


# -- the search -----------------------------------------------------------------------------

def repair(hand: Hand, target: str | None = None, max_edits: int = 2, limit: int = 10,
           executor: Executor | None = None, progress=None, describe=None) -> RepairResult:
    """The repairs of fewest edits (up to `limit`, verified), trying up to `max_edits` edits."""
    from ..errors import DexgroupError

    ex = executor or Executor()
    progress = progress or (lambda stage, done, total: None)
    start = time.perf_counter()
    if target is None and not hand.actuations:
        raise DexgroupError(f'hand "{hand.name}" has no actuate line: there is nothing it leaves uncontrolled to '
                            "repair (give --target SET to repair its set)", path=hand.path, label="nothing-to-repair")
    if target is not None:
        from .search import check_target

        check_target(target)
    before = ex.map(verify, [(hand_text(hand), target, describe)])[0]
    result = RepairResult(hand, target, before, [], where=ex.describe())
    if before["repaired"]:
        result.seconds = time.perf_counter() - start
        return result
    seen = {canonical_hash(hand)}
    frontier: list[tuple[tuple[str, ...], Hand]] = [((), hand)]
    order = 0
    try:
        for n in range(1, max_edits + 1):
            level: list[tuple[tuple[str, ...], Hand, str]] = []
            for done, edited in frontier:
                for said, new in edits(edited):
                    level.append((done + (said,), new, hand_text(new)))
            tasks = [([t for _, _, t in level[i:i + TASK]], target) for i in range(0, len(level), TASK)]
            marks: list = [None] * len(tasks)
            count = 0
            for i, out in ex.as_completed(screen, tasks):
                marks[i] = out
                count += len(out)
                progress(f"{n} edit{'s' * (n != 1)}", count, len(level))
            flat = [m for out in marks for m in out]
            result.tried += len(level)
            frontier = []
            passed = []
            for (what, new, text), mark in zip(level, flat):
                if mark is None:
                    continue
                result.valid += 1
                key = canonical_hash(new)
                if key in seen:
                    continue
                seen.add(key)
                frontier.append((what, new))
                if mark:
                    order += 1
                    passed.append(Repair(what, text, order))
            result.screened += len(passed)
            found = _verified(passed, target, limit, ex, progress, describe)
            if found:
                result.repairs, result.edits = found, n
                break
    except KeyboardInterrupt:
        result.complete = False
    result.seconds = time.perf_counter() - start
    return result


def _verified(passed: list[Repair], target, limit: int, ex: Executor, progress, describe) -> list[Repair]:
    """The first `limit` of the screened repairs that their analysis confirms, in order."""
    out: list[Repair] = []
    while passed and (not limit or len(out) < limit):
        k = limit - len(out) if limit else len(passed)
        head, passed = passed[:k], passed[k:]
        for i, check in ex.as_completed(verify, [(r.text, target, describe) for r in head]):
            head[i].check = check
            progress("verifying", i + 1, len(head))
        out += [r for r in head if r.verified]
    return sorted(out, key=lambda r: r.order)
