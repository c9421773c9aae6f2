"""Immutable models of a hand, as the `.hand` file states it.

Each model carries the `Span` of the source text it came from, so that every
later error (a contradiction found by the geometry knowledge base, an axis an
actuation names but no joint has) can point at the line the user wrote.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Literal

from ..errors import NOWHERE, Span
from .catalog import joint_kinds


@dataclass(frozen=True)
class Frozen:
    """The base of the immutable models: frozen dataclasses, built by keywords, compared and
    hashed by value.

    Plain dataclasses rather than a validating library: every model is built by dexgroup's own
    parser and checks from text already checked, and building the classes of such a library
    cost a tenth of a second of every command's start-up. `model_dump` and `model_copy` are
    kept for callers of the Python API."""

    def model_dump(self) -> dict:
        """The fields as plain data, models as dicts (recursively), tuples kept."""
        return dataclasses.asdict(self)

    def model_copy(self, update: dict | None = None):
        """A copy with the fields of `update` replaced."""
        return dataclasses.replace(self, **(update or {}))


@dataclass(frozen=True, kw_only=True)
class DirectionName(Frozen):
    """A named unit direction: `u1`, or one of the palm's `x`, `y`, `z`."""

    kind: Literal["name"] = "name"
    name: str
    span: Span = NOWHERE

    def __str__(self) -> str:
        return self.name

    @property
    def key(self) -> tuple:
        return ("name", self.name)


@dataclass(frozen=True, kw_only=True)
class Line(Frozen):
    """`line(P, Q)`: the direction from point P to point Q."""

    kind: Literal["line"] = "line"
    p: str
    q: str
    span: Span = NOWHERE

    def __str__(self) -> str:
        return f"line({self.p}, {self.q})"

    @property
    def key(self) -> tuple:
        # As a direction of a line, line(P, Q) and line(Q, P) are one.
        return ("line",) + tuple(sorted((self.p, self.q)))


Direction = DirectionName | Line


@dataclass(frozen=True, kw_only=True)
class Axis(Frozen):
    """One actuable degree of freedom of a joint: a rotation, translation or screw.

    `name` is how an `actuate` line refers to it, e.g. `A1:u1`; `motion` is the
    one-parameter subgroup it generates: R (rotation), T (translation) or H (screw).
    """

    name: str
    motion: Literal["R", "T", "H"]
    point: str | None
    direction: Direction
    pitch: float | str | None = None


@dataclass(frozen=True, kw_only=True)
class Joint(Frozen):
    """A joint of a finger's chain, palm to fingertip: its kind, point and directions."""

    kind: Literal["revolute", "prismatic", "helical", "cylindrical", "universal", "spherical"]
    point: str | None
    directions: tuple[DirectionName, ...] = ()  # the language names a joint's directions
    pitch: float | str | None = None
    span: Span = NOWHERE
    point_span: Span = NOWHERE  # the point's name; the joint's span when it has none
    # The bodies it joins, where the file names them: `from B to B'` (a joint of the hand, not of
    # a finger) or `to B'` (a finger's joint that leads to a named body); None: the finger's chain.
    source: str | None = None
    target: str | None = None
    source_span: Span = NOWHERE
    target_span: Span = NOWHERE

    @property
    def label(self) -> str:
        return self.point if self.point is not None else f"{self.kind} along {self.directions[0]}"

    @property
    def dof(self) -> int:
        return joint_kinds()[self.kind].dof

    def axes(self) -> tuple[Axis, ...]:
        """The joint's actuable axes, named as the joint catalog says (`P:u`, …)."""
        out = []
        for spec in joint_kinds()[self.kind].axes:
            d = self.directions[0 if spec.direction == "u" else 1]
            names = dict(zip("uv", map(str, self.directions)))
            name = spec.name.format(**names)
            if self.point is not None:
                name = f"{self.point}:{name}"
            out.append(Axis(name=name, motion=spec.motion, point=self.point, direction=d, pitch=self.pitch))
        return tuple(out)


