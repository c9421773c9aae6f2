"""The hand at a configuration Θ of its closed chain (Θ = 0: the grasp): where its joints' points
and directions, and its contacts, are carried by the links before them; the object's twists
there; and the configuration with some axes at given values, the rest of the chain following."""

from __future__ import annotations

import numpy as np

from ..algebra.terms import Dir, LineDir
from ..certificate import lie
from ..certificate.certify import closed_chain, link_rows
from ..certificate.chains import chain
from ..derivation.hand_terms import contact_term, joint_term, part_term
from ..errors import DexgroupError
from ..hand.bodies import links
from ..hand.model import AxisRef, Hand, Joint
from ..language.validate import no_axis, resolve_axis


class Pose:
    """The hand's geometry at a configuration Θ of its closed chain (Θ = 0: the grasp).

    Offers what `numeric.generators` reads, so the derivation's terms can be
    evaluated where the hand now is: joint points and directions carried by the
    links before them, contact points and frames by the fingertips."""

    def __init__(self, hand: Hand, w, Theta: np.ndarray | None = None):
        self.hand, self.w = hand, w
        self.cc = closed_chain(hand, w)
        self.Theta = np.zeros(self.cc.n) if Theta is None else Theta  # ψ, with coupled joints
        self.points: dict[str, np.ndarray] = {}
        self.directions: dict[str, np.ndarray] = {}
        self.joints = []  # per finger: (finger, [(joint, the directions of its generators here)])
        self.tangents, self.normals = {}, {}
        self.pitches = getattr(w, "pitches", {})
        for f, theta, g in self._fingers(hand, w):
            k, joints = 0, []
            for j in f.joints:
                C = chain(joint_term(j), w)
                if j.point is not None:
                    self.points.setdefault(j.point, _apply(g, w.point(j.point)))
                axes = []
                names = [str(d) for d in j.directions]
                for i, xi in enumerate(C):
                    name = names[min(i, len(names) - 1)] if names else None
                    direction = g[:3, :3] @ _twist_direction(xi)  # the axis, carried by the links before it
                    if name is not None and name not in ("x", "y", "z"):
                        self.directions.setdefault(name, direction)
                    axes.append(direction)
                    g = g @ lie.exp(xi, theta[k])
                    k += 1
                joints.append((j, axes))
            c = f.contact
            self.points.setdefault(c.name, _apply(g, w.point(c.name)))
            R = g[:3, :3]
            self.normals[c.name] = R @ w.normals[c.name]
            t1, t2 = w.tangents[c.name]
            self.tangents[c.name] = (R @ t1, R @ t2)
            for d in (c.normal, c.along):
                if d is not None and d.name not in ("x", "y", "z"):
                    self.directions.setdefault(d.name, R @ w.direction(Dir(d.name)))
            self.joints.append((f, joints))
        # a graph's own joints (`from B to B'`), each at its point as the body it comes from carries it
        self.hand_joints = [(j, self._axes(j, self.at[j.source or "palm"], w)) for j in hand.joints]

    def _axes(self, j, g: np.ndarray, w) -> list[np.ndarray]:
        if j.point is not None:
            self.points.setdefault(j.point, _apply(g, w.point(j.point)))
        return [g[:3, :3] @ _twist_direction(xi) for xi in chain(joint_term(j), w)]

    def _fingers(self, hand: Hand, w):
        """Each finger with its joints' angles and the pose of the body it starts from: the palm,
        or, in a graph of bodies, the body the links before it carry (`link_rows`)."""
        self.at = {"palm": np.eye(4)}  # the pose of each body (of a graph's; the palm's alone for fingers)
        if hand.serial:
            yield from ((f, theta, np.eye(4)) for f, theta in zip(hand.fingers, self.cc.split(self.Theta)))
            return
        rows = self.cc.params @ self.Theta if self.cc.params is not None else self.Theta
        angles = []
        for first, n, forward in link_rows(hand, w):
            a = rows[first : first + n]
            angles.append(a if forward else a[::-1])
        ls = links(hand)
        at = self.at
        for _ in ls:  # each body's pose, from the palm out along the links (a tree of them)
            for x, a in zip(ls, angles):
                if x.source in at and x.target not in at:
                    at[x.target] = at[x.source] @ lie.product(chain(part_term(x.part, finite=True), w), a)
                elif x.target in at and x.source not in at:
                    at[x.source] = at[x.target] @ lie.inverse(lie.product(chain(part_term(x.part, finite=True), w), a))
        of = {id(x.part): a for x, a in zip(ls, angles)}
        for f in hand.fingers:
            yield f, np.concatenate([of[id(j)] for j in f.joints] + [of[id(f.contact)]]), at[f.base]

    def point(self, p) -> np.ndarray:
        name = getattr(p, "name", p)
        return self.points[name] if name in self.points else self.w.point(name)

    def direction(self, d) -> np.ndarray:
        if isinstance(d, LineDir):
            v = self.point(d.q) - self.point(d.p)
            return v / np.linalg.norm(v)
        if isinstance(d, Dir) and d.name in self.directions:
            return self.directions[d.name]
        return self.w.direction(d)


