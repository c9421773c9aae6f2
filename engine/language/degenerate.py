"""Contacts the hand's own relations put on an axis of their finger's joints: a rotation about
an axis through the contact cannot move it, so that joint moves the fingertip and not the
contact, and the analysis is of a degenerate grasp. Written in the file (`import` writes
`parallel line(J, C) u` where the model's contact lies on J's axis), so every command on the
file says so again."""

from __future__ import annotations

from ..hand.model import Hand, Line
from .validate import geometry


def degenerate_contacts(hand: Hand) -> list[str]:
    """One warning per contact and joint axis of its finger that the relations put it on."""
    g = geometry(hand)
    out = []
    for f in hand.fingers:
        c = f.contact.name
        for j in f.joints:
            if j.kind not in ("revolute", "universal") or j.point is None:
                continue  # (a slide or a screw moves a point on its axis)
            line = Line(p=j.point, q=c)
            on = [d for d in j.directions if j.point == c or (g.knows(line) and g.parallel(line, d))]
            for d in on:
                out.append(f"contact {c} of finger {f.name} lies on the axis {d} of its own joint {j.point}"
                           f" (line({j.point}, {c}) ∥ {d}): that joint cannot move the contact, and the analysis is"
                           " of a degenerate grasp; put the contact off that axis")
    return out