@dataclass(frozen=True, kw_only=True)
class Contact(Frozen):
    """`contact C TYPE [normal n] [along w]`: the fingertip touches the object at C."""

    name: str
    type: str
    normal: DirectionName | None = None
    along: DirectionName | None = None
    span: Span = NOWHERE
    name_span: Span = NOWHERE
    type_span: Span = NOWHERE


@dataclass(frozen=True, kw_only=True)
class Body(Frozen):
    """`body B`: a link with a name, which joints of several fingers, or of a loop, join."""

    name: str
    span: Span = NOWHERE


@dataclass(frozen=True, kw_only=True)
class Finger(Frozen):
    """A finger: its joints, from its base (the palm, or `finger F from B`) to the fingertip, and
    the contact that ends it."""

    name: str
    joints: tuple[Joint, ...]
    contact: Contact
    span: Span = NOWHERE
    name_span: Span = NOWHERE
    base: str = "palm"
    base_span: Span = NOWHERE

    def axes(self) -> tuple[Axis, ...]:
        return tuple(a for j in self.joints for a in j.axes())

    def __repr__(self) -> str:
        chain = ", ".join([*(f"{j.kind} {j.label}" for j in self.joints), f"contact {self.contact.name} {self.contact.type}"])
        return f"<Finger {self.name}: {chain}>"

    __str__ = __repr__


@dataclass(frozen=True, kw_only=True)
class Relation(Frozen):
    """`parallel a b …` or `perpendicular a b`: an architectural relation between directions."""

    kind: Literal["parallel", "perpendicular"]
    terms: tuple[Direction, ...]
    span: Span = NOWHERE

    def __str__(self) -> str:
        return " ".join([self.kind, *map(str, self.terms)])


@dataclass(frozen=True, kw_only=True)
class AxisRef(Frozen):
    """An axis as an `actuate` or `couple` line names it (`A1:u1`), resolved by validate.py."""

    text: str
    span: Span = NOWHERE


@dataclass(frozen=True, kw_only=True)
class Combined(Frozen):
    """`(1 * C1 + 1 * C2)` in an `actuate` line: one actuator driving a linear combination of
    axes (a tendon over several joints). Held still, it holds Σ cᵢ θᵢ, one condition."""

    terms: tuple[tuple[float, AxisRef], ...]
    span: Span = NOWHERE

    @property
    def text(self) -> str:
        rhs = " ".join(f"{'-' if r < 0 else '+'} {abs(r):g} * {a.text}" for r, a in self.terms)
        return "(" + (rhs[2:] if rhs.startswith("+") else "-" + rhs[1:]) + ")"


@dataclass(frozen=True, kw_only=True)
class Actuation(Frozen):
    """An actuation scheme: the axes whose motion the actuators control (an actuator on one axis,
    or `Combined` on several)."""

    name: str | None
    axes: tuple[AxisRef | Combined, ...]
    span: Span = NOWHERE

    @property
    def single(self) -> tuple[AxisRef, ...]:
        """The actuators on one axis each."""
        return tuple(a for a in self.axes if isinstance(a, AxisRef))

    @property
    def combined(self) -> tuple[Combined, ...]:
        return tuple(a for a in self.axes if isinstance(a, Combined))


@dataclass(frozen=True, kw_only=True)
class Coupling(Frozen):
    """`couple D1 = 1.0 * B1`: the follower axis moves as a linear combination of its leaders'
    motions (θ_D1 = 1.0 θ_B1), as a URDF mimic joint or an MJCF joint equality does."""

    axis: AxisRef
    terms: tuple[tuple[float, AxisRef], ...]
    span: Span = NOWHERE

    def __str__(self) -> str:
        rhs = " ".join(f"{'-' if r < 0 else '+'} {abs(r):g} * {a.text}" for r, a in self.terms)
        return f"couple {self.axis.text} = {rhs[2:] if rhs.startswith('+') else '-' + rhs[1:]}"


