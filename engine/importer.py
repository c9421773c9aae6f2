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

import math
import re
from dataclasses import dataclass, field

import numpy as np

from .certificate import lie
from .errors import DexgroupError, did_you_mean
from .model_files import Body, JointSpec, Tree, read

SAMPLES = 8  # random configurations the relations must hold at
SEED = 0
TOL_DEG, TOL_M = 0.5, 5e-4  # default tolerance: angles, and distances between points and lines
KEYWORDS = {"hand", "finger", "revolute", "prismatic", "helical", "cylindrical", "universal", "spherical", "along",
            "pitch", "contact", "normal", "parallel", "perpendicular", "line", "actuate", "couple", "x", "y", "z"}
PALM_AXES = ("x", "y", "z")


@dataclass
class Options:
    palm: str | None = None
    tips: list[tuple[str, np.ndarray | None]] = field(default_factory=list)
    contact: str = "point-with-friction"
    at: dict[str, float] | None = None
    tol_deg: float = TOL_DEG
    tol_m: float = TOL_M
    samples: int = SAMPLES
    seed: int = SEED


@dataclass
class FingerJoint:
    """A joint of the `.hand` file: one to three source joints (a universal joint is two
    concurrent revolute axes; a third through the same point is written at that point too)."""

    kind: str  # revolute, prismatic, universal, spherical
    sources: list[JointSpec]
    point: str = ""
    dirs: list[str] = field(default_factory=list)


@dataclass
class Finger:
    name: str
    tip: str
    bodies: list[str]  # palm side first, tip last
    joints: list[FingerJoint]
    contact_point: np.ndarray  # in the tip's frame
    contact_how: str
    contact: str = ""


@dataclass
class Imported:
    text: str  # the .hand file
    hand: object  # its parsed Hand
    witness: object  # the real geometry at the grasp configuration, for the certificate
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


# -- kinematics ------------------------------------------------------------------


def _topological(tree: Tree) -> list[str]:
    children, out, stack = tree.children(), [], [tree.root]
    while stack:
        n = stack.pop()
        out.append(n)
        stack.extend(reversed(children[n]))
    return out


def _motion(j: JointSpec, q) -> np.ndarray:
    if j.kind == "revolute":
        return lie.exp(lie.rotation_twist(j.anchor, j.axis), float(q) - j.ref)
    if j.kind == "prismatic":
        return lie.exp(lie.translation_twist(j.axis), float(q) - j.ref)
    if j.kind == "ball":
        R = lie.exp(lie.rotation_twist(j.anchor, np.asarray(q, float)), 1.0) if np.ndim(q) else np.eye(4)
        return R
    return np.eye(4)  # floating / planar joints are never moved (they are outside the fingers)


def kinematics(tree: Tree, order: list[str], q: dict) -> tuple[dict, dict]:
    """World poses of the bodies and world lines (point, unit direction) of the joints at q."""
    T, lines = {}, {}
    for name in order:
        b = tree.bodies[name]
        G = (T[b.parent] if b.parent is not None else np.eye(4)) @ b.origin
        for j in b.joints:
            lines[j.name] = (G[:3, :3] @ j.anchor + G[:3, 3], G[:3, :3] @ j.axis)
            G = G @ _motion(j, q.get(j.name, j.ref))
        T[name] = G
    return T, lines


def _random_config(joints: list[JointSpec], rng) -> dict:
    q = {}
    for j in joints:
        if j.kind == "ball":
            v = rng.normal(size=3)
            q[j.name] = v / np.linalg.norm(v) * rng.uniform(0, 1.0)
            continue
        lo, hi = j.lower, j.upper
        if lo is None or hi is None or hi <= lo:
            lo, hi = (-np.pi, np.pi) if j.kind == "revolute" else (-0.05, 0.05)
        q[j.name] = rng.uniform(lo, hi)
    return q


# -- structure: palm, tips, fingers ----------------------------------------------


