"""`dexgroup import`: a URDF or MJCF model as a `.hand` file, with architectural relations.

Fingers are the serial chains from the palm to each tip. Relations are inferred from the
model's kinematics at several random configurations within the joint limits, and a
relation is kept only if it holds at every one of them (within the tolerance): that is
what the architecture guarantees, not an accident of the file's reference pose, whose
extra coincidences are written as comments. With `--at` one given configuration is
analysed instead, and the relations that hold there are kept.

The importer also keeps the real geometry at the grasp configuration as a `Witness`, so
that the certificate can be computed at the real joints as well as at random geometry
that satisfies the relations.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

import numpy as np

from ..certificate.witness import Witness, admits_witness, given_witness, model_witness
from ..errors import DexgroupError, did_you_mean
from ..hand.catalog import contact_names, load_contacts
from ..hand.model import Hand
from ..language.parser import parse_text
from .actuators import actuation
from .chains import Finger, FingerJoint, Shared, axis_ref, joint_lines, moving_joints, shared_lines, split
from .files import Tree, fail, read
from .loops import close, graph, loop_joints, loop_lines
from .posture import posture_values
from .relations import (
    PALM_AXES,
    _between,
    _candidates,
    _concurrent,
    _meet,
    _random_config,
    _relations,
    _topological,
    kinematics,
    structure,
)

SAMPLES = 8  # random configurations the relations must hold at
SEED = 0
TOL_DEG, TOL_M = 0.5, 5e-4  # default tolerance: angles, and distances between points and lines
KEYWORDS = {"hand", "finger", "revolute", "prismatic", "helical", "cylindrical", "universal", "spherical", "along",
            "pitch", "contact", "normal", "parallel", "perpendicular", "line", "actuate", "couple", "x", "y", "z",
            "body", "from", "to"}


@dataclass
class Options:
    palm: str | None = None
    tips: list[tuple[str, np.ndarray | str | None]] = field(default_factory=list)  # (body, point | site or geom)
    contact: str = "point-with-friction"
    at: dict[str, float] | None = None
    tol_deg: float = TOL_DEG
    tol_m: float = TOL_M
    samples: int = SAMPLES
    seed: int = SEED
    posture: str | None = None  # the model's own geometry at: reference (default), random:SEED, keyframe:NAME, J=V,…


@dataclass
class Imported:
    text: str  # the .hand file
    hand: Hand  # its parsed Hand, with the model's geometry at the posture (`Hand.coordinates`)
    witness: Witness  # the model's geometry at the posture, for the certificate
    report: dict  # what was found, kept, skipped: the JSON of `import --format json`
    warnings: list[str]


# -- names -----------------------------------------------------------------------


class Names:
    """Model names made into `.hand` names: letters, digits and `_` only (so nothing a
    shell or LaTeX would read survives), never a keyword, unique."""

    def __init__(self):
        self.used: set[str] = set(PALM_AXES)

    def make(self, raw: str, prefix: str = "") -> str:
        base = prefix + re.sub(r"[^A-Za-z0-9_]", "_", raw)
        base = re.sub(r"_+", "_", base).strip("_") or "n"
        if base[0].isdigit():
            base = "j" + base
        if base in KEYWORDS:
            base += "_"
        name, k = base, 2
        while name in self.used:
            name, k = f"{base}_{k}", k + 1
        self.used.add(name)
        return name


def comment_text(s: str) -> str:
    """Source text made safe for a `#` comment: one line, printable."""
    return "".join(ch if ch.isprintable() else f"\\x{ord(ch):02x}" for ch in s)


# -- the import ------------------------------------------------------------------


def import_model(path: str, opts: Options | None = None) -> Imported:
    opts = opts or Options()
    tree = read(path)
    return import_tree(tree, opts)


def import_tree(tree: Tree, opts: Options) -> Imported:
    entry = contact_names(load_contacts()).get(opts.contact)
    if entry is None:
        raise DexgroupError(f"unknown contact type '{opts.contact}'"
                            f"{did_you_mean(opts.contact, contact_names(load_contacts()))}", path="<contact>",
                            label="unknown-contact")
    if "along" in entry.needs:
        raise DexgroupError(f"contact {opts.contact}: this type needs the direction of the contact line, which a"
                            " model file does not give; import supports the types that need none or a normal only",
                            path="<contact>", label="contact-needs")
    report: dict = {"source": tree.path, "format": tree.format, "model": tree.name, "warnings": []}
    warnings = report["warnings"]
    if tree.loops:
        what, line = tree.loops[0]
        raise fail(f"{what} is not supported: only connect, weld, joint and tendon equalities are read",
                   tree.path, tree.text, line, label="closed-loop")
    held = {c.follower for c in tree.couplings if not c.terms}
    palm, tips = structure(tree, opts, report)
    order = _topological(tree)
    names = Names()

    # fingers from the palm or from the body where their chains part; the chains they share
    bases, shared = split(tree, palm, [t for t, _ in tips], held)
    fingers: list[Finger] = []
    for tip, point in tips:
        bodies = _between(tree, bases[tip], tip)
        joints = moving_joints(tree, bodies, held, tip)
        if not joints:
            where = f"the palm '{palm}'" if bases[tip] == palm else f"'{bases[tip]}', where its chain leaves the others'"
            raise DexgroupError(f"tip '{tip}' has no moving joint between it and {where}"
                                f"{_candidates(tree, palm)}", path=tree.path,
                                label="bad-tip")
        p, how, frame, site = _given_point(tree, tip, point)
        fingers.append(Finger(names.make(tip), tip, bodies, [FingerJoint("", [j]) for j in joints], p, how,
                              base=bases[tip], frame=frame, site=site))
    chains: list[Finger | Shared] = [*fingers, *shared]

    finger_joints = [j for c in chains for fj in c.joints for j in fj.sources]
    edges, leads, palm_link = graph(tree, palm, [t for t, _ in tips], finger_joints, held, order)
    hand_joints, loop_bodies = loop_joints(edges, leads, palm_link, fingers)  # (none without closures)
    finger_joints += [hj.sources[0] for hj in hand_joints if hj.sources]  # (the joints the postures move)
    rng = np.random.default_rng(opts.seed)
    if opts.at is not None:
        known = {j.name: j for b in tree.bodies.values() for j in b.joints}
        for k in opts.at:
            if k not in known:
                raise DexgroupError(f"{k}=…: no joint is called '{k}'{did_you_mean(k, known)}", path="<at>",
                                    label="unknown-joint")
        configs = [close(tree, {j.name: opts.at.get(j.name, j.ref) for j in finger_joints},
                         {j.name: j.ref for j in finger_joints}, set(opts.at))[0]]
        report["configuration"] = {"how": "given by --at; the other joints at their reference values",
                                   "values": dict(configs[0])}
    else:
        reference = {j.name: j.ref for j in finger_joints}
        configs = [close(tree, _random_config(finger_joints, rng), reference)[0] for _ in range(opts.samples)]
        report["configuration"] = {"how": f"random within the joint limits (seed {opts.seed}); the first of the"
                                          f" {opts.samples} configurations the relations are checked at",
                                   "values": {k: float(v) if np.ndim(v) == 0 else [float(x) for x in np.ravel(v)]
                                              for k, v in configs[0].items()}}
    reference = {j.name: j.ref for j in finger_joints}
    if opts.at is not None and opts.posture is None:  # --at's configuration is the grasp's
        posture, posture_how = configs[0], "given by --at"
    else:
        posture, posture_how = posture_values(tree, finger_joints, opts.posture)

    needs_normal = "normal" in entry.needs
    for f in fingers:
        if f.contact_point is None:
            f.contact_point, f.contact_how, f.frame, f.site = _contact_point(tree, order, f, configs, opts, palm)
        if needs_normal and f.frame is None:
            raise _no_frame(tree, f, opts.contact)
        if needs_normal and f.site in tree.bodies[f.tip].unoriented:
            warnings.append(f"the contact normal of finger {f.name} is the z axis of {f.contact_how}, whose frame"
                            " is not its surface's (a sphere or a mesh): give the normal by a site with its z axis"
                            f" along it, named with --tip {f.tip}@NAME")

    def frames(q):
        """Joint lines and contact points in the palm's frame at q."""
        T, lines = kinematics(tree, order, q)
        Pi = np.linalg.inv(T[palm])
        L = {n: (Pi[:3, :3] @ p + Pi[:3, 3], Pi[:3, :3] @ w) for n, (p, w) in lines.items()}
        C = {f.name: Pi[:3, :3] @ (T[f.tip][:3, :3] @ f.contact_point + T[f.tip][:3, 3]) + Pi[:3, 3] for f in fingers}
        for f in fingers:  # a contact normal: the z axis of the contact point's frame
            if needs_normal and f.frame is not None:
                C[("normal", f.name)] = Pi[:3, :3] @ T[f.tip][:3, :3] @ f.frame[:, 2]
        for hj in hand_joints:  # a connect's point: its anchor on its first body
            if hj.closure is not None:
                c, B = hj.closure, T[hj.closure.body1]
                C[("closure", c.name)] = Pi[:3, :3] @ (B[:3, :3] @ c.anchor1 + B[:3, 3]) + Pi[:3, 3]
        return L, C

    at = [frames(q) for q in configs]
    ref = frames(reference)

    # universal joints: consecutive revolute axes through one point, at every configuration
    for ch in chains:  # (a hand joint is one line: two axes at most, where a finger's may take a third)
        merged: list[FingerJoint] = []
        for fj in ch.joints:
            j = fj.sources[0]
            last = merged[-1] if merged else None
            if (last is not None and last.kind in ("revolute", "universal") and j.kind == "revolute"
                    and len(last.sources) < (3 if isinstance(ch, Finger) else 2) and not last.to
                    and not (fj.to and len(last.sources) == 2)  # (a third axis is a line of its own, before `to`)
                    and _concurrent(last.sources, j, at, opts)):
                last.sources.append(j)
                last.kind, last.to = "universal", fj.to
                continue
            merged.append(FingerJoint({"revolute": "revolute", "prismatic": "prismatic", "ball": "spherical"}[j.kind],
                                      [j], to=fj.to))
        ch.joints = merged

    # names: a one-axis joint's point is its joint's name (which names its axis), its direction
    # u_<joint>; a universal joint's axes are named by their joints (the language names an axis
    # by its direction's name), its point by both (joint_0_0 and joint_1_0 meet at joint_0_0_1_0)
    for ch in chains:
        for fj in ch.joints:
            if fj.kind == "universal":
                first, second = fj.sources[0].name, fj.sources[1].name
                cut = next((i for i, (a, b) in enumerate(zip(first, second)) if a != b), len(second))
                while 0 < cut < len(second) and second[cut - 1].isdigit() and second[cut].isdigit():
                    cut -= 1  # not inside a number: joint_13 and joint_14 share joint_
                rest = second[cut:] or second  # (the part of the second name after what it shares)
                fj.point = names.make(f"{first}_{rest}")
                fj.dirs = [names.make(j.name) for j in fj.sources]
                continue
            fj.point = names.make(fj.sources[0].name)
            if fj.kind != "spherical":
                fj.dirs = [names.make(j.name, "u_") for j in fj.sources]
    for f in fingers:
        f.contact = names.make(f.name, "C_")
        if needs_normal:
            f.normal = names.make(f.name, "n_")
    body_names = {palm: "palm"}
    for s in shared:  # the links of a shared chain: the model's body each joint moves
        s.inner = [names.make(next(b for b in s.bodies if fj.sources[-1] in tree.bodies[b].joints))
                   for fj in s.joints[:-1]]
        body_names[s.target] = names.make(s.target)
    for hj in hand_joints:  # a loop's joints; its links' names need not differ from the points'
        hj.point = names.make(hj.closure.name if hj.closure is not None else hj.sources[0].name)
        hj.dirs = [names.make(j.name, "u_") for j in hj.sources]
    links = Names()
    links.used = {"palm", "object", *body_names.values()}
    body_names.update({palm_link: "palm", **{b: body_names.get(b) or links.make(b) for b in loop_bodies}})
    for fj in [fj for f in fingers for fj in f.joints] + hand_joints:
        fj.to = body_names[fj.to] if fj.to else ""
    for hj in hand_joints:
        hj.source = body_names[hj.source]

    def point_of(fj, frame):
        L = frame[0]
        if fj.kind == "universal":
            return _meet(L[fj.sources[0].name], L[fj.sources[1].name])
        return L[fj.sources[0].name][0]

    def geometry_at(frame):
        """Points and directions of the .hand names at one configuration."""
        pts, dirs = {}, {a: e for a, e in zip(PALM_AXES, np.eye(3))}
        for f in chains:
            for fj in f.joints:
                pts[fj.point] = point_of(fj, frame)
                for j, d in zip(fj.sources, fj.dirs):
                    dirs[d] = frame[0][j.name][1]
        for f in fingers:
            pts[f.contact] = frame[1][f.name]
            if f.normal:
                dirs[f.normal] = frame[1][("normal", f.name)]
        for hj in hand_joints:
            pts[hj.point] = frame[1][("closure", hj.closure.name)] if hj.closure is not None else point_of(hj, frame)
            for j, d in zip(hj.sources, hj.dirs):
                dirs[d] = frame[0][j.name][1]
        return pts, dirs

    samples = [geometry_at(fr) for fr in at]
    reference_geo = geometry_at(ref)
    relations, comments = _relations(fingers, samples, reference_geo, opts, warnings)

    couplings = []
    every = [*chains, Shared("", "", [], list(hand_joints))]  # (every joint's axis, by axis_ref)
    in_fingers = {j.name for j in finger_joints}
    for c in tree.couplings:
        if not c.terms:
            warnings.append(f"joint {c.follower} is held constant by an equality: treated as fixed")
            continue
        members = [c.follower] + [j for _, j in c.terms]
        outside = [m for m in members if m not in in_fingers]
        if outside:
            warnings.append(f"{c.source} of {c.follower} involves {', '.join(outside)}, outside the fingers: ignored")
            continue
        couplings.append((c, [axis_ref(every, m) for m in members]))
    report["couplings"] = [{"follower": c.follower, "terms": [{"ratio": r, "joint": j} for r, j in c.terms],
                            "source": c.source, "line": c.line} for c, _ in couplings]
    report["actuate"], report["actuators"], notes = actuation(tree, in_fingers, lambda j: axis_ref(every, j))
    report["notes"] = list(tree.notes) + notes

    drawn = (shared, body_names, ([body_names[b] for b in loop_bodies], hand_joints))
    text = _write(tree, opts, report, fingers, relations, comments, couplings, palm, drawn)

    hand = parse_text(text, f"<import of {tree.path}>")
    hand, text = _check_witness(hand, text, tree, opts, report, fingers, relations, comments, couplings, palm, drawn)
    pts, dirs = geometry_at(frames(posture))
    text = _with_coordinates(text, tree, posture_how, posture, pts, dirs)
    hand = parse_text(text, f"<import of {tree.path}>")  # with its coordinates, as a later run on the file reads them
    assert hand.coordinates is not None
    witness = model_witness(hand)
    assert witness is not None
    report["posture"] = {"how": posture_how, "values": dict(hand.coordinates.posture)}
    report["shared"] = [{"from": body_names[s.source], "to": body_names[s.target], "bodies": s.bodies,
                         "joints": [{"kind": fj.kind, "point": fj.point, "sources": [j.name for j in fj.sources]}
                                    for fj in s.joints]} for s in shared]
    report["loops"] = [{"kind": hj.kind, "point": hj.point, "from": hj.source, "to": hj.to,
                        "source": hj.closure.name if hj.closure is not None else hj.sources[0].name}
                       for hj in hand_joints]
    report["fingers"] = [{"name": f.name, "tip": f.tip, "from": body_names[f.base], "contact": f.contact,
                          "contact_point": f.contact_how, **({"normal": f.normal} if f.normal else {}),
                          "joints": [{"kind": fj.kind, "point": fj.point, "sources": [j.name for j in fj.sources]}
                                     for fj in f.joints]} for f in fingers]
    report["relations"] = [{"text": r[0], "residual": r[1]} for r in relations]
    report["reference_only"] = [{"text": r[0], "residual": r[1]} for r in comments]
    return Imported(text, hand, witness, report, warnings)


