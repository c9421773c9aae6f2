"""A 3-D picture of a hand at its grasp, and of what the object can do there.

The picture is data first: `drawing(hand)` returns a `Drawing`, a list of named
elements with the 3-D coordinates of everything it draws (the palm frame, each
finger's links and joint axes, the contact points and normals, the object's free
motions as screw axes, and with `actuate` what the actuators leave
uncontrolled). Tests read the coordinates; `Drawing.figure()` renders them with
matplotlib, headless.

The geometry is the hand's witness (seed 0, the certificate's first): random
numbers that satisfy the relations and nothing more, so the picture is one
generic instance of the hand, not its real dimensions. A model imported with
real geometry passes it as `geometry=`: anything with the witness's reading
interface (`point(name)`, `direction(Dir)`, `normals`, `tangents`, `pitches`).

The free motions come from the derivation's result, factor by factor: `R(P, u)`
is the line through P along u, `T(u)` an arrow, `H(P, u, h)` a line with its
pitch, `G(u)` two translations normal to u and a rotation about a parallel to u
(drawn through the object's centre, as any parallel will do). Where no rule
reduces the set, the picture shows a basis of the object's twists at the grasp
from the numeric certificate instead, and says so. Every drawn motion is checked
against the certificate's twist space at the drawn configuration (`checked`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..algebra.terms import Sub, Term, factors, has_meet
from ..analysis.pipeline import analyze
from ..certificate import lie
from ..certificate.chains import generators
from ..certificate.witness import make_witness
from ..derivation.hand_terms import joint_term
from ..derivation.steps import Status
from ..hand.bodies import links
from ..hand.model import Hand, Joint
from . import figure as backend
from .pose import Pose, configuration, object_twists


@dataclass(frozen=True)
class Element:
    """One drawn thing: its kind, the `.hand` name it is labelled with, its points."""

    kind: str  # frame, palm, link, joint, contact, normal, object, motion
    name: str
    points: tuple[tuple[float, float, float], ...]
    label: str = ""  # the text drawn next to it ("" for none)
    motion: str = ""  # rotation, translation, helical, spherical, planar, all (motions and joint axes)
    direction: tuple[float, float, float] | None = None
    pitch: float | None = None
    role: str = ""  # for motions: free or uncontrolled
    checked: bool | None = None  # for motions: in the certificate's twist space at this configuration
    term: str = ""  # the factor it draws, in the paper's notation
    finger: str = ""  # the finger it belongs to (joints, links, contacts, normals)

    def point(self, k: int = 0) -> np.ndarray:
        return np.array(self.points[k])


@dataclass
class Drawing:
    hand: Hand
    elements: list[Element]
    title: str
    geometry: str  # "witness (seed 0)" or where an imported geometry came from
    result: str = ""
    uncontrolled: str = ""
    status: str = ""  # the free motions' status, one word, as `analyze` prints it
    uncontrolled_status: str = ""
    notes: list[str] = field(default_factory=list)
    scale: float = 1.0  # the length of a drawn joint axis, from the hand's size
    witness: Any = field(default=None, repr=False)  # the geometry drawn (a Witness, or an imported one)
    locked: frozenset = frozenset()  # the axes the actuators hold, for the uncontrolled motions

    def find(self, kind: str | None = None, name: str | None = None, role: str | None = None) -> list[Element]:
        return [e for e in self.elements if (kind is None or e.kind == kind) and (name is None or e.name == name)
                and (role is None or e.role == role)]

    def names(self) -> list[str]:
        """Every label drawn, in order."""
        return [e.label for e in self.elements if e.label]

    def to_json(self) -> dict:
        def rounded(v):
            return [round(float(x), 6) for x in v]

        return {
            "hand": self.hand.name,
            "geometry": self.geometry,
            "result": self.result,
            "uncontrolled": self.uncontrolled,
            "notes": self.notes,
            "elements": [
                {"kind": e.kind, "name": e.name, "label": e.label, "points": [rounded(p) for p in e.points],
                 **({"motion": e.motion} if e.motion else {}),
                 **({"direction": rounded(e.direction)} if e.direction is not None else {}),
                 **({"pitch": e.pitch} if e.pitch is not None else {}),
                 **({"finger": e.finger} if e.finger else {}),
                 **({"role": e.role, "checked": e.checked, "term": e.term} if e.kind == "motion" else {})}
                for e in self.elements
            ],
        }

    # -- rendering ------------------------------------------------------------
    def figure(self, size: tuple[float, float] = (8.0, 7.0)):
        return backend.figure(self, size)

    def save(self, path: str) -> None:
        backend.save(self, path)

    def _repr_svg_(self) -> str:
        return backend.svg(self)


# -- the picture's data -----------------------------------------------------------


def _t(v) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v)
    return x, y, z


def _screw(xi: np.ndarray) -> tuple[str, np.ndarray, np.ndarray, float | None]:
    """A twist as (motion, a point on its axis, its unit direction, its pitch)."""
    w, v = xi[:3], xi[3:]
    nw = float(np.linalg.norm(w))
    if nw < 1e-9 * max(1.0, float(np.linalg.norm(v))):
        return "translation", np.zeros(3), v / np.linalg.norm(v), None
    u = w / nw
    h = float(np.dot(w, v) / nw**2)
    p = np.cross(w, v) / nw**2
    return ("rotation" if abs(h) < 1e-9 else "helical"), p, u, (None if abs(h) < 1e-9 else h)


def _extent(anchor: np.ndarray, u: np.ndarray, motion: str, box: tuple, L: float) -> tuple:
    """The drawn points of a motion: its anchor, then the two ends of its axis, the part of the
    line inside the box around the hand (so that no line runs off the picture), or of its arrow."""
    if motion == "translation":
        return _t(anchor), _t(anchor), _t(anchor + 0.8 * L * u)
    lo, hi = box
    t0, t1 = -np.inf, np.inf
    for k in range(3):  # the slab of each axis of the box
        if abs(u[k]) < 1e-12:
            if not lo[k] <= anchor[k] <= hi[k]:
                t0, t1 = 1.0, 0.0
            continue
        a, b = sorted(((lo[k] - anchor[k]) / u[k], (hi[k] - anchor[k]) / u[k]))
        t0, t1 = max(t0, a), min(t1, b)
    if not t0 < t1:  # the axis misses the box: a short stretch about its anchor
        t0, t1 = -0.5 * L, 0.5 * L
    return _t(anchor), _t(anchor + t0 * u), _t(anchor + t1 * u)


def _motions(t: Term, pose: Pose, center: np.ndarray, role: str, basis: np.ndarray | None,
             box: tuple, L: float) -> list[Element]:
    """The screws that draw a term's factors at the pose, each checked against the
    certificate's twist space `basis` (None: not checked)."""
    def checked(xi) -> bool | None:
        if basis is None:
            return None
        return basis.shape[1] > 0 and lie.rank(np.hstack([basis, xi[:, None]])) == basis.shape[1]

    out = []
    for f in factors(t):
        if not isinstance(f, Sub) or f.kind == "I":
            continue
        gens = generators(f, pose)
        word = f.render()
        labels = _factor_labels(f, len(gens))
        for xi, label in zip(gens, labels):
            motion, p, u, h = _screw(xi)
            if motion == "translation" or f.kind in ("G", "Y", "X", "D", "T3", "P"):
                anchor = center  # a translation has no axis; G, Y, X, D turn about any parallel
            elif f.kind in ("R", "H", "C", "S", "S2"):
                anchor = pose.point(f.args[0])  # the named point on the axis
            else:
                anchor = p
            drawn = (lie.translation_twist(u) if motion == "translation" else
                     lie.screw_twist(anchor, u, h) if motion == "helical" and h is not None else
                     lie.rotation_twist(anchor, u))
            out.append(Element("motion", word, _extent(anchor, u, motion, box, L), label, motion, _t(u), h, role,
                               checked(drawn), word))
    return out


