"""Coupled joints as the file states them (`couple D1 = 1.0 * B1`): which axes a coupling ties.

The linear map a coupling makes from free parameters to joint angles, and what locking axes
does through it, is numeric: `dexgroup.certificate.coupling`.
"""

from __future__ import annotations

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


def hold(hand: Hand, combined) -> tuple[Hand, list[str]]:
    """The hand with each combined actuator (`(1 * C1 + 1 * C2)`, resolved names) held still:
    Σ cᵢ θᵢ = 0 is one more coupling. Written over the leaders (a follower by its own terms), it
    makes the last leader it names follow the others, and the couplings that led by that axis
    lead by the others instead, so no coupling is chained. A combination that the couplings
    already hold (all its terms cancel) holds nothing more. Also the axes it holds still outright
    (a combination of one axis, or a follower whose leaders all are), for `actuate`."""
    from .model import AxisRef, Coupling

    couplings = {c.axis.text: {ref.text: r for r, ref in c.terms} for c in hand.couplings}
    for comb in combined:
        row: dict[str, float] = {}
        for c, ref in comb.terms:
            for leader, r in (couplings.get(ref.text) or {ref.text: 1.0}).items():
                row[leader] = row.get(leader, 0.0) + c * r
        row = {k: v for k, v in row.items() if abs(v) > 1e-12}
        if not row:
            continue
        follower = list(row)[-1]
        own = {k: -v / row[follower] for k, v in row.items() if k != follower}
        for terms in couplings.values():  # who led by the new follower now leads by its leaders
            if follower in terms:
                r = terms.pop(follower)
                for k, v in own.items():
                    terms[k] = terms.get(k, 0.0) + r * v
        couplings[follower] = own
    made = tuple(Coupling(axis=AxisRef(text=f), terms=tuple((r, AxisRef(text=k)) for k, r in terms.items()
                                                             if abs(r) > 1e-12))
                 for f, terms in couplings.items())
    return hand.model_copy(update={"couplings": tuple(c for c in made if c.terms)}), [c.axis.text for c in made
                                                                                       if not c.terms]