def _contact_point(tree: Tree, order, f: Finger, configs, opts: Options, palm: str):
    """The default contact point of finger f, in its tip's frame: the first of the tip body's
    sites and geoms (a mesh geom where its frame is), then its centre of mass, that lies off
    every axis of the finger's revolute joints at every configuration (a rotation about an
    axis through the contact cannot move it); else the tip's origin. With it, how it was
    chosen, its frame (a site's or geom's; None for the others), whose z axis is the normal
    of a contact type that needs one, and the site's or geom's name ("" for the others)."""
    kin = [kinematics(tree, order, q) for q in configs]
    axes = [j.name for b in _between(tree, palm, f.tip) for j in tree.bodies[b].joints if j.kind == "revolute"]
    tb = tree.bodies[f.tip]
    candidates: list[tuple[np.ndarray, str, np.ndarray | None, str]] = [
        (p, f"{kind} '{name}' of {f.tip}", R, name) for name, p, kind, R in tb.sites]
    if tb.inertial is not None:
        candidates.append((tb.inertial, f"the centre of mass of {f.tip}", None, ""))
    for p, how, R, name in candidates:
        if all(np.linalg.norm(np.cross(T[f.tip][:3, :3] @ p + T[f.tip][:3, 3] - lines[n][0], lines[n][1])) > opts.tol_m
               for T, lines in kin for n in axes):
            return np.asarray(p, float), how, R, name
    return np.zeros(3), f"the origin of {f.tip}", None, ""  # (on an axis, the relations warn and say so in the file)


