"""A hand model written back as `.hand` text, and its canonical form.

`hand_text` is the inverse of the parser on what a model holds (comments and layout aside): the
search, the repairs and the sweeps all write their hands through it, and each written hand is
parsed again before it is analysed, so that what is reported is what the file says.

`canonical(hand)` is the hand's text with its fingers in a canonical order and its names
replaced by their order of first occurrence (points P1, P2 …, directions d1 …, pitches h1 …; the
palm's x, y, z stay), its relations and actuate lines sorted, labels dropped. Two hands equal up
to finger order and renaming have one canonical text, and `canonical_hash` keys the sweep tables
and names the designs.
"""

from __future__ import annotations

import hashlib
from collections import Counter
from itertools import permutations, product
from math import factorial, prod

from ..hand.model import AxisRef, Combined, DirectionName, Finger, Hand, Line

PALM = frozenset("xyz")
MAX_ORDERS = 720  # finger orders tried among fingers that look alike; beyond, the given order


def hand_text(hand: Hand, name: str | None = None, rename=None, sort: bool = False, labels: bool = True) -> str:
    """The `.hand` text of a model. `rename` maps names (a dict or function); with `sort`, the
    relations and actuate lines come sorted (the canonical form)."""
    names = rename or {}
    r = rename if callable(rename) else (lambda n: names.get(n, n))

    def d(x) -> str:
        if isinstance(x, Line):
            ends = (r(x.p), r(x.q))
            return f"line({', '.join(sorted(ends) if sort else ends)})"
        return r(x.name)

    def axis(a) -> str:
        if isinstance(a, Combined):  # one actuator on several axes
            rhs = " ".join(f"{'-' if k < 0 else '+'} {abs(k):g} * {axis(ref)}" for k, ref in a.terms)
            return f"({rhs[2:] if rhs.startswith('+') else '-' + rhs[1:]})"
        if rename is None:
            return short.get(a.text, a.text)
        return ":".join(p if p == "slide" else r(p) for p in a.text.split(":"))

    short = short_names(hand) if rename is None else {}

    lines = [f'hand "{hand.name if name is None else name}" {{']
    for i, f in enumerate(hand.fingers, 1):
        lines.append(f"    finger {f.name if labels else i} {{")
        for j in f.joints:
            point = f" {r(j.point)}" if j.point is not None else ""
            if j.kind == "spherical":
                lines.append(f"        spherical{point}")
                continue
            axes = ", ".join(d(x) for x in j.directions)
            pitch = "" if j.pitch is None else f" pitch {r(j.pitch) if isinstance(j.pitch, str) else repr(j.pitch)}"
            lines.append(f"        {j.kind}{point} along {axes}{pitch}")
        c = f.contact
        opts = "".join(f" {k} {d(v)}" for k, v in (("normal", c.normal), ("along", c.along)) if v is not None)
        lines.append(f"        contact {r(c.name)} {c.type}{opts}")
        lines.append("    }")
    relations = [" ".join([x.kind, *(sorted(map(d, x.terms)) if sort else map(d, x.terms))]) for x in hand.relations]
    acts = []
    for act in hand.actuations:
        named = [axis(x) for x in act.axes]
        label = f"{act.name}: " if act.name and labels else ""
        acts.append("actuate " + label + " ".join(sorted(named) if sort else named))
    couples = []
    for cp in hand.couplings:
        rhs = " ".join(f"{'-' if k < 0 else '+'} {abs(k):g} * {axis(ref)}" for k, ref in cp.terms)
        couples.append(f"couple {axis(cp.axis)} = {rhs[2:] if rhs.startswith('+') else '-' + rhs[1:]}")
    for group in (relations, acts, couples):
        lines.extend(f"    {x}" for x in (sorted(group) if sort else group))
    lines.append("}")
    return "\n".join(lines) + "\n"


def short_names(hand: Hand) -> dict[str, str]:
    """Each actuable axis's full name (`A1:u1`) -> the name a designer writes: its joint's point
    where no other axis is at that point (`A1`), else the full name (`A1:u1` of a cylindrical A1)."""
    axes = hand.axes()
    at = Counter(a.point for a in axes if a.point is not None)
    names = {a.name for a in axes}
    return {a.name: a.point if a.point is not None and at[a.point] == 1 and a.point not in names else a.name
            for a in axes}


def _names(fingers, relations) -> dict[str, str]:
    """Points, directions and named pitches in order of first occurrence, renamed P1 …, d1 …, h1 …."""
    out: dict[str, str] = {}
    count = {"P": 0, "d": 0, "h": 0}

    def see(name, kind):
        if name not in out and name not in PALM:
            count[kind] += 1
            out[name] = f"{kind}{count[kind]}"

    def direction(x):
        if isinstance(x, Line):
            see(x.p, "P"), see(x.q, "P")
        else:
            see(x.name, "d")

    for f in fingers:
        for j in f.joints:
            if j.point is not None:
                see(j.point, "P")
            for x in j.directions:
                direction(x)
            if isinstance(j.pitch, str):
                see(j.pitch, "h")
        see(f.contact.name, "P")
        for x in (f.contact.normal, f.contact.along):
            if x is not None:
                direction(x)
    for rel in relations:
        for x in rel.terms:
            direction(x)
    return out


