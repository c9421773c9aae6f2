"""Contact equivalents derived from the Bruyninckx–Hunt chain (paper, sec. II.B).

A contact between the fingertip surface Φ_A and the object surface Φ_B at C is
the chain of eq. (3), fingertip side first, so that it reads as the motion of
the object relative to the fingertip (as a contact's factor does in a finger):

    K = R(A_R, u_a)·R(A_r, w_a)·R(C, v)·R(B_r, w_b)·R(B_R, u_b)

A_r, A_R (B_r, B_R) are the centres of maximum and minimum curvature of Φ_A
(Φ_B) on the normal v at C, and u_a, w_a (u_b, w_b) its directions of maximum
and minimum curvature, orthonormal with v. A contact type of the catalog is a
preset of (fingertip shape, object shape, friction); `derive_contact` applies
it to K in recorded steps and reduces the result with the engine's rules:

- curvature: a centre at C puts its joint's axis through C; a centre at
  infinity turns R(X, u) into the translation T(v × u) (the limit of the twist
  (u, X × u) / |X − C|), in the tangent plane and perpendicular to u;
- friction (the comments of catalogs/contacts.toml): resistant joints are
  locked, i.e. become {I};
- rules of `rules/` (`derive.simplify`), then S2(C), the named factor of a
  soft finger, where a point fingertip leaves two tangent rotations at C.

`check_contact` compares the result with the catalog's `equivalent`: equal in
the engine's canonical form for an exact entry; for a `first-order` entry,
where the chain is not a subgroup, the same tangent space at the identity and
the same dimension (numeric certificate), recorded as `≃`, never as `=`.
Anything else is an error of the catalog.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .algebra.geometry import Geometry
from .algebra.terms import IDENTITY, Cross, Dir, LineDir, Pt, Sub, Term, factors, has_meet, map_args, product
from .conditions import Context
from .derive import Engine, Step, normalize
from .errors import DexgroupError, Note, did_you_mean
from .hand.catalog import ContactType, _field_span, _table_line, contact_names, load_contacts
from .hand.model import DirectionName, Line
from .language.expressions import parse_term
from .resources import data_file
from .witness import Valuation

FIRST_ORDER = "≃"  # the relation of a first-order step: same tangent space at the identity
SEEDS = (0, 1, 2)  # numeric valuations for dimensions and first-order steps

# What each shape does to a surface's two centres (r: maximum curvature, R: minimum):
# "C" at the contact point, "oo" at infinity, "own" its own finite point, "r" the r-centre's point.
SHAPES = {
    "point": ("C", "C", "a sharp point: both centres of curvature at C"),
    "edge": ("C", "oo", "a straight sharp edge along {w}: its centre of maximum curvature at C, "
             "of minimum curvature (along the edge) at infinity"),
    "sphere": ("own", "r", "a sphere: both centres at its centre {r}"),
    "cylinder": ("own", "oo", "a cylinder of axis ({r}, {w}): its centre of minimum curvature at infinity"),
    "plane": ("oo", "oo", "a plane: both centres at infinity"),
    "any": ("own", "own", "a generic surface: two distinct centres {r}, {R} on the normal"),
}


@dataclass(frozen=True)
class Joint:
    """One joint of K: its place in eq. (3), its axis, and what the preset made of it."""

    place: str  # A_R, A_r, C, B_r, B_R
    axis: str  # u_a, w_a, v, w_b, u_b
    side: str  # fingertip, normal, object
    centre: str | None  # the point its axis passes through; None: at infinity (a translation)
    locked: bool = False

    def term(self) -> Term:
        if self.locked:
            return IDENTITY
        if self.centre is None:
            return Sub("T", (Cross("v", self.axis),))
        return Sub("R", (Pt(self.centre), Dir(self.axis)))


def bruyninckx_hunt() -> tuple[Joint, ...]:
    """K of eq. (3), every joint at its own centre."""
    return (Joint("A_R", "u_a", "fingertip", "A_R"), Joint("A_r", "w_a", "fingertip", "A_r"),
            Joint("C", "v", "normal", "C"), Joint("B_r", "w_b", "object", "B_r"), Joint("B_R", "u_b", "object", "B_R"))


def chain_term(joints) -> Term:
    return product(*(j.term() for j in joints))


@dataclass
class ContactDerivation:
    """A contact type's derivation: steps as `derive.Step`, read by the printers below."""

    entry: ContactType
    joints: tuple[Joint, ...] = ()  # K after the preset: what the numeric tests rebuild
    steps: list[Step] = field(default_factory=list)
    derived: Term | None = None  # where the rules end
    equivalent: Term | None = None  # the catalog's equivalent over the derivation's names
    relation: str = "="  # "=" (the chain's set) or FIRST_ORDER
    dim: int | None = None
    dim_how: str = ""
    names: dict = field(default_factory=dict)  # the catalog's letters -> the derivation's names
    assumptions: tuple[str, ...] = ()
    rules: tuple = ()  # the rule set the derivation used (its printers cite the rules by id)

    def add(self, **kw) -> Step:
        s = Step(number=len(self.steps) + 1, **kw)
        self.steps.append(s)
        return s