def _path_up(tree: Tree, body: str) -> list[str]:
    out = [body]
    while tree.bodies[out[-1]].parent is not None:
        out.append(tree.bodies[out[-1]].parent)
    return out  # body first, root last


def _moving(b: Body) -> bool:
    return any(j.kind != "fixed" for j in b.joints)


def _between(tree: Tree, top: str, body: str) -> list[str]:
    """Bodies strictly below `top` down to `body`, top side first (error if not below)."""
    up = _path_up(tree, body)
    if top not in up:
        return []
    return list(reversed(up[: up.index(top)]))


def _lca(tree: Tree, bodies: list[str]) -> str:
    paths = [list(reversed(_path_up(tree, b))) for b in bodies]
    common = paths[0][0]
    for level in zip(*paths):
        if len(set(level)) > 1:
            break
        common = level[0]
    return common


def structure(tree: Tree, opts: Options, report: dict) -> tuple[str, list[tuple[str, np.ndarray | None]]]:
    """The palm and the tips, per the options or the defaults, with what was skipped."""
    path = tree.path
    for name, _ in opts.tips:
        if name not in tree.bodies:
            raise DexgroupError(f"tip {name}: no body or link is called '{name}'{did_you_mean(name, tree.bodies)}",
                                path="<tip>", label="missing-body")
    if opts.palm is not None and opts.palm not in tree.bodies:
        raise DexgroupError(f"palm {opts.palm}: no body or link is called '{opts.palm}'"
                            f"{did_you_mean(opts.palm, tree.bodies)}", path="<palm>", label="missing-body")
    children = tree.children()
    if opts.tips:
        tips = list(opts.tips)
    else:
        leaves = [n for n in _topological(tree) if not children[n]]
        top = opts.palm or tree.root
        cands = [n for n in leaves if any(_moving(tree.bodies[b]) for b in _between(tree, top, n))]
        palm = opts.palm
        for _ in range(len(tree.bodies)):  # the palm is where the tips' chains meet; repeat as leaves drop out
            if not cands:
                break
            palm = opts.palm or _lca(tree, cands)
            keep = [n for n in cands if any(_moving(tree.bodies[b]) for b in _between(tree, palm, n))]
            if keep == cands:
                break
            cands = keep
        skipped = [n for n in leaves if n not in cands]
        report["skipped_leaves"] = [{"body": n, "why": "no moving joint between it and the palm (a virtual frame)"}
                                    for n in skipped]
        tips = [(n, None) for n in cands]
    if not tips:
        raise DexgroupError("no fingertips: no leaf body has a moving joint between it and the palm; name them with"
                            " --tip BODY", path=path, label="no-fingers")
    palm = opts.palm or (_lca(tree, [t for t, _ in tips]) if len(tips) > 1 else _first_moving_parent(tree, tips[0][0]))
    for t, _ in tips:
        if t == palm or palm not in _path_up(tree, t):
            raise DexgroupError(f"tip '{t}' is not below the palm '{palm}'", path=path, label="bad-tip")
    # Two tips whose chains share a moving joint below the palm are not two serial fingers.
    owner: dict[str, str] = {}
    for t, _ in tips:
        for b in _between(tree, palm, t):
            for j in tree.bodies[b].joints:
                if j.kind != "fixed" and j.name in owner and owner[j.name] != t:
                    raise DexgroupError(
                        f"tips '{owner[j.name]}' and '{t}' share joint '{j.name}' below the palm '{palm}': a finger is"
                        " a serial chain from the palm; choose the palm with --palm or the tips with --tip",
                        path=path, label="shared-joint")
                owner[j.name] = t
    report["palm"] = palm
    report["left_out"] = [{"joint": j.name, "kind": j.kind, "body": b}
                          for b in reversed(_path_up(tree, palm)) for j in tree.bodies[b].joints]
    return palm, tips


def _first_moving_parent(tree: Tree, tip: str) -> str:
    """With one tip, the palm is the body above its chain's first moving joint."""
    up = _path_up(tree, tip)
    for b in reversed(up):
        if _moving(tree.bodies[b]):
            return tree.bodies[b].parent
    return tree.root


