"""Semantic checks of a parsed `.hand` file, and the hand's geometry knowledge base.

Each check raises one `DexgroupError` with its own label, pointing at the
text that is wrong and, in notes, at the text it clashes with. Independent checks
(each finger, name, relation, actuation …) run as units: an error ends its unit and is
kept, the others go on, and the errors come out together, up to ERROR_LIMIT. A check
whose premises an earlier error broke (the geometry, over names of the wrong kind) does
not run.
"""

from __future__ import annotations

import math

from ..algebra.geometry import PALM, Contradiction, Geometry
from ..errors import DexgroupError, Note, Span, did_you_mean
from ..hand.catalog import contact_names, load_contacts
from ..hand.model import (
    Actuation,
    AxisRef,
    Combined,
    Contact,
    Coupling,
    DirectionName,
    Finger,
    Hand,
    Joint,
    RawBodies,
    RawCoordinates,
    RawFinger,
    Relation,
)
from .bodies import PALM_BODY, check_graph, declared_bodies
from .checker import Checker as _Checker
from .coordinates import coordinates

# The witness draws its points at scale 1 (and a named pitch in [0.2, 1]), and a pitch p makes a
# screw's translation part |p| times its rotation part; a coupling ratio r makes one axis turn |r|
# times as fast as another. On a helical finger against a revolute one (object mobility 2 for any
# nonzero pitch), and on a coupled 2R finger against a revolute one, the certificate agrees up to
# 1e7, its seeds disagree at 1e8 and it finds other dimensions from 1e10; 1e300 gave overflow
# warnings, and a traceback for a ratio. 1e6 keeps a decade spare. (Tiny values, down to 1e-300,
# are analysed alike: nothing to refuse there.)
MAX_NUMBER = 1e6


def validate(raw, text: str, path: str) -> Hand:
    """Build the Hand from the parser's raw tree, checking everything a name can get wrong."""

    check = _Checker(text, path)
    raw_fingers = [s for s in raw.statements if isinstance(s, RawFinger)]
    fingers = []
    for s in raw_fingers:
        with check.unit():
            fingers.append(_finger(check, s))
    relations = tuple(s for s in raw.statements if isinstance(s, Relation))
    actuations = tuple(s for s in raw.statements if isinstance(s, Actuation))
    couplings = tuple(s for s in raw.statements if isinstance(s, Coupling))
    between = tuple(s for s in raw.statements if isinstance(s, Joint))  # `… from B to B'`
    for j in between:
        with check.unit():
            _pitch(check, j)
    bodies = declared_bodies(check, [s for s in raw.statements if isinstance(s, RawBodies)])

    seen: dict[str, Finger] = {}
    for f in fingers:
        with check.unit():
            check.once(seen, f.name, f, "duplicate-finger", f"finger {f.name} is declared twice", f.name_span,
                       f"finger {f.name} is first declared here", lambda g: g.name_span)
    if not raw_fingers:
        raise check.fail("no-fingers", f'hand "{raw.name}" has no fingers', raw.span)
    if len(seen) < len(raw_fingers):
        check.stop()  # a finger left out, or two of one name: the names below would be wrong

    hand = Hand(
        name=raw.name,
        fingers=tuple(fingers),
        relations=relations,
        actuations=actuations,
        path=path,
        span=raw.span,
        bodies=bodies,
        joints=between,
    )
    if bodies or between or any(f.base != PALM_BODY or any(j.target for j in f.joints) for f in fingers):
        check_graph(check, hand)
    _check_names(check, hand)
    names_ok = not check.errors
    hand = hand.model_copy(update={"actuations": _check_actuations(check, hand)})
    if couplings:
        with check.unit():
            hand = hand.model_copy(update={"couplings": _check_couplings(check, hand, couplings)})
    if names_ok:  # the geometry relates directions: a name of the wrong kind would mislead it
        with check.unit():
            _check_geometry(check, hand)
    check.stop()
    blocks = [s for s in raw.statements if isinstance(s, RawCoordinates)]
    if blocks:  # a model's own geometry, checked against the relations
        try:
            hand = hand.model_copy(update={"coordinates": coordinates(hand, blocks, *declared_names(hand),
                                                                      geometry(hand))})
        except DexgroupError as err:
            err.text = text  # the line and its caret
            raise
    return hand


