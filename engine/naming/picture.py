"""A set's tangent space at the grasp in the hand's own terms: the hand's named geometry at a
witness (points, one direction per parallel class, line(P, Q), cross(u, v), pitches), the
subgroups over it whose Lie algebra lies in the space, and the space as screws (pitch and axis,
named where the axis is a named line): what `identify` searches over, and what it prints for a
set it cannot name.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from ..algebra.terms import Cross, Dir, LineDir, Pitch, Pt, Sub, Term, sub
from ..certificate import lie
from ..certificate.chains import chain, generators
from ..certificate.witness import Witness
from ..hand.model import Hand
from ..language.validate import declared_names

TOL = 1e-7  # a twist lies in a space when its residual is below TOL (relative)


@dataclass(frozen=True)
class Named:
    """The hand's names at a witness: points, directions (one per class), pitches."""

    points: dict[str, np.ndarray]
    directions: list[tuple[object, np.ndarray]]  # (Dir | LineDir | Cross, unit vector)
    pitches: list[tuple[Pitch, float]]


def named_geometry(hand: Hand, w: Witness) -> Named:
    if ("named", hand) not in w.derived:
        w.derived["named", hand] = _named_geometry(hand, w)
    return w.derived["named", hand]


def _named_geometry(hand: Hand, w: Witness) -> Named:
    g = w.geometry
    points = {p: w.points[p] for p in declared_names(hand)[0] if p in w.points}
    dirs: list[tuple[object, np.ndarray]] = []
    V = np.zeros((0, 3))  # the vectors of dirs, stacked: one cross product per call, not per pair

    def add(term, vec):
        nonlocal V
        vec = vec / np.linalg.norm(vec)
        if not len(V) or np.min(np.linalg.norm(np.cross(V, vec), axis=1)) > 1e-9:
            dirs.append((term, vec))
            V = np.vstack([V, vec])

    for cls in g.classes():  # one direction per parallel class, as the derivation writes it
        r = g.representative(cls[0])
        term = Dir(r.name) if hasattr(r, "name") else LineDir(r.p, r.q)
        add(term, w.direction(term))
    names = [t for t, _ in dirs if isinstance(t, Dir)]
    for p, q in combinations(sorted(points), 2):
        if np.linalg.norm(points[q] - points[p]) > 1e-9:
            add(LineDir(p, q), points[q] - points[p])
    for u, v in combinations(names, 2):
        c = np.cross(w.direction(u), w.direction(v))
        if np.linalg.norm(c) > 1e-9:
            add(Cross(u.name, v.name), c)
    pitches = sorted({(Pitch(k), val) for k, val in w.pitches.items()}, key=lambda x: str(x[0]))
    numeric = {j.pitch for f in hand.fingers for j in f.joints if isinstance(getattr(j, "pitch", None), float)}
    pitches += [(Pitch(float(h)), float(h)) for h in sorted(numeric)]  # type: ignore[arg-type, type-var]
    return Named(points, dirs, pitches)


def _contained(basis: np.ndarray, Q: np.ndarray) -> bool:
    """Does the column space of `basis` lie in the space with orthonormal basis Q?"""
    if basis.size == 0:
        return True
    r = basis - Q @ (Q.T @ basis)
    return float(np.max(np.linalg.norm(r, axis=0) / np.maximum(np.linalg.norm(basis, axis=0), 1e-300))) < TOL


def algebra(s: Term, w) -> np.ndarray:
    C = chain(s, w)
    return lie.span(C.T) if C.size else np.zeros((6, 0))