# -- the import ------------------------------------------------------------------


def import_model(path: str, opts: Options | None = None) -> Imported:
    opts = opts or Options()
    tree = read(path)
    return import_tree(tree, opts)


def import_tree(tree: Tree, opts: Options) -> Imported:
    from .hand.catalog import contact_names, load_contacts

    entry = contact_names(load_contacts()).get(opts.contact)
    if entry is None:
        raise DexgroupError(f"unknown contact type '{opts.contact}'"
                            f"{did_you_mean(opts.contact, contact_names(load_contacts()))}", path="<contact>",
                            label="unknown-contact")
    if entry.needs:
        raise DexgroupError(f"contact {opts.contact}: this type needs a contact normal or line, which a model"
                            " file does not give; import supports the types that need none", path="<contact>",
                            label="contact-needs")
    report: dict = {"source": tree.path, "format": tree.format, "model": tree.name, "warnings": []}
    warnings = report["warnings"]
    if tree.loops:
        what, line = tree.loops[0]
        from .model_files import fail

        raise fail(f"{what} is not supported yet: a closed loop inside a finger (a four-bar linkage) is refused",
                   tree.path, tree.text, line, label="closed-loop")
    held = {c.follower for c in tree.couplings if not c.terms}
    palm, tips = structure(tree, opts, report)
    order = _topological(tree)
    names = Names()

    fingers: list[Finger] = []
    for tip, point in tips:
        bodies = _between(tree, palm, tip)
        joints = []
        for b in bodies:
            for j in tree.bodies[b].joints:
                if j.kind == "fixed" or j.name in held:
                    continue
                if j.kind in ("floating", "planar"):
                    raise DexgroupError(
                        f"joint '{j.name}' in the chain to '{tip}' is {j.kind}: a {j.kind} joint inside a finger is not"
                        " a lower pair the analysis knows (it would let the fingertip float); make it fixed or"
                        " choose the palm below it", path=tree.path, span=_line_span(j.line), text=tree.text,
                        label="bad-joint")
                joints.append(j)
        if not joints:
            raise DexgroupError(f"tip '{tip}' has no moving joint between it and the palm '{palm}'", path=tree.path,
                                label="bad-tip")
        tb = tree.bodies[tip]
        if point is not None:
            cp, how = point, f"given in {tip}'s frame"
        elif tb.sites:
            cp, how = tb.sites[0][1], f"site or geom '{tb.sites[0][0]}' of {tip}"
        else:
            cp, how = np.zeros(3), f"the origin of {tip}"
        fingers.append(Finger(names.make(tip), tip, bodies, [FingerJoint("", [j]) for j in joints], cp, how))

    finger_joints = [j for f in fingers for fj in f.joints for j in fj.sources]
    rng = np.random.default_rng(opts.seed)
    if opts.at is not None:
        known = {j.name: j for b in tree.bodies.values() for j in b.joints}
        for k in opts.at:
            if k not in known:
                raise DexgroupError(f"{k}=…: no joint is called '{k}'{did_you_mean(k, known)}", path="<at>",
                                    label="unknown-joint")
        configs = [{j.name: opts.at.get(j.name, j.ref) for j in finger_joints}]
        report["configuration"] = {"how": "given by --at; the other joints at their reference values",
                                   "values": dict(configs[0])}
    else:
        configs = [_random_config(finger_joints, rng) for _ in range(opts.samples)]
        report["configuration"] = {"how": f"random within the joint limits (seed {opts.seed}); the first of the"
                                          f" {opts.samples} configurations the relations are checked at",
                                   "values": {k: float(v) if np.ndim(v) == 0 else list(map(float, v))
                                              for k, v in configs[0].items()}}
    reference = {j.name: j.ref for j in finger_joints}

    def frames(q):
        """Joint lines and contact points in the palm's frame at q."""
        T, lines = kinematics(tree, order, q)
        Pi = np.linalg.inv(T[palm])
        L = {n: (Pi[:3, :3] @ p + Pi[:3, 3], Pi[:3, :3] @ w) for n, (p, w) in lines.items()}
        C = {f.name: Pi[:3, :3] @ (T[f.tip][:3, :3] @ f.contact_point + T[f.tip][:3, 3]) + Pi[:3, 3] for f in fingers}
        return L, C

    at = [frames(q) for q in configs]
    ref = frames(reference)

    # universal joints: consecutive revolute axes through one point, at every configuration
    for f in fingers:
        merged: list[FingerJoint] = []
        for fj in f.joints:
            j = fj.sources[0]
            last = merged[-1] if merged else None
            if (last is not None and last.kind in ("revolute", "universal") and j.kind == "revolute"
                    and len(last.sources) < 3 and _concurrent(last.sources, j, at, opts)):
                last.sources.append(j)
                last.kind = "universal"
                continue
            merged.append(FingerJoint({"revolute": "revolute", "prismatic": "prismatic", "ball": "spherical"}[j.kind],
                                      [j]))
        f.joints = merged

    # names: the point is the (first) joint's name, each axis u_<joint>
    axis_of: dict[str, str] = {}  # source joint -> its direction name
    for f in fingers:
        for fj in f.joints:
            fj.point = names.make(fj.sources[0].name)
            if fj.kind != "spherical":
                fj.dirs = [names.make(j.name, "u_") for j in fj.sources]
                axis_of.update({j.name: d for j, d in zip(fj.sources, fj.dirs)})
        f.contact = names.make(f.name, "C_")

    def point_of(fj, frame):
        L = frame[0]
        if fj.kind == "universal":
            return _meet(L[fj.sources[0].name], L[fj.sources[1].name])
        return L[fj.sources[0].name][0]

    def geometry_at(frame):
        """Points and directions of the .hand names at one configuration."""
        pts, dirs = {}, {a: e for a, e in zip(PALM_AXES, np.eye(3))}
        for f in fingers:
            for fj in f.joints:
                pts[fj.point] = point_of(fj, frame)
                for j, d in zip(fj.sources, fj.dirs):
                    dirs[d] = frame[0][j.name][1]
            pts[f.contact] = frame[1][f.name]
        return pts, dirs

    samples = [geometry_at(fr) for fr in at]
    reference_geo = geometry_at(ref)
    relations, comments = _relations(fingers, samples, reference_geo, opts, warnings)

    couplings = []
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
        couplings.append((c, [axis_ref(fingers, m) for m in members]))
    report["couplings"] = [{"follower": c.follower, "terms": [{"ratio": r, "joint": j} for r, j in c.terms],
                            "source": c.source, "line": c.line} for c, _ in couplings]
    report["notes"] = list(tree.notes)

    text = _write(tree, opts, report, fingers, relations, comments, couplings, palm)
    from .language.parser import parse_text

    hand = parse_text(text, f"<import of {tree.path}>")
    hand, text = _check_witness(hand, text, tree, opts, report, fingers, relations, comments, couplings, palm)
    witness = real_witness(hand, samples[0], opts.seed)
    report["fingers"] = [{"name": f.name, "tip": f.tip, "contact": f.contact, "contact_point": f.contact_how,
                          "joints": [{"kind": fj.kind, "point": fj.point, "sources": [j.name for j in fj.sources]}
                                     for fj in f.joints]} for f in fingers]
    report["relations"] = [{"text": r[0], "residual": r[1]} for r in relations]
    report["reference_only"] = [{"text": r[0], "residual": r[1]} for r in comments]
    return Imported(text, hand, witness, report, warnings)


