"""The report page's 3-D scene, as data: `dexgroup draw`'s elements, and the sliders' frames.

`scene(d)` takes a `Drawing` (the hand at its grasp with its free and uncontrolled screws)
and returns what the page's script reads (JSON): every element with an id, its finger and the
text its hover label shows, the fingers with their elements, and per screw the path its slider
steps through (`render.motion`): the configurations of the hand along the finite branch, or
the object alone along the twist, "first order only", where the certificate's local analysis
gives no finite branch. Each frame lists the points of the elements that move.
"""

from __future__ import annotations

import numpy as np

from ..certificate import lie
from ..certificate.certify import certify_seed, closed_chain
from . import motion as mo
from .drawing import Drawing, Element, hand_elements
from .pose import Pose, _axis_rows, object_twists

DIGITS = 6  # decimals of the coordinates written (the hand's size is about 1, or 0.1 m for a real one)


def _r(v) -> list[float]:
    return [round(float(x), DIGITS) + 0.0 for x in v]


def hover(e: Element) -> list[str]:
    """What the page shows on hovering an element: its name, then what it is."""
    if e.kind == "frame":
        return [e.name, "palm frame axis"]
    if e.kind == "joint":
        single = e.label and e.label == e.name.split(":")[0]
        title = e.label if single else e.name
        detail = f"{e.motion} axis of {e.term}" if e.motion in ("rotation", "translation", "helical") else \
            f"{e.motion} joint {e.term}"
        return [title, detail + (f", pitch {e.pitch:.3g}" if e.pitch is not None else "") + f" (finger {e.finger})"]
    if e.kind == "link":
        return [e.name, "from the palm's origin through its joints to its contact"]
    if e.kind == "contact":
        return [e.name, f"contact, {e.term} (finger {e.finger})"]
    if e.kind == "normal":
        return [e.name, "the contact's normal"]
    if e.kind == "motion":
        what, _, how = e.label.partition(": ")
        return [f"{e.role}: {what}", how + ("" if e.checked is not False else
                                            " (NOT among the certificate's twists at this configuration)")]
    return [e.name, ""]


def _follower(d: Drawing, locked: frozenset) -> tuple[mo.Follower, object]:
    """The chain that follows a screw with `locked` held, and the local analysis at the drawn geometry."""
    hand, w = d.hand, d.witness
    cc = closed_chain(hand, w)
    index, P = _axis_rows(hand, w, cc)
    rows = np.array([P[index[a]] for a in sorted(locked)]).reshape(-1, cc.n)
    T = object_twists(hand, w, np.zeros(cc.n), locked)
    local = certify_seed(hand, getattr(w, "seed", 0), locked, witness=w).local
    return mo.Follower(cc, rows, T), local


def _points(elements: list[Element], ids: list[int]) -> list[float]:
    return [c for i in ids for p in elements[i].points for c in _r(p)]


def _path_frames(d: Drawing, e: Element, path: mo.Path, moving: list[int], obj: int) -> list[list[float]]:
    if path.mode == "finite" and path.thetas is not None:
        return [_points(hand_elements(Pose(d.hand, d.witness, Theta), d.scale), moving) for Theta in path.thetas]
    xi = mo.twist(e.motion, e.points[0], e.direction, e.pitch)
    frames = []
    for s in path.values:  # first order only: the object alone, by exp(s ξ)
        g = lie.exp(xi, s)
        frames.append([c for p in d.elements[obj].points for c in _r(g[:3, :3] @ np.array(p) + g[:3, 3])])
    return frames


def scene(d: Drawing) -> dict:
    n_hand = len(hand_elements(Pose(d.hand, d.witness), d.scale))  # the elements before the motions
    elements = []
    for i, e in enumerate(d.elements):
        elements.append({"id": i, "kind": e.kind, "name": e.name, "points": [_r(p) for p in e.points],
                         "hover": hover(e), **({"motion": e.motion} if e.motion else {}),
                         **({"role": e.role} if e.role else {}), **({"finger": e.finger} if e.finger else {})})
    fingers = [{"name": f"finger {f.name}", "elements": [i for i, e in enumerate(d.elements) if e.finger == f.name]}
               for f in d.hand.fingers]
    moving = [i for i, e in enumerate(d.elements[:n_hand]) if e.kind not in ("frame", "palm")]
    obj = next(i for i, e in enumerate(d.elements) if e.kind == "object")
    followers: dict[str, tuple] = {}
    screws = []
    for i, e in enumerate(d.elements):
        if e.kind != "motion":
            continue
        if e.role not in followers:
            followers[e.role] = _follower(d, d.locked if e.role == "uncontrolled" else frozenset())
        follower, local = followers[e.role]
        xi = mo.twist(e.motion, e.points[0], e.direction, e.pitch)
        path = mo.path(follower, local, xi, e.motion, d.scale, e.checked)
        ids = moving if path.mode == "finite" else [obj]
        what, _, how = e.label.partition(": ")
        screws.append({"id": i, "role": e.role, "title": f"{what}: {how}" if how else what, "mode": path.mode,
                       "note": path.note, "unit": path.unit, "values": [round(s, DIGITS) for s in path.values],
                       "zero": path.values.index(0.0), "moving": ids,
                       "frames": _path_frames(d, e, path, ids, obj)})
    analyses = [f"{role} motions: the certificate's local analysis at the drawn geometry finds {local.describe()}"
                for role, (_, local) in followers.items()]
    return {"hand": d.hand.name, "geometry": d.geometry, "scale": d.scale, "notes": d.notes, "analyses": analyses,
            "elements": elements, "fingers": fingers, "screws": screws}
