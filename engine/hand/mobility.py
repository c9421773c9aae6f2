"""Step 2: structural mobility by the Chebychev–Grübler–Kutzbach criterion, eq. (2)."""

from __future__ import annotations

from dataclasses import dataclass

from .bodies import bodies, links
from .catalog import contact_names, load_contacts
from .model import Frozen, Hand

T_SPATIAL = 6  # motion type t_i of a spatial loop


@dataclass(frozen=True, kw_only=True)
class Mobility(Frozen):
    """L links, J joints, F joint freedoms, λ = J − L + 1 loops, M = F − Σ t_i (≥ 0)."""

    L: int
    J: int
    F: int
    loops: int
    M: int
    couplings: int = 0  # `couple` lines: each one more holonomic constraint, M = F − Σ t_i − c

    def model_dump(self) -> dict:
        out = super().model_dump()
        if not self.couplings:  # the JSON of an uncoupled hand keeps its keys
            out.pop("couplings", None)
        return out

    def __str__(self) -> str:
        c = f", c = {self.couplings}" if self.couplings else ""
        return f"L = {self.L}, J = {self.J}, F = {self.F}, λ = {self.loops}{c}, M = {self.M}"


def contact_dof(hand: Hand, finger) -> int:
    return contact_names(load_contacts())[finger.contact.type].dof


def mobility(hand: Hand) -> Mobility:
    # Bodies: the palm, the links, and the object; the contact is the last joint of each
    # finger's limb. λ is the graph's cycle rank (it is connected: validate.py).
    joined = links(hand)
    L, J = len(bodies(hand, joined)), len(joined)
    F = sum(j.dof for j in hand.all_joints()) + sum(contact_dof(hand, f) for f in hand.fingers)
    loops = J - L + 1
    c = len(hand.couplings)
    return Mobility(L=L, J=J, F=F, loops=loops, M=max(F - T_SPATIAL * loops - c, 0), couplings=c)
