"""The hand as a graph: its bodies (the palm, the links, the object) and the joints and
contacts that join them, each from its palm side to its object side, in file order.

Plain data, no graph library: `check`, step 2's count and the derivation read it, and
the derivation's recorded graph (dexgroup.derivation.graph) is built from it.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import DexgroupError
from .model import Contact, Finger, Hand, Joint

PALM, OBJECT = "palm", "object"


@dataclass(frozen=True)
class Link:
    """A joint or a contact of the hand between two bodies: `source` on the palm side (where
    the finger's chain comes from), `target` on the object side."""

    finger: Finger | None  # None: a joint of the hand (`from B to B'`), not of one finger
    source: str
    target: str
    part: Joint | Contact


def links(hand: Hand) -> tuple[Link, ...]:
    """The hand's joints and contacts, finger by finger in file order, each from the palm (or
    the finger's base) outwards, then the hand's own joints between named bodies. A finger's
    k-th link is the body "FINGER.k", unless its joint leads `to` a named body."""
    out = []
    for f in hand.fingers:
        previous = f.base
        for k, j in enumerate(f.joints, 1):
            link = j.target or f"{f.name}.{k}"
            out.append(Link(f, previous, link, j))
            previous = link
        out.append(Link(f, previous, OBJECT, f.contact))
    out += [Link(None, j.source or PALM, j.target or PALM, j) for j in hand.joints]
    return tuple(out)


def bodies(hand: Hand) -> list[str]:
    """The bodies in the paper's numbering: the palm first, the links finger by finger from the
    palm outwards (a named one where a link first names it), the object last."""
    out = dict.fromkeys([PALM])  # a dict as an ordered set: a long file's check stays linear
    for x in links(hand):
        for b in (x.source, x.target):
            if b != OBJECT:
                out.setdefault(b)
    return [*out, OBJECT]


def require_serial(hand: Hand, what: str) -> None:
    """Refuse, for `what`, a hand that is not serial fingers from the palm (named bodies, joints
    between them): what works finger by finger cannot read it honestly."""
    if not hand.serial:
        span = (hand.bodies[0].span if hand.bodies else hand.joints[0].span)
        raise DexgroupError(f"{what} works on serial fingers from the palm; this hand has named bodies and joints"
                            " between them (a shared joint, or a loop inside a finger)", path=hand.path, span=span,
                            label="not-serial")
