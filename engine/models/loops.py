"""A model's closed loops (MJCF `connect` and `weld` equalities): the links its joints join, the
joints off every finger that close loops with the fingers, and postures that keep the loops closed.

A link is a set of bodies that move as one: a body without a moving joint is its parent's link, a
weld makes its two bodies one link, and the joints of one body (MJCF allows several) have links
between them of their own. A `connect` is a ball joint between its two bodies' links at its anchor.

A posture of a model with loops must close them. `close` takes joint values (a draw within the
limits, or values given) and moves from the reference configuration, where MuJoCo's anchors
close the loops by construction, toward them in steps: each step predicts the joints' values and
corrects the joints not given by Gauss–Newton's least-change step (the pseudo-inverse of the
closure's Jacobian, by finite differences) until the loops close. The joint couplings of the
model (joint and tendon equalities, mimics) are closure equations too. A step that does not
converge or leaves a joint's limits ends the walk at the last closed configuration: a random
posture is then the closed configuration on the reference's branch toward the draw.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..certificate import lie
from ..errors import DexgroupError
from .chains import FingerJoint, joint_lines
from .relations import _topological, kinematics
from .tree import ClosureSpec, Tree, fail

STEPS, ITERATIONS, TOL, H = 8, 30, 1e-11, 1e-7


@dataclass
class Links:
    link: dict[str, str]  # body -> its link (the name of its link's topmost body)
    before: dict[str, str]  # joint -> the link on the palm side
    after: dict[str, str]  # joint -> the link on the tip side


def links(tree: Tree, held: set[str], order: list[str]) -> Links:
    """Bodies into links, and each moving joint's two links (`order`: parents first)."""
    up: dict[str, str] = {}

    def find(b: str) -> str:
        while up.get(b, b) != b:
            b = up[b]
        return b

    def moving(b: str) -> list:
        return [j for j in tree.bodies[b].joints if j.kind != "fixed" and j.name not in held]

    for name in order:
        b = tree.bodies[name]
        if b.parent is not None and not moving(name):
            up[name] = find(b.parent)
    for c in tree.closures:
        if c.kind == "weld":
            ends = sorted({find(c.body1), find(c.body2)}, key=order.index)
            if len(ends) == 2:  # the one nearer the root names the link
                up[ends[1]] = ends[0]
    before, after = {}, {}
    for name in order:  # (a body's joints after its first have links of their own between them)
        parent = tree.bodies[name].parent
        js = moving(name)
        for k, j in enumerate(js):
            before[j.name] = find(parent) if k == 0 and parent is not None else f"{name}#{k}"
            after[j.name] = find(name) if k == len(js) - 1 else f"{name}#{k + 1}"
    return Links({n: find(n) for n in tree.bodies}, before, after)


def loop_edges(tree: Tree, g: Links, finger_joints: set[str], palm: str, tips: list[str],
               below: set[str]) -> tuple[list[str], list]:
    """The joints off every finger (of the bodies below the palm) and the connects that lie on a
    loop through the fingers: what is left when branches that end nowhere (a body joined by one
    joint, not a fingertip) are pruned, repeatedly."""
    edges: dict[str | int, tuple[str, str]] = {}  # a joint's name, a connect's index
    for b in [n for n in tree.bodies if n in below]:  # (in the file's order)
        for j in tree.bodies[b].joints:
            if j.name in g.before:
                edges[j.name] = (g.before[j.name], g.after[j.name])
    for k, c in enumerate(tree.closures):
        if c.kind == "connect":
            edges[k] = (g.link[c.body1], g.link[c.body2])
    anchored = {g.link[palm]} | {g.link[t] for t in tips}
    while True:
        degree: dict[str, int] = {}
        for a, b in edges.values():
            degree[a] = degree.get(a, 0) + 1
            degree[b] = degree.get(b, 0) + 1
        dead = [e for e, (a, b) in edges.items() if e not in finger_joints
                and any(degree[n] < 2 and n not in anchored for n in (a, b))]
        if not dead:
            break
        for e in dead:
            del edges[e]
    return ([e for e in edges if isinstance(e, str) and e not in finger_joints],
            [tree.closures[e] for e in edges if isinstance(e, int)])


# -- closed postures ---------------------------------------------------------------------------


def _residual(tree: Tree, order: list[str], q: dict) -> np.ndarray:
    T, _ = kinematics(tree, order, q)
    ref = {j.name: j.ref for b in tree.bodies.values() for j in b.joints}
    out = []
    for c in tree.closures:
        A, B = T[c.body1], T[c.body2]
        if c.kind == "connect":
            out.append(A[:3, :3] @ c.anchor1 + A[:3, 3] - B[:3, :3] @ c.anchor2 - B[:3, 3])
        else:  # weld: body2's pose in body1's frame is the one it has at the reference
            assert c.relpose is not None
            out.append(lie.log(lie.inverse(c.relpose) @ lie.inverse(A) @ B))
    for k in tree.couplings:
        if k.terms and k.follower in q and all(j in q for _, j in k.terms):
            out.append(np.array([q[k.follower] - ref[k.follower] - k.offset
                                 - sum(r * (q[j] - ref[j]) for r, j in k.terms)]))
    return np.concatenate(out) if out else np.zeros(0)


def _within(tree: Tree, q: dict) -> bool:
    for b in tree.bodies.values():
        for j in b.joints:
            if j.name in q and np.ndim(q[j.name]) == 0 and j.lower is not None and j.upper is not None:
                if not j.lower - 1e-9 <= q[j.name] <= j.upper + 1e-9:
                    return False
    return True


