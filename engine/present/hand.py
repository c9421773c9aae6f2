"""A hand as `dexgroup check` prints it: one line per finger (its joints' subgroups and its
contact's equivalent), the structural mobility, the actuation and coupling lines; and as JSON."""

from __future__ import annotations

from ..derivation.hand_terms import contact_equivalent, joint_subgroup
from ..hand.bodies import PALM
from ..hand.mobility import mobility
from ..hand.model import Hand
from ..language.degenerate import degenerate_contacts
from ..language.validate import resolve_axis


def _finger_line(f) -> str:
    chain = " · ".join([*(joint_subgroup(j) + (f" (to {j.target})" if j.target else "") for j in f.joints),
                        contact_equivalent(f.contact)])
    dof = sum(j.dof for j in f.joints)
    n = len(f.joints)
    base = f" from {f.base}" if f.base != PALM else ""
    return (f"finger {f.name}{base}: {n} joint{'s' if n != 1 else ''} ({dof} dof), contact {f.contact.name}"
            f" {f.contact.type}: {chain}")


def _joint_line(j) -> str:
    return f"joint {j.label} from {j.source} to {j.target}: {joint_subgroup(j)} ({j.dof} dof)"


def _joint_json(j) -> dict:
    ends = {"from": j.source, "to": j.target} if j.source else {"to": j.target} if j.target else {}
    return {"kind": j.kind, "point": j.point, "directions": [str(d) for d in j.directions],
            "subgroup": joint_subgroup(j), "dof": j.dof, **ends}


def summary_text(hand: Hand) -> str:
    m = mobility(hand)
    lines = [f'hand "{hand.name}" ({hand.path}): {len(hand.fingers)} fingers, ok']
    if hand.bodies:
        lines.append("  bodies: " + " ".join(b.name for b in hand.bodies))
    lines += ["  " + _finger_line(f) for f in hand.fingers]
    lines += ["  " + _joint_line(j) for j in hand.joints]
    lines.append(f"  structural mobility, eq. (2): {m}")
    for a in hand.actuations:
        lines.append(f"  actuate {a.name + ': ' if a.name else ''}{' '.join(r.text for r in a.axes)}")
    lines += [f"  {c}" for c in hand.couplings]
    lines += [f"  warning: {w}" for w in degenerate_contacts(hand)]
    return "\n".join(lines)


def summary_json(hand: Hand) -> dict:
    return {
        "hand": hand.name,
        "file": hand.path,
        "fingers": [
            {
                "name": f.name,
                **({"from": f.base} if f.base != PALM else {}),
                "joints": [_joint_json(j) for j in f.joints],
                "contact": {"point": f.contact.name, "type": f.contact.type,
                            "equivalent": contact_equivalent(f.contact)},
                "axes": [a.name for a in f.axes()],
            }
            for f in hand.fingers
        ],
        **({"bodies": [b.name for b in hand.bodies], "joints": [_joint_json(j) for j in hand.joints]}
           if not hand.serial else {}),
        "mobility": mobility(hand).model_dump(),
        "warnings": degenerate_contacts(hand),
        "actuations": [
            {"name": a.name, "axes": [resolve_axis(hand, r)[0].name for r in a.single],
             **({"combined": [[{"ratio": k, "axis": ref.text} for k, ref in c.terms] for c in a.combined]}
                if a.combined else {})} for a in hand.actuations
        ],
        **({"couplings": [{"axis": c.axis.text, "terms": [{"ratio": r, "axis": ref.text} for r, ref in c.terms]}
                          for c in hand.couplings]} if hand.couplings else {}),
    }