def _given_point(tree: Tree, tip: str, given):
    """A --tip's contact point in the tip's frame, how it was given, its frame and its site: three
    numbers (no frame, no site), or the name of a site or geom of the tip body (its point and frame)."""
    if given is None or not isinstance(given, str):
        return given, f"given in {tip}'s frame", None, ""
    named = {name: (p, kind, R) for name, p, kind, R in tree.bodies[tip].sites}
    if given not in named:
        shown = ", ".join(named) or "none"
        raise DexgroupError(f"--tip {tip}@{given}: body '{tip}' has no site or geom called '{given}'"
                            f"{did_you_mean(given, named)}; its sites and geoms: {shown}", path="<tip>",
                            label="bad-tip")
    p, kind, R = named[given]
    return np.asarray(p, float), f"{kind} '{given}' of {tip}, given by --tip", R, given


def _no_frame(tree: Tree, f: Finger, contact: str) -> DexgroupError:
    """A contact type that needs a normal, at a contact point with no frame to take it from."""
    return DexgroupError(
        f"contact {contact} needs a contact normal, which import takes from the frame of the site or geom the"
        f" contact point is (its z axis); finger {f.name}'s contact point, {f.contact_how}, has none. Give body"
        f" '{f.tip}' a site or geom off its joints' axes whose z axis is the normal (MJCF: <site pos=\"…\""
        f" zaxis=\"…\"/>; URDF: <collision><origin xyz=\"…\" rpy=\"…\"/>…</collision>) and name it with"
        f" --tip {f.tip}@NAME, or import with a contact type that needs no normal", path=tree.path,
        label="contact-needs")


