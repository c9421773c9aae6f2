"""A robot model's kinematics as `dexgroup import` reads it: the bodies in order, each joint's
motion, the forward kinematics at a configuration and random configurations within the limits;
the palm, the tips and the fingers between them; and the architectural relations between the
joints' axes that hold at every sampled configuration."""

from __future__ import annotations

import math

import numpy as np

from ..certificate import lie
from ..errors import DexgroupError, did_you_mean
from .files import Body, JointSpec, Tree

PALM_AXES = ("x", "y", "z")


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
    T: dict = {}
    lines: dict = {}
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
    parent = tree.bodies[body].parent
    while parent is not None:
        out.append(parent)
        parent = tree.bodies[parent].parent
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


def structure(tree: Tree, opts, report: dict) -> tuple[str, list[tuple[str, np.ndarray | str | None]]]:
    """The palm and the tips, per the options or the defaults, with what was skipped."""
    path = tree.path
    for name, _ in opts.tips:
        if name not in tree.bodies:
            raise DexgroupError(f"tip {name}: no body or link is called '{name}'{did_you_mean(name, tree.bodies)}"
                                f"{_candidates(tree)}", path="<tip>", label="missing-body")
    if opts.palm is not None and opts.palm not in tree.bodies:
        raise DexgroupError(f"palm {opts.palm}: no body or link is called '{opts.palm}'"
                            f"{did_you_mean(opts.palm, tree.bodies)}", path="<palm>", label="missing-body")
    children = tree.children()
    if opts.tips:
        tips = list(opts.tips)
    else:
        ends = {b for c in tree.closures for b in (c.body1, c.body2)}  # a loop's end is no fingertip
        leaves = [n for n in _topological(tree) if not children[n] and n not in ends]
        top = opts.palm or tree.root
        cands = [n for n in leaves if any(_moving(tree.bodies[b]) for b in _between(tree, top, n))]
        palm = opts.palm
        for _ in range(len(tree.bodies)):  # the palm is where the tips' chains meet; repeat as leaves drop out
            if not cands:
                break
            palm = opts.palm or _lca(tree, cands)
            keep = [n for n in cands if any(_moving(tree.bodies[b]) for b in _between(tree, palm, n))]
            keep = [n for n in keep if not _rides_on(tree, palm, n, keep)]
            if keep == cands:
                break
            cands = keep
        skipped = [n for n in leaves if n not in cands]
        report["skipped_leaves"] = [{"body": n, "why": "no moving joint between it and the palm (a virtual frame)"
                                     if not any(_moving(tree.bodies[b]) for b in _between(tree, palm, n)) else
                                     "no moving joint of its own: it moves with another tip's chain (a frame on a link)"}
                                    for n in skipped] + [
            {"body": n, "why": "an end of a loop an equality closes"} for n in _topological(tree)
            if not children[n] and n in ends]
        tips = [(n, None) for n in cands]
    if not tips:
        raise DexgroupError("no fingertips: no leaf body has a moving joint between it and the palm; name them with"
                            " --tip BODY", path=path, label="no-fingers")
    palm = opts.palm or (_lca(tree, [t for t, _ in tips]) if len(tips) > 1 else _first_moving_parent(tree, tips[0][0]))
    for t, _ in tips:
        if t == palm or palm not in _path_up(tree, t):
            raise DexgroupError(f"tip '{t}' is not below the palm '{palm}'{_candidates(tree, palm)}", path=path,
                                label="bad-tip")
    report["palm"] = palm
    report["left_out"] = [{"joint": j.name, "kind": j.kind, "body": b}
                          for b in reversed(_path_up(tree, palm)) for j in tree.bodies[b].joints]
    return palm, tips


def _moving_joints(tree: Tree, top: str, body: str) -> set[str]:
    return {j.name for b in _between(tree, top, body) for j in tree.bodies[b].joints if j.kind != "fixed"}


def _rides_on(tree: Tree, palm: str, leaf: str, leaves: list[str]) -> bool:
    """Does every moving joint below the palm that moves `leaf` move another of the leaves too,
    which has more (or, of two on one link, comes first)? Then the leaf is a frame on that
    leaf's chain (on a shared link, or beside its tip), not a fingertip of its own."""
    mine = _moving_joints(tree, palm, leaf)
    for other in leaves:
        if other != leaf:
            theirs = _moving_joints(tree, palm, other)
            if mine < theirs or (mine == theirs and leaves.index(other) < leaves.index(leaf)):
                return True
    return False


def _candidates(tree: Tree, top: str | None = None) -> str:
    """The leaf bodies with a moving joint between them and `top` (the root): the fingertips to
    choose from, as a clause of a message."""
    children = tree.children()
    top = top or tree.root
    leaves = [n for n in _topological(tree) if not children[n]
              and any(_moving(tree.bodies[b]) for b in _between(tree, top, n))]
    if not leaves:
        return ""
    shown = ", ".join(leaves[:12]) + (f" and {len(leaves) - 12} more" if len(leaves) > 12 else "")
    return f"; the candidate fingertips (leaf bodies below {top} with a moving joint between) are {shown}"


def _first_moving_parent(tree: Tree, tip: str) -> str:
    """With one tip, the palm is the body above its chain's first moving joint."""
    up = _path_up(tree, tip)
    for b in reversed(up):
        parent = tree.bodies[b].parent
        if _moving(tree.bodies[b]) and parent is not None:  # (a moving body has a joint to its parent)
            return parent
    return tree.root


# -- relations -------------------------------------------------------------------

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
    lo: np.ndarray | None = None
    hi: np.ndarray | None = None
    for g in geos:
        U = np.array([g[1][n] for n in names], float)
        norm = np.sqrt(np.vecdot(U, U))
        c = np.abs(np.vecdot(U[:, None], U[None])) / (norm[:, None] * norm[None])
        A = np.degrees(np.arccos(np.minimum(1.0, c)))
        lo, hi = (A, A) if lo is None or hi is None else (np.minimum(lo, A), np.maximum(hi, A))
    assert lo is not None and hi is not None, "no geometry"
    return lo, hi


def _concurrent(sources: list[JointSpec], j: JointSpec, at, opts) -> bool:
    """Does revolute j's axis meet the previous ones' at one point, at every configuration,
    without being parallel to them?"""
    for L, _ in at:
        prev = L[sources[0].name]
        if _angle(prev[1], L[j.name][1]) < opts.tol_deg or _line_distance(prev, L[j.name]) > opts.tol_m:
            return False
        if len(sources) == 2 and np.linalg.norm(_meet(prev, L[j.name]) - _meet(prev, L[sources[1].name])) > opts.tol_m:
            return False
    return True


def _relations(fingers, samples, reference, opts, warnings):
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

    def worst(M):
        return np.maximum.reduceat(np.maximum.reduceat(M[np.ix_(order, order)], starts, axis=0), starts, axis=1)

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
            for d in own:
                par = max(_angle(g[0][q] - g[0][p], g[1][d]) for g in samples)
                perp = max(90.0 - _angle(g[0][q] - g[0][p], g[1][d]) for g in samples)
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