def _factor_labels(f: Sub, n: int) -> list[str]:
    word = f.render()
    k, a = f.kind, f.args
    if k == "R":
        return [f"{word}: rotation about the line through {a[0]} along {a[1]}"]
    if k == "T":
        return [f"{word}: translation along {a[0]}"]
    if k == "H":
        return [f"{word}: screw about the line through {a[0]} along {a[1]}, pitch {a[2]}"]
    if k == "C":
        return [f"{word}: rotation about the line through {a[0]} along {a[1]}", f"{word}: translation along {a[1]}"]
    if k in ("P", "G", "Y"):
        planar = [f"{word}: translation normal to {a[0]}"] * 2
        return planar + ([] if k == "P" else [f"{word}: rotation about any parallel to {a[0]}" if k == "G"
                                              else f"{word}: screw about any parallel to {a[0]}, pitch {a[1]}"])
    if k == "X":
        return [f"{word}: translation"] * 3 + [f"{word}: rotation about any parallel to {a[0]}"]
    if k == "T3":
        return [f"{word}: translation"] * 3
    if k in ("S", "S2"):
        return [f"{word}: rotation about an axis through {a[0]}"] * n
    if k == "D":
        return [f"{word}: rotation"] * 3 + [f"{word}: translation"] * 3
    return [word] * n


