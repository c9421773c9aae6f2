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

The certificate's `check_contact` (dexgroup.certificate.contacts) compares the
result with the catalog's `equivalent`; the printers are dexgroup.present.contacts.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from ..algebra.geometry import Geometry
from ..algebra.terms import IDENTITY, Cross, Dir, LineDir, Pt, Sub, Term, factors, has_meet, map_args, product
from ..errors import NOWHERE, DexgroupError, Note
from ..hand.catalog import ContactType, _field_span, _table_line
from ..hand.model import DirectionName, Line
from ..language.expressions import parse_term
from ..rulebook.conditions import Context
from ..rulebook.files import default_rules
from .engine import Engine
from .matching import normalize
from .steps import Step

FIRST_ORDER = "≃"  # the relation of a first-order step: same tangent space at the identity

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
    facts: dict = field(default_factory=dict)  # id -> the lattice facts its steps cite

    def add(self, **kw) -> Step:
        s = Step(number=len(self.steps) + 1, **kw)
        self.steps.append(s)
        return s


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
        apart = "distinct from each other and " if len(finite) > 1 else ""
        assumptions.append(f"{', '.join(finite)} on the normal at C, {apart}not at C")
    return why.format(r=r_place, R=R_place, w=f"w_{s.lower()}"), changes, assumptions


def _friction(joints: list[Joint], mode: str) -> tuple[list[str], list[str]]:
    """Lock the resistant joints (in place), as catalogs/contacts.toml defines the modes."""
    changes: list[str] = []
    assumptions: list[str] = []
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
    rules = rules if rules is not None else default_rules()
    d = ContactDerivation(entry=entry, rules=rules)
    label = entry.name
    joints = list(bruyninckx_hunt())
    t = chain_term(joints)
    last: int | None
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


# -- the catalog's equivalent, over the derivation's names ----------------------------------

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


def catalog_error(entry: ContactType, path: Path, field_name: str, message: str) -> DexgroupError:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError:
        text = None
    span = None
    if text is not None:
        line = _table_line(text, entry.name)
        span = _field_span(text, line, field_name) if line else None
    return DexgroupError(message, path=str(path), span=span if span is not None else NOWHERE, text=text,
                         label="catalog-mismatch")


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
        raise catalog_error(entry, path, "equivalent",
                     f"contact '{entry.name}': its equivalent names '{exc.args[0]}'; an equivalent names only "
                     f"{', '.join(names)}" + ("" if w else " (w only for an edge or a cylinder)")) from None
    except TypeError:
        raise catalog_error(entry, path, "equivalent",
                     f"contact '{entry.name}': an equivalent is a product of subgroups, not an intersection") from None
