"""A hand as `dexgroup check` prints it: one line per finger (its joints' subgroups and its
contact's equivalent), the structural mobility, the actuation and coupling lines; and as JSON."""

from __future__ import annotations

from ..derivation.hand_terms import contact_equivalent, joint_subgroup
from ..hand.mobility import mobility
from ..hand.model import Hand
from ..language.validate import resolve_axis


def _finger_line(f) -> str:
    chain = " · ".join([*(joint_subgroup(j) for j in f.joints), contact_equivalent(f.contact)])
    dof = sum(j.dof for j in f.joints)
    n = len(f.joints)
    return f"finger {f.name}: {n} joint{'s' if n != 1 else ''} ({dof} dof), contact {f.contact.name} {f.contact.type}: {chain}"


def summary_text(hand: Hand) -> str:
    m = mobility(hand)
    lines = [f'hand "{hand.name}" ({hand.path}): {len(hand.fingers)} fingers, ok']
    lines += ["  " + _finger_line(f) for f in hand.fingers]
    lines.append(f"  structural mobility, eq. (2): {m}")
    for a in hand.actuations:
        lines.append(f"  actuate {a.name + ': ' if a.name else ''}{' '.join(r.text for r in a.axes)}")
    lines += [f"  {c}" for c in hand.couplings]
    return "\n".join(lines)


def summary_json(hand: Hand) -> dict:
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
        **({"couplings": [{"axis": c.axis.text, "terms": [{"ratio": r, "axis": ref.text} for r, ref in c.terms]}
                          for c in hand.couplings]} if hand.couplings else {}),
    }