def _near_basis(basis: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Another basis of the same twists, read at the point c: rotations with orthonormal
    directions, stripped of the space's pure translations, then those translations. Its
    screw axes pass near c, where an arbitrary basis may put them far away."""
    if basis.shape[1] == 0:
        return basis
    W = basis[:3]
    V = basis[3:] + np.cross(W.T, c).T  # velocities at c: v + ω × c
    _, sv, Qt = np.linalg.svd(W)  # rows of Qt: combinations carrying rotation first, then W's null space
    r = int(np.sum(sv > 1e-8 * max(sv.max(initial=0.0), 1.0)))
    Wn, Vn = W @ Qt.T, V @ Qt.T
    T = lie.span(Vn[:, r:]) if r < Wn.shape[1] else np.zeros((3, 0))
    out = []
    for i in range(r):
        w, v = Wn[:, i], Vn[:, i] - T @ (T.T @ Vn[:, i])
        n = np.linalg.norm(w)
        w, v = w / n, v / n
        out.append(np.concatenate([w, v - np.cross(w, c)]))  # back to the velocity at the origin
    out += [np.concatenate([np.zeros(3), t]) for t in T.T]
    return np.array(out).T


def _numeric_motions(basis: np.ndarray, center: np.ndarray, role: str, what: str, box: tuple,
                     L: float) -> list[Element]:
    basis = _near_basis(basis, center)
    out = []
    for i in range(basis.shape[1]):
        motion, p, u, h = _screw(basis[:, i])
        anchor = center if motion == "translation" else p + np.dot(center - p, u) * u
        label = f"free twist {i + 1} of {basis.shape[1]} (numeric: the derivation gives {what})"
        out.append(Element("motion", f"twist {i + 1}", _extent(anchor, u, motion, box, L), label, motion, _t(u), h,
                           role, None, what))  # the certificate's own twists: nothing to check them against
    return out


def _set(a) -> str:
    """': {R(…)} (dim 1, proved)', or ' ⊆ {…} (an outer bound, …)' with coupled joints."""
    if a.derivation.relation == "=":
        return f": {a.result} (dim {a.dim}, {a.status})"
    return f" ⊆ {a.result} (an outer bound, dim {a.dim}, {a.status}; drawn: the certificate's twists)"


def _analysis(hand: Hand, actuate=None):
    """The analysis whose result is drawn, with the status `analyze` prints: where no rule proves
    the set, the certificate's identification says what it is (identified, unnamed or unresolved)."""
    a = analyze(hand, actuate=actuate, certificate=False)
    return a if a.derivation.status == Status.PROVED else analyze(hand, actuate=actuate)


def _exact(a) -> bool:
    """Is the analysis's result the set itself, free of intersections, factor by factor
    drawable? (Not where no rule reduces it, nor an outer bound from coupled joints.)"""
    return not has_meet(a.result) and a.derivation.relation == "="


def hand_elements(pose: Pose, L: float) -> list[Element]:
    """The hand's drawn elements at a pose: the palm frame (axes of length L), the palm, each
    finger's joint axes, link, contact and normal, and the object (its contact points)."""
    elements: list[Element] = []
    contacts = np.array([pose.point(f.contact.name) for f in pose.hand.fingers])
    for name, e in zip("xyz", np.eye(3)):
        elements.append(Element("frame", name, (_t(np.zeros(3)), _t(L * e)), name, direction=_t(e)))
    elements.append(Element("palm", "palm", (_t(np.zeros(3)),), "palm"))

    start = _anchors(pose)  # where a named body is drawn from: the point of the first joint into it
    for f, joints in pose.joints:
        anchors = []
        previous = start.get(f.base, np.zeros(3))
        for m, (j, axes) in enumerate(joints):
            if j.point is not None:
                p = pose.point(j.point)
            else:  # a prismatic joint without a point: halfway along its link
                nxt = next((pose.point(k.point) for k, _ in joints[m + 1:] if k.point is not None),
                           pose.point(f.contact.name))
                p = (previous + nxt) / 2
            anchors.append(p)
            previous = p
            names = [a.name for a in j.axes()]
            for i, u in enumerate(axes if j.kind != "spherical" else ()):
                motion = "translation" if j.kind == "prismatic" or (j.kind == "cylindrical" and i == 1) else \
                    "helical" if j.kind == "helical" else "rotation"
                pts = (_t(p), _t(p + L * u)) if motion == "translation" else (_t(p - 0.5 * L * u), _t(p + 0.5 * L * u))
                pitch = pose.pitches.get(j.pitch, j.pitch) if j.kind == "helical" else None
                # a joint is labelled once, by its name (a universal joint at its point, below)
                label = ("" if j.kind == "universal" or i > 0 else f"{j.label} (pitch {j.pitch})" if j.kind == "helical"
                         else j.label)
                elements.append(Element("joint", names[i], pts, label, motion, _t(u),
                                        float(pitch) if pitch is not None else None, term=str(joint_term(j)),
                                        finger=f.name))
            if j.kind in ("universal", "spherical"):
                elements.append(Element("joint", j.label, (_t(p),), j.label, j.kind,
                                        term=str(joint_term(j)), finger=f.name))
        c = pose.point(f.contact.name)
        chain_pts = [start.get(f.base, np.zeros(3)), *anchors, c]
        elements.append(Element("link", f"finger {f.name}", tuple(_t(q) for q in chain_pts), "", finger=f.name))
        elements.append(Element("contact", f.contact.name, (_t(c),), f.contact.name, term=f.contact.type,
                                finger=f.name))
        n = pose.normals[f.contact.name]
        named = f.contact.normal.name if f.contact.normal is not None else ""
        elements.append(Element("normal", named or f"normal at {f.contact.name}", (_t(c), _t(c + 0.6 * L * n)),
                                named, direction=_t(n), finger=f.name))
    for j, axes in pose.hand_joints:  # a graph's own joints: the axis, and the link between its bodies
        p = pose.point(j.point) if j.point is not None else start.get(j.source or "palm", np.zeros(3))
        for a, u in zip(j.axes(), axes if j.kind != "spherical" else ()):
            pts = (_t(p), _t(p + L * u)) if a.motion == "T" else (_t(p - 0.5 * L * u), _t(p + 0.5 * L * u))
            elements.append(Element("joint", a.name, pts, j.label, {"R": "rotation", "T": "translation"}.get(
                a.motion, "helical"), _t(u), term=str(joint_term(j))))
        ends = [start.get(j.source or "palm", np.zeros(3)), p, start.get(j.target or "palm", p)]
        elements.append(Element("link", f"joint {j.label}", tuple(_t(q) for q in ends), ""))
    elements.append(Element("object", "object", tuple(_t(q) for q in contacts), "object"))
    return elements


def _anchors(pose: Pose) -> dict[str, np.ndarray]:
    """Each named body's drawn place: the point of the first joint (in the file's order) into it."""
    out: dict[str, np.ndarray] = {}
    for x in links(pose.hand):
        if isinstance(x.part, Joint) and x.part.point is not None and x.target not in out:
            out[x.target] = pose.point(x.part.point)
    return out


def drawing(hand: Hand, actuate: list[str] | tuple[str, ...] | None = None, at: dict[str, float] | None = None,
            geometry=None, analysis=None, where: str | None = None) -> Drawing:
    """The picture's data: the hand at the grasp (or at `at`), its free motions, and
    with `actuate` what those actuators leave uncontrolled. `geometry` replaces the
    witness (e.g. an imported model's real geometry, `Imported.witness`), and `where`
    says what it is."""
    w = geometry if geometry is not None else make_witness(hand, 0, layout="hand")
    where = where or ("generic geometry satisfying the relations, drawn about the places of a hand (witness seed 0,"
                      " layout 'hand')" if geometry is None else "the geometry given")
    Theta = configuration(hand, w, at) if at else None
    pose = Pose(hand, w, Theta)
    # the free motions: those of the given analysis, unless it is of an actuation (then its result is what escapes)
    a = analysis if analysis is not None and not analysis.actuators else _analysis(hand)
    elements: list[Element] = []

    contacts = np.array([pose.point(f.contact.name) for f in hand.fingers])
    spread = np.concatenate([contacts] + [np.array([pose.point(j.point)]) for f in hand.fingers for j in f.joints
                                          if j.point is not None] + [np.zeros((1, 3))])
    L = 0.25 * max(np.ptp(spread, axis=0).max(), 1e-9)  # the length of a drawn axis: a quarter of the hand
    center = contacts.mean(axis=0)
    box = (spread.min(axis=0) - 0.6 * L, spread.max(axis=0) + 0.6 * L)  # where the screw lines are drawn

    elements += hand_elements(pose, L)

    free_basis = object_twists(hand, w, pose.Theta)
    if not _exact(a):
        elements += _numeric_motions(free_basis, center, "free", a.result.render(), box, L)
    else:
        elements += _motions(a.result, pose, center, "free", free_basis, box, L)
    d = Drawing(hand, elements, f'hand "{hand.name}": {a.status}', where, a.result.render(), scale=L, witness=w,
                status=a.status)
    if actuate:
        u = _analysis(hand, list(actuate))
        locked = d.locked = u.derivation.locked
        basis = object_twists(u.hand, w, pose.Theta, locked)  # (u.hand: with a combined actuator held)
        if not _exact(u):
            d.elements += _numeric_motions(basis, center, "uncontrolled", u.result.render(), box, L)
        else:
            d.elements += _motions(u.result, pose, center, "uncontrolled", basis, box, L)
        d.uncontrolled, d.uncontrolled_status = u.result.render(), u.status
        d.title += f"; uncontrolled: {u.status}"
        d.notes.append(f"actuated: {', '.join([*sorted(locked), *u.held])}; uncontrolled{_set(u)}")
    if at:
        d.notes.append("at " + ", ".join(f"{k} = {v:g}" for k, v in at.items()) + " (the rest of the chain follows)")
    d.notes.insert(0, f"free motions of the object{_set(a)}")
    return d