# -- the preset: curvature and friction ------------------------------------------


def line_direction(entry: ContactType) -> str | None:
    """The direction a line contact's `w` means: the straight direction of an edge or
    cylinder (its direction of minimum curvature), fingertip first."""
    for shape, w in ((entry.fingertip, "w_a"), (entry.object, "w_b")):
        if shape in ("edge", "cylinder"):
            return w
    return None


def _curvature(joints: list[Joint], side: str, shape: str) -> tuple[str, list[str], list[str]]:
    """Apply a surface's shape to its two joints (in place): (why, changes, assumptions)."""
    s = "A" if side == "fingertip" else "B"
    r_place, R_place = f"{s}_r", f"{s}_R"
    r_to, R_to, why = SHAPES[shape]
    where = {"C": "C", "oo": None, "own": None, "r": r_place}
    changes, assumptions = [], []
    for k, j in enumerate(joints):
        if j.place not in (r_place, R_place):
            continue
        to = r_to if j.place == r_place else R_to
        centre = j.place if to == "own" else where[to]
        if centre == j.centre:
            continue
        new = replace(j, centre=centre)
        if centre is None:
            reason = f"its centre {j.place} at infinity: the translation perpendicular to {j.axis} in the tangent plane"
        elif centre == "C":
            reason = f"its centre {j.place} at C"
        else:
            reason = f"its centre {j.place} is {centre}"
        changes.append(f"{j.term()} becomes {new.term()} ({reason})")
        joints[k] = new
    finite = list(dict.fromkeys(j.centre for j in joints if j.side == side and j.centre not in (None, "C")))
    if finite:
        assumptions.append(f"{', '.join(finite)} on the normal at C, {'distinct from each other and ' if len(finite) > 1 else ''}not at C")
    return why.format(r=r_place, R=R_place, w=f"w_{s.lower()}"), changes, assumptions


def _friction(joints: list[Joint], mode: str) -> tuple[list[str], list[str]]:
    """Lock the resistant joints (in place), as catalogs/contacts.toml defines the modes."""
    changes, assumptions = [], []
    if mode == "none":
        return changes, assumptions
    for k, j in enumerate(joints):
        if j.locked:
            continue
        if j.side == "object":
            reason = "the object side resists (no slip)"
        elif j.side == "fingertip" and j.centre is None:
            reason = "a translation of the fingertip over the object is a slide, which friction resists"
            assumptions.append(f"friction resists the slide {j.term()}")
        elif j.side == "normal" and mode == "sliding+torsion":
            reason = "torsional friction resists the rotation about the normal"
        else:
            continue
        changes.append(f"{j.term()} is locked ({reason})")
        joints[k] = replace(j, locked=True)
    return changes, assumptions


def context(joints) -> Context:
    """The knowledge base of the contact's names: u_a, w_a, v and u_b, w_b, v orthonormal;
    every finite centre on the normal line at C. Nothing else holds (generic)."""
    g = Geometry()
    why = frozenset({Note("principal directions of a surface and its normal are orthonormal")})
    for a, b in (("u_a", "w_a"), ("u_a", "v"), ("w_a", "v"), ("u_b", "w_b"), ("u_b", "v"), ("w_b", "v")):
        g.add_perpendicular(DirectionName(name=a), DirectionName(name=b), why)
    on_normal = frozenset({Note("centres of curvature lie on the normal at C")})
    for p in sorted({j.centre for j in joints if j.centre not in (None, "C")}):
        g.add_parallel(Line(p="C", q=p), DirectionName(name="v"), on_normal)
    return Context(geometry=g.freeze(), normals={"C": "v"})


