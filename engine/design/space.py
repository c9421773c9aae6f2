"""The space of hand architectures that `dexgroup design` searches, and its text form.

A finger is a serial chain over the joint vocabulary (R, P, H, C, U, S) ending in a contact of
the catalog. Its axis directions are the palm's (those the target names), or directions of its
own, each introduced once and then reused: `free` (generic), `perp z` (perpendicular to a palm
direction) or `toward k` (from the k-th joint's point through the contact point: the axis passes
through the contact). A contact's normal is the palm's or one of the finger's directions, its
line direction also a new one (the language makes it perpendicular to the normal). These are
the relations of the `.hand` language (parallel, perpendicular, `line(P, Q)`), and they tie
each finger to the palm only: whatever the finger does not state is generic, as in any `.hand`
file.

A finger's text names its own directions a, b, … in the order they first occur, so that it is
its canonical form: `R(z) R(a) point-with-friction; a perp z`. A design is a multiset of fingers
(finger order and names carry no meaning), written as its fingers' texts in sorted order joined
by ` / `: its canonical form. Designs travel to workers as these texts.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from functools import cached_property
from itertools import product as cartesian
from typing import Literal

from ..hand.catalog import contact_names, load_contacts
from ..hand.model import Contact, DirectionName, Finger, Hand, Joint, Line, Relation

JointKindName = Literal["revolute", "prismatic", "helical", "cylindrical", "universal", "spherical"]

PALM = ("x", "y", "z")
KINDS: dict[str, JointKindName] = {"R": "revolute", "P": "prismatic", "H": "helical", "C": "cylindrical",
                                   "U": "universal", "S": "spherical"}
SLOTS = {"R": 1, "P": 1, "H": 1, "C": 1, "U": 2, "S": 0}  # axis directions a joint takes
POINTED = frozenset("RHCUS")  # joints at a point (a prismatic joint has none)
CLASS_LETTERS = "abcdefgh"
POINT_LETTERS = "ABDEFGJK"  # the joints' points by position in the chain (C is the contact's)
DIRECTION_LETTERS = "uvwstqrm"  # a finger's own directions, by first occurrence


def contact_order() -> tuple[str, ...]:
    """The catalog's contact types in its order: the order of contact simplicity."""
    return tuple(load_contacts())


def contact_entry(name: str):
    return contact_names(load_contacts())[name]


