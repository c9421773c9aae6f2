"""Reading an MJCF file with MuJoCo's own `MjSpec`, after the guard of files.py: MuJoCo resolves
`<default>` classes, frames, orientations and angle units the way the simulator does. What
the kinematics do not need is taken out before compiling, so that a model without its asset
files still loads: plugins and extensions (with a note), meshes (a mesh geom stays, as a
small sphere where it was: its position is a candidate contact point), height fields,
skins and textures (and the materials' references to them). Nothing in a file is executed;
`<include>` (other files) is refused, naming the file to import instead.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import require
from .tree import ActuatorSpec, Body, ClosureSpec, CouplingSpec, JointSpec, Tree, fail


def read_mjcf(root, text: str, path: str) -> Tree:
    includes = [el.get("file") or "?" for el in root.iter("include")]
    if includes:
        at = text.find("<include")
        line = text.count("\n", 0, at) + 1
        folder = Path(path).parent
        named = ", ".join(str(folder / f) for f in includes)
        raise fail(f"<include> is refused: import reads one file; import the model file itself instead (this one"
                   f" includes {named})", path, text, line, at - text.rfind("\n", 0, at), label="include",
                   length=len("<include"))
    text_in, notes, plugin_actuators = _strip_plugins(root, text)
    require("mujoco", "reading MJCF", path)
    import mujoco
    try:
        spec = mujoco.MjSpec.from_string(text_in)
        meshes = _strip_assets(spec, mujoco, notes)
        explicit = [b.name for b in spec.bodies if b.explicitinertial]
        spec.compiler.boundmass, spec.compiler.boundinertia = 1e-6, 1e-9  # bodies without geoms have no mass
        model = spec.compile()
        mesh_ids = {g.id for g in meshes}
    except Exception as exc:  # MuJoCo's errors are plain exceptions with its message and line
        msg = str(exc).replace("\n", " ").strip()
        m = re.search(r"line (\d+)", msg)
        raise fail(f"MuJoCo cannot read the model: {msg}", path, text, int(m[1]) if m else 0,
                   label="bad-model") from None
    tree = _from_mujoco(model, mujoco, text, path, root.get("model"), mesh_ids, set(explicit), plugin_actuators)
    tree.notes[:0] = notes
    return tree


def _strip_plugins(root, text: str):
    """The text without its `<extension>` and `<plugin>` elements (blanked, newlines kept, so that
    MuJoCo's line numbers stay the file's); the notes saying so; and the actuator plugins, which
    act on a joint or a tendon as an actuator does."""
    found = [el for el in root.iter() if el.tag in ("extension", "plugin")]
    if not found:
        return text, [], []
    names = sorted({el.get("plugin") for el in root.iter("plugin") if el.get("plugin")})
    notes = [f"plugins stripped ({', '.join(names) or 'unnamed'}): they are simulation code, which the kinematics"
             " do not need"]
    actuators = []
    for act in root.iter("actuator"):
        for el in act.iter("plugin"):
            target = el.get("joint") or el.get("tendon")
            if target:
                kind = "joint" if el.get("joint") else "tendon"
                actuators.append(ActuatorSpec(el.get("name") or f"plugin {el.get('plugin') or '?'}", kind, target,
                                              [], f"actuator plugin {el.get('plugin') or el.get('instance') or '?'}"))
    blank = re.compile(r"<(extension|plugin)\b[^>]*?/>|<(extension|plugin)\b[^>]*?>.*?</\2\s*>", re.S)
    masked = re.sub(r"<!--.*?-->", lambda m: " " * len(m[0]), text, flags=re.S)  # a comment may name them
    out = text
    for m in blank.finditer(masked):
        out = out[:m.start()] + re.sub(r"[^\n]", " ", m[0]) + out[m.end():]
    return out, notes, actuators


def _strip_assets(spec, mujoco, notes: list[str]) -> list:
    """Meshes, height fields, skins and textures out: their files may be missing and the
    kinematics need none. A mesh geom becomes a small sphere where the mesh's frame is (its
    position stays a candidate contact point); a material keeps its colour, not its textures."""
    G = mujoco.mjtGeom
    meshes = []
    for g in list(spec.geoms):
        if g.type in (G.mjGEOM_HFIELD, G.mjGEOM_SDF):
            spec.delete(g)
        elif g.type == G.mjGEOM_MESH or g.meshname:
            g.type, g.meshname, g.size = G.mjGEOM_SPHERE, "", [1e-3, 0, 0]
            meshes.append(g)
    for mat in spec.materials:
        mat.textures = [""] * len(mat.textures)
    kinds = (("mesh", spec.meshes), ("height field", spec.hfields), ("skin", spec.skins), ("texture", spec.textures))
    gone = [f"{len(group)} {what}{'es' * (what == 'mesh') or 's'}" if len(group) > 1 else f"1 {what}"
            for what, group in kinds if group]
    for group in (spec.meshes, spec.hfields, spec.skins, spec.textures):
        for item in list(group):
            spec.delete(item)
    if gone:
        notes.append(f"visual assets left out ({', '.join(gone)}): their files are not read")
    return meshes


def _quat_matrix(q) -> np.ndarray:
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _line_of(text: str, tag: str, name: str) -> int:
    m = re.search(rf"<{tag}\b[^>]*\bname\s*=\s*[\"']{re.escape(name)}[\"']", text)
    return text.count("\n", 0, m.start()) + 1 if m else 0


def _from_mujoco(m, mujoco, text: str, path: str, model_name: str | None, mesh_ids=frozenset(),
                 explicit=frozenset(), plugin_actuators=()) -> Tree:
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
    for s in range(m.nsite):  # sites first: a model names its fingertip points so
        bodies[body_names[m.site_bodyid[s]]].sites.append((name_of(OBJ.mjOBJ_SITE, s), np.array(m.site_pos[s]),
                                                           "site", _quat_matrix(m.site_quat[s])))
    for g in range(m.ngeom):
        bodies[body_names[m.geom_bodyid[g]]].sites.append((name_of(OBJ.mjOBJ_GEOM, g), np.array(m.geom_pos[g]),
                                                           "mesh geom" if g in mesh_ids else "geom",
                                                           _quat_matrix(m.geom_quat[g])))
        if g in mesh_ids or int(m.geom_type[g]) == int(mujoco.mjtGeom.mjGEOM_SPHERE):
            bodies[body_names[m.geom_bodyid[g]]].unoriented.add(name_of(OBJ.mjOBJ_GEOM, g))
    for i, n in enumerate(body_names):
        if n in explicit:
            bodies[n].inertial = np.array(m.body_ipos[i], dtype=float)
    tree = Tree(path, "MJCF", model_name or Path(path).stem, text, bodies)
    joint_names = [name_of(OBJ.mjOBJ_JOINT, j) for j in range(m.njnt)]
    one_value = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    for k in range(m.nkey):  # `--posture keyframe:NAME`: each hinge's and slide's value in the key's qpos
        tree.keyframes[mujoco.mj_id2name(m, OBJ.mjOBJ_KEY, k) or f"key{k}"] = {
            joint_names[j]: float(m.key_qpos[k][m.jnt_qposadr[j]]) for j in range(m.njnt) if int(m.jnt_type[j]) in one_value}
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
            tree.couplings.append(CouplingSpec(ja, [(float(coef[1]), jb)], "joint equality", line, float(coef[0])))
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
        elif kind in (int(mujoco.mjtEq.mjEQ_CONNECT), int(mujoco.mjtEq.mjEQ_WELD)):
            tree.closures.append(_closure(m, mujoco, e, ename, "connect" if kind == int(mujoco.mjtEq.mjEQ_CONNECT)
                                          else "weld", body_names, text))
        else:
            tree.loops.append((f"a type-{kind} equality ({ename})", _line_of(text, "[a-z]+", ename)))
    trn = {int(mujoco.mjtTrn.mjTRN_JOINT): "joint", int(mujoco.mjtTrn.mjTRN_TENDON): "tendon"}
    for a in range(m.nu):
        name, how = name_of(OBJ.mjOBJ_ACTUATOR, a), trn.get(int(m.actuator_trntype[a]))
        target = m.actuator_trnid[a][0]
        if how == "joint":
            tree.actuators.append(ActuatorSpec(name, how, joint_names[target], [(1.0, joint_names[target])],
                                               "actuator", _line_of(text, "[a-z]+", name)))
        elif how == "tendon" and tendon_joints(target) is not None:
            js = tendon_joints(target) or []
            tree.actuators.append(ActuatorSpec(name, how, tendon_names[target], js, "actuator",
                                               _line_of(text, "[a-z]+", name)))
            if target not in held:
                tree.notes.append(f"actuator {name} pulls tendon {tendon_names[target]} over "
                                  + ", ".join(f"{c:g}·{j}" for c, j in js)
                                  + ": it sets that sum only, so the joints are not coupled kinematically")
        else:
            tree.notes.append(f"actuator {name} acts on a site, a body or a spatial tendon: not a joint's axis, left out")
    for p in plugin_actuators:
        t = tendon_names.index(p.target) if p.kind == "tendon" and p.target in tendon_names else -1
        p.terms = [(1.0, p.target)] if p.kind == "joint" else (tendon_joints(t) or [] if t >= 0 else [])
        if p.terms:
            tree.actuators.append(p)
    return tree


def _closure(m, mujoco, e: int, ename: str, what: str, body_names: list[str], text: str) -> ClosureSpec:
    """A connect or weld equality: its two bodies (the world where body2 is left out) and, for a
    connect, the anchor in each body's frame (MuJoCo's, which close the loop at qpos0); between two
    sites, the sites' bodies and points (a weld of sites keeps the pose the bodies have at qpos0)."""
    OBJ = mujoco.mjtObj
    o1, o2 = int(m.eq_obj1id[e]), int(m.eq_obj2id[e])
    if int(m.eq_objtype[e]) == int(OBJ.mjOBJ_SITE):
        b1, b2 = int(m.site_bodyid[o1]), int(m.site_bodyid[o2])
        a1, a2 = np.array(m.site_pos[o1], float), np.array(m.site_pos[o2], float)
    else:
        b1, b2 = o1, max(o2, 0)
        a1, a2 = np.array(m.eq_data[e][0:3], float), np.array(m.eq_data[e][3:6], float)
    names = (body_names[b1], body_names[b2])
    return ClosureSpec(ename, what, *names, a1, a2, line=_line_of(text, what, ename) or _line_eq(text, what, names[0]))


def _line_eq(text: str, tag: str, first: str) -> int:
    """The line of the equality element `<tag … "first" …>`, searched from `<equality>` on."""
    start = max(text.find("<equality"), 0)
    m = re.compile(rf"<{tag}\b[^>]*[\"']{re.escape(first)}[\"']").search(text, start)
    return text.count("\n", 0, m.start()) + 1 if m else 0