def subgroups_in(T: np.ndarray, hand: Hand, w: Witness, kinds: tuple[str, ...] | None = None) -> list[Sub]:
    """Hervé's subgroups over the named geometry whose Lie algebra lies in T, without repeats
    (two names of one subgroup, such as R(C1, line(C1,C3)) and R(C3, line(C1,C3)), count once;
    the first name, in the order below, is kept)."""
    Q = lie.span(T)
    named = named_geometry(hand, w)
    cands: list[Sub] = []
    pts = sorted(named.points)
    for kind in ("T3", "D"):
        cands.append(sub(kind))
    for d, _ in named.directions:
        cands += [Sub("X", (d,)), Sub("G", (d,)), Sub("P", (d,)), Sub("T", (d,))]
        cands += [Sub("Y", (d, h)) for h, _ in named.pitches]
    for p in pts:
        cands.append(Sub("S", (Pt(p),)))
        for d, _ in named.directions:
            cands += [Sub("C", (Pt(p), d)), Sub("R", (Pt(p), d))]
            cands += [Sub("H", (Pt(p), d, h)) for h, _ in named.pitches]

    if kinds is not None:
        cands = [c for c in cands if c.kind in kinds]
    cands = [c for c in cands if c.dim <= T.shape[1]]
    gens = [generators(c, w) for c in cands]
    # Every generator against T at once (thousands of them over a four-finger hand's points
    # and lines): a generator lies in T when its residual off T is below TOL, relatively.
    X = np.array([x for g in gens for x in g]).reshape(-1, 6)
    r = X - (X @ Q) @ Q.T
    inside = np.linalg.norm(r, axis=1) / np.maximum(np.linalg.norm(X, axis=1), 1e-300) < TOL
    ends = np.cumsum([len(g) for g in gens])
    out, seen = [], set()
    for c, g, end in zip(cands, gens, ends):
        if not inside[end - len(g) : end].all():
            continue
        a = algebra(c, w)
        key = tuple(np.round(a @ a.T, 6).ravel())  # the orthogonal projector names the space
        if key in seen:
            continue
        seen.add(key)
        out.append(c)
    return out


@dataclass(frozen=True)
class Screw:
    """One twist of the tangent space: its pitch and axis, named where that is possible."""

    twist: tuple[float, ...]
    pitch: float | None  # None for a translation (infinite pitch)
    point: tuple[float, float, float] | None  # a point of the axis (None for a translation)
    direction: tuple[float, float, float]
    name: str | None  # "rotation about the line through C1 and C3", or None

    def describe(self) -> str:
        if self.name:
            return self.name
        d = ", ".join(f"{x:.3f}" for x in self.direction)
        if self.pitch is None:
            return f"translation along ({d}) at the witness"
        p = ", ".join(f"{x:.3f}" for x in self.point or ())
        what = "rotation" if abs(self.pitch) < 1e-9 else f"screw of pitch {self.pitch:.4g}"
        return f"{what} about the axis through ({p}) along ({d}) at the witness"

    def to_json(self) -> dict:
        return {"pitch": self.pitch, "point": self.point, "direction": self.direction,
                "named": self.name, "text": self.describe()}


def _screw(xi: np.ndarray) -> tuple[float | None, np.ndarray | None, np.ndarray]:
    k = int(np.argmax(np.abs(xi)))
    xi = xi if xi[k] > 0 else -xi  # one sign for a line: its largest component positive
    w, v = xi[:3], xi[3:]
    nw = float(np.linalg.norm(w))
    if nw < 1e-9 * max(float(np.linalg.norm(v)), 1.0):
        return None, None, v / np.linalg.norm(v)
    return float(w @ v / nw**2), np.cross(w, v) / nw**2, w / nw


def _partial_name(h, p, d, named: Named) -> str | None:
    """A screw off the named lines, named as far as its axis allows: a named point on it, or
    its direction, with the rest in coordinates at the witness."""
    dn = _direction_name(d, named)

    def coords(v) -> str:
        return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"

    if h is None:
        return f"translation along {dn}" if dn is not None else None
    what = "rotation" if abs(h) < 1e-9 else f"screw of pitch {h:.4g}"
    on = [n for n, q in sorted(named.points.items()) if np.linalg.norm(np.cross(q - p, d)) < 1e-7]
    if on and dn is not None:
        return f"{what} about the axis through {on[0]} along {dn}"
    if on:
        return f"{what} about an axis through {on[0]} along {coords(d)} at the witness"
    if dn is not None:
        return f"{what} about an axis along {dn} through {coords(p)} at the witness"
    return None


def _direction_name(d, ascii_names: Named) -> object | None:
    for term, vec in ascii_names.directions:
        if np.linalg.norm(np.cross(vec, d)) < 1e-7:
            return term
    return None