def _finger(check: _Checker, raw) -> Finger:
    contacts = [i for i in raw.items if isinstance(i, Contact)]
    joints = [i for i in raw.items if isinstance(i, Joint)]
    if not contacts:
        raise check.fail(
            "no-contact",
            f"finger {raw.name} has no contact: a finger ends in exactly one `contact C TYPE`",
            raw.span,
        )
    if len(contacts) > 1:
        raise check.fail(
            "two-contacts",
            f"finger {raw.name} has {len(contacts)} contacts; a finger ends in exactly one",
            contacts[1].span,
            [Note("its first contact is here", contacts[0].span)],
        )
    if raw.items[-1] is not contacts[0]:
        after = raw.items[raw.items.index(contacts[0]) + 1]
        raise check.fail(
            "joint-after-contact",
            f"finger {raw.name} has a joint after its contact; the contact is the fingertip and comes last",
            after.span,
            [Note("the contact is here", contacts[0].span)],
        )
    for j in joints:
        _pitch(check, j)
    contact = contacts[0]
    with check.unit():  # a finger with a contact type to fix still declares its names
        contact = _contact(check, contact)
    return Finger(name=raw.name, joints=tuple(joints), contact=contact, span=raw.span, name_span=raw.name_span,
                  base=raw.base, base_span=raw.base_span)


def _pitch(check: _Checker, j: Joint) -> None:
    if isinstance(j.pitch, float) and not math.isfinite(j.pitch):  # 1e999 reads as inf
        raise check.fail("bad-number", f"the pitch of {j.point} is not a finite number", j.span)
    if isinstance(j.pitch, float) and abs(j.pitch) > MAX_NUMBER:
        raise check.fail("bad-number", f"the pitch of {j.point} is {j.pitch:g}; pitches above {MAX_NUMBER:g} in "
                         "absolute value are refused (the numeric checks cannot follow them)", j.span)


def _contact(check: _Checker, c: Contact) -> Contact:
    names = contact_names(load_contacts())
    if c.type not in names:
        raise check.fail(
            "unknown-contact",
            f"unknown contact type '{c.type}'{did_you_mean(c.type, names)}"
            f" (known: {', '.join(sorted(load_contacts()))})",
            c.type_span,
        )
    entry = names[c.type]
    for need in entry.needs:
        if getattr(c, need) is None:
            what = {"normal": "the contact normal", "along": "the direction of the contact line"}[need]
            raise check.fail(
                "contact-needs",
                f"contact type '{entry.name}' needs {what}: write `contact {c.name} {c.type} {need} n`",
                c.span,
            )
    return c.model_copy(update={"type": entry.name})


def declared_names(hand: Hand) -> tuple[dict[str, Span], dict[str, Span]]:
    """Points and directions the hand declares by use, with where each is first used."""
    points: dict[str, Span] = {}
    directions: dict[str, Span] = {p: Span(line=0, column=0, end_line=0, end_column=0) for p in PALM}
    for f, joints in _in_order(hand):  # finger by finger (its joints, its contact), the hand's joints last
        for j in joints:
            if j.point is not None:
                points.setdefault(j.point, j.point_span)
            for d in j.directions:
                directions.setdefault(d.name, d.span)
        if f is None:
            continue
        c = f.contact
        points.setdefault(c.name, c.name_span)
        for n in (c.normal, c.along):
            if n is not None:
                directions.setdefault(n.name, n.span)
    return points, directions


def _in_order(hand: Hand) -> list[tuple[Finger | None, tuple[Joint, ...]]]:
    """The fingers with their joints, then the hand's own joints (without a finger): the order
    in which names are first declared, which the witness draws them in."""
    return [*((f, f.joints) for f in hand.fingers), (None, hand.joints)]