def _s2(d: ContactDerivation, label: str, t: Term, ctx: Context, last: int | None) -> tuple[Term, int | None]:
    """R(C, u_a)·R(C, w_a) = S2(C): the definition of S2 in the contact's tangent frame.

    Only a point fingertip leaves these two rotations, and its principal directions
    are free (every direction curves alike), so they may be taken as that frame."""
    fs = list(factors(t))
    pair = [Sub("R", (Pt("C"), Dir("u_a"))), Sub("R", (Pt("C"), Dir("w_a")))]
    for i in range(len(fs) - 1):
        if fs[i : i + 2] == pair:
            rhs = product(*fs[:i], Sub("S2", (Pt("C"),)), *fs[i + 2 :])
            s = d.add(label=label, lhs=t, rhs=rhs, relation="=", rule="def-S2", premises=(last,) if last else (),
                      assumptions=("the point fingertip's free principal directions (u_a, w_a) are the contact's "
                                   "tangent frame",),
                      note="S2(C) = R(C, t1)·R(C, t2) for the tangent frame (t1, t2) at C")
            return rhs, s.number
    return t, last


def derive_contact(entry: ContactType, rules=None) -> ContactDerivation:
    """The derivation of a contact type's equivalent from K; checks nothing (see check_contact)."""
    from .ruleset import default_rules

    rules = rules if rules is not None else default_rules()
    d = ContactDerivation(entry=entry, rules=rules)
    label = entry.name
    joints = list(bruyninckx_hunt())
    t = chain_term(joints)
    last = d.add(label=label, lhs=t, rhs=t, relation="=", rule="bruyninckx-hunt",
                 note="eq. (3): the fingertip's joints at A_R, A_r, the normal's at C, the object's at B_r, B_R").number

    for side, shape in (("fingertip", entry.fingertip), ("object", entry.object)):
        why, changes, assumptions = _curvature(joints, side, shape)
        rhs = chain_term(joints)
        if changes or assumptions:
            note = f"{shape} {side}, {why}" + (": " + "; ".join(changes) if changes else "")
            last = d.add(label=label, lhs=t, rhs=rhs, relation="=", rule="curvature", premises=(last,),
                         assumptions=tuple(assumptions), note=note).number
        t = rhs

    changes, assumptions = _friction(joints, entry.friction)
    if changes:
        rhs = chain_term(joints)
        last = d.add(label=label, lhs=t, rhs=rhs, relation="=", rule="friction", premises=(last,),
                     assumptions=tuple(assumptions),
                     note=f"friction {entry.friction}: resistant joints count as locked: " + "; ".join(changes)).number
        t = rhs
    d.joints = tuple(joints)

    ctx = context(joints)
    norm = normalize(t, ctx)
    if norm != t:
        last = d.add(label=label, lhs=t, rhs=norm, relation="=", rule="relations", premises=(last,),
                     note="directions by their parallel class: v × u ∥ w and v × w ∥ u for each surface's "
                          "orthonormal frame (u, w, v)").number
        t = norm
    engine = Engine(None, rules, ctx=ctx)
    t, last = engine.simplify(d, label, t, last)
    if entry.fingertip == "point":
        t2, last = _s2(d, label, t, ctx, last)
        if t2 != t:
            t, last = engine.simplify(d, label, t2, last)
    d.derived = t
    d.assumptions = tuple(a for s in d.steps for a in s.assumptions)
    return d


# -- the check against the catalog --------------------------------------------------


def unit(x: np.ndarray) -> np.ndarray:
    return x / np.linalg.norm(x)


def valuation(rng) -> Valuation:
    """Random numbers for the contact's names: C, an orthonormal frame (u_a, w_a, v) and
    the object's frame (u_b, w_b, v) at a generic angle to it, and every centre on the
    normal at a random distance from C (distinct, on either side)."""
    C = rng.normal(size=3)
    v = unit(rng.normal(size=3))
    u_a = unit(np.cross(v, rng.normal(size=3)))
    w_a = np.cross(v, u_a)
    phi = rng.uniform(0.3, np.pi / 2 - 0.3) + rng.integers(4) * np.pi / 2  # neither parallel nor perpendicular
    u_b = np.cos(phi) * u_a + np.sin(phi) * w_a
    w_b = np.cross(v, u_b)
    rho = rng.permutation([1, -1, 1, -1]) * rng.uniform(0.4, 1.6, 4)
    while np.min(np.abs(np.subtract.outer(rho, rho)) + np.eye(4)) < 0.2:
        rho = rng.permutation([1, -1, 1, -1]) * rng.uniform(0.4, 1.6, 4)
    points = {"C": C} | {p: C + r * v for p, r in zip(("A_r", "A_R", "B_r", "B_R"), rho)}
    return Valuation(points=points, directions={"v": v, "u_a": u_a, "w_a": w_a, "u_b": u_b, "w_b": w_b},
                     tangents={"C": (u_a, w_a)})