def _describe_named(s: Sub) -> str:
    k, a = s.kind, s.args

    def line(p, d):
        if isinstance(d, LineDir) and p.name in (d.p, d.q):
            return f"the line through {d.p} and {d.q}"
        return f"the axis through {p} along {d}"

    if k == "R":
        return f"rotation about {line(a[0], a[1])}"
    if k == "T":
        return f"translation along {a[0]}"
    if k == "H":
        return f"screw of pitch {a[2]} about {line(a[0], a[1])}"
    return str(s)


def principal_screws(B: np.ndarray) -> np.ndarray:
    """The principal screws of the screw system spanned by B's columns (none a translation):
    the twists where the pitch h(ξ) = ω·v / ω·ω is stationary, in increasing pitch, as unit
    twists. Unlike an orthonormal basis from an SVD, which any rotation of equal singular
    values leaves as good, they belong to the system, not to the basis that describes it
    (Ball's principal screws; a cylindroid's two for a 2-system)."""
    if B.shape[1] < 2:
        return B
    W, V = B[:3], B[3:]
    L = np.linalg.cholesky(W.T @ W)  # ω·ω is positive on a system without translations
    Li = np.linalg.inv(L)
    _, Y = np.linalg.eigh(Li @ ((W.T @ V + V.T @ W) / 2) @ Li.T)  # h(Bx) = xᵀPx / xᵀMx, stationary
    S = B @ (Li.T @ Y)
    return S / np.linalg.norm(S, axis=0)


def first_order_picture(T: np.ndarray, hand: Hand, w: Witness) -> list[Screw]:
    """A basis of T as screws: first the named one-parameter subgroups that lie in T (rotations
    about named lines, translations along named directions, screws of named pitch), greedily
    while they add a dimension; then the rest of T, orthogonal to them, in coordinates at the
    witness (with a named direction or point on the axis where there is one): its translations,
    then its principal screws in increasing pitch."""
    Q = lie.span(T)
    named = named_geometry(hand, w)
    chosen: list[np.ndarray] = []
    out: list[Screw] = []
    if T.shape[1] == 6:
        return [Screw((0.0,) * 6, None, None, (0.0, 0.0, 0.0), "every twist: the tangent space is all six directions")]
    one_param = subgroups_in(T, hand, w, kinds=("R", "T", "H"))
    contacts = {f.contact.name for f in hand.fingers}

    def preference(s):  # translations, then rotations about contact points along named directions
        point = s.args[0].name if s.kind != "T" else ""
        return ("TRH".index(s.kind), point not in contacts, not isinstance(s.args[-1 if s.kind == "T" else 1], Dir), str(s))

    for s in sorted(one_param, key=preference):
        xi = algebra(s, w)[:, 0]
        if lie.rank(np.column_stack(chosen + [xi])) > len(chosen):
            chosen.append(xi)
            h, p, d = _screw(xi)
            out.append(Screw(tuple(xi), h, None if p is None else tuple(p), tuple(d), _describe_named(s)))
    if chosen:
        rest = lie.null_space(np.column_stack(chosen).T)  # orthogonal complement of the named ones
        R = lie.intersect(Q, rest) if rest.size else np.zeros((6, 0))
    else:
        R = Q
    pure = lie.intersect(R, np.vstack([np.zeros((3, 3)), np.eye(3)])) if R.shape[1] else R
    if pure.shape[1]:  # translations first, then the rest of T, orthogonal to them
        R = lie.intersect(R, lie.null_space(pure.T)) if R.shape[1] > pure.shape[1] else np.zeros((6, 0))
    R = np.hstack([pure, principal_screws(R)])
    translations = [x for x in chosen if np.linalg.norm(x[:3]) < 1e-9] + list(pure.T)
    for xi in R.T:
        h, p, d = _screw(xi)
        if h is not None and abs(h) > 1e-9 and translations:
            # A rotation reads better than a screw: add the named translations that cancel the pitch.
            t = np.array(translations)
            a = t[:, 3:] @ xi[:3]  # d(w·v)/dc for xi + Σ c·t
            if np.linalg.norm(a) > 1e-9:
                xi = xi - a * (xi[:3] @ xi[3:]) / (a @ a) @ t
                xi = xi / np.linalg.norm(xi)
                h, p, d = _screw(xi)
        out.append(Screw(tuple(xi), h, None if p is None else tuple(p), tuple(d), _partial_name(h, p, d, named)))
    return out
