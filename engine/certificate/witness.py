"""Witness geometry: random numbers that satisfy a hand's relations and nothing more.

Every parallel class of the knowledge base gets one unit vector (the palm's x,
y, z are the frame's axes), every point a position. Declared perpendicularity
and `line(P, Q)` memberships are solved for by least squares from a seeded
random start, which lands on a generic point of the set of geometries the
relations allow. A witness that happens to satisfy a relation the hand did
not declare (two classes parallel, a perpendicularity, coincident points) is
drawn again, so that whatever holds at the witness holds for the hand.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..algebra.geometry import PALM, Geometry
from ..algebra.terms import Cross, Dir, LineDir, Pt
from ..derivation.hand_terms import finger_term
from ..errors import DexgroupError, Note
from ..hand.model import DirectionName, Hand
from ..language.validate import declared_names, geometry
from . import lie
from .chains import chain
from .solve import gauss_newton

GENERIC_TOL = 1e-3  # a witness closer than this to an undeclared coincidence is redrawn
SOLVE_TOL = 1e-10


@dataclass
class Witness:
    """Numeric geometry for one hand: points, class directions, contact frames."""

    hand: Hand
    seed: int
    points: dict[str, np.ndarray]
    class_vectors: dict[tuple, np.ndarray]  # root key of a parallel class -> unit vector
    normals: dict[str, np.ndarray]  # contact point -> unit normal
    tangents: dict[str, tuple[np.ndarray, np.ndarray]]  # contact point -> two tangent axes
    pitches: dict[str, float]  # symbolic helical pitches -> a generic value
    geometry: Geometry = field(repr=False)
    # What is derived from the witness and asked for again and again (the identification's
    # named geometry), computed once: a witness is not modified once it is made.
    derived: dict = field(default_factory=dict, repr=False, compare=False)

    def point(self, p: Pt | str) -> np.ndarray:
        return self.points[p.name if isinstance(p, Pt) else p]

    def direction(self, d) -> np.ndarray:
        if isinstance(d, LineDir):
            return _unit(self.points[d.q] - self.points[d.p])
        if isinstance(d, Cross):
            return _unit(np.cross(self.direction(Dir(d.u)), self.direction(Dir(d.v))))
        key = ("name", d.name)
        if self.geometry.knows(DirectionName(name=d.name)):
            return self.class_vectors[self.geometry.find(key)]
        raise KeyError(f"unknown direction {d.name}")


@dataclass
class Valuation:
    """Numbers for the variables of a rule: what a property test instantiates.

    Offers what `numeric` reads of a Witness: point(), direction(), tangents, pitches."""

    points: dict[str, np.ndarray]
    directions: dict[str, np.ndarray]
    tangents: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    pitches: dict[str, float] = field(default_factory=dict)

    def point(self, p) -> np.ndarray:
        return self.points[p.name if isinstance(p, Pt) else p]

    def direction(self, d) -> np.ndarray:
        if isinstance(d, LineDir):
            return _unit(self.points[d.q] - self.points[d.p])
        if isinstance(d, Cross):
            return _unit(np.cross(self.directions[d.u], self.directions[d.v]))
        return self.directions[d.name]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


@lru_cache(maxsize=256)
def make_witness(hand: Hand, seed: int = 0, attempts: int = 100, layout: str = "random") -> Witness:
    """The hand's witness for a seed (cached: a witness is never modified). With layout="hand"
    the points are drawn about the places of a hand instead of anywhere (`hand_layout`): as
    generic, and for a picture that looks like a hand."""
    return _make_witness(hand, seed, attempts, layout=layout)


LAYOUT_SPREAD = 0.12  # how far a point of the "hand" layout is drawn from its place


def hand_layout(hand: Hand) -> dict[str, np.ndarray]:
    """Where the points of a hand would be: the fingers around the palm's origin, one side of
    the palm (z > 0), each rising and bending in towards the object, its contact near the
    others'; finger i of n at angle 2πi/n about z."""
    places: dict[str, np.ndarray] = {}
    n = len(hand.fingers)
    for i, f in enumerate(hand.fingers):
        phi = 2 * np.pi * i / n
        out = np.array([np.cos(phi), np.sin(phi), 0.0])
        m = len(f.joints)
        for k, j in enumerate(f.joints):
            if j.point is not None:
                rise = np.array([0.0, 0.0, 1.6 * (k + 0.5) / (m + 1)])
                places.setdefault(j.point, (1 - 0.45 * k / max(m, 1)) * out + rise)
        places.setdefault(f.contact.name, 0.35 * out + np.array([0, 0, 1.7]))
    return places