def valuations(seeds=SEEDS) -> list[Valuation]:
    return [valuation(np.random.default_rng(10_000 + s)) for s in seeds]


def _rename(t: Term, names: dict[str, str]) -> Term:
    if has_meet(t):
        raise TypeError("an intersection")

    def arg(a):
        if isinstance(a, Pt):
            return Pt(names[a.name])
        if isinstance(a, Dir):
            return Dir(names[a.name])
        if isinstance(a, LineDir):
            return LineDir(names[a.p], names[a.q])
        if isinstance(a, Cross):
            return Cross(names[a.u], names[a.v])
        return a

    return map_args(t, arg)


def _error(entry: ContactType, path: Path, field_name: str, message: str) -> DexgroupError:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError:
        text = None
    span = None
    if text is not None:
        line = _table_line(text, entry.name)
        span = _field_span(text, line, field_name) if line else None
    kw = {"span": span} if span is not None else {}
    return DexgroupError(message, path=str(path), text=text, label="catalog-mismatch", **kw)


def catalog_term(entry: ContactType, path: Path) -> tuple[Term, dict[str, str]]:
    """The entry's equivalent over the derivation's names: C, v and w (the line's direction)."""
    names = {"C": "C", "v": "v"}
    w = line_direction(entry)
    if w is not None:
        names["w"] = w
    t = parse_term(entry.equivalent, path=str(path))
    try:
        return _rename(t, names), names
    except KeyError as exc:
        raise _error(entry, path, "equivalent",
                     f"contact '{entry.name}': its equivalent names '{exc.args[0]}'; an equivalent names only "
                     f"{', '.join(names)}" + ("" if w else " (w only for an edge or a cylinder)")) from None
    except TypeError:
        raise _error(entry, path, "equivalent",
                     f"contact '{entry.name}': an equivalent is a product of subgroups, not an intersection") from None


def _dim(t: Term, vals) -> tuple[int, str]:
    if isinstance(t, Sub):
        return t.dim, ""
    from .numeric import generic_dim

    dims = {generic_dim(t, w, np.random.default_rng(s)) for w, s in zip(vals, SEEDS)}
    if len(dims) != 1:
        raise ValueError(f"unstable dimension of {t}: {sorted(dims)}")
    return dims.pop(), "numeric"


def first_order(lhs: Term, rhs: Term, vals) -> tuple[int, int, bool]:
    """(dim lhs, dim rhs, same tangent space at the identity) at every valuation; a
    disagreement between valuations raises ValueError (the numbers are not firm)."""
    from . import lie
    from .numeric import generic_dim, tangent_at_identity

    out = set()
    for w, s in zip(vals, SEEDS):
        rng = np.random.default_rng(s)
        out.add((generic_dim(lhs, w, rng), generic_dim(rhs, w, rng),
                 lie.same_space(tangent_at_identity(lhs, w), tangent_at_identity(rhs, w))))
    if len(out) != 1:
        raise ValueError(f"{lhs} and {rhs} compare differently at different random geometries: {sorted(out)}")
    return out.pop()


def _a(shape: str) -> str:
    return ("an " if shape[0] in "aeiou" else "a ") + shape


def check_contact(d: ContactDerivation, path: Path | None = None, rules=None) -> ContactDerivation:
    """Does the derivation reach the catalog's equivalent? Records the verdict in d and
    returns it; a mismatch raises a DexgroupError pointing at the catalog entry."""

    path = path or data_file("catalogs", "contacts.toml")
    entry = d.entry
    target, d.names = catalog_term(entry, path)
    ctx = context(d.joints)
    # The catalog's form, in the same canonical form as the derivation's (its own steps are not kept).
    target, _ = Engine(None, rules, ctx=ctx).simplify(ContactDerivation(entry), entry.name,
                                                      normalize(target, ctx), None)
    d.equivalent = target
    vals = valuations()
    shown = f"{entry.equivalent}" + (f" (w = {d.names['w']})" if "w" in d.names else "")
    try:
        if d.derived == target:
            d.relation = "="
        else:
            dl, dr, same = first_order(d.derived, target, vals)
            if entry.equality == "first-order" and same and dl == dr:
                d.relation = FIRST_ORDER
                d.add(label=entry.name, lhs=d.derived, rhs=target, relation=FIRST_ORDER, rule="first-order",
                      premises=(d.steps[-1].number,), dim=dr, dim_how="numeric",
                      note="the same tangent space at the identity and the same dimension (numeric, at random "
                           "geometry): a first-order statement, not an equality of sets")
            else:
                if same and dl == dr:
                    from .certificate import compare_at

                    sets = compare_at(d.derived, target, vals, list(SEEDS), samples=2)
                    how = ("they agree to first order (the same tangent space at the identity) but are different "
                           "sets (sampled elements of one are not in the other)" if not sets.equal else
                           "they agree numerically, but no rule proves them equal (a rule for rules/ is missing)")
                    hint = "; if only the first order is meant, say `equality = \"first-order\"`" if not sets.equal else ""
                elif dl == dr:
                    how, hint = "they differ even to first order (their tangent spaces at the identity differ)", ""
                else:
                    how, hint = f"its dimension is {dl}, not {dr}", ""
                raise _error(entry, path, "equivalent",
                             f"contact '{entry.name}': the Bruyninckx–Hunt chain of {_a(entry.fingertip)} fingertip on "
                             f"{_a(entry.object)} object with friction {entry.friction} gives {d.derived}, not the "
                             f"catalog's {shown}: {how}{hint}")
        d.dim, d.dim_how = _dim(d.derived, vals)
    except ValueError as exc:
        raise _error(entry, path, "equivalent", f"contact '{entry.name}': {exc}") from None
    if d.dim != entry.dof:
        raise _error(entry, path, "dof", f"contact '{entry.name}': dof = {entry.dof}, but its equivalent "
                                         f"{shown} has dimension {d.dim}")
    return d


