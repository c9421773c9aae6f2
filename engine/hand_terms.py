"""A hand's joints and contacts as terms of the displacement algebra (steps 1 and 3)."""

from __future__ import annotations

from functools import lru_cache

from .graph import contact_equivalent, joint_subgroup
from .model import Finger
from .terms import Term, parse_term, product


@lru_cache(maxsize=4096)
def joint_term(j) -> Term:
    return parse_term(joint_subgroup(j))


@lru_cache(maxsize=4096)
def contact_term(c) -> Term:
    return parse_term(contact_equivalent(c))


def finger_term(f: Finger, locked: frozenset[str] = frozenset()) -> Term:
    """The finger's serial chain, palm to fingertip: joints, then the contact's equivalent.

    `locked` names axes (`A1:u1`) an actuation holds still: their subgroups become {I}.
    """
    from .terms import sub

    factors = []
    for j in f.joints:
        axes = j.axes()
        if not locked or not any(a.name in locked for a in axes):
            factors.append(joint_term(j))
            continue
        for a in axes:  # lock axis by axis: a universal joint keeps its free rotation
            if a.name not in locked:
                factors.append(
                    sub(a.motion, a.point, str(a.direction)) if a.motion == "R"
                    else sub("T", str(a.direction)) if a.motion == "T"
                    else sub("H", a.point, str(a.direction), a.pitch)
                )
        if j.kind == "spherical":
            factors.append(joint_term(j))
    return product(*factors, contact_term(f.contact))