def axis_ref(fingers: list[Finger], joint: str) -> str:
    """How a `couple` or `actuate` line names a source joint's axis."""
    for f in fingers:
        for fj in f.joints:
            for j, d in zip(fj.sources, fj.dirs):
                if j.name == joint:
                    return fj.point if len(fj.dirs) == 1 else f"{fj.point}:{d}"
    raise KeyError(joint)


def _line_span(line: int):
    from .errors import Span

    return Span(line=line, column=1, end_line=line, end_column=2) if line else Span(line=0, column=0, end_line=0, end_column=0)


def _meet(l1, l2) -> np.ndarray:
    """The midpoint of the common perpendicular of two lines (their meeting point)."""
    (p1, w1), (p2, w2) = l1, l2
    A = np.array([[w1 @ w1, -w1 @ w2], [w1 @ w2, -w2 @ w2]])
    b = np.array([(p2 - p1) @ w1, (p2 - p1) @ w2])
    s, t = np.linalg.lstsq(A, b, rcond=None)[0]
    return (p1 + s * w1 + p2 + t * w2) / 2


def _line_distance(l1, l2) -> float:
    (p1, w1), (p2, w2) = l1, l2
    n = np.cross(w1, w2)
    if np.linalg.norm(n) < 1e-9:
        return float(np.linalg.norm(np.cross(p2 - p1, w1)))
    return float(abs((p2 - p1) @ n) / np.linalg.norm(n))


