"""A `coordinates` block: a model's own geometry in one posture, checked against the hand's
relations (what `dexgroup import` writes, so that later runs on the `.hand` file evaluate the
certificate there too).

Every point and every named direction of the hand gets a vector (the palm's x, y, z are the
frame's own axes), and the vectors must meet the relations the file states, within TOL_DEG:
the members of a parallel class (named directions and `line(P, Q)`s) parallel, perpendicular
classes perpendicular. A model's relations hold within the import's tolerance, not exactly.
"""

from __future__ import annotations

import math

from ..algebra.geometry import Geometry
from ..errors import DexgroupError, Note
from ..hand.model import Coordinates, Hand, RawCoordinates

TOL_DEG = 1.0  # twice the import's default tolerance of a relation
PALM = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def _unit(v) -> tuple[float, float, float] | None:
    n = math.sqrt(sum(c * c for c in v))
    return None if n < 1e-12 else (v[0] / n, v[1] / n, v[2] / n)


def _angle(a, b) -> float:
    """Degrees between two lines (0 to 90, sign ignored)."""
    return math.degrees(math.acos(min(1.0, abs(sum(x * y for x, y in zip(a, b))))))


def coordinates(hand: Hand, raw: list[RawCoordinates], points: dict, directions: dict, g: Geometry) -> Coordinates | None:
    """The hand's Coordinates from its `coordinates` block (None without one); `points` and
    `directions` are the names the hand declares (validate.declared_names), `g` its geometry."""
    if not raw:
        return None
    block = raw[0]
    if len(raw) > 1:
        raise DexgroupError("a hand has one `coordinates` block", path=hand.path, span=raw[1].span,
                            label="duplicate-coordinates", notes=[Note("the first is here", raw[0].span)])
    given: dict = {}
    for name, v, span in block.vectors:
        if name in given:
            raise DexgroupError(f"{name} has coordinates twice", path=hand.path, span=span, label="bad-coordinates")
        if name not in points and (name not in directions or name in PALM):
            what = "a palm axis: its coordinates are the frame's" if name in PALM else "not a point nor a direction"
            raise DexgroupError(f"{name} is {what} of hand \"{hand.name}\"", path=hand.path, span=span,
                                label="bad-coordinates")
        if name in directions and _unit(v) is None:
            raise DexgroupError(f"direction {name} has length zero", path=hand.path, span=span,
                                label="bad-coordinates")
        given[name] = (v, span)
    missing = [n for n in [*points, *(d for d in directions if d not in PALM)] if n not in given]
    if missing:
        raise DexgroupError(f"the coordinates give no vector for {', '.join(missing[:5])}"
                            + (f" and {len(missing) - 5} more" if len(missing) > 5 else "")
                            + ": every point and direction of the hand needs one", path=hand.path, span=block.span,
                            label="bad-coordinates")
    _check_relations(hand, block, given, g)
    return Coordinates(points=tuple((n, given[n][0]) for n in points),
                       directions=tuple((d, _unit(given[d][0]) or (0.0, 0.0, 0.0)) for d in directions if d not in PALM),
                       posture=tuple(block.joints), how=block.how, source=block.source, span=block.span)


def _check_relations(hand: Hand, block: RawCoordinates, given: dict, g: Geometry) -> None:
    vectors = {n: v for n, (v, _) in given.items()}

    def vector(key: tuple):
        if key[0] == "name":
            return PALM.get(key[1]) or _unit(vectors[key[1]])
        p, q = vectors[key[1]], vectors[key[2]]
        return _unit(tuple(b - a for a, b in zip(p, q)))

    def fail(what: str, key: tuple) -> DexgroupError:
        at = given[key[1]][1] if key[1] in given else block.span  # the vector at fault: a direction's, a point's
        return DexgroupError(f"the coordinates do not meet the hand's relations: {what} (tolerance {TOL_DEG:g}°)",
                             path=hand.path, span=at, label="bad-coordinates",
                             notes=[Note(f"`{r}`", r.span) for r in hand.relations][:3])

    first: dict = {}
    for k in g.order:
        v = vector(k)
        if v is None:  # two points at one place (a contact on a joint's point): no direction to check
            continue
        r = g.find(k)
        if r in first and _angle(first[r][1], v) > TOL_DEG:
            raise fail(f"{g.term(k)} is {_angle(first[r][1], v):.2g}° from {g.term(first[r][0])}, parallel to it", k)
        first.setdefault(r, (k, v))
    for a, b in g.perpendicular_pairs():
        if a in first and b in first and 90 - _angle(first[a][1], first[b][1]) > TOL_DEG:
            raise fail(f"{g.term(first[a][0])} and {g.term(first[b][0])} are "
                       f"{_angle(first[a][1], first[b][1]):.3g}° apart, perpendicular by the relations", first[b][0])