# -- writing ---------------------------------------------------------------------


def _fmt_res(r: float, unit: str) -> str:
    return f"{r:.3g}°" if unit == "angle" else f"{r:.3g} m"


def _write(tree: Tree, opts: Options, report, fingers, relations, comments, couplings, palm, graph, note: str = "") -> str:
    src = os.path.basename(tree.path)
    out = [f"# Imported by `dexgroup import` from {comment_text(src)} ({tree.format}, model \"{comment_text(tree.name)}\").",
           f"# Palm: {comment_text(palm)}."]
    if report.get("left_out"):
        out.append("# Left out between the root and the palm: " + ", ".join(
            f"{comment_text(x['joint'])} ({x['kind']})" for x in report["left_out"]) + ".")
    for x in report.get("skipped_leaves", []):
        out.append(f"# Skipped leaf {comment_text(x['body'])}: {x['why']}.")
    if opts.at is not None:
        out.append("# Relations hold at the one configuration given by --at (the others at their reference values);"
                   " they are kept for that grasp only.")
    else:
        out.append(f"# Relations hold at {opts.samples} random configurations within the joint limits (seed {opts.seed}),"
                   f" tolerance {opts.tol_deg:g}° and {opts.tol_m:g} m; each with its worst residual.")
    for w in report["warnings"]:
        out.append(f"# warning: {comment_text(w)}")
    for n in report["notes"]:
        out.append(f"# note: {comment_text(n)}")
    if note:
        out.append(f"# note: {note}")
    name = re.sub(r"[^A-Za-z0-9 _.+-]", "_", tree.name) or "imported"
    out.append(f'hand "{name}" {{')
    shared, body_names, (loop_bodies, hand_joints) = graph
    out += shared_lines(shared, body_names, comment_text)
    for f in fingers:
        base = body_names[f.base]
        out.append(f"    finger {f.name}{'' if base == 'palm' else ' from ' + base} {{    #"
                   f" {comment_text(' -> '.join([f.base, *f.bodies]))}")
        out += [f"        {x}" for fj in f.joints for x in joint_lines(fj, comment_text, f" to {fj.to}" if fj.to else "")]
        cp = ", ".join(f"{v:.4g}" for v in f.contact_point)
        normal = f" normal {f.normal}" if f.normal else ""
        out.append(f"        contact {f.contact} {opts.contact}{normal}    # {comment_text(f.contact_how)}: ({cp})"
                   + ("; the normal is its frame's z axis" if f.normal else ""))
        out.append("    }")
    out += loop_lines(loop_bodies, hand_joints, comment_text)
    for text, res, unit in relations:
        out.append(f"    {text}    # worst {_fmt_res(res, unit)}")
    if comments:
        out.append("    # At the reference pose only (not architectural; worst elsewhere in brackets):")
        for text, res, unit in comments:
            out.append(f"    # {text}    [{_fmt_res(res, unit)}]")
    for c, refs in couplings:
        follower, leaders = refs[0], refs[1:]
        rhs = ""
        for (r, _), ref in zip(c.terms, leaders):
            rhs += (f"{r:.6g} * {ref}" if not rhs else f" {'-' if r < 0 else '+'} {abs(r):.6g} * {ref}")
        out.append(f"    couple {follower} = {rhs}    # {comment_text(c.source)}: {comment_text(c.follower)}"
                   + (f", line {c.line}" if c.line else ""))
    if report["actuate"]:
        n = len(report["actuators"])
        out.append(f"    actuate model: {' '.join(report['actuate'])}    # the model's {n} actuator{'s' * (n != 1)}: "
                   + comment_text(", ".join(a["name"] for a in report["actuators"])))
    out.append("}")
    return "\n".join(out) + "\n"