def contact(name: str, path: Path | None = None) -> ContactDerivation:
    """The checked derivation of a contact type, by name or alias."""
    catalog = contact_names(load_contacts(path))
    if name not in catalog:
        known = sorted(load_contacts(path))
        raise DexgroupError(f"unknown contact type '{name}'{did_you_mean(name, list(catalog))} "
                            f"(known: {', '.join(known)})", path="dexgroup contacts", label="unknown-contact")
    return check_contact(derive_contact(catalog[name]), path)


# -- printing ------------------------------------------------------------------------


def _why(s: Step) -> str:
    parts = [s.rule]
    if s.premises:
        parts.append("from " + ", ".join(f"({p})" for p in s.premises))
    if s.assumptions:
        parts.append("assuming " + "; ".join(s.assumptions))
    if s.dim is not None:
        parts.append(f"dim {s.dim}" + (" (numeric)" if s.dim_how == "numeric" else ""))
    return "; ".join(parts)


def text(d: ContactDerivation, ascii: bool = False) -> str:
    from .algebra.terms import ASCII
    from .printers import TEXT, UNICODE, rules_footer, rules_used

    e = d.entry
    aka = f" (also {', '.join(e.aliases)})" if e.aliases else ""
    out = [f"{e.name}{aka}: {e.fingertip} fingertip, {e.object} object, friction {e.friction}"]
    for s in d.steps:
        head = "K" if s.number == 1 else " "
        rhs = s.rhs if s.number > 1 else s.lhs
        rel = s.relation if s.number > 1 else "="
        line = f"  ({s.number}) {head} {rel} {rhs.render(ascii)}    [{_why(s)}]"
        out.append(line)
        if s.note and s.rule in ("curvature", "friction", "first-order"):
            out.append(f"        {s.note}")
    how = "exact" if d.relation == "=" else "to first order only"
    w = f", w = {d.names['w']}" if "w" in d.names else ""
    out.append(f"  equivalent: {d.equivalent.render(ascii)} (dof {d.dim}; {how}{w}); source: {e.source}")
    out += rules_footer(rules_used(d, d.steps), TEXT if ascii else UNICODE, "    ")
    body = "\n".join(out)
    return body.translate(ASCII | {ord("≃"): "~="}) if ascii else body


def to_json(d: ContactDerivation, ascii: bool = False) -> dict:
    from .printers import rules_used

    e = d.entry
    return {
        "name": e.name, "aliases": list(e.aliases), "fingertip": e.fingertip, "object": e.object,
        "friction": e.friction,
        "steps": [{"number": s.number, "lhs": s.lhs.render(ascii), "rhs": s.rhs.render(ascii),
                   "relation": "~=" if ascii and s.relation == FIRST_ORDER else s.relation,
                   "rule": s.rule, "premises": list(s.premises), "assumptions": list(s.assumptions), "note": s.note}
                  for s in d.steps],
        "derived": d.derived.render(ascii), "equivalent": d.equivalent.render(ascii), "catalog": e.equivalent,
        "equality": "exact" if d.relation == "=" else "first-order", "names": d.names, "dof": d.dim,
        "source": e.source,
        "rules_used": [{"id": r.id, "title": r.name, "cite": r.cite} for r in rules_used(d, d.steps)],
    }