def _correct(tree, order, q: dict, free: list[str]) -> dict | None:
    q = dict(q)
    for _ in range(ITERATIONS):
        r = _residual(tree, order, q)
        if float(r @ r) < TOL ** 2:
            return q
        J = np.empty((r.size, len(free)))
        for k, n in enumerate(free):
            dq = dict(q)
            dq[n] = q[n] + H
            J[:, k] = (_residual(tree, order, dq) - r) / H
        step = np.linalg.lstsq(J, -r, rcond=None)[0]
        for n, s in zip(free, step):
            q[n] = q[n] + s
    return None


def close(tree: Tree, values: dict, reference: dict,
          given: frozenset[str] | set[str] = frozenset()) -> tuple[dict, float]:
    """`values` (one value per joint) moved onto the model's loops, and how far (0 to 1) the walk
    from the reference toward them got. The joints `given` keep the values they are given."""
    if not tree.closures:
        return dict(values), 1.0
    order = _topological(tree)
    T, _ = kinematics(tree, order, reference)
    for c in tree.closures:
        if c.relpose is None:
            c.relpose = lie.inverse(T[c.body1]) @ T[c.body2]
    names = [n for n in values if np.ndim(values[n]) == 0]
    free = [n for n in names if n not in given]
    start = _correct(tree, order, dict(reference), free)
    if start is None:  # (MuJoCo's own anchors close a loop at qpos0; two sites, or a weld's relpose, need not)
        c = tree.closures[0]
        raise fail(f"the model's loops do not close near its reference configuration (qpos0): no joint values"
                   f" nearby satisfy its equalities ({', '.join(x.name for x in tree.closures)}) and couplings",
                   tree.path, tree.text, c.line, label="closed-loop")
    good, reached = start, 0.0
    for t in np.linspace(0, 1, STEPS + 1)[1:]:  # predict by the step toward the values, then correct
        step = 1.0 / STEPS
        guess = {n: float(good[n] + step * (values[n] - reference[n])) for n in names}
        q = _correct(tree, order, guess, free)
        if q is None or not _within(tree, q):
            break
        good, reached = q, float(t)
    return {**values, **good}, reached


def graph(tree: Tree, palm: str, tips: list[str], finger_joints: list, held: set[str], order: list[str]):
    """The loops' edges, each (a joint or a connect, the link on its one side, the link on its
    other), the link each finger joint leads to, and the palm's link; nothing without closures."""
    if not tree.closures:
        return [], {}, palm
    g = links(tree, held, order)
    below, stack, children = set(), [palm], tree.children()
    while stack:
        b = stack.pop()
        below.add(b)
        stack += children[b]
    for c in tree.closures:
        outside = [b for b in (c.body1, c.body2) if b not in below]
        if outside:
            raise fail(f"the {c.kind} equality {c.name} closes a loop through {outside[0]}, which is not below the palm"
                       f" '{palm}': import's hand is the tree below its palm; choose the palm with --palm",
                       tree.path, tree.text, c.line, label="closed-loop")
    joints, connects = loop_edges(tree, g, {j.name for j in finger_joints}, palm, tips, below - {palm})
    specs = {j.name: j for b in below for j in tree.bodies[b].joints}
    edges = [(specs[n], g.before[n], g.after[n]) for n in joints] + [(c, g.link[c.body1], g.link[c.body2])
                                                                   for c in connects]
    return edges, {j.name: g.after[j.name] for j in finger_joints}, g.link[palm]


# -- the loops' joints in the .hand file ------------------------------------------------------


@dataclass
class HandJoint(FingerJoint):
    """A joint of the hand between two links (`from B to B'`, `to` from FingerJoint): a joint on a
    loop off the fingers, or a connect (`closure`: a ball joint at its anchor, without sources)."""

    source: str = ""
    closure: ClosureSpec | None = None


def loop_joints(edges, leads: dict[str, str], palm_link: str, fingers) -> tuple[list[HandJoint], list[str]]:
    """The hand's joints of the loops' edges (named later) and the links they join, which become
    named bodies; each finger joint that leads to one of them says so (its `to`)."""
    hand_joints: list[HandJoint] = []
    bodies: list[str] = []
    for e, a, b in edges:
        if isinstance(e, ClosureSpec):
            hand_joints.append(HandJoint("spherical", [], to=b, source=a, closure=e))
        elif e.kind in ("revolute", "prismatic"):
            hand_joints.append(HandJoint(e.kind, [e], to=b, source=a))
        else:
            raise DexgroupError(f"joint '{e.name}' on a loop is {e.kind}: a loop's joints must be hinges or slides",
                                path="<model>", label="bad-joint")
        bodies += [n for n in (a, b) if n != palm_link and n not in bodies]
    for f in fingers:
        for fj in f.joints:
            if leads.get(fj.sources[0].name) in bodies:
                fj.to = leads[fj.sources[0].name]
    return hand_joints, bodies


def loop_lines(bodies: list[str], hand_joints: list[HandJoint], comment) -> list[str]:
    """The `body` line of the loops' links and their joints, as statements of the hand."""
    if not hand_joints:
        return []
    out = [f"    body {' '.join(bodies)}    # the links that the loops' joints join"]
    for hj in hand_joints:
        between = f" from {hj.source} to {hj.to}"
        if hj.closure is None:
            out += [f"    {x}" for x in joint_lines(hj, comment, between)]
            continue
        c = hj.closure
        out.append(f"    spherical {hj.point}{between}    # "
                   + comment(f"{c.kind} equality {c.name} of {c.body1} and {c.body2}: a ball joint at its anchor"
                             + (f", line {c.line}" if c.line else "")))
    return out
