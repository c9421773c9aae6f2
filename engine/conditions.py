"""Side conditions of rules, answered by the hand's geometry knowledge base.

A condition either follows from the declared relations (no assumption), or
fails because the relations contradict it, or holds generically: then it is
recorded as a genericity assumption of the step that used it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .geometry import Geometry
from .model import DirectionName, Line
from .terms import Cross, Dir, LineDir, Sub


@dataclass(frozen=True)
class Context:
    """What conditions may ask: the knowledge base, and the contacts' declared normals."""

    geometry: Geometry
    normals: dict  # contact point -> declared normal direction name, if any
    memo: dict = field(default_factory=dict, compare=False, hash=False)  # the engine's memo tables

    def _model(self, d):
        if isinstance(d, Dir):
            return DirectionName(name=d.name)
        if isinstance(d, LineDir):
            return Line(p=d.p, q=d.q)
        return None

    def parallel(self, a, b) -> bool:
        if a == b:
            return True
        if isinstance(a, Cross) or isinstance(b, Cross):
            if isinstance(a, Cross) and isinstance(b, Cross):
                return {a.u, a.v} == {b.u, b.v}
            c, d = (a, b) if isinstance(a, Cross) else (b, a)
            return self.perpendicular(d, Dir(c.u)) and self.perpendicular(d, Dir(c.v))
        ma, mb = self._known(a, b)
        return ma.key == mb.key or self.geometry.parallel(ma, mb)

    def perpendicular(self, a, b) -> bool:
        if isinstance(a, Cross) or isinstance(b, Cross):
            if isinstance(a, Cross) and isinstance(b, Cross):
                return False
            c, d = (a, b) if isinstance(a, Cross) else (b, a)
            return self.parallel(d, Dir(c.u)) or self.parallel(d, Dir(c.v))
        ma, mb = self._known(a, b)
        return self.geometry.perpendicular(ma, mb)

    def _known(self, *ds):
        """The directions as the knowledge base's terms, added (and closed over) if new:
        a line(P, Q) no relation mentions may still follow from them, e.g. by collinearity."""
        out = []
        for d in ds:
            m = self._model(d)
            if m.key not in self.geometry.terms:
                self.geometry.add_term(m)
                self.geometry.close()
            out.append(m)
        return out


def check(name: str, args: list, ctx: Context) -> tuple[bool, str | None]:
    """(holds, the genericity assumption it needs or None)."""
    if name == "parallel":
        return ctx.parallel(*args), None
    if name == "perpendicular":
        return ctx.perpendicular(*args), None
    if name == "nonparallel":
        u, v = args
        if ctx.parallel(u, v):
            return False, None
        return True, None if ctx.perpendicular(u, v) else f"{u} ∦ {v}"
    if name == "nonperpendicular":
        u, v = args
        if ctx.perpendicular(u, v):
            return False, None
        return True, None if ctx.parallel(u, v) else f"{u} not ⊥ {v}"
    if name == "distinct":
        names = [a.name for a in args]
        if len(set(names)) < len(names):
            return False, None
        return True, f"{', '.join(names)} distinct" if len(names) > 2 else f"{names[0]} ≠ {names[1]}"
    if name == "subgroup":  # a term, not a direction: a question of kind, never an assumption
        (t,) = args
        return isinstance(t, Sub) and t.is_subgroup, None
    if name == "ordered":
        return str(args[0]) < str(args[1]), None
    if name == "off-axis":
        a, b, u = args
        if a.name == b.name or ctx.parallel(LineDir(a.name, b.name), u):
            return False, None
        return True, f"{a} is not on the axis ({b}, {u})"
    if name == "noncollinear":
        u, *pts = args
        names = [p.name for p in pts]
        if len(set(names)) < 3:
            return False, None
        for i in range(3):
            for j in range(i + 1, 3):
                if ctx.parallel(LineDir(names[i], names[j]), u):
                    return False, None
        if ctx.parallel(LineDir(names[0], names[1]), LineDir(names[0], names[2])):
            return False, None
        return True, f"the axes along {u} through {', '.join(names)} are not coplanar"
    if name == "noncoplanar":
        ds = args
        for i in range(3):
            for j in range(i + 1, 3):
                if ctx.parallel(ds[i], ds[j]):
                    return False, None
        for k in list(ctx.geometry.order):
            common = ctx.geometry.terms[k]
            probe = Dir(common.name) if isinstance(common, DirectionName) else LineDir(common.p, common.q)
            if all(ctx.perpendicular(probe, d) for d in ds):
                return False, None
        return True, f"{', '.join(map(str, ds))} are not coplanar"
    if name in ("spanning", "spanning-c"):
        return _spanning(name, args, ctx)
    if name == "transversal":
        u, n = args
        normal = ctx.normals.get(n.name)
        if normal is not None and ctx.perpendicular(u, Dir(normal)):
            return False, None
        return True, f"{u} is not tangent to the contact at {n}"
    raise ValueError(f"unknown condition {name}")


def _on_axis(ctx: Context, p, a, u) -> bool:
    """Is the point p on the axis through a along u, by the relations?"""
    return p.name == a.name or ctx.parallel(LineDir(p.name, a.name), u)


def _coplanar_axes(ctx: Context, u, *pts) -> bool:
    """Are the axes along u through these points in one plane, by the relations?"""
    names = [p.name for p in pts]
    if len(set(names)) < len(names):
        return True
    if any(ctx.parallel(LineDir(a, b), u) for i, a in enumerate(names) for b in names[i + 1 :]):
        return True
    return ctx.parallel(LineDir(names[0], names[1]), LineDir(names[0], names[2]))


def _spanning(name: str, args: list, ctx: Context) -> tuple[bool, str | None]:
    """The moments about N of the axes (with S(N), the rotations about N) span the
    translations. It fails where the relations put an axis through N, or make two
    moments parallel (parallel axes in one plane with N, or three parallel axes);
    otherwise it holds generically."""
    n, *rest = args
    axes = [(rest[i], rest[i + 1]) for i in range(0, len(rest), 2)]
    if any(_on_axis(ctx, n, a, u) for a, u in axes):
        return False, None
    if name == "spanning":
        if ctx.parallel(axes[0][1], axes[1][1]) and ctx.parallel(axes[0][1], axes[2][1]):
            return False, None  # all moments perpendicular to the common direction
        pairs = [(x, y) for i, x in enumerate(axes) for y in axes[i + 1 :]]
    else:  # C(A, u): the translation u, the moment of (A, u), and that of (B, v)
        (a, u), (b, v) = axes
        if ctx.parallel(u, v) and _coplanar_axes(ctx, u, a, b, n):
            return False, None
        pairs = []
    for (a, u), (b, v) in pairs:
        if ctx.parallel(u, v) and _coplanar_axes(ctx, u, a, b, n):
            return False, None  # parallel moments
    if name == "spanning-c":
        (a, u), (b, v) = axes
        return True, f"C({a}, {u}), R({b}, {v}) and S({n}) span every direction"
    return True, f"the axes {', '.join(f'({a}, {u})' for a, u in axes)} have independent moments about {n}"