def _angle(a, b) -> float:
    """Degrees between two lines' directions (0 to 90, sign ignored). (`norm(a)` is
    `sqrt(a·a)`, as numpy computes it, without its overhead: this is called per pair.)"""
    c = abs(a.dot(b)) / (math.sqrt(a.dot(a)) * math.sqrt(b.dot(b)))
    return float(np.degrees(np.arccos(min(1.0, c))))


def _angles(geos, names) -> tuple[np.ndarray, np.ndarray]:
    """The least and the greatest `_angle` between every two of the named directions over
    the geometries, as arrays (name, name). The same arithmetic as `_angle`, hence the same
    numbers: `vecdot` takes the dot product that `a.dot(b)` takes (BLAS's), where `U @ U.T`
    would sum in another order and change the last bits of the residuals printed."""
    lo = hi = None
    for g in geos:
        U = np.array([g[1][n] for n in names], float)
        norm = np.sqrt(np.vecdot(U, U))
        c = np.abs(np.vecdot(U[:, None], U[None])) / (norm[:, None] * norm[None])
        A = np.degrees(np.arccos(np.minimum(1.0, c)))
        lo, hi = (A, A) if lo is None else (np.minimum(lo, A), np.maximum(hi, A))
    return lo, hi


def _concurrent(sources: list[JointSpec], j: JointSpec, at, opts: Options) -> bool:
    """Does revolute j's axis meet the previous ones' at one point, at every configuration,
    without being parallel to them?"""
    for L, _ in at:
        prev = L[sources[0].name]
        if _angle(prev[1], L[j.name][1]) < opts.tol_deg or _line_distance(prev, L[j.name]) > opts.tol_m:
            return False
        if len(sources) == 2 and np.linalg.norm(_meet(prev, L[j.name]) - _meet(prev, L[sources[1].name])) > opts.tol_m:
            return False
    return True


# -- relations -------------------------------------------------------------------