def _local(f: Finger) -> str:
    """A finger's text with its own names replaced: what finger orders are sorted by."""
    return hand_text(Hand(name="", fingers=(f,)), rename=_names((f,), ()), labels=False)


def _by_class(hand: Hand, fingers: tuple[Finger, ...]) -> Hand:
    """The hand with each direction written as its parallel class (a palm direction where the
    class has one, else its first name in this finger order), and its relations as the closed
    knowledge base states them: the lines in each class, and the perpendicular classes. Hands that
    say the same thing in other words (`along u1` with `parallel u1 z`, or `along z`) agree."""
    from ..hand.model import Relation
    from ..language.validate import geometry

    g = geometry(hand)
    order = [d for f in fingers for j in f.joints for d in j.directions]
    order += [d for f in fingers for d in (f.contact.normal, f.contact.along) if d is not None]
    rep: dict[tuple, DirectionName | Line] = {}
    for cls in g.classes():
        keys = {d.key for d in cls}
        palm = [d for d in cls if isinstance(d, DirectionName) and d.name in PALM]
        named = palm or [d for d in order if d.key in keys and isinstance(d, DirectionName)]
        first = named[0] if named else cls[0]
        for k in keys:
            rep[k] = DirectionName(name=first.name) if isinstance(first, DirectionName) else first

    def r(d):
        return rep.get(d.key, d)

    def finger(f: Finger) -> Finger:
        joints = tuple(j.model_copy({"directions": tuple(r(d) for d in j.directions)}) for j in f.joints)
        c = f.contact.model_copy({"normal": f.contact.normal and r(f.contact.normal),
                                  "along": f.contact.along and r(f.contact.along)})
        return f.model_copy({"joints": joints, "contact": c})

    def ref(a):  # `A1:u1` names its direction by its class too
        if isinstance(a, Combined):
            return a.model_copy({"terms": tuple((k, ref(x)) for k, x in a.terms)})
        head, *rest = a.text.split(":")
        named = [x if x == "slide" else getattr(rep.get(("name", x)), "name", x) for x in rest]
        return AxisRef(text=":".join([head, *named]))

    actuations = tuple(a.model_copy({"axes": tuple(map(ref, a.axes))}) for a in hand.actuations)
    couplings = tuple(c.model_copy({"axis": ref(c.axis), "terms": tuple((k, ref(x)) for k, x in c.terms)})
                      for c in hand.couplings)
    relations = []
    for cls in g.classes():
        lines = [d for d in cls if isinstance(d, Line)]
        head = r(cls[0])
        members = lines if isinstance(head, Line) else [*lines, head]
        if len(members) > 1:
            relations.append(Relation(kind="parallel", terms=tuple(members)))
    for a, b in g.perpendicular_pairs():
        x, y = r(g.term(a)), r(g.term(b))
        if not (isinstance(x, DirectionName) and isinstance(y, DirectionName) and {x.name, y.name} <= PALM):
            relations.append(Relation(kind="perpendicular", terms=(x, y)))
    return Hand(name="", fingers=tuple(finger(f) for f in fingers), relations=tuple(relations),
                actuations=actuations, couplings=couplings)


def canonical(hand: Hand) -> str:
    """The canonical text of a hand (see the module's docstring)."""
    keyed = sorted(hand.fingers, key=lambda f: _local(_by_class(hand, (f,)).fingers[0]))
    groups: list[list[Finger]] = []
    for f in keyed:
        if groups and _local(groups[-1][0]) == _local(f):
            groups[-1].append(f)
        else:
            groups.append([f])
    orders = [list(permutations(g)) for g in groups] if prod(factorial(len(g)) for g in groups) <= MAX_ORDERS \
        else [[tuple(g)] for g in groups]
    best = ""
    for choice in product(*orders):
        h = _by_class(hand, tuple(f for g in choice for f in g))
        text = hand_text(h, rename=_names(h.fingers, h.relations), sort=True, labels=False)
        best = text if not best or text < best else best
    return best


def canonical_hash(hand: Hand) -> str:
    """The canonical text's hash; with a model's geometry (a `coordinates` block), that too, by
    its names as written: one model at two postures is two hands to analyse."""
    text = canonical(hand)
    c = hand.coordinates
    if c is not None:
        text += repr((sorted(c.points), sorted(c.directions), sorted(c.posture)))
    return hashlib.sha256(text.encode()).hexdigest()[:12]