@dataclass(frozen=True, kw_only=True)
class Coordinates(Frozen):
    """A model's own geometry at one posture, at which the certificate is evaluated besides its
    generic witnesses: coordinates of the hand's points and directions in the palm's frame
    (metres), and the joint values of that posture (radians, metres; a ball joint's rotation vector)."""

    points: tuple[tuple[str, tuple[float, float, float]], ...]
    directions: tuple[tuple[str, tuple[float, float, float]], ...]
    posture: tuple[tuple[str, float | tuple[float, ...]], ...] = ()
    how: str = ""  # reference, random:SEED, keyframe:NAME, or the JOINT=VALUE list given
    source: str = ""  # the model file it was taken from
    span: Span = NOWHERE


@dataclass(frozen=True, kw_only=True)
class Hand(Frozen):
    """A hand as its `.hand` file states it: fingers, relations, actuation schemes, couplings,
    and, beyond serial fingers from the palm, named bodies and the joints between them."""

    name: str
    fingers: tuple[Finger, ...]
    relations: tuple[Relation, ...] = ()
    actuations: tuple[Actuation, ...] = ()
    couplings: tuple[Coupling, ...] = ()  # follower and leaders by their axis names (resolved)
    coordinates: Coordinates | None = None  # a model's own geometry, where the hand came from one
    path: str = "<string>"
    span: Span = NOWHERE
    bodies: tuple[Body, ...] = ()  # `body` lines: the named links
    joints: tuple[Joint, ...] = ()  # joints `from B to B'`, of the hand rather than of one finger

    def __hash__(self) -> int:
        # A hand keys many caches (witness, context, schemes); hashing its whole
        # tree of frozen models each time costs more than the look-ups themselves.
        # Kept beside the fields (a copy with other fields is a new object, without it).
        h = self.__dict__.get("_hash")
        if h is None:
            h = self.__dict__["_hash"] = hash((self.name, self.fingers, self.relations, self.actuations,
                                               self.couplings, self.coordinates, self.path, self.span, self.bodies, self.joints))
        return h

    def __getstate__(self) -> dict:
        # Not what is kept beside the fields (`_hash`, `_geometry`): a string's hash differs from
        # one process to the next, and the knowledge base is made again from the fields.
        return {k: v for k, v in self.__dict__.items() if not k.startswith("_")}

    def axes(self) -> tuple[Axis, ...]:
        return tuple(a for j in self.all_joints() for a in j.axes())

    def all_joints(self) -> tuple[Joint, ...]:
        """Every joint: the fingers', finger by finger, then the hand's own (`from B to B'`)."""
        return tuple(j for f in self.fingers for j in f.joints) + self.joints

    @property
    def serial(self) -> bool:
        """Is every finger a serial chain from the palm, as the paper's hands are (no named body)?"""
        return not self.bodies and not self.joints

    def __repr__(self) -> str:  # short: the fields of a hand run to thousands of characters
        n, k = len(self.fingers), len(self.axes())
        return f'<Hand "{self.name}": {n} finger{"s" * (n != 1)}, {k} ax{"es" if k != 1 else "is"}, from {self.path}>'

    __str__ = __repr__

    def finger(self, name: str) -> Finger:
        for f in self.fingers:
            if f.name == name:
                return f
        raise KeyError(name)


# -- what the parser hands to validate.py -------------------------------------------


@dataclass
class RawFinger:
    """A finger as written, before validate.py checks it has exactly one contact."""

    name: str
    items: list
    name_span: Span
    span: Span
    base: str = "palm"
    base_span: Span = NOWHERE


@dataclass
class RawBodies:
    """A `body` line as written: the names and where each stands."""

    names: list[tuple[str, Span]]
    span: Span


@dataclass
class RawCoordinates:
    """A `coordinates` block as written: the posture, the model, each name's vector with where
    it stands, and the posture's joint values."""

    how: str
    source: str
    vectors: list[tuple[str, tuple[float, float, float], Span]]
    joints: list[tuple[str, float]]
    span: Span


@dataclass
class RawHand:
    """A hand as written: its statements in order, before validate.py checks them."""

    name: str
    statements: list
    span: Span