def _relations(fingers, samples, reference, opts: Options, warnings):
    """Parallel classes and perpendicular pairs of directions (palm axes included), and
    lines between consecutive points of a finger parallel or perpendicular to its axes,
    each with its worst residual; relations true at the reference pose only, as comments."""
    dirs = list(samples[0][1])  # x, y, z first, then the joint axes in finger order
    tol = opts.tol_deg
    # worst angles over the configurations, of every two directions: parallel, perpendicular
    least, par = _angles(samples, dirs)
    perp = 90.0 - least
    ref_angle = _angles([reference], dirs)[0]
    classes: list[list[int]] = []
    class_of: dict[int, int] = {}
    for i in range(len(dirs)):  # the first class all of whose members it is parallel to
        near = sorted({class_of[j] for j in np.flatnonzero(par[i, :i] <= tol)})
        k = next((k for k in near if np.all(par[i, classes[k]] <= tol)), None)
        if k is None:
            k = len(classes)
            classes.append([])
        classes[k].append(i)
        class_of[i] = k
    kept, comments = [], []
    for c in classes:
        if len(c) > 1:
            kept.append((f"parallel {' '.join(dirs[i] for i in c)}", float(par[np.ix_(c, c)].max()), "angle"))
    # the worst over the members of two classes, for every two classes
    order = [i for c in classes for i in c]
    starts = np.cumsum([0] + [len(c) for c in classes[:-1]])
    worst = lambda M: np.maximum.reduceat(np.maximum.reduceat(M[np.ix_(order, order)], starts, axis=0), starts, axis=1)
    perp_c, par_c, perp_ref_c, par_ref_c = worst(perp), worst(par), worst(90.0 - ref_angle), worst(ref_angle)
    first = [dirs[c[0]] for c in classes]
    candidates = np.minimum(np.minimum(perp_c, perp_ref_c), par_ref_c) <= tol
    for ia, ib in zip(*np.nonzero(np.triu(candidates, 1))):  # in the order of the classes
        a, b = first[ia], first[ib]
        if a in PALM_AXES and b in PALM_AXES:
            continue
        if perp_c[ia, ib] <= tol:
            kept.append((f"perpendicular {a} {b}", float(perp_c[ia, ib]), "angle"))
        elif perp_ref_c[ia, ib] <= tol:
            comments.append((f"perpendicular {a} {b}", float(perp_c[ia, ib]), "angle"))
        if par_ref_c[ia, ib] <= tol:
            comments.append((f"parallel {a} {b}", float(par_c[ia, ib]), "angle"))
    classes = [[dirs[i] for i in c] for c in classes]
    rep = {d: c[0] for c in classes for d in c}
    # Points: a revolute or prismatic joint's point is only a point of its axis (the
    # model's joint origin; any other would do), so relations between such points say
    # nothing about the hand. The points that are the hand's own are the centres of
    # universal and spherical joints and the contacts: lines between those of a finger,
    # parallel or perpendicular to its axes or the palm's, and a contact on an axis.
    # (Within a finger only: lines between the knuckles of different fingers, fixed in the
    # palm, were measured to change no result on the real hands, and cost the witness much.)
    for f in fingers:
        mine = [fj.point for fj in f.joints if fj.kind in ("universal", "spherical")] + [f.contact]
        own = list(dict.fromkeys([rep[d] for fj in f.joints for d in fj.dirs] + list(PALM_AXES)))
        pairs = [(p, q) for i, p in enumerate(mine) for q in mine[i + 1:]]
        for p, q in pairs:
            if min(np.linalg.norm(g[0][q] - g[0][p]) for g in samples) < opts.tol_m:
                continue
            line = lambda g: g[0][q] - g[0][p]
            for d in own:
                par = max(_angle(line(g), g[1][d]) for g in samples)
                perp = max(90.0 - _angle(line(g), g[1][d]) for g in samples)
                if par <= opts.tol_deg:
                    kept.append((f"parallel line({p}, {q}) {d}", par, "angle"))
                elif perp <= opts.tol_deg:
                    kept.append((f"perpendicular line({p}, {q}) {d}", perp, "angle"))
        for fj in f.joints:
            for d in fj.dirs:
                dist = max(float(np.linalg.norm(np.cross(g[0][f.contact] - g[0][fj.point], g[1][d]))) for g in samples)
                if dist <= opts.tol_m:
                    warnings.append(f"contact {f.contact} of finger {f.name} lies on the axis {d} of its own joint"
                                    f" {fj.point}: that joint cannot move the contact, and the analysis degenerates;"
                                    " give the contact point with --tip BODY@x,y,z")
                    if fj.kind != "universal" and f"parallel line({fj.point}, {f.contact}) {rep[d]}" not in [k[0] for k in kept]:
                        kept.append((f"parallel line({fj.point}, {f.contact}) {rep[d]}", dist, "distance"))
    return kept, comments


# -- writing ---------------------------------------------------------------------


def _fmt_res(r: float, unit: str) -> str:
    return f"{r:.3g}°" if unit == "angle" else f"{r:.3g} m"


