"""The hand as a graph: its bodies (the palm, the links, the object) and the joints and
contacts that join them, each from its palm side to its object side, in file order.

Plain data, no graph library: `check`, step 2's count and the derivation read it, and
the derivation's recorded graph (dexgroup.derivation.graph) is built from it.
"""

from __future__ import annotations

from dataclasses import dataclass

from .model import Contact, Finger, Hand, Joint

PALM, OBJECT = "palm", "object"


@dataclass(frozen=True)
class Link:
    """A joint or a contact of the hand between two bodies: `source` on the palm side (where
    the finger's chain comes from), `target` on the object side."""

    finger: Finger
    source: str
    target: str
    part: Joint | Contact


def links(hand: Hand) -> tuple[Link, ...]:
    """The hand's joints and contacts, finger by finger in file order, each from the palm
    outwards. A finger's k-th link is the body "FINGER.k"."""
    out = []
    for f in hand.fingers:
        previous = PALM
        for k, j in enumerate(f.joints, 1):
            link = f"{f.name}.{k}"
            out.append(Link(f, previous, link, j))
            previous = link
        out.append(Link(f, previous, OBJECT, f.contact))
    return tuple(out)


def bodies(hand: Hand) -> list[str]:
    """The bodies in the paper's numbering: the palm first, the links finger by finger from the
    palm outwards, the object last."""
    out = [PALM]
    for x in links(hand):
        if x.target != OBJECT and x.target not in out:
            out.append(x.target)
    return out + [OBJECT]
