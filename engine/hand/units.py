"""The hand's independent parts for step 5 at scale: what an actuator's locking reaches.

Between the palm and the object a hand is parts in parallel: take the palm and the object out
of its graph and each connected piece that is left (a serial finger; fingers sharing a spread
joint; a finger with the loop of a four-bar linkage) joins the palm to the object by itself. The
object's set is the intersection of the pieces' sets, and what locking a piece's axes does to
its set depends on that piece alone. A coupling ties the pieces its axes lie in into one unit,
and so does an `actuate` line's combined actuator (one motor over joints of several fingers:
held, it is one more coupling), so that a unit's set, coupled as it is, depends on its own
locked axes alone. For the paper's
hands (serial fingers, couplings within a finger) the units are the fingers.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from .bodies import OBJECT, PALM, Link, links
from .model import Contact, Finger, Hand, Joint


@dataclass(frozen=True)
class Unit:
    """One unit: the hand of its own fingers and joints (`hand`, with the couplings among its
    axes), the axes an actuator can drive there, and its pieces, each a serial finger from the
    palm (its constraint is the engine's serial reduction) or a hand of its own (the graph's)."""

    name: str  # its fingers' names, joined: "1", "1+2"
    hand: Hand
    axes: tuple[str, ...]
    pieces: tuple[Finger | Hand, ...]

    @property
    def finger(self) -> Finger | None:
        """The unit's one serial finger from the palm, where it is one (the paper's case)."""
        (p, *more) = self.pieces
        return p if isinstance(p, Finger) and not more else None


@lru_cache(maxsize=64)
def units(hand: Hand) -> tuple[Unit, ...]:
    """The hand's units, in the order of their first fingers."""
    ls = links(hand)
    root = list(range(len(ls)))  # union-find over the links

    def find(i: int) -> int:
        while root[i] != i:
            root[i] = root[root[i]]
            i = root[i]
        return i

    def join(i: int, j: int) -> None:
        root[find(i)] = find(j)

    at: dict[str, int] = {}  # a body other than the palm and the object: a link that touches it
    for i, x in enumerate(ls):
        for b in (x.source, x.target):
            if b not in (PALM, OBJECT):
                join(i, at.setdefault(b, i))
    piece_of = {i: find(i) for i in range(len(ls))}
    owner = {a.name: i for i, x in enumerate(ls) if not isinstance(x.part, Contact) for a in x.part.axes()}
    for c in hand.couplings:  # a coupling makes one unit of the pieces it ties
        for _, ref in c.terms:
            join(owner[c.axis.text], owner[ref.text])
    for act in hand.actuations:  # and so does a combined actuator (a tendon): held, it is a coupling
        for comb in act.combined:
            for _, ref in comb.terms[1:]:
                join(owner[comb.terms[0][1].text], owner[ref.text])
    groups: dict[int, list[int]] = {}
    for i in range(len(ls)):
        groups.setdefault(find(i), []).append(i)
    followers = {c.axis.text for c in hand.couplings}
    out = []
    for members in groups.values():
        fingers, joints = _split([ls[i] for i in members])
        by_piece: dict[int, list[Link]] = {}
        for i in members:
            by_piece.setdefault(piece_of[i], []).append(ls[i])
        pieces: list[Finger | Hand] = []
        for part in by_piece.values():
            fs, js = _split(part)
            if not js and len(fs) == 1 and fs[0].base == PALM and all(j.target is None for j in fs[0].joints):
                pieces.append(fs[0])  # the paper's finger: the engine's serial reduction reads it
            else:
                pieces.append(_sub_hand(hand, fs, js))
        sub = _sub_hand(hand, fingers, joints)
        axes = tuple(a.name for a in sub.axes() if a.name not in followers)
        out.append(Unit("+".join(f.name for f in fingers), sub, axes, tuple(pieces)))
    return tuple(out)


def _split(ls: list[Link]) -> tuple[tuple[Finger, ...], tuple[Joint, ...]]:
    """The fingers these links belong to, and the hand's own joints among them."""
    fingers = tuple(dict.fromkeys(x.finger for x in ls if x.finger is not None))
    return fingers, tuple(x.part for x in ls if x.finger is None and isinstance(x.part, Joint))


def _sub_hand(hand: Hand, fingers: tuple[Finger, ...], joints: tuple[Joint, ...]) -> Hand:
    """The hand of these fingers and joints alone: the bodies they name, the couplings among
    their axes."""
    axes = {a.name for f in fingers for a in f.axes()} | {a.name for j in joints for a in j.axes()}
    named = {f.base for f in fingers} | {j.target for f in fingers for j in f.joints} \
        | {b for j in joints for b in (j.source, j.target)}
    return hand.model_copy({"fingers": fingers, "joints": joints, "actuations": (),
                            "bodies": tuple(b for b in hand.bodies if b.name in named),
                            "couplings": tuple(c for c in hand.couplings if c.axis.text in axes)})
