"""The chains of joints that `dexgroup import` writes: each finger from the palm, or from the
body where its chain leaves the other fingers' chains, to its tip; and the chains that several
fingers share (a spread or palm joint), which the `.hand` file writes as joints of the hand
between named bodies (`body B`, `revolute S along u from palm to B`, `finger F from B`).

A model's tree is cut at its branch bodies: the palm, and every body below it where the chains
to two or more tips part. The joints between two branch bodies are a shared chain; a shared
chain without a moving joint joins nothing (its lower body moves with the upper one).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import pairwise

import numpy as np

from ..errors import DexgroupError, Span
from .files import JointSpec, Tree
from .relations import _between


@dataclass
class FingerJoint:
    """A joint of the `.hand` file: one to three source joints (a universal joint is two
    concurrent revolute axes; a third through the same point is written at that point too)."""

    kind: str  # revolute, prismatic, universal, spherical
    sources: list[JointSpec]
    point: str = ""
    dirs: list[str] = field(default_factory=list)
    to: str = ""  # the named body it leads to, where a loop meets a finger (`to B`; engine/models/loops.py)


@dataclass
class Finger:
    name: str
    tip: str
    bodies: list[str]  # below its base, the base side first, the tip last
    joints: list[FingerJoint]
    contact_point: np.ndarray | None  # in the tip's frame (None: the default, chosen off the joint axes)
    contact_how: str
    contact: str = ""
    base: str = ""  # the model body it starts from (the palm, or a branch body)
    frame: np.ndarray | None = None  # the contact point's frame in the tip's (a site's, a geom's), where it has one
    site: str = ""  # the site or geom of the tip body the contact point is at, if any
    normal: str = ""  # the contact normal's direction name, for a contact type that needs one


@dataclass
class Shared:
    """A chain of joints between two branch bodies of the model, which every finger below
    `target` rides on: the `.hand` file's joints of the hand, `from` one body `to` the next."""

    source: str  # model bodies: the branch body above, the one below
    target: str
    bodies: list[str]  # below `source`, down to `target`
    joints: list[FingerJoint]
    inner: list[str] = field(default_factory=list)  # .hand names of the links between its joints


def line_span(line: int) -> Span:
    return Span(line=line, column=1, end_line=line, end_column=2) if line else Span(line=0, column=0, end_line=0, end_column=0)


def moving_joints(tree: Tree, bodies: list[str], held: set[str], what: str) -> list[JointSpec]:
    """The moving joints of the bodies, in order, without those an equality holds still."""
    out = []
    for b in bodies:
        for j in tree.bodies[b].joints:
            if j.kind == "fixed" or j.name in held:
                continue
            if j.kind in ("floating", "planar"):
                raise DexgroupError(
                    f"joint '{j.name}' in the chain to '{what}' is {j.kind}: a {j.kind} joint inside a finger is not"
                    " a lower pair the analysis knows (it would let the fingertip float); make it fixed or"
                    " choose the palm below it", path=tree.path, span=line_span(j.line), text=tree.text,
                    label="bad-joint")
            out.append(j)
    return out


def split(tree: Tree, palm: str, tips: list[str], held: set[str]) -> tuple[dict[str, str], list[Shared]]:
    """Each tip's base (the model body its finger starts from) and the shared chains, the palm's
    side first. A tree without a joint that two tips share: every base is the palm, no chain."""
    paths = {t: [palm, *_between(tree, palm, t)] for t in tips}
    for t, p in paths.items():
        for u in tips:
            if u != t and u in p:
                raise DexgroupError(f"tip '{u}' lies on the chain to tip '{t}': a fingertip is where a finger ends;"
                                    " choose the tips with --tip", path=tree.path, label="bad-tip")
    parts: dict[str, set[str]] = {}
    for p in paths.values():
        for a, b in pairwise(p):
            parts.setdefault(a, set()).add(b)
    branch = {palm} | {b for b, below in parts.items() if len(below) > 1}
    alias = {palm: palm}  # a branch body -> the branch body it moves with (itself, if a chain moves it)
    shared = []
    for b in sorted(branch - {palm}, key=lambda b: len(_between(tree, palm, b))):  # the palm's side first
        p = next(p for p in paths.values() if b in p)
        above = next(a for a in reversed(p[:p.index(b)]) if a in branch)
        bodies = p[p.index(above) + 1:p.index(b) + 1]
        joints = moving_joints(tree, bodies, held, b)
        alias[b] = b if joints else alias[above]
        if joints:
            shared.append(Shared(alias[above], b, bodies, [FingerJoint("", [j]) for j in joints]))
    bases = {t: alias[next(a for a in reversed(p[:-1]) if a in branch)] for t, p in paths.items()}
    return bases, shared


def axis_ref(chains, joint: str) -> str:
    """How a `couple` or `actuate` line names a source joint's axis (chains: fingers, shared)."""
    for c in chains:
        for fj in c.joints:
            for j, d in zip(fj.sources, fj.dirs):
                if j.name == joint:  # a universal joint's axis by its direction's name
                    return fj.point if len(fj.dirs) == 1 else d
    raise KeyError(joint)


def _limits(j: JointSpec) -> str:
    if j.lower is None or j.upper is None:
        return "no limits"
    return f"range [{j.lower:.4g}, {j.upper:.4g}]"


def joint_lines(fj: FingerJoint, comment, between: str = "") -> list[str]:
    """The `.hand` lines of one joint (without indentation), `between` (` from A to B`) after it."""
    src = "; ".join(f"{comment(j.name)} ({j.kind}, {_limits(j)})" for j in fj.sources)
    if fj.kind == "universal":
        out = [f"universal {fj.point} along {fj.dirs[0]}, {fj.dirs[1]}{between}    # {src}"]
        if len(fj.dirs) == 3:  # a third axis through the same point stays actuable
            out.append(f"revolute {fj.point} along {fj.dirs[2]}    # through the same point")
        return out
    if fj.kind == "spherical":
        return [f"spherical {fj.point}{between}    # {src}"]
    return [f"{fj.kind} {fj.point} along {fj.dirs[0]}{between}    # {src}"]


def shared_lines(shared: list[Shared], body_names: dict[str, str], comment) -> list[str]:
    """The `body` line and the hand's joints of the shared chains (indented as the hand's statements)."""
    if not shared:
        return []
    names = [n for s in shared for n in [*s.inner, body_names[s.target]]]
    out = [f"    body {' '.join(names)}"]
    for s in shared:
        ends = [body_names[s.source], *s.inner, body_names[s.target]]
        out.append(f"    # shared by the fingers below {comment(s.target)}: {comment(' -> '.join([s.source, *s.bodies]))}")
        for k, fj in enumerate(s.joints):
            out += [f"    {x}" for x in joint_lines(fj, comment, f" from {ends[k]} to {ends[k + 1]}")]
    return out
