"""Reading URDF and MJCF files into one kinematic tree (engine/models/tree.py), safely.

URDF is read with the standard library's XML parser behind `defusedxml` (no DTD, so no
entity expansion and no external entity), which keeps every fixed joint and frame the
file names, its mimic tags and the line of each element. MJCF is read by MuJoCo's own
`MjSpec` after the same guard (engine/models/mjcf.py), with what would need other files
(meshes, textures, plugins) taken out first. Nothing in a file is executed.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from ..errors import DexgroupError, unreadable
from .mjcf import read_mjcf
from .tree import ActuatorSpec, Body, CouplingSpec, JointSpec, Tree, fail

__all__ = ["ActuatorSpec", "Body", "CouplingSpec", "JointSpec", "Tree", "fail", "parse", "read"]

MAX_BYTES = 5_000_000  # a hand's description is a few tens of kB; larger is refused


def read(path: str | Path) -> Tree:
    """A URDF or MJCF file as a Tree; located DexgroupErrors for what is wrong with it."""
    if str(path) == "":  # not Path(""), the current folder
        raise unreadable(path)
    path = Path(path)
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise unreadable(path, exc) from None
    if path.is_dir():
        raise unreadable(path)
    if size > MAX_BYTES:
        raise DexgroupError(f"{path} is {size} bytes; model files over {MAX_BYTES} bytes are refused",
                            path=str(path), label="too-large")
    try:
        text = path.read_bytes().decode("utf-8")
    except (UnicodeDecodeError, OSError) as exc:
        raise DexgroupError(f"cannot read {path}: {exc}", path=str(path), label="unreadable") from None
    return parse(text, str(path))


def parse(text: str, path: str = "<string>") -> Tree:
    root, lines = _parse_xml(text, path)
    if root.tag == "robot":
        return _urdf(root, lines, text, path)
    if root.tag == "mujoco":
        return read_mjcf(root, text, path)
    raise fail(f"the root element is <{root.tag}>: a URDF file has <robot>, an MJCF file <mujoco>", path, text,
               lines.get(root, 1), label="bad-model")


# -- XML, guarded ------------------------------------------------------------------


def _parse_xml(text: str, path: str):
    import xml.etree.ElementTree as ET

    from defusedxml import DefusedXmlException
    from defusedxml.ElementTree import DefusedXMLParser

    lines: dict = {}

    class Builder(ET.TreeBuilder):
        def start(self, tag, attrs):
            el = super().start(tag, attrs)
            lines[el] = parser.parser.CurrentLineNumber
            return el

    parser = DefusedXMLParser(target=Builder(), forbid_dtd=True, forbid_entities=True, forbid_external=True)
    try:
        parser.feed(text)
        root = parser.close()
    except DefusedXmlException as exc:
        at = re.search(r"<!(DOCTYPE|ENTITY)", text)
        line = text.count("\n", 0, at.start()) + 1 if at else 1
        column = at.start() - text.rfind("\n", 0, at.start()) if at else 1
        raise fail(f"document type declarations and entities are refused ({type(exc).__name__}): they can expand"
                   " without bound or read other files", path, text, line, column, label="unsafe-xml",
                   length=9) from None
    except ET.ParseError as exc:
        line, column = exc.position
        raise fail(f"malformed XML: {str(exc).split(':')[0]}", path, text, line, column + 1, label="malformed-xml") from None
    return root, lines


# -- URDF --------------------------------------------------------------------------

_URDF_KINDS = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic", "fixed": "fixed",
               "floating": "floating", "planar": "planar"}


def _floats(s: str | None, n: int, default, path, text, line) -> np.ndarray:
    if s is None:
        return np.array(default, dtype=float)
    try:
        v = np.array([float(x) for x in s.split()], dtype=float)
    except ValueError:
        v = np.zeros(0)
    if v.size != n or not np.all(np.isfinite(v)):
        raise fail(f"expected {n} numbers, found '{s}'", path, text, line, label="bad-number")
    return v


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: R = Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _urdf(robot, lines, text: str, path: str) -> Tree:
    links = {}
    for el in robot.findall("link"):
        name = el.get("name")
        if not name:
            raise fail("a <link> without a name", path, text, lines[el], label="bad-model")
        if name in links:
            raise fail(f"link '{name}' is declared twice", path, text, lines[el], label="duplicate-link")
        links[name] = lines[el]
    bodies = {n: Body(n, None, np.eye(4), line=ln) for n, ln in links.items()}
    for el in robot.findall("link"):  # candidate contact points: collision, then visual origins; the inertial
        b = bodies[el.get("name")]
        for tag in ("collision", "visual"):
            for k, sub in enumerate(el.findall(tag)):
                o = sub.find("origin")
                xyz = _floats(o.get("xyz") if o is not None else None, 3, [0, 0, 0], path, text, lines[sub])
                rpy = _floats(o.get("rpy") if o is not None else None, 3, [0, 0, 0], path, text, lines[sub])
                b.sites.append((sub.get("name") or f"{tag} {k}", xyz, f"{tag} geometry", rpy_matrix(*rpy)))
                if sub.find("geometry/sphere") is not None or sub.find("geometry/mesh") is not None:
                    b.unoriented.add(sub.get("name") or f"{tag} {k}")
        o = el.find("inertial/origin")
        if o is not None:
            b.inertial = _floats(o.get("xyz"), 3, [0, 0, 0], path, text, lines[o])
    parent_joint: dict[str, str] = {}
    mimics = []
    for el in robot.findall("joint"):
        line = lines[el]
        name, kind = el.get("name"), el.get("type")
        if not name:
            raise fail("a <joint> without a name", path, text, line, label="bad-model")
        if kind not in _URDF_KINDS:
            raise fail(f"joint '{name}' has type '{kind}'; URDF's types are {', '.join(_URDF_KINDS)}", path, text, line,
                       label="bad-joint")
        p, c = el.find("parent"), el.find("child")
        for tag, sub in (("parent", p), ("child", c)):
            if sub is None or sub.get("link") not in links:
                what = "has no <" + tag + ">" if sub is None else f"names {tag} link '{sub.get('link')}', which is not declared"
                raise fail(f"joint '{name}' {what}", path, text, lines.get(sub, line), label="missing-link")
        child = c.get("link")
        if child in parent_joint:
            raise fail(f"link '{child}' is the child of two joints ('{parent_joint[child]}' and '{name}'): a joint cycle"
                       " or a closed loop, which URDF cannot describe", path, text, line, label="joint-cycle")
        parent_joint[child] = name
        o = el.find("origin")
        xyz = _floats(o.get("xyz") if o is not None else None, 3, [0, 0, 0], path, text, line)
        rpy = _floats(o.get("rpy") if o is not None else None, 3, [0, 0, 0], path, text, line)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = rpy_matrix(*rpy), xyz
        b = bodies[child]
        b.parent, b.origin = p.get("link"), T
        if _URDF_KINDS[kind] != "fixed":
            a = el.find("axis")
            axis = _floats(a.get("xyz") if a is not None else None, 3, [1, 0, 0], path, text, lines.get(a, line))
            if np.linalg.norm(axis) < 1e-12:
                raise fail(f"joint '{name}' has a zero axis", path, text, lines.get(a, line), label="bad-joint")
            lim = el.find("limit")
            lo = hi = None
            if lim is not None and kind != "continuous":
                lo, hi = (float(lim.get(k)) if lim.get(k) is not None else None for k in ("lower", "upper"))
            b.joints.append(JointSpec(name, _URDF_KINDS[kind], axis / np.linalg.norm(axis), np.zeros(3), lo, hi, line))
        m = el.find("mimic")
        if m is not None:
            mimics.append((name, m, lines[m]))
    tree = Tree(path, "URDF", robot.get("name") or Path(path).stem, text, bodies)
    _check_tree(tree, text, path)
    moving = {j.name for b in bodies.values() for j in b.joints}
    for name, m, line in mimics:
        leader = m.get("joint")
        if leader not in moving:
            raise fail(f"joint '{name}' mimics '{leader}', which is not a moving joint of the file", path, text, line,
                       label="missing-joint")
        ratio = float(m.get("multiplier", "1"))
        tree.couplings.append(CouplingSpec(name, [(ratio, leader)], "mimic", line, float(m.get("offset", "0"))))
    for el in robot.iter("transmission"):  # ROS's actuators: one joint each (a differential is a note)
        joints = [j.get("name") for j in el.findall("joint") if j.get("name")]
        acts = [a.get("name") for a in el.findall("actuator") if a.get("name")]
        tname = el.get("name") or (acts[0] if acts else "transmission")
        if len(joints) == 1 and joints[0] in moving:
            tree.actuators.append(ActuatorSpec(tname, "joint", joints[0], [(1.0, joints[0])], "transmission",
                                               lines[el]))
        else:
            tree.notes.append(f"transmission {tname} over {', '.join(joints) or 'no moving joint'}: not one joint's"
                              " actuator, left out")
    return tree


def _check_tree(tree: Tree, text: str, path: str) -> None:
    roots = [b for b in tree.bodies.values() if b.parent is None]
    if not tree.bodies:
        raise fail("the model has no links or bodies: there is no hand in it", path, text, 1, label="bad-model")
    if len(roots) != 1:
        names = ", ".join(b.name for b in roots[:6])
        line = roots[1].line if len(roots) > 1 else 1
        raise fail(f"the model has {len(roots)} root bodies ({names}): it must be one tree"
                   + (" (every body has a parent: a joint cycle)" if not roots else ""), path, text, line,
                   label="joint-cycle" if not roots else "bad-model")
    seen, stack, children = set(), [roots[0].name], tree.children()
    while stack:
        n = stack.pop()
        seen.add(n)
        stack += children[n]
    loose = [b for b in tree.bodies.values() if b.name not in seen]
    if loose:  # bodies whose parents lead round in a circle
        raise fail(f"body '{loose[0].name}' is on a joint cycle: following its parents never reaches the root",
                   path, text, loose[0].line, label="joint-cycle")