def _spot(places: dict | None, name: str, rng) -> np.ndarray:
    """A random point: anywhere (standard normal), or near its place in the layout."""
    x = rng.normal(size=3)
    return x if places is None or name not in places else places[name] + LAYOUT_SPREAD * x


def admits_witness(hand: Hand, seed: int = 0, attempts: int = 100) -> bool:
    """Does `make_witness(hand, seed)` find generic geometry, rather than raise? The same
    draws, stopping at the first generic one instead of looking on for one that is also
    well conditioned (which, with many fingers, takes many draws)."""
    try:
        _make_witness(hand, seed, attempts, condition=0.0)
        return True
    except DexgroupError:
        return False


def _make_witness(hand: Hand, seed: int, attempts: int, condition: float | None = None,
                  layout: str = "random") -> Witness:
    condition = CONDITION if condition is None else condition
    places = hand_layout(hand) if layout == "hand" else None
    g = geometry(hand)
    points, _ = declared_names(hand)
    rng = np.random.default_rng(seed)
    last_problem, best = "", None
    for _ in range(attempts):
        w, problem, ratio = _draw(hand, g, list(points), rng, seed, places)
        if w is not None:
            if ratio >= condition:
                return w
            if best is None or ratio > best[0]:
                best = (ratio, w)
        last_problem = problem
    if best is not None:
        return best[1]  # generic, though less well conditioned than we like
    raise DexgroupError(
        f"no geometry satisfies the relations of this hand ({last_problem})",
        path=hand.path,
        span=hand.span,
        label="contradiction",
        notes=[Note(f"`{r}`", r.span) for r in hand.relations],
    )