@dataclass(frozen=True, order=True)
class FingerSpec:
    """One finger: joints (kind, direction tokens), its contact, and the definitions of its own
    directions a, b, … (`free`, `perp z`, `toward k`). Tokens are palm names or class letters."""

    joints: tuple[tuple[str, tuple[str, ...]], ...]
    contact: str
    normal: str | None = None
    along: str | None = None
    classes: tuple[str, ...] = ()

    @cached_property
    def text(self) -> str:
        parts = [f"{k}({','.join(d)})" for k, d in self.joints]
        opts = [f"{name}={v}" for name, v in (("normal", self.normal), ("along", self.along)) if v is not None]
        parts.append(self.contact + (f"({','.join(opts)})" if opts else ""))
        defs = ", ".join(f"{CLASS_LETTERS[i]} {d}" for i, d in enumerate(self.classes) if d != "free")
        return " ".join(parts) + (f"; {defs}" if defs else "")

    def __str__(self) -> str:
        return self.text

    @classmethod
    def parse(cls, text: str) -> FingerSpec:
        body, _, defs = text.partition(";")
        tokens = body.split()
        joints, contact = [], tokens[-1]
        for t in tokens[:-1]:
            kind, _, rest = t.partition("(")
            joints.append((kind, tuple(x for x in rest.rstrip(")").split(",") if x)))
        normal = along = None
        if "(" in contact:
            contact, _, rest = contact.partition("(")
            for opt in rest.rstrip(")").split(","):
                key, _, value = opt.partition("=")
                normal, along = (value, along) if key == "normal" else (normal, value)
        letters = {x for _, d in joints for x in d} | {normal, along}
        n = sum(1 for c in CLASS_LETTERS if c in letters)
        classes = ["free"] * n
        for d in filter(None, (x.strip() for x in defs.split(","))):
            letter, _, definition = d.partition(" ")
            classes[CLASS_LETTERS.index(letter)] = definition
        return cls(tuple(joints), contact, normal, along, tuple(classes))

    @cached_property
    def chain(self) -> FingerSpec:
        """The finger's chain alone (its joints and their directions), with a bare point contact."""
        used = {x for _, d in self.joints for x in d}
        n = sum(1 for c in CLASS_LETTERS[: len(self.classes)] if c in used)
        return FingerSpec(self.joints, "point-with-friction", classes=self.classes[:n])

    @property
    def joint_count(self) -> int:
        return len(self.joints)

    @property
    def contact_cost(self) -> int:
        return contact_order().index(self.contact)

    def point(self, j: int, i: int) -> str | None:
        """The name of the j-th joint's point (0-based) in the i-th finger of a hand."""
        return f"{POINT_LETTERS[j]}{i}" if self.joints[j][0] in POINTED else None

    @staticmethod
    def direction(token: str, i: int) -> str:
        """The name of a direction token in the i-th finger: a palm name, or u{i}, v{i} …"""
        return token if token in PALM else f"{DIRECTION_LETTERS[CLASS_LETTERS.index(token)]}{i}"

    def named(self, token: str, i: int) -> DirectionName:
        return DirectionName(name=self.direction(token, i))

    def contact_model(self, i: int) -> Contact:
        return Contact(name=f"C{i}", type=self.contact, normal=self.named(self.normal, i) if self.normal else None,
                       along=self.named(self.along, i) if self.along else None)

    def model(self, i: int) -> tuple[Finger, tuple[Relation, ...]]:
        """The finger as the i-th of a hand (names A{i}, u{i}, C{i} …) and its relations."""
        c = f"C{i}"
        joints = []
        for j, (kind, dirs) in enumerate(self.joints):
            pitch = f"h{i}{CLASS_LETTERS[j]}" if kind == "H" else None
            directions = tuple(self.named(d, i) for d in dirs)
            joints.append(Joint(kind=KINDS[kind], point=self.point(j, i), directions=directions, pitch=pitch))
        contact = self.contact_model(i)
        relations = []
        for k, definition in enumerate(self.classes):
            d = self.named(CLASS_LETTERS[k], i)
            word, _, arg = definition.partition(" ")
            if word == "perp":
                relations.append(Relation(kind="perpendicular", terms=(d, DirectionName(name=arg))))
            elif word == "toward":
                relations.append(Relation(kind="parallel", terms=(d, Line(p=f"{POINT_LETTERS[int(arg) - 1]}{i}", q=c))))
        return Finger(name=str(i), joints=tuple(joints), contact=contact), tuple(relations)


@dataclass(frozen=True)
class DesignSpec:
    """A hand architecture: its fingers in canonical (sorted) order."""

    fingers: tuple[FingerSpec, ...]

    @classmethod
    def of(cls, fingers) -> DesignSpec:
        return cls(tuple(sorted(fingers, key=lambda f: f.text)))

    @cached_property
    def text(self) -> str:
        return " / ".join(f.text for f in self.fingers)

    @classmethod
    def parse(cls, text: str) -> DesignSpec:
        return cls.of(FingerSpec.parse(t.strip()) for t in text.split(" / "))

    @cached_property
    def hash(self) -> str:
        """The canonical hash of the design's hand (`hands.canonical_hash`)."""
        from .hands import canonical_hash

        return canonical_hash(self.hand(name=""))

    @property
    def joints(self) -> int:
        return sum(f.joint_count for f in self.fingers)

    @property
    def contact_cost(self) -> int:
        return sum(f.contact_cost for f in self.fingers)

    def hand(self, name: str | None = None, actuate: tuple[str, ...] = ()) -> Hand:
        """The design as a hand model (fingers 1, 2, … in canonical order)."""
        from ..hand.model import Actuation, AxisRef

        fingers: list[Finger] = []
        relations: list[Relation] = []
        for i, f in enumerate(self.fingers, 1):
            finger, rel = f.model(i)
            fingers.append(finger)
            relations.extend(rel)
        # A prismatic joint has no point, and its axis is named by its direction alone: where
        # another axis has that name (two prismatic joints along z), an actuate line could not
        # tell them apart, so those joints get their place's point (A2, as a revolute joint would).
        names = Counter(a.name for f in fingers for a in f.axes())
        fingers = [f.model_copy({"joints": tuple(
            j.model_copy({"point": f"{POINT_LETTERS[k]}{i}"}) if j.point is None and any(
                names[a.name] > 1 for a in j.axes()) else j for k, j in enumerate(f.joints))})
            for i, f in enumerate(fingers, 1)]
        acts = (Actuation(name=None, axes=tuple(AxisRef(text=a) for a in actuate)),) if actuate else ()
        return Hand(name=f"design-{self.hash}" if name is None else name, fingers=tuple(fingers),
                    relations=tuple(relations), actuations=acts)


