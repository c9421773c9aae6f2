"""The kinematic tree that a URDF or MJCF file is read into (engine/models/files.py reads it):
bodies joined by joints, each body with its pose relative to its parent at the reference
configuration and the joints that move it there (in the body's frame); the couplings,
closures and actuators the file declares; and the located error for what is wrong with it."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import DexgroupError, Span


@dataclass
class JointSpec:
    name: str
    kind: str  # revolute, prismatic, ball, fixed, floating, planar
    axis: np.ndarray  # unit, in the child body's frame
    anchor: np.ndarray  # a point of the axis, in the child body's frame
    lower: float | None = None
    upper: float | None = None
    line: int = 0
    ref: float = 0.0  # the value at which the body sits at its `origin` (MJCF's qpos0)


@dataclass
class Body:
    name: str
    parent: str | None
    origin: np.ndarray  # 4×4: parent frame → this body's frame at the reference configuration
    joints: list[JointSpec] = field(default_factory=list)  # applied in order after `origin`
    # candidate contact points in the body's frame, best first: (name, point, kind, R), kind one of
    # "site", "geom", "mesh geom" (a mesh whose file is not read: where its frame is), R the
    # candidate's frame (3×3, its axes in the body's frame: a contact normal is its z axis)
    sites: list[tuple[str, np.ndarray, str, np.ndarray]] = field(default_factory=list)
    unoriented: set[str] = field(default_factory=set)  # the geoms among them whose frame is not their surface's (spheres, meshes)
    line: int = 0
    inertial: np.ndarray | None = None  # the centre of mass, where the file gives it


@dataclass
class CouplingSpec:
    follower: str  # joint names
    terms: list[tuple[float, str]]
    source: str  # "mimic", "joint equality", "tendon T"
    line: int = 0
    offset: float = 0.0  # θ_f − ref_f = offset + Σ r (θ_l − ref_l): a mimic's offset, a joint equality's polycoef[0]


@dataclass
class ActuatorSpec:
    """An actuator of the model: on one joint, or pulling a tendon over several (Σ cᵢ qᵢ)."""

    name: str
    kind: str  # "joint" or "tendon"
    target: str  # the joint's or the tendon's name
    terms: list[tuple[float, str]]  # (coefficient, joint)
    source: str  # what declares it: "motor", "position", "actuator plugin mujoco.pid", "transmission"
    line: int = 0


@dataclass
class ClosureSpec:
    """An equality that closes a loop: a `connect` (a ball joint: body1's point `anchor1`, in its
    frame, is body2's `anchor2`) or a `weld` (body2's pose in body1's frame stays `relpose`)."""

    name: str
    kind: str  # "connect" or "weld"
    body1: str
    body2: str
    anchor1: np.ndarray
    anchor2: np.ndarray
    relpose: np.ndarray | None = None  # 4×4, a weld's: None, as it is at the reference configuration
    line: int = 0


@dataclass
class Tree:
    path: str
    format: str  # "URDF" or "MJCF"
    name: str
    text: str
    bodies: dict[str, Body]
    couplings: list[CouplingSpec] = field(default_factory=list)
    loops: list[tuple[str, int]] = field(default_factory=list)  # unsupported closures: (what, line)
    notes: list[str] = field(default_factory=list)  # reported, not modelled (e.g. stripped plugins)
    actuators: list[ActuatorSpec] = field(default_factory=list)
    keyframes: dict[str, dict[str, float]] = field(default_factory=dict)  # MJCF <key>: name -> joint values
    closures: list[ClosureSpec] = field(default_factory=list)  # the loops that equalities close

    @property
    def root(self) -> str:
        return next(b.name for b in self.bodies.values() if b.parent is None)

    def children(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {n: [] for n in self.bodies}
        for b in self.bodies.values():
            if b.parent is not None:
                out[b.parent].append(b.name)
        return out


def fail(message: str, path: str, text: str | None = None, line: int = 0, column: int = 1, label: str = "bad-model",
         length: int = 1) -> DexgroupError:
    span = Span(line=line, column=column, end_line=line, end_column=column + max(length, 1))
    return DexgroupError(message, path=path, span=span if line else Span(line=0, column=0, end_line=0, end_column=0),
                         text=text if line else None, label=label)


