"""Reading URDF and MJCF files into one kinematic tree, safely.

A `Tree` is bodies joined by joints, each body with its pose relative to its parent at
the reference configuration and the joints that move it there (in the body's frame).
URDF is read with the standard library's XML parser behind `defusedxml` (no DTD, so no
entity expansion and no external entity), which keeps every fixed joint and frame the
file names, its mimic tags and the line of each element. MJCF is read by MuJoCo's own
`MjSpec` after the same guard, with its mesh, height-field and texture elements removed
before compiling, so that a model without its mesh files still loads: MuJoCo resolves
`<default>` classes, frames, orientations and angle units the way the simulator does.
Nothing in a file is executed; `<include>` (other files) and `<extension>` (plugins) are
refused.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import DexgroupError, Span, require, unreadable

MAX_BYTES = 5_000_000  # a hand's description is a few tens of kB; larger is refused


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
    sites: list[tuple[str, np.ndarray]] = field(default_factory=list)  # candidate contact points
    line: int = 0


@dataclass
class CouplingSpec:
    follower: str  # joint names
    terms: list[tuple[float, str]]
    source: str  # "mimic", "joint equality", "tendon T"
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
    notes: list[str] = field(default_factory=list)  # reported, not modelled (e.g. actuated tendons)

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


def read(path: str | Path) -> Tree:
    """A URDF or MJCF file as a Tree; located DexgroupErrors for what is wrong with it."""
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
        return _mjcf(root, text, path)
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
        tree.couplings.append(CouplingSpec(name, [(ratio, leader)], "mimic", line))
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


# -- MJCF --------------------------------------------------------------------------


def _mjcf(root, text: str, path: str) -> Tree:
    for tag in ("include", "extension", "plugin"):
        el = root.find(f".//{tag}")
        if el is not None:
            at = text.find(f"<{tag}")
            line = text.count("\n", 0, at) + 1
            raise fail(f"<{tag}> is refused: import reads one file and runs nothing from it", path, text, line,
                       at - text.rfind("\n", 0, at), label="unsafe-xml", length=len(tag) + 1)
    require("mujoco", "reading MJCF", path)
    import mujoco
    try:
        spec = mujoco.MjSpec.from_string(text)
        for g in list(spec.geoms):  # geometry is not kinematics, and its files may be missing
            if g.type in (mujoco.mjtGeom.mjGEOM_MESH, mujoco.mjtGeom.mjGEOM_HFIELD, mujoco.mjtGeom.mjGEOM_SDF):
                spec.delete(g)
        for group in (spec.meshes, spec.hfields, spec.skins, spec.textures):
            for item in list(group):
                spec.delete(item)
        spec.compiler.boundmass, spec.compiler.boundinertia = 1e-6, 1e-9  # bodies without geoms have no mass
        model = spec.compile()
    except Exception as exc:  # MuJoCo's errors are plain exceptions with its message and line
        msg = str(exc).replace("\n", " ").strip()
        m = re.search(r"line (\d+)", msg)
        raise fail(f"MuJoCo cannot read the model: {msg}", path, text, int(m[1]) if m else 0,
                   label="bad-model") from None
    return _from_mujoco(model, mujoco, text, path, root.get("model"))


def _quat_matrix(q) -> np.ndarray:
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _line_of(text: str, tag: str, name: str) -> int:
    m = re.search(rf"<{tag}\b[^>]*\bname\s*=\s*[\"']{re.escape(name)}[\"']", text)
    return text.count("\n", 0, m.start()) + 1 if m else 0


def _from_mujoco(m, mujoco, text: str, path: str, model_name: str | None) -> Tree:
    def name_of(kind, i) -> str:
        return mujoco.mj_id2name(m, kind, i) or f"{kind.name[6:].lower()}{i}"  # unnamed: geom3

    OBJ = mujoco.mjtObj
    bodies: dict[str, Body] = {}
    kinds = {int(mujoco.mjtJoint.mjJNT_HINGE): "revolute", int(mujoco.mjtJoint.mjJNT_SLIDE): "prismatic",
             int(mujoco.mjtJoint.mjJNT_BALL): "ball", int(mujoco.mjtJoint.mjJNT_FREE): "floating"}
    body_names = [name_of(OBJ.mjOBJ_BODY, i) for i in range(m.nbody)]
    for i in range(m.nbody):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = _quat_matrix(m.body_quat[i]), m.body_pos[i]
        parent = None if i == 0 else body_names[m.body_parentid[i]]
        bodies[body_names[i]] = Body(body_names[i], parent, T, line=_line_of(text, "body", body_names[i]))
    for j in range(m.njnt):
        b = bodies[body_names[m.jnt_bodyid[j]]]
        jn = name_of(OBJ.mjOBJ_JOINT, j)
        lo, hi = (float(m.jnt_range[j][0]), float(m.jnt_range[j][1])) if m.jnt_limited[j] else (None, None)
        axis = np.array(m.jnt_axis[j], dtype=float)
        ref = float(m.qpos0[m.jnt_qposadr[j]]) if int(m.jnt_type[j]) in (int(mujoco.mjtJoint.mjJNT_HINGE),
                                                                         int(mujoco.mjtJoint.mjJNT_SLIDE)) else 0.0
        b.joints.append(JointSpec(jn, kinds[int(m.jnt_type[j])], axis / max(np.linalg.norm(axis), 1e-12),
                                  np.array(m.jnt_pos[j], dtype=float), lo, hi, _line_of(text, "joint", jn), ref))
    for s in range(m.nsite):
        bodies[body_names[m.site_bodyid[s]]].sites.append((name_of(OBJ.mjOBJ_SITE, s), np.array(m.site_pos[s])))
    for g in range(m.ngeom):
        b = bodies[body_names[m.geom_bodyid[g]]]
        if not b.sites:  # a geom's centre when the body has no site
            b.sites.append((name_of(OBJ.mjOBJ_GEOM, g), np.array(m.geom_pos[g])))
    tree = Tree(path, "MJCF", model_name or Path(path).stem, text, bodies)
    joint_names = [name_of(OBJ.mjOBJ_JOINT, j) for j in range(m.njnt)]
    tendon_names = [name_of(OBJ.mjOBJ_TENDON, t) for t in range(m.ntendon)]

    def tendon_joints(t):
        out = []
        for k in range(m.tendon_adr[t], m.tendon_adr[t] + m.tendon_num[t]):
            if int(m.wrap_type[k]) != int(mujoco.mjtWrap.mjWRAP_JOINT):
                return None  # a spatial tendon: no fixed linear relation between joints
            out.append((float(m.wrap_prm[k]), joint_names[m.wrap_objid[k]]))
        return out

    held = set()
    for e in range(m.neq):
        kind, line = int(m.eq_type[e]), 0
        ename = mujoco.mj_id2name(m, OBJ.mjOBJ_EQUALITY, e) or f"equality {e}"
        if not m.eq_active0[e]:
            tree.notes.append(f"{ename}: inactive at start, ignored")
            continue
        if kind == int(mujoco.mjtEq.mjEQ_JOINT):
            ja, jb = joint_names[m.eq_obj1id[e]], (joint_names[m.eq_obj2id[e]] if m.eq_obj2id[e] >= 0 else None)
            coef = m.eq_data[e][:5]
            line = _line_eq(text, "joint", ja)
            if jb is None:  # joint1 held at a constant: a lock
                tree.couplings.append(CouplingSpec(ja, [], "joint equality (held constant)", line))
                continue
            if np.any(np.abs(coef[2:]) > 0):
                raise fail(f"the joint equality {ja} = polynomial({jb}) is not linear (polycoef {list(coef)}): only linear"
                           " couplings are supported", path, text, line, label="unsupported-coupling")
            tree.couplings.append(CouplingSpec(ja, [(float(coef[1]), jb)], "joint equality", line))
        elif kind == int(mujoco.mjtEq.mjEQ_TENDON):
            t1 = m.eq_obj1id[e]
            line = _line_eq(text, "tendon", tendon_names[t1])
            js = tendon_joints(t1)
            if js is None or m.eq_obj2id[e] >= 0:  # (without tendon2, polycoef is the held length)
                raise fail(f"the tendon equality on '{tendon_names[t1]}' is not a fixed length of a fixed tendon:"
                           " not supported", path, text, line, label="unsupported-coupling")
            # Σ cᵢ qᵢ held constant: the last joint follows the others
            (cf, follower), rest = js[-1], js[:-1]
            tree.couplings.append(CouplingSpec(follower, [(-c / cf, j) for c, j in rest], f"tendon {tendon_names[t1]}",
                                               line))
            held.add(t1)
        else:
            what = {int(mujoco.mjtEq.mjEQ_CONNECT): "connect", int(mujoco.mjtEq.mjEQ_WELD): "weld"}.get(kind, f"type-{kind}")
            o1, o2 = m.eq_obj1id[e], m.eq_obj2id[e]
            kind_obj = OBJ.mjOBJ_SITE if int(m.eq_objtype[e]) == int(OBJ.mjOBJ_SITE) else OBJ.mjOBJ_BODY
            names = [name_of(kind_obj, o) for o in (o1, o2) if o >= 0]
            tree.loops.append((f"a {what} equality ({ename}) closing a loop between {' and '.join(names)}",
                               _line_eq(text, what, names[0]) if names else 0))
    for a in range(m.nu):
        if int(m.actuator_trntype[a]) == int(mujoco.mjtTrn.mjTRN_TENDON) and m.actuator_trnid[a][0] not in held:
            t = m.actuator_trnid[a][0]
            js = tendon_joints(t) or []
            tree.notes.append(f"actuator {name_of(OBJ.mjOBJ_ACTUATOR, a)} pulls tendon {tendon_names[t]} over "
                              + ", ".join(f"{c:g}·{j}" for c, j in js)
                              + ": it sets that sum only, so the joints are not coupled kinematically")
    return tree


def _line_eq(text: str, tag: str, first: str) -> int:
    """The line of the equality element `<tag … "first" …>`, searched from `<equality>` on."""
    start = max(text.find("<equality"), 0)
    m = re.compile(rf"<{tag}\b[^>]*[\"']{re.escape(first)}[\"']").search(text, start)
    return text.count("\n", 0, m.start()) + 1 if m else 0