@dataclass(frozen=True)
class Vocabulary:
    """What fingers are made of: joint kinds, contact types, the palm directions to use."""

    kinds: tuple[str, ...] = tuple(KINDS)
    contacts: tuple[str, ...] | None = None  # None: the whole catalog
    palm: tuple[str, ...] = ("z",)
    max_joints: int = 2

    def fingers(self):
        """Every finger of the vocabulary, fewest joints first, in a fixed order."""
        for n in range(self.max_joints + 1):
            for kinds in cartesian(self.kinds, repeat=n):
                yield from self._chains(kinds, 0, (), ())

    def _chains(self, kinds, j, joints, classes):
        if j == len(kinds):
            yield from self._contacts(joints, classes)
            return
        kind = kinds[j]
        for dirs, cls in self._directions(SLOTS[kind], classes, j + 1 if kind in POINTED else None, ()):
            if kind == "U" and dirs[0] == dirs[1]:
                continue  # a universal joint's two axes are different directions
            yield from self._chains(kinds, j + 1, joints + ((kind, dirs),), cls)

    def _directions(self, n, classes, joint, taken):
        """Every choice of n direction tokens at one joint: palm names, the finger's directions
        so far, or a new one (free, perpendicular to a palm name, toward the contact)."""
        if n == 0:
            yield taken, classes
            return
        new = ["free", *(f"perp {p}" for p in self.palm)]
        if joint is not None and f"toward {joint}" not in classes:
            new.append(f"toward {joint}")
        options = [(p, classes) for p in self.palm]
        options += [(CLASS_LETTERS[k], classes) for k in range(len(classes))]
        options += [(CLASS_LETTERS[len(classes)], classes + (d,)) for d in new if len(classes) < len(CLASS_LETTERS)]
        for tok, cls in options:
            yield from self._directions(n - 1, cls, joint, taken + (tok,))

    def _contacts(self, joints, classes):
        for name in self.contacts or contact_order():
            needs = contact_entry(name).needs
            # A contact's normal is the palm's or one of the finger's own directions (a new,
            # generic one only where there is neither): a face turned anyhow adds designs by
            # the thousand that differ from these only in what they leave unconstrained.
            normals = self._slot(classes, new=not (self.palm or classes)) if "normal" in needs else [(None, classes)]
            for normal, cls in normals:
                alongs = [(None, cls)]
                if "along" in needs:
                    # A contact line lies in the contact plane: the palm's names across the
                    # normal, or a new direction, which the language makes perpendicular to it.
                    if normal is None:
                        alongs = self._slot(cls)
                    else:
                        alongs = [(p, cls) for p in self.palm if normal in PALM and p != normal]
                        alongs.append((CLASS_LETTERS[len(cls)], cls + ("free",)))
                for along, cls2 in alongs:
                    yield FingerSpec(joints, name, normal, along, cls2)

    def _slot(self, classes, new: bool = True):
        out = [(p, classes) for p in self.palm] + [(CLASS_LETTERS[k], classes) for k in range(len(classes))]
        if new and len(classes) < len(CLASS_LETTERS):
            out.append((CLASS_LETTERS[len(classes)], classes + ("free",)))
        return out