def _check_witness(hand, text, tree, opts, report, fingers, relations, comments, couplings, palm, graph):
    """The relations must admit generic random geometry (the certificate's witness). Where
    the point relations defeat it, they are kept as comments instead, and the file says so."""
    if not any("line(" in r[0] for r in relations):
        return hand, text  # directions alone: the witness's solve handles them (and is the analysis's cost)
    if all(admits_witness(hand, seed) for seed in (0, 1, 2)):  # the certificate's seeds
        return hand, text
    direction_only = [r for r in relations if "line(" not in r[0]]
    dropped = [r for r in relations if "line(" in r[0]]
    text = _write(tree, opts, report, fingers, direction_only, comments + dropped, couplings, palm, graph,
                  note="relations between points are comments: with them no generic witness geometry was found")
    hand = parse_text(text, f"<import of {tree.path}>")
    relations[:] = direction_only
    return hand, text


def real_witness(hand, geo, seed: int = 0):
    """A Witness holding the imported geometry (points, directions) at one configuration."""
    pts, dirs = geo
    return given_witness(hand, pts, dirs, seed)


def _with_coordinates(text: str, tree: Tree, how: str, posture: dict, pts: dict, dirs: dict) -> str:
    """The .hand text with its `coordinates` block: the model's geometry in the posture, palm frame,
    metres, every point and direction to nine digits, and the posture's joint values."""
    import os

    def vec(v) -> str:
        return "(" + ", ".join(f"{float(x):.9g}" for x in v) + ")"

    def string(s: str) -> str:  # a source name, inert (as the .hand names are: nothing a shell or LaTeX reads)
        return '"' + re.sub(r"[^A-Za-z0-9_.:=,+ -]", "_", s) + '"'

    out = [f"    coordinates {string(how)} from {string(os.path.basename(tree.path))} {{"
           "    # the model's own geometry in that posture: palm frame, metres"]
    out += [f"        {p} = {vec(v)}" for p, v in pts.items()]
    out += [f"        {d} = {vec(v / np.linalg.norm(v))}" for d, v in dirs.items() if d not in PALM_AXES]
    for j, v in posture.items():
        if np.ndim(v) == 0:
            out.append(f"        joint {string(j)} = {float(v):.9g}")
        else:  # a ball joint's rotation vector: not a value the block holds
            out.append(f"        # joint {comment_text(j)} = {vec(np.ravel(v))} (a ball joint's rotation vector)")
    out.append("    }")
    body, end = text.rstrip("\n").rsplit("\n", 1)  # the hand's closing brace last
    return "\n".join([body, *out, end]) + "\n"