def _draw(hand: Hand, g: Geometry, point_names: list[str], rng, seed: int, places: dict | None = None):
    roots = g.roots()
    fixed = {}
    for i, name in enumerate(PALM):
        fixed[g.find(("name", name))] = np.eye(3)[i]
    free_roots = [r for r in roots if r not in fixed]
    lines = g.lines()
    line_points = sorted({p for k in lines for p in k[1:]})
    n_dir, n_pt = 3 * len(free_roots), 3 * len(line_points)

    def unpack(x):
        vec = dict(fixed)
        for i, r in enumerate(free_roots):
            vec[r] = x[3 * i : 3 * i + 3]
        pts = {p: x[n_dir + 3 * i : n_dir + 3 * i + 3] for i, p in enumerate(line_points)}
        return vec, pts

    perps = g.perpendicular_pairs()

    def residuals(x):
        vec, pts = unpack(x)
        out = [np.dot(vec[r], vec[r]) - 1.0 for r in free_roots]
        out += [np.dot(vec[a], vec[b]) for a, b in perps]
        for k in lines:
            d = pts[k[2]] - pts[k[1]]
            out.extend(np.cross(d / max(np.linalg.norm(d), 1e-9), vec[g.find(k)]))
        return np.array(out) if out else np.zeros(1)

    index = {r: 3 * i for i, r in enumerate(free_roots)}  # where each free direction sits in x
    at = {p: n_dir + 3 * i for i, p in enumerate(line_points)}

    def jacobian(x):
        """The residuals' derivatives, in closed form (finite differences cost 2n solves)."""
        vec, pts = unpack(x)
        rows = []
        for r in free_roots:
            row = np.zeros(x.size)
            row[index[r] : index[r] + 3] = 2 * vec[r]
            rows.append(row)
        for a, b in perps:
            row = np.zeros(x.size)
            if a in index:
                row[index[a] : index[a] + 3] += vec[b]
            if b in index:
                row[index[b] : index[b] + 3] += vec[a]
            rows.append(row)
        for k in lines:
            d = pts[k[2]] - pts[k[1]]
            n = max(np.linalg.norm(d), 1e-9)
            dhat, v = d / n, vec[g.find(k)]
            block = np.zeros((3, x.size))
            if g.find(k) in index:  # ∂(d̂ × v)/∂v = [d̂]×
                i = index[g.find(k)]
                block[:, i : i + 3] = lie.hat(dhat)
            dd = -lie.hat(v) @ (np.eye(3) - np.outer(dhat, dhat)) / n  # ∂(d̂ × v)/∂d
            block[:, at[k[2]] : at[k[2]] + 3] += dd
            block[:, at[k[1]] : at[k[1]] + 3] -= dd
            rows.extend(block)
        return np.array(rows) if rows else np.zeros((1, x.size))

    x0 = rng.normal(size=n_dir + n_pt)
    if places is not None:  # the points on lines start near their places
        for i, p in enumerate(line_points):
            if p in places:
                k = n_dir + 3 * i
                x0[k : k + 3] = places[p] + LAYOUT_SPREAD * x0[k : k + 3]
    if n_dir + n_pt:
        x = gauss_newton(residuals, x0, jacobian, _blocks(free_roots, perps, lines, g, index, at))
        r = residuals(x)
        if not np.all(np.isfinite(r)) or np.max(np.abs(r)) > SOLVE_TOL:
            return None, "the least-squares solve did not reach zero residual", 0.0
    else:
        x = x0
    vec, pts = unpack(x)
    vec = {r: _unit(v) for r, v in vec.items()}
    points = {p: _spot(places, p, rng) for p in point_names}
    points.update({p: np.array(v) for p, v in pts.items()})
    normals, tangents = {}, {}
    for f in hand.fingers:
        c = f.contact
        n = vec[g.find(c.normal.key)] if c.normal is not None else _unit(rng.normal(size=3))
        normals[c.name] = n
        if c.along is not None:
            a = vec[g.find(c.along.key)]
        else:
            a = _unit(np.cross(n, rng.normal(size=3)))
        tangents[c.name] = (a, np.cross(n, a))
    pitches = {
        j.pitch: float(rng.uniform(0.2, 1.0)) for j in hand.all_joints() if isinstance(j.pitch, str)
    }
    w = Witness(hand, seed, points, vec, normals, tangents, pitches, g)
    # points that a solved line or a contact frame depends on stay as they are
    kept = set(line_points) | {p for f in hand.fingers for d in (f.contact.normal, f.contact.along)
                               if d is not None and d.key[0] == "line" for p in d.key[1:]}
    ratio = _repair(w, kept, rng, places)

    # Nothing more than declared: classes pairwise non-parallel, undeclared pairs not
    # perpendicular, points apart. The tolerance shrinks with the number of pairs, so
    # that a random draw passes with a probability that does not fall with the hand's
    # size; an exact coincidence of the solve (~1e-10) stays far below it.
    V = np.array([vec[r] for r in roots]).reshape(-1, 3)
    tol = GENERIC_TOL * min(1.0, 100 / max(1, len(roots) * (len(roots) - 1) // 2))
    cos = np.abs(V @ V.T)
    for a, b in zip(*np.nonzero(np.triu(1 - np.minimum(cos, 1.0) < tol**2 / 2, 1))):  # sin < tol
        return None, f"{g.term(roots[a])} came out parallel to {g.term(roots[b])}", 0.0
    for a, b in zip(*np.nonzero(np.triu(cos < tol, 1))):
        if not g.perpendicular_classes(roots[a], roots[b]):
            return None, f"{g.term(roots[a])} came out perpendicular to {g.term(roots[b])}", 0.0
    names = list(points)
    X = np.array([points[p] for p in names]).reshape(-1, 3)
    tol = GENERIC_TOL * min(1.0, 100 / max(1, len(names) * (len(names) - 1) // 2))
    for p, q in zip(*np.nonzero(np.triu(np.linalg.norm(X[:, None] - X[None], axis=2) < tol, 1))):
        return None, f"points {names[p]} and {names[q]} came out coincident", 0.0
    return w, "", ratio


def _blocks(free_roots, perps, lines, g: Geometry, index, at) -> list[tuple[np.ndarray, np.ndarray]]:
    """The residuals (rows) and unknowns (columns) of `_draw`'s system that form independent
    blocks: unknowns are joined when one residual involves both (a perpendicularity its two
    free directions, a `line(P, Q)` its points and its class). The palm's axes are constants
    and join nothing, so the fingers of a hand usually solve apart."""
    parent: dict = {}

    def find(k):
        while parent.setdefault(k, k) != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    rows: list[list] = []  # the unknowns of each residual row, in `residuals`' order
    rows += [[("d", r)] for r in free_roots]
    rows += [[("d", r) for r in pair if r in index] for pair in perps]
    for k in lines:
        rows += [[("p", k[1]), ("p", k[2])] + ([("d", g.find(k))] if g.find(k) in index else [])] * 3
    for keys in rows:
        for k in keys[1:]:
            parent[find(k)] = find(keys[0])
    cols: dict = {}
    for kind, r in [("d", r) for r in free_roots] + [("p", p) for p in at]:
        start = index[r] if kind == "d" else at[r]
        cols.setdefault(find((kind, r)), []).extend(range(start, start + 3))
    members: dict = {}
    for i, keys in enumerate(rows):
        if keys:  # a row of constants only (two palm axes) moves nothing
            members.setdefault(find(keys[0]), []).append(i)
    return [(np.array(members.get(b, []), dtype=int), np.array(c)) for b, c in cols.items()]


CONDITION = 0.02  # smallest / largest nonzero singular value of each finger's twists


def _finger_conditioning(f, w: Witness) -> float:
    """Generic is not enough for numerics: a finger whose axes nearly line up with
    its contact has a Jacobian so ill-conditioned that the least squares deciding
    membership lose their way. Such a draw is generic but unlucky. Returns the
    finger's smallest / largest nonzero singular value."""
    s = np.linalg.svd(chain(finger_term(f), w), compute_uv=False)
    s = s[s > 1e-8 * max(s[0], 1.0)] if s.size else s
    return s[-1] / s[0] if s.size else 1.0


REPAIRS = 30  # redraws of one finger's own points before the whole draw is redone


def _repair(w: Witness, kept: set[str], rng, places: dict | None = None) -> float:
    """Redraw the own points of each finger not comfortably conditioned (points no
    relation and no other finger mentions), finger by finger, keeping the best
    draw; returns the worst finger's conditioning. Redrawing the whole witness
    instead succeeds with a probability that falls geometrically with the number
    of fingers (each is unlucky about a third of the time): a 20-finger witness
    took seconds to minutes."""
    owners: dict[str, int] = {}
    for f in w.hand.fingers:
        for p in {j.point for j in f.joints if j.point is not None} | {f.contact.name}:
            owners[p] = owners.get(p, 0) + 1
    worst = 1.0
    for f in w.hand.fingers:
        ratio = _finger_conditioning(f, w)
        own = sorted(p for p in {j.point for j in f.joints if j.point is not None} | {f.contact.name}
                     if owners[p] == 1 and p not in kept)
        others = np.array([v for p, v in w.points.items() if p not in own]).reshape(-1, 3)
        for _ in range(REPAIRS if own else 0):
            if ratio >= 2 * CONDITION:  # comfortably, not just at the threshold
                break
            new = {p: _spot(places, p, rng) for p in own}
            pts = np.array(list(new.values()))
            near = np.linalg.norm(np.vstack([others, pts])[None] - pts[:, None], axis=2)
            near[:, len(others):] += np.eye(len(pts))  # a point is not near itself
            if near.min() < GENERIC_TOL:
                continue
            old = {p: w.points[p] for p in own}
            w.points.update(new)
            r = _finger_conditioning(f, w)
            if r > ratio:
                ratio = r
            else:
                w.points.update(old)
        worst = min(worst, ratio)
    return worst


def given_witness(hand: Hand, points: dict, directions: dict, seed: int = 0) -> Witness:
    """A Witness holding given geometry, not drawn: a model's own (`Hand.coordinates`, the import's).
    Each parallel class takes the direction of one member (a palm axis where it has one, else a
    named direction, else a `line(P, Q)`'s); the points are as given; a contact's frame is its
    declared normal and tangent, else drawn from `seed` (a point contact's does not matter)."""
    g = geometry(hand)
    directions = {**dict(zip(PALM, np.eye(3))), **directions}  # the palm's frame is the coordinates'
    classes: dict[tuple, list[tuple]] = {}
    for k in g.order:
        classes.setdefault(g.find(k), []).append(k)
    rng = np.random.default_rng(seed)

    def vector(m) -> np.ndarray:
        return np.asarray(directions[m[1]] if m[0] == "name" else
                          np.asarray(points[m[2]], float) - np.asarray(points[m[1]], float), float)

    vectors = {}
    for r, members in classes.items():
        ordered = sorted(members, key=lambda m: (m[0] != "name" or m[1] not in PALM, m[0] != "name"))
        # a line(P, Q) whose points are at one place (a contact on a joint's point) has no direction
        v = next((x for x in map(vector, ordered) if np.linalg.norm(x) > 1e-12), None)
        vectors[r] = _unit(v if v is not None else rng.normal(size=3))
    names, _ = declared_names(hand)
    normals, tangents = {}, {}
    for f in hand.fingers:
        c = f.contact
        n = vectors[g.find(c.normal.key)] if c.normal is not None else _unit(rng.normal(size=3))
        a = vectors[g.find(c.along.key)] if c.along is not None else _unit(np.cross(n, rng.normal(size=3)))
        normals[c.name], tangents[c.name] = n, (a, np.cross(n, a))
    pitches = {j.pitch: float(rng.uniform(0.2, 1.0)) for f in hand.fingers for j in f.joints
               if isinstance(j.pitch, str)}
    return Witness(hand, -1, {p: np.asarray(points[p], float) for p in names}, vectors, normals, tangents, pitches, g)


@lru_cache(maxsize=64)
def model_witness(hand: Hand) -> Witness | None:
    """The witness at the hand's own coordinates (a model's geometry at its posture), or None."""
    c = hand.coordinates
    if c is None:
        return None
    return given_witness(hand, {p: np.array(v) for p, v in c.points}, {d: np.array(v) for d, v in c.directions})
