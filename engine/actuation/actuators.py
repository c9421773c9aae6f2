"""What one actuator drives, in the schemes survey: an actuable axis of a unit (`hand.units`), or,
when the schemes choose among an `actuate` line's actuators (`schemes --among NAME`), one of that
line's actuators, an axis or a combination of axes (`(1 * A2 + 1 * A3)`, a tendon over two
joints) counted as one. Held still, a combined actuator holds its combination: one more
coupling of the hand (`couplings.hold`)."""

from __future__ import annotations

from ..hand.couplings import hold
from ..hand.model import Actuation, Combined, Hand
from ..hand.units import units
from ..language.validate import resolve_axis


def actuators_of(hand: Hand, i: int, among: Actuation | None = None) -> list[str | Combined]:
    """What one actuator of unit i drives: each of its actuable axes (a coupled follower moves
    with its leaders), or with `among` (an `actuate` line) that line's actuators in the unit, an
    axis by its full name and a combined one (`(1 * A2 + 1 * A3)`) as one."""
    u = units(hand)[i]
    if among is None:
        return list(u.axes)
    mine = {a.name for a in u.hand.axes()}
    return [x for x in among_units(hand, among) if (x if isinstance(x, str) else x.terms[0][1].text) in mine]


def among_units(hand: Hand, among: Actuation) -> list[str | Combined]:
    """An `actuate` line's actuators as the survey's units: its axes by their full names, its
    combined ones as they are (their terms name full names; each lies in one unit, since a
    combined actuator ties the pieces its axes lie in, `hand.units`)."""
    out: list[str | Combined] = []
    for x in among.axes:
        if isinstance(x, Combined):
            out.append(x)
        else:
            axis = resolve_axis(hand, x)[0]
            assert axis is not None  # (validated with the hand)
            out.append(axis.name)
    return out


def unit_name(x: str | Combined) -> str:
    return x if isinstance(x, str) else x.text


def held_still(hand: Hand, chosen: list[str | Combined]) -> tuple[Hand, frozenset[str]]:
    """The hand with these actuators held still (a combined one: one more coupling,
    `couplings.hold`), and the axes they lock."""
    single = frozenset(x for x in chosen if isinstance(x, str))
    combined = [x for x in chosen if isinstance(x, Combined)]
    if not combined:
        return hand, single
    held, still = hold(hand, combined)
    return held, single | frozenset(still)


def chosen(xs: list[str | Combined], mask: int) -> list[str | Combined]:
    return [x for b, x in enumerate(xs) if mask >> b & 1]


def held_by_name(hand: Hand, among: Actuation | None, names: frozenset[str]) -> tuple[Hand, frozenset[str]]:
    """The hand with the actuators called `names` held still, and the axes they lock (`held_still`)."""
    xs = [x for i in range(len(units(hand))) for x in actuators_of(hand, i, among)]
    return held_still(hand, [x for x in xs if unit_name(x) in names])