def _apply(g: np.ndarray, p: np.ndarray) -> np.ndarray:
    return g[:3, :3] @ p + g[:3, 3]


def _twist_direction(xi: np.ndarray) -> np.ndarray:
    w = xi[:3]
    return w / np.linalg.norm(w) if np.linalg.norm(w) > 1e-12 else xi[3:] / np.linalg.norm(xi[3:])


def axis_index(hand: Hand, w) -> dict[str, int]:
    """Where each named axis's parameter sits in the closed chain's Θ (fingers in order,
    each joint's generators in its axes' order, then the contact's)."""
    index, k = {}, 0
    if not hand.serial:  # a graph of bodies: where each joint's rows first stand in its walks
        for x, (first, n, forward) in zip(links(hand), link_rows(hand, w)):
            for i, a in enumerate(x.part.axes() if isinstance(x.part, Joint) else ()):
                index[a.name] = first + i if forward else first + n - 1 - i
        return index
    for f in hand.fingers:
        for j in f.joints:
            for i, a in enumerate(j.axes()):
                index[a.name] = k + i
            k += chain(joint_term(j), w).shape[0]
        k += chain(contact_term(f.contact), w).shape[0]
    return index


def _axis_rows(hand: Hand, w, cc) -> tuple[dict[str, int], np.ndarray]:
    """(where each axis sits among the chains' generator rows, the map P with angles = P ψ)."""
    index = axis_index(hand, w)
    return index, (cc.params if cc.params is not None else np.eye(sum(cc.sizes)))


def object_twists(hand: Hand, w, Theta: np.ndarray, locked=frozenset()) -> np.ndarray:
    """A basis of the object's twists at configuration Θ with the `locked` axes held: the
    first finger's twists over the velocities that keep the chain closed and the locked
    axes still (coupled joints move together through the chain's parameter map)."""
    cc = closed_chain(hand, w)
    index, P = _axis_rows(hand, w, cc)
    A = np.vstack([cc.constraint_matrix(Theta), *(P[index[a]][None, :] for a in locked)])
    N = lie.null_space(A) if A.shape[0] else np.eye(cc.n)
    J1 = cc.jacobians(Theta)[0] @ P[: cc.offsets[1]]
    return lie.span(J1 @ N) if N.size else np.zeros((6, 0))


def configuration(hand: Hand, w, at: dict[str, float]) -> np.ndarray:
    """Θ with the named axes at the given values (radians, or lengths for slides) and
    the rest of the closed chain following, as near the grasp as the closure allows
    (least-norm Gauss–Newton). A value the chain cannot reach is an error."""
    cc = closed_chain(hand, w)
    index, P = _axis_rows(hand, w, cc)
    rows, values = [], []
    for name, value in at.items():
        axis, candidates = resolve_axis(hand, AxisRef(text=name))
        if axis is None:
            raise DexgroupError((no_axis(hand, name) if not candidates else f"no joint axis is called '{name}'" +
                                f"; '{name}' carries {len(candidates)} axes: {', '.join(c.name for c in candidates)}"),
                                path="<at>", label="unknown-axis")
        rows.append(P[index[axis.name]])
        values.append(value)
    R, v = np.array(rows), np.array(values)
    Theta = np.zeros(cc.n)
    with np.errstate(all="ignore"):  # a value far beyond any motion near the grasp overflows: said below
        for _ in range(100):  # closure and the given values together, least-norm steps from the grasp
            r = np.concatenate([cc.residual(Theta), R @ Theta - v])
            if np.linalg.norm(r) < 1e-12:
                return Theta
            if not np.all(np.isfinite(r)):
                break
            try:
                Theta = Theta - np.linalg.lstsq(np.vstack([cc.constraint_matrix(Theta), R]), r, rcond=None)[0]
            except np.linalg.LinAlgError:
                break
        if np.linalg.norm(np.concatenate([cc.residual(Theta), R @ Theta - v])) < 1e-9:
            return Theta
    raise DexgroupError("the hand cannot close its chain with " + ", ".join(f"{k}={v:g}" for k, v in at.items())
                        + " near the grasp: the other joints cannot follow", path="<at>", label="unreachable")
