"""The public Python API: load a hand, and ask what it can do.

    >>> import dexgroup
    >>> hand = dexgroup.load("catalogs/hands/2F-2RR.hand")
    >>> dexgroup.mobility(hand).M
    4
"""

from __future__ import annotations

from .graph import contact_equivalent, joint_subgroup
from .mobility import Mobility, mobility
from .model import Hand
from .parser import load, parse_text

__all__ = ["load", "parse_text", "mobility", "Mobility", "summary_text", "summary_json"]


def _finger_line(f) -> str:
    chain = " · ".join([*(joint_subgroup(j) for j in f.joints), contact_equivalent(f.contact)])
    dof = sum(j.dof for j in f.joints)
    return f"finger {f.name}: {len(f.joints)} joints ({dof} dof), contact {f.contact.name} {f.contact.type}: {chain}"


def summary_text(hand: Hand) -> str:
    m = mobility(hand)
    lines = [f'hand "{hand.name}" ({hand.path}): {len(hand.fingers)} fingers, ok']
    lines += ["  " + _finger_line(f) for f in hand.fingers]
    lines.append(f"  structural mobility, eq. (2): {m}")
    for a in hand.actuations:
        lines.append(f"  actuate {a.name + ': ' if a.name else ''}{' '.join(r.text for r in a.axes)}")
    return "\n".join(lines)


def summary_json(hand: Hand) -> dict:
    from .validate import resolve_axis

    return {
        "hand": hand.name,
        "file": hand.path,
        "fingers": [
            {
                "name": f.name,
                "joints": [
                    {"kind": j.kind, "point": j.point, "directions": [str(d) for d in j.directions],
                     "subgroup": joint_subgroup(j), "dof": j.dof}
                    for j in f.joints
                ],
                "contact": {"point": f.contact.name, "type": f.contact.type,
                            "equivalent": contact_equivalent(f.contact)},
                "axes": [a.name for a in f.axes()],
            }
            for f in hand.fingers
        ],
        "mobility": mobility(hand).model_dump(),
        "actuations": [
            {"name": a.name, "axes": [resolve_axis(hand, r)[0].name for r in a.axes]} for a in hand.actuations
        ],
    }
