"""The check of a contact type's derivation against the catalog (paper, sec. II.B).

`check_contact` compares the derivation of dexgroup.derivation.contacts with the catalog's
`equivalent`: equal in the engine's canonical form for an exact entry; for a `first-order`
entry, where the chain is not a subgroup, the same tangent space at the identity and the
same dimension (numerically, at random geometry), recorded as `≃`, never as `=`. Anything
else is an error of the catalog.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..algebra.terms import Sub, Term
from ..derivation.contacts import FIRST_ORDER, ContactDerivation, catalog_error, catalog_term, context, derive_contact
from ..derivation.engine import Engine
from ..derivation.matching import normalize
from ..errors import DexgroupError, did_you_mean
from ..hand.catalog import contact_names, load_contacts
from ..resources import data_file
from . import lie
from .compare import compare_at
from .numeric import generic_dim, tangent_at_identity
from .witness import Valuation

SEEDS = (0, 1, 2)  # numeric valuations for dimensions and first-order steps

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


def _dim(t: Term, vals) -> tuple[int, str]:
    if isinstance(t, Sub):
        return t.dim, ""
    dims = {generic_dim(t, w, np.random.default_rng(s)) for w, s in zip(vals, SEEDS)}
    if len(dims) != 1:
        raise ValueError(f"unstable dimension of {t}: {sorted(dims)}")
    return dims.pop(), "numeric"


def first_order(lhs: Term, rhs: Term, vals) -> tuple[int, int, bool]:
    """(dim lhs, dim rhs, same tangent space at the identity) at every valuation; a
    disagreement between valuations raises ValueError (the numbers are not firm)."""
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
    derived = d.derived
    assert derived is not None, "derive_contact first"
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
            dl, dr, same = first_order(derived, target, vals)
            if entry.equality == "first-order" and same and dl == dr:
                d.relation = FIRST_ORDER
                d.add(label=entry.name, lhs=d.derived, rhs=target, relation=FIRST_ORDER, rule="first-order",
                      premises=(d.steps[-1].number,), dim=dr, dim_how="numeric",
                      note="the same tangent space at the identity and the same dimension (numeric, at random "
                           "geometry): a first-order statement, not an equality of sets")
            else:
                if same and dl == dr:
                    sets = compare_at(d.derived, target, vals, list(SEEDS), samples=2)
                    how = ("they agree to first order (the same tangent space at the identity) but are different "
                           "sets (sampled elements of one are not in the other)" if not sets.equal else
                           "they agree numerically, but no rule proves them equal (a rule for rules/ is missing)")
                    hint = "; if only the first order is meant, say `equality = \"first-order\"`" if not sets.equal else ""
                elif dl == dr:
                    how, hint = "they differ even to first order (their tangent spaces at the identity differ)", ""
                else:
                    how, hint = f"its dimension is {dl}, not {dr}", ""
                raise catalog_error(entry, path, "equivalent",
                             f"contact '{entry.name}': the Bruyninckx–Hunt chain of {_a(entry.fingertip)} fingertip on "
                             f"{_a(entry.object)} object with friction {entry.friction} gives {d.derived}, not the "
                             f"catalog's {shown}: {how}{hint}")
        d.dim, d.dim_how = _dim(derived, vals)
    except ValueError as exc:
        raise catalog_error(entry, path, "equivalent", f"contact '{entry.name}': {exc}") from None
    if d.dim != entry.dof:
        raise catalog_error(entry, path, "dof", f"contact '{entry.name}': dof = {entry.dof}, but its equivalent "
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