def _check_names(check: _Checker, hand: Hand) -> None:
    points, directions = declared_names(hand)
    for name in sorted(set(points) & set(directions)):
        with check.unit():
            _name_kind(check, name, points[name], directions[name])
    contacts: dict[str, Contact] = {}
    for f in hand.fingers:
        c = f.contact
        with check.unit():
            check.once(contacts, c.name, c, "duplicate-contact",
                       f"contact point {c.name} is declared twice: each fingertip touches the object at its own point",
                       c.span, "first declared here", lambda d: d.span)

    for r in hand.relations:
        for t in r.terms:
            with check.unit():
                _relation_term(check, r, t, points, directions)


def _name_kind(check: _Checker, name: str, point: Span, direction: Span) -> None:
    # Point at the later use, with the first one as a note; a palm direction has none.
    first, later = sorted((point, direction), key=lambda s: (s.line, s.column))
    if first.line < 1:
        raise check.fail("name-kind", f"'{name}' is a palm direction (x, y, z) and cannot name a point", later)
    raise check.fail(
        "name-kind",
        f"'{name}' is used both as a point and as a direction",
        later,
        [Note(f"'{name}' is first used here", first)],
    )


def _relation_term(check: _Checker, r: Relation, t, points, directions) -> None:
    """One term of a relation: a direction, or line(P, Q) over two distinct points."""
    if isinstance(t, DirectionName):
        if t.name in points:
            raise check.fail(
                "name-kind",
                f"'{t.name}' is a point; `{r.kind}` relates directions (write line(P, Q) for the direction from P to Q)",
                t.span,
            )
        if t.name not in directions:
            raise check.fail(
                "undeclared",
                f"direction '{t.name}' is used only in a relation: no joint axis, contact normal or palm direction"
                f" is called that{did_you_mean(t.name, directions)}",
                t.span,
            )
    else:
        for p in (t.p, t.q):
            if p in directions:
                raise check.fail("name-kind", f"'{p}' is a direction; line(P, Q) joins two points", t.span)
            if p not in points:
                raise check.fail(
                    "undeclared",
                    f"point '{p}' in {t} is used only in a relation: no joint or contact is at it"
                    f"{did_you_mean(p, points)}",
                    t.span,
                )
        if t.p == t.q:
            raise check.fail("degenerate-line", f"{t} has no direction: its two points are the same", t.span)


def _relation_note(r: Relation) -> Note:
    return Note(f"`{r}`", r.span)


def geometry(hand: Hand) -> Geometry:
    """The closed knowledge base of the hand's declared relations (and implied ones).

    Made once per hand and kept beside its fields, as its hash is: it lives as long as the
    hand, not as long as the process (a module-level cache kept every hand analysed, and a
    long file's `check` paid at exit for the collector walking all of it)."""
    g = hand.__dict__.get("_geometry")
    if g is None:
        g = hand.__dict__["_geometry"] = _geometry(hand)
    return g


def _geometry(hand: Hand) -> Geometry:
    g = Geometry.palm()
    for f, joints in _in_order(hand):
        for j in joints:
            for d in j.directions:
                g.add_term(d)
        if f is None:
            continue
        c = f.contact
        for n in (c.normal, c.along):
            if n is not None:
                g.add_term(n)
        if c.normal is not None and c.along is not None:
            # A contact line lies in the common tangent plane.
            why = frozenset({Note(f"contact {c.name}: its line lies in the tangent plane", c.span)})
            g.add_perpendicular(c.along, c.normal, why, close=False)
    add_relations(g, hand.relations)
    g.close()  # once: closing after every fact made a long file's check quadratic
    return g.freeze()


def add_relations(g: Geometry, relations) -> None:
    """The relations' facts into the knowledge base, unclosed (the caller closes once)."""
    for r in relations:
        why = frozenset({_relation_note(r)})
        first, *rest = r.terms
        if r.kind == "parallel":
            for t in rest:
                g.add_parallel(first, t, why, close=False)
        else:
            terms = list(r.terms)
            for i, a in enumerate(terms):
                for b in terms[i + 1 :]:
                    g.add_perpendicular(a, b, why, close=False)