def _limits(j: JointSpec) -> str:
    if j.lower is None or j.upper is None:
        return "no limits"
    return f"range [{j.lower:.4g}, {j.upper:.4g}]"


def _write(tree: Tree, opts: Options, report, fingers, relations, comments, couplings, palm, note: str = "") -> str:
    import os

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
    for n in tree.notes:
        out.append(f"# note: {comment_text(n)}")
    if note:
        out.append(f"# note: {note}")
    name = re.sub(r"[^A-Za-z0-9 _.+-]", "_", tree.name) or "imported"
    out.append(f'hand "{name}" {{')
    for f in fingers:
        out.append(f"    finger {f.name} {{    # {comment_text(palm)} -> {comment_text(' -> '.join(f.bodies))}")
        for fj in f.joints:
            src = "; ".join(f"{comment_text(j.name)} ({j.kind}, {_limits(j)})" for j in fj.sources)
            if fj.kind == "universal":
                out.append(f"        universal {fj.point} along {fj.dirs[0]}, {fj.dirs[1]}    # {src}")
                if len(fj.dirs) == 3:  # a third axis through the same point stays actuable
                    out.append(f"        revolute {fj.point} along {fj.dirs[2]}    # through the same point")
            elif fj.kind == "spherical":
                out.append(f"        spherical {fj.point}    # {src}")
            else:
                out.append(f"        {fj.kind} {fj.point} along {fj.dirs[0]}    # {src}")
        cp = ", ".join(f"{v:.4g}" for v in f.contact_point)
        out.append(f"        contact {f.contact} {opts.contact}    # {comment_text(f.contact_how)}: ({cp})")
        out.append("    }")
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
    out.append("}")
    return "\n".join(out) + "\n"


def _check_witness(hand, text, tree, opts, report, fingers, relations, comments, couplings, palm):
    """The relations must admit generic random geometry (the certificate's witness). Where
    the point relations defeat it, they are kept as comments instead, and the file says so."""
    from .certificate.witness import admits_witness
    from .language.parser import parse_text

    if not any("line(" in r[0] for r in relations):
        return hand, text  # directions alone: the witness's solve handles them (and is the analysis's cost)
    if all(admits_witness(hand, seed) for seed in (0, 1, 2)):  # the certificate's seeds
        return hand, text
    direction_only = [r for r in relations if "line(" not in r[0]]
    dropped = [r for r in relations if "line(" in r[0]]
    text = _write(tree, opts, report, fingers, direction_only, comments + dropped, couplings, palm,
                  note="relations between points are comments: with them no generic witness geometry was found")
    hand = parse_text(text, f"<import of {tree.path}>")
    relations[:] = direction_only
    return hand, text


def real_witness(hand, geo, seed: int = 0):
    """A Witness holding the imported geometry at the grasp configuration: each parallel
    class takes the real direction of one member (a palm axis where it has one)."""
    from .certificate.witness import Witness
    from .language.validate import declared_names, geometry

    pts, dirs = geo
    g = geometry(hand)
    classes: dict[tuple, list[tuple]] = {}
    for k in g.order:
        classes.setdefault(g.find(k), []).append(k)
    vectors = {}
    for r, members in classes.items():
        pick = next((m for m in members if m[0] == "name" and m[1] in PALM_AXES), None) \
            or next((m for m in members if m[0] == "name"), None) or members[0]
        if pick[0] == "name":
            v = dirs[pick[1]]
        else:
            v = pts[pick[2]] - pts[pick[1]]
        vectors[r] = v / np.linalg.norm(v)
    rng = np.random.default_rng(seed)
    points, _ = declared_names(hand)
    normals, tangents = {}, {}
    for f in hand.fingers:
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        a = np.cross(n, rng.normal(size=3))
        a /= np.linalg.norm(a)
        normals[f.contact.name], tangents[f.contact.name] = n, (a, np.cross(n, a))
    return Witness(hand, -1, {p: np.asarray(pts[p], float) for p in points}, vectors, normals, tangents, {}, g)
