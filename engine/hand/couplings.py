"""Coupled joints as the file states them (`couple D1 = 1.0 * B1`): which axes a coupling ties.

The linear map a coupling makes from free parameters to joint angles, and what locking axes
does through it, is numeric: `dexgroup.certificate.coupling`.
"""

from __future__ import annotations

from ..errors import DexgroupError
from .bodies import require_serial
from .model import Hand


def coupled_axes(hand: Hand) -> set[str]:
    """Every axis that a coupling names, follower or leader."""
    return {c.axis.text for c in hand.couplings} | {ref.text for c in hand.couplings for _, ref in c.terms}


def active_couplings(hand: Hand, locked: frozenset[str] = frozenset()) -> list[tuple[str, set[str]]]:
    """The couplings that still tie moving axes once `locked` (already closed by
    `fixed_axes`) is held: (the coupling as written, the moving axes it ties)."""
    out = []
    for c in hand.couplings:
        moving = {c.axis.text, *(ref.text for _, ref in c.terms)} - set(locked)
        if c.axis.text in moving:
            out.append((str(c), moving))
    return out


def actuable(hand: Hand, f) -> list[str]:
    """A finger's axes that an actuator can drive: a follower moves with its leaders."""
    followers = {c.axis.text for c in hand.couplings}
    return [a.name for a in f.axes() if a.name not in followers]


def check_within_fingers(hand: Hand) -> None:
    """Step 5 at scale works finger by finger, so every coupling must stay in one finger, and
    every finger is a serial chain from the palm."""
    require_serial(hand, "the schemes survey")
    owner = {a.name: f.name for f in hand.fingers for a in f.axes()}
    for c in hand.couplings:
        fingers = {owner[c.axis.text], *(owner[ref.text] for _, ref in c.terms)}
        if len(fingers) > 1:
            raise DexgroupError(f"`{c}` couples fingers {', '.join(sorted(fingers))}: the schemes survey works finger by"
                                " finger and handles couplings within one finger only", path=hand.path, span=c.span,
                                label="cross-finger-coupling")