def _check_geometry(check: _Checker, hand: Hand) -> None:
    try:
        geometry(hand)
    except Contradiction as c:
        # Notes in source order; the derived facts, which stand nowhere in the file, last.
        notes = sorted(c.reasons, key=lambda n: (n.span.line < 1, n.span.line, n.span.column, n.message))
        at = [n for n in notes if n.span.line > 0]
        primary = at[-1] if at else Note("", hand.span)  # the relation that closed the contradiction
        raise check.fail(
            "contradiction",
            f"contradictory relations: {c.a} would be both parallel and perpendicular to {c.b}",
            primary.span,
            [n for n in notes if n is not primary],
        ) from None
    _check_universal_joints(check, hand, geometry(hand))


def _check_universal_joints(check: _Checker, hand: Hand, g: Geometry) -> None:
    """A universal joint's two axes cross at its point, so they must not be parallel."""
    for j in hand.all_joints():
        if j.kind != "universal":
            continue
        u, v = j.directions
        if u.key == v.key:
            raise check.fail(
                "degenerate-joint", f"the two axes of universal joint {j.point} are the same direction {u}", v.span
            )
        if g.parallel(u, v):
            why = sorted(g.explain_parallel(u.key, v.key), key=lambda n: (n.span.line < 1, n.span.line, n.span.column))
            raise check.fail(
                "degenerate-joint",
                f"the two axes {u} and {v} of universal joint {j.point} are parallel: a universal joint needs two"
                " crossing axes",
                j.span,
                [Note(f"{u} ∥ {v} because of {n.message}" if n.span.line > 0 else n.message, n.span) for n in why],
            )


def axis_spellings(hand: Hand) -> list[str]:
    """What a user may write for the hand's axes, to suggest from: `A1:u1` and its point `A1`."""
    return list(dict.fromkeys(n for a in hand.axes() for n in (a.name, a.name.partition(":")[0])))


def resolve_axis(hand: Hand, ref: AxisRef):
    """The axis an `actuate` line names, or None with the candidates it could mean."""
    axes = hand.axes()
    exact = [a for a in axes if a.name == ref.text]
    if len(exact) == 1:
        return exact[0], []
    if exact:  # e.g. two `prismatic along x` joints without points: both axes are `x`
        return None, exact
    at_point = [a for a in axes if a.point == ref.text]
    if len(at_point) == 1:
        return at_point[0], []
    # an axis by its direction's name, where one axis alone goes along it (a universal joint's
    # `u` names `P:u`); the palm's x, y, z are everyone's
    along = [a for a in axes if str(a.direction) == ref.text] if not at_point and ref.text not in ("x", "y", "z") else []
    if len(along) == 1:
        return along[0], []
    return None, at_point


def _check_actuations(check: _Checker, hand: Hand) -> tuple[Actuation, ...]:
    """Each scheme's actuators name axes, none twice; a combined actuator's terms are stored by
    their axes' full names, with nonzero finite coefficients."""
    names: dict[str, Actuation] = {}
    out = []
    for act in hand.actuations:
        if act.name is not None:
            with check.unit():
                check.once(names, act.name, act, "duplicate-actuation", f"actuation scheme '{act.name}' is declared twice",
                           act.span, "first declared here", lambda a: a.span)
        chosen: dict[str, AxisRef] = {}
        actuators: list = []
        for item in act.axes:
            refs = [item] if isinstance(item, AxisRef) else [ref for _, ref in item.terms]
            full = []
            for ref in refs:
                with check.unit():
                    axis = _axis(check, hand, ref)
                    check.once(chosen, axis.name, ref, "duplicate-axis", f"axis {axis.name} is actuated twice in one"
                               " scheme", ref.span, "first named here", lambda r: r.span)
                    full.append(ref.model_copy(update={"text": axis.name}))
            if isinstance(item, Combined):
                for (ratio, ref) in item.terms:
                    if ratio == 0 or not math.isfinite(ratio) or abs(ratio) > MAX_NUMBER:
                        raise check.fail("bad-number", f"the coefficient of {ref.text} is {ratio:g}: write a nonzero"
                                         f" number up to {MAX_NUMBER:g} in absolute value", ref.span)
                if len(full) == len(item.terms):
                    item = item.model_copy(update={"terms": tuple((r, f) for (r, _), f in zip(item.terms, full))})
            actuators.append(item)
        out.append(act.model_copy(update={"axes": tuple(actuators)}))
    return tuple(out)


