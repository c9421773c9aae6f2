"""A hand's joints and contacts as terms of the displacement algebra (steps 1 and 3).

The catalogs write each joint's subgroup and each contact's equivalent over
placeholder names (`R(P, u)`, `P(v)·S(C)`). A template is parsed once into a
term; a joint's or contact's term is that term with the placeholders replaced,
argument by argument (`map_args`), never by rewriting text.
"""

from __future__ import annotations

from functools import cache, lru_cache

from ..algebra.terms import Dir, LineDir, Meet, Pitch, Pt, Sub, Term, factors, map_args, meet, product, sub
from ..hand.catalog import contact_names, joint_kinds, load_contacts
from ..hand.model import Contact, Finger, Joint, Line
from ..language.expressions import parse_term


@cache
def template(text: str) -> Term:
    """A catalog template as a term over its placeholder names."""
    return parse_term(text)


def _fill(t: Term, values: dict) -> Term:
    """The template t with its placeholders (points, directions, pitches) replaced by `values`."""

    def arg(a):
        if isinstance(a, (Pt, Dir)):
            return values.get(a.name, a)
        if isinstance(a, Pitch) and isinstance(a.value, str):
            return values.get(a.value, a)
        return a

    return map_args(t, arg)


def _direction(d):
    return LineDir(d.p, d.q) if isinstance(d, Line) else Dir(d.name)


@lru_cache(maxsize=4096)
def joint_term(j: Joint) -> Term:
    """`R(A1, u1)` for `revolute A1 along u1`, from the joint catalog's template."""
    values: dict[str, object] = {"P": Pt(j.point or "?")}
    if j.pitch is not None:
        values["p"] = Pitch(j.pitch)
    values.update(zip("uv", map(_direction, j.directions)))
    return _fill(template(joint_kinds()[j.kind].subgroup), values)


@lru_cache(maxsize=4096)
def contact_term(c: Contact) -> Term:
    """`S(C1)` for `contact C1 point-with-friction`, from the contact catalog."""
    entry = contact_names(load_contacts())[c.type]
    values: dict[str, object] = {"C": Pt(c.name)}
    if c.normal is not None:
        values["v"] = Dir(c.normal.name)
    if c.along is not None:
        values["w"] = Dir(c.along.name)
    return _fill(template(entry.equivalent), values)


def plain(t: Term) -> str:
    """A product written without braces, as the catalogs write it: `R(A1, u1)·R(A1, v1)`."""
    return "·".join(str(f)[1:-1] for f in factors(t))


def joint_subgroup(j: Joint) -> str:
    return plain(joint_term(j))


def contact_equivalent(c: Contact) -> str:
    return plain(contact_term(c))


# The certificate's finite model of a contact whose catalog equivalent holds only to first
# order. A frictionless point contact keeps the fingertip point C on the object's face; on a
# planar face Π (through C, normal v) the object's displacements relative to the fingertip are
# {h : C ∈ h(Π)} = S(C)·P(v): turn about C, then slide the face in its own plane, which turns
# with the object. Its tangent space at the identity is that of P(v)·S(C) (the catalog's), but
# the finite sets differ: after a turn the face slides along its turned plane, so a fingertip
# that can itself move in the tangent plane reaches a 2-dimensional patch of the face, and the
# finger's set is 6-dimensional near the grasp, not 5. A curved face is not modelled.
FINITE_CONTACTS = {"point-without-friction": "S(C)·P(v)"}


@lru_cache(maxsize=4096)
def finite_contact_term(c: Contact) -> Term:
    """The contact's finite model for the certificate (FINITE_CONTACTS), else its equivalent."""
    entry = contact_names(load_contacts())[c.type]
    if entry.name not in FINITE_CONTACTS:
        return contact_term(c)
    values: dict[str, object] = {"C": Pt(c.name)}
    if c.normal is not None:
        values["v"] = Dir(c.normal.name)
    return _fill(template(FINITE_CONTACTS[entry.name]), values)


def finger_term(f: Finger, locked: frozenset[str] = frozenset(), finite: bool = False) -> Term:
    """The finger's serial chain, palm to fingertip: joints, then the contact's equivalent
    (with `finite`, the certificate's finite model of the contact, `finite_contact_term`).

    `locked` names axes (`A1:u1`) an actuation holds still: their subgroups become {I}.
    """
    factors_ = [t for j in f.joints for t in joint_factors(j, locked)]
    return product(*factors_, finite_contact_term(f.contact) if finite else contact_term(f.contact))


def joint_factors(j: Joint, locked: frozenset[str] = frozenset()) -> list[Term]:
    """A joint's subgroup as factors, with the axes `locked` names held still ({I})."""
    axes = j.axes()
    if not locked or not any(a.name in locked for a in axes):
        return [joint_term(j)]
    out: list[Term] = []
    for a in axes:  # lock axis by axis: a universal joint keeps its free rotation
        if a.name not in locked:
            out.append(
                sub(a.motion, a.point, _direction(a.direction)) if a.motion == "R"
                else sub("T", _direction(a.direction)) if a.motion == "T"
                else sub("H", a.point, _direction(a.direction), a.pitch)
            )
    if j.kind == "spherical":
        out.append(joint_term(j))
    return out


def part_term(part: Joint | Contact, locked: frozenset[str] = frozenset(), finite: bool = False) -> Term:
    """The term of one edge of the hand's graph: a joint's (with `locked` axes held), or a
    contact's equivalent (with `finite`, its finite model)."""
    if isinstance(part, Contact):
        return finite_contact_term(part) if finite else contact_term(part)
    return product(*joint_factors(part, locked))


def inverse(t: Term) -> Term:
    """The set of inverses of t's elements: an edge walked from its object side to its palm side.
    A subgroup is its own; a product's is its factors' in reverse order, an intersection's its
    parts'. S2 (not a subgroup) has none written here: ValueError."""
    if isinstance(t, Sub):
        if not t.is_subgroup:
            raise ValueError(f"no inverse of {t} is written in the algebra")
        return t
    if isinstance(t, Meet):
        return meet(*(inverse(p) for p in t.parts))
    return product(*(inverse(f) for f in reversed(factors(t))))
