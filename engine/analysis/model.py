"""The certificate at a model's own geometry in its posture (`Hand.coordinates`), beside the
generic witnesses: the object's dimension there, to first order and nearby, the local verdict,
whether the model there behaves as its architecture does generically, and the object's twists
there as screws in the model's coordinates (the palm's frame, metres).

The derivation is the architecture's; this says what the model itself does at that posture: a
real hand at its reference posture (straight fingers) is often a singular grasp of its generic
architecture.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..certificate.certify import Certificate, SeedReport, certify_seed, closed_chain
from ..certificate.witness import model_witness
from ..hand.model import Coordinates, Hand
from ..naming.picture import Screw, first_order_picture


@dataclass
class AtModel:
    """The certificate at the model's geometry, with `locked` axes held (none: the object's free
    twists; an `actuate` line's: what its actuators leave uncontrolled)."""

    coordinates: Coordinates
    report: SeedReport
    generic: bool  # the same dimensions and verdict as at the generic witnesses
    screws: list[Screw]  # a basis of the object's twists at the grasp there
    locked: frozenset[str] = frozenset()

    @property
    def verdict(self) -> str | None:
        return self.report.local.verdict if self.report.local is not None else None

    def to_json(self) -> dict:
        r = self.report
        return {"posture": {"how": self.coordinates.how, "values": dict(self.coordinates.posture)},
                "source": self.coordinates.source, "frame": "palm, metres",
                "tangent_dim": r.tangent_dim, "finite_dim": r.finite_dim, "verdict": self.verdict,
                "sampled": r.sampled, "generic": self.generic, "screws": [screw_json(s) for s in self.screws]}

    def lines(self, what: str = "free") -> list[str]:
        """The text's lines: the posture, the dimensions and verdict, then each screw."""
        r, c = self.report, self.coordinates
        joints = f" of {len(c.posture)} joint{'s' * (len(c.posture) != 1)}" if c.posture else ""
        head = (f"at the model's own geometry ({c.how} posture{joints}; palm frame, metres):"
                f" object dim {r.finite_dim} (tangent space {r.tangent_dim}), {self.verdict}"
                + ("" if not r.sampled else ", by the survey nearby")
                + ("; as the architecture generically" if self.generic else
                   "; NOT as the architecture generically: a special posture of this model"))
        return [head] + [f"  {what}: {screw_text(s)}" for s in self.screws]


def screw_text(s: Screw) -> str:
    """A screw in the model's coordinates (the witness is the model's geometry), named where
    its axis is a named line."""
    return s.describe().replace(" at the witness", "")


def screw_json(s: Screw) -> dict:
    def nm(x):  # to the nanometre: the last bits of a solve are not the model's
        return None if x is None else round(float(x), 9) + 0.0

    return {"pitch": nm(s.pitch), "point": None if s.point is None else [nm(x) for x in s.point],
            "direction": [nm(x) for x in s.direction], "named": s.name if s.name and " at the witness" not in s.name else None,
            "text": screw_text(s)}


def _key(r: SeedReport) -> tuple:
    return r.tangent_dim, r.finite_dim, r.local.key() if r.local is not None else None


def at_model(hand: Hand, locked: frozenset[str], generic: Certificate | None) -> AtModel | None:
    """The certificate at the hand's own coordinates with `locked` held, or None without them.
    `generic` is the certificate at the random witnesses, to compare with."""
    w = model_witness(hand)
    if w is None or hand.coordinates is None:
        return None
    report = certify_seed(hand, 0, locked, witness=w)
    same = generic is not None and all(_key(report) == _key(s) for s in generic.seeds)
    cc = closed_chain(hand, w, locked)
    T = cc.object_tangent(np.zeros(cc.n))
    return AtModel(hand.coordinates, report, same, first_order_picture(T, hand, w) if T.shape[1] else [], locked)