def _axis(check: _Checker, hand: Hand, ref: AxisRef):
    """The axis an `actuate` or `couple` line names, or a located error saying why none."""
    axis, candidates = resolve_axis(hand, ref)
    if axis is None and candidates:
        names = list(dict.fromkeys(a.name for a in candidates))
        why = (
            f"'{ref.text}' carries {len(candidates)} axes; name one: {', '.join(names)}"
            if len(names) == len(candidates)
            else f"'{ref.text}' names {len(candidates)} joint axes that have the same name; give their joints"
            " distinct points to tell them apart"
        )
        raise check.fail("ambiguous-axis", why, ref.span)
    if axis is None:
        raise check.fail("unknown-axis", no_axis(hand, ref.text), ref.span)
    return axis


def no_axis(hand: Hand, text: str) -> str:
    """Why `text` names no axis of the hand: a passive joint, a contact, or a misspelling."""
    if any(j.kind == "spherical" and j.point == text for j in hand.all_joints()):
        return f"spherical joint {text} is passive: its rotations have no axes to actuate"
    finger = next((f for f in hand.fingers if f.contact.name == text), None)
    if finger is not None:
        return f"{text} is the contact of finger {finger.name}, not a joint: it has no axis"
    return f"no joint axis is called '{text}'{did_you_mean(text, axis_spellings(hand))}"


def _check_couplings(check: _Checker, hand: Hand, couplings: tuple[Coupling, ...]) -> tuple[Coupling, ...]:
    """Each follower is coupled once, to leaders that are not followers themselves (so
    there is no cycle), with nonzero ratios; axes are stored by their full names."""
    resolved: list[Coupling] = []
    followers: dict = {}
    for c in couplings:
        follower = _axis(check, hand, c.axis).name
        check.once(followers, follower, c, "duplicate-coupling", f"axis {follower} is coupled twice", c.axis.span,
                   "first coupled here", lambda d: d.span)
        terms: list = []
        seen: dict = {}
        for ratio, ref in c.terms:
            leader = _axis(check, hand, ref).name
            if leader == follower:
                raise check.fail("self-coupling", f"axis {follower} is coupled to itself", ref.span)
            if leader in seen:
                raise check.fail("duplicate-axis", f"axis {leader} appears twice in one coupling", ref.span,
                                 [Note("first named here", seen[leader].span)])
            if not math.isfinite(ratio):
                raise check.fail("bad-number", f"the ratio of {leader} is not a finite number", ref.span)
            if abs(ratio) > MAX_NUMBER:
                raise check.fail("bad-number", f"the ratio of {leader} is {ratio:g}; ratios above {MAX_NUMBER:g} in "
                                 "absolute value are refused (the numeric checks cannot follow them)", ref.span)
            if ratio == 0:
                raise check.fail("zero-coupling", f"the ratio of {leader} is 0: leave the term out", ref.span)
            seen[leader] = ref
            terms.append((ratio, ref.model_copy(update={"text": leader})))
        resolved.append(c.model_copy(update={"axis": c.axis.model_copy(update={"text": follower}), "terms": tuple(terms)}))
    for c in resolved:
        for _, ref in c.terms:
            if ref.text in followers:
                raise check.fail(
                    "chained-coupling",
                    f"axis {ref.text} is itself coupled; write {c.axis.text} in terms of {ref.text}'s leaders",
                    ref.span,
                    [Note(f"{ref.text} is coupled here", followers[ref.text].span)],
                )
    return tuple(resolved)
