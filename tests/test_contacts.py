"""Contact equivalents derived from the Bruyninckx–Hunt chain (engine/contacts.py).

For every catalog contact: (a) the derivation, by the engine's rules, reaches the
catalog's equivalent (or, for an entry marked first-order, agrees with it to
first order, recorded as such); (b) independently of the rules, the chain's twists
at random geometry (locked joints removed, translations for centres at infinity)
span the equivalent's tangent space at the identity, of dimension dof, and for the
exact entries sampled finite elements of each lie in the other. The expected
values are the catalog's own; the negative controls feed the checks wrong
equivalents and watch them fail.
"""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

from dexgroup.derivation import contacts as bh
from dexgroup.hand.catalog import ContactType, load_contacts
from dexgroup.certificate.compare import compare_at
from dexgroup.certificate.contacts import check_contact
from dexgroup.cli import main
from dexgroup.errors import DexgroupError
from dexgroup.certificate.lie import rank, same_space
from dexgroup.certificate.chains import chain
from dexgroup.resources import data_file
from dexgroup.rulebook.files import default_rules
from dexgroup.algebra.terms import Dir, Pt, Sub, product
from dexgroup.language.expressions import parse_term
from dexgroup.certificate.witness import Valuation

CATALOG = load_contacts()
ENTRIES = [pytest.param(e, id=e.name) for e in CATALOG.values()]
PRESET_STEPS = {"bruyninckx-hunt", "curvature", "friction", "relations", "def-S2", "first-order"}
SEEDS = (11, 12)


def unit(x):
    return x / np.linalg.norm(x)


# -- the chain as numbers, built here from the preset's joints, not from the rules --------


def numeric_chain(joints, rng):
    """(twists as rows, a Valuation, the chain as a term over fresh names at those numbers).

    Geometry: a random contact point C and normal v; the fingertip's principal frame
    (u_a, w_a) and the object's (u_b, w_b) at a random angle; each finite centre of
    curvature on the normal at a random distance from C. A joint about the axis u
    through p has the twist (u, p × u); a joint whose centre is at infinity has
    (0, v × u), the limit of (u, (C + ρv) × u)/ρ as ρ → ∞."""
    C = rng.normal(size=3)
    v = unit(rng.normal(size=3))
    u_a = unit(np.cross(v, rng.normal(size=3)))
    w_a = np.cross(v, u_a)
    phi = rng.uniform(0.4, 1.2)
    u_b = np.cos(phi) * u_a + np.sin(phi) * w_a
    w_b = np.cross(v, u_b)
    axes = {"v": v, "u_a": u_a, "w_a": w_a, "u_b": u_b, "w_b": w_b}
    centres = {"C": C}
    for name in ("A_r", "A_R", "B_r", "B_R"):
        centres[name] = C + rng.choice([-1, 1]) * rng.uniform(0.4, 1.5) * v
    twists, points, dirs, factors = [], {}, {}, []
    for k, j in enumerate(joints):
        if j.locked:
            continue
        u = axes[j.axis]
        if j.centre is None:
            dirs[f"d{k}"] = np.cross(v, u)
            twists.append(np.concatenate([np.zeros(3), dirs[f"d{k}"]]))
            factors.append(Sub("T", (Dir(f"d{k}"),)))
        else:
            p = centres[j.centre]
            points[f"P{k}"], dirs[f"d{k}"] = p, u
            twists.append(np.concatenate([u, np.cross(p, u)]))
            factors.append(Sub("R", (Pt(f"P{k}"), Dir(f"d{k}"))))
    val = Valuation(points=centres | points, directions=axes | dirs, tangents={"C": (u_a, w_a)})
    return np.array(twists).reshape(-1, 6), val, product(*factors)


def tangent_check(joints, equivalent, dof, rng) -> tuple[bool, bool]:
    """(the chain's twists span the equivalent's tangent space at I, their rank is dof)."""
    twists, val, _ = numeric_chain(joints, rng)
    eq = chain(equivalent, val)
    return same_space(twists.T, eq.T), rank(twists.T) == dof


def equivalent_of(entry: ContactType):
    return bh.catalog_term(entry, data_file("catalogs", "contacts.toml"))[0]


# -- (a) the derivation ------------------------------------------------------------------


@pytest.mark.parametrize("entry", ENTRIES)
def test_the_derivation_reaches_the_catalog_equivalent(entry):
    d = check_contact(bh.derive_contact(entry))
    rules = {r.id for r in default_rules()} | set(d.facts)  # the rule files' rules, the lattice's facts
    assert all(s.rule in PRESET_STEPS or s.rule in rules for s in d.steps), [s.rule for s in d.steps]
    assert d.dim == entry.dof
    assert d.steps[-1].rhs == d.equivalent
    if entry.equality == "exact":
        # An equality of sets, every step `=`, ending in the catalog's term.
        assert d.relation == "=" and d.derived == d.equivalent
        assert all(s.relation == "=" for s in d.steps)
    else:
        # First order only: the last step says so, and no step claims `=` with the equivalent.
        last = d.steps[-1]
        assert (last.relation, last.rule) == (bh.FIRST_ORDER, "first-order")
        assert d.derived != d.equivalent
        assert not any(s.relation == "=" and s.rhs == d.equivalent for s in d.steps)


def test_the_preset_steps_say_what_became_of_each_joint():
    d = bh.derive_contact(CATALOG["planar-with-friction"])
    curvature = [s for s in d.steps if s.rule == "curvature"]
    assert len(curvature) == 2 and all("at infinity" in s.note for s in curvature)
    friction = next(s for s in d.steps if s.rule == "friction")
    assert friction.rhs == Sub("I") and "torsion" in friction.note and friction.assumptions


# -- (b) the chain's twists, numerically -------------------------------------------------


@pytest.mark.parametrize("entry", ENTRIES)
def test_the_chain_twists_span_the_equivalent(entry):
    d = bh.derive_contact(entry)
    equivalent = equivalent_of(entry)
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        same, dof = tangent_check(d.joints, equivalent, entry.dof, rng)
        assert same, f"{entry.name}: the chain's twists do not span the tangent space of {equivalent}"
        assert dof, f"{entry.name}: the chain's twists do not have rank {entry.dof}"


@pytest.mark.parametrize("entry", ENTRIES)
def test_finite_elements_of_the_chain_lie_in_the_equivalent(entry):
    d = bh.derive_contact(entry)
    _, val, term = numeric_chain(d.joints, np.random.default_rng(SEEDS[0]))
    cmp = compare_at(term, equivalent_of(entry), [val], [SEEDS[0]], samples=2)
    assert cmp.lhs_dim == cmp.rhs_dim == entry.dof and cmp.same_tangent
    if entry.equality == "exact":
        assert cmp.lhs_in_rhs and cmp.rhs_in_lhs, cmp
    else:
        # Marked first-order because it is not more: sampled elements tell the sets apart.
        assert not (cmp.lhs_in_rhs and cmp.rhs_in_lhs), cmp


SHAPES = list(bh.SHAPES)


@pytest.mark.parametrize("friction", ["none", "sliding", "sliding+torsion"])
def test_every_preset_derivation_keeps_the_chain_tangent_space(friction):
    """Beyond the catalog: for every pair of shapes the derived term's twists at the
    identity are the chain's (the preset steps and rules lose or add nothing)."""
    rng = np.random.default_rng(7)
    for fingertip, obj in itertools.product(SHAPES, SHAPES):
        entry = ContactType(name="t", fingertip=fingertip, object=obj, friction=friction, equivalent="I", dof=0,
                            source="test")
        d = bh.derive_contact(entry)
        twists, val, _ = numeric_chain(d.joints, rng)
        assert same_space(twists.T, chain(d.derived, val).T), f"{fingertip} on {obj}, {friction}: {d.derived}"


def test_a_centre_at_infinity_gives_the_translation_perpendicular_to_its_axis():
    rng = np.random.default_rng(3)
    C, v = rng.normal(size=3), unit(rng.normal(size=3))
    u = unit(np.cross(v, rng.normal(size=3)))
    for rho in (1e3, 1e6):
        twist = np.concatenate([u, np.cross(C + rho * v, u)]) / rho
        assert np.allclose(twist, np.concatenate([np.zeros(3), np.cross(v, u)]), atol=10 / rho)


# -- negative controls -------------------------------------------------------------------


def test_swapped_equivalents_fail_the_numeric_check():
    entries = list(CATALOG.values())
    checked = 0
    for a, b in itertools.permutations(entries, 2):
        if a.equivalent == b.equivalent:
            continue
        same, dof = tangent_check(bh.derive_contact(a).joints, equivalent_of(b), b.dof, np.random.default_rng(5))
        assert not (same and dof), f"{a.name}'s chain passes as {b.name}'s {b.equivalent}"
        checked += 1
    assert checked == len(entries) * (len(entries) - 1)


def test_sampled_elements_tell_sets_with_one_tangent_space_apart():
    """G(v)·R(C, w) has the tangent space of an edge on a plane, but is the inverse motion."""
    entry = CATALOG["line-without-friction"]
    _, val, term = numeric_chain(bh.derive_contact(entry).joints, np.random.default_rng(SEEDS[0]))
    cmp = compare_at(term, parse_term("G(v)·R(C, w_a)"), [val], [SEEDS[0]], samples=2)
    assert cmp.lhs_dim == cmp.rhs_dim and cmp.same_tangent
    assert not cmp.lhs_in_rhs and not cmp.rhs_in_lhs


def _catalog(tmp_path, name, field, value):
    """A copy of the shipped catalog with one field of one entry set to `value`."""
    lines = data_file("catalogs", "contacts.toml").read_text(encoding="utf-8").split("\n")
    start = lines.index(f"[{name}]")
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("[")), len(lines))
    at = next((i for i in range(start, end) if lines[i].split("=")[0].strip() == field), None)
    if at is None:
        lines.insert(start + 1, f"{field} = {value}")
    else:
        lines[at] = f"{field} = {value}"
    path = tmp_path / "contacts.toml"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path, load_contacts(path)[name]


@pytest.mark.parametrize("name, field, value, words", [
    pytest.param("point-with-friction", "equivalent", '"G(v)"', ["gives {S(C)}", "differ even to first order"],
                 id="swapped-with-planar-without-friction"),
    pytest.param("soft-finger", "equivalent", '"S(C)"', ["gives {S2(C)}", "dimension is 2, not 3"], id="soft-as-hard"),
    pytest.param("line-without-friction", "equivalent", '"G(v)·R(C, w)"', ["agree to first order", "different sets",
                 "first-order"], id="the-inverse-motion"),
    pytest.param("point-without-friction", "equality", '"exact"', ["agree to first order"], id="first-order-as-exact"),
    pytest.param("planar-without-friction", "equality", '"first-order"', None, id="first-order-but-exact"),
    pytest.param("line-with-friction", "equivalent", '"R(C, v)"', ["differ even to first order"], id="wrong-axis"),
    pytest.param("planar-with-friction", "dof", "1", ["dof = 1", "dimension 0"], id="wrong-dof"),
    pytest.param("line-with-friction", "equivalent", '"R(A, w)"', ["names 'A'"], id="a-name-it-cannot-have"),
])
def test_a_catalog_entry_the_chain_contradicts_is_an_error(tmp_path, name, field, value, words):
    path, entry = _catalog(tmp_path, name, field, value)
    d = bh.derive_contact(entry)
    if words is None:  # more modest than true is not false: accepted, and found exact
        assert check_contact(d, path).relation == "="
        return
    with pytest.raises(DexgroupError) as exc:
        check_contact(d, path)
    err = exc.value
    assert err.label == "catalog-mismatch" and all(w in err.message for w in words), err.message
    line = err.line_text(err.span.line)
    assert line is not None and line.startswith(f"{field if field != 'equality' else 'equivalent'} =")


# -- the command line ----------------------------------------------------------------------


def test_contacts_command_prints_every_contact(capsys):
    main(["contacts"])
    out = capsys.readouterr().out
    for e in CATALOG.values():
        assert f"{e.name}" in out and f"{e.fingertip} fingertip, {e.object} object, friction {e.friction}" in out
        assert f"(dof {e.dof}; " in out and e.source in out
    assert out.count("equivalent: ") == len(CATALOG)
    assert "≃ {P(v)}·{S(C)}" in out and "to first order only" in out


def test_contacts_command_by_alias_and_as_json(capsys):
    main(["contacts", "hard-finger", "--format", "json"])
    data = json.loads(capsys.readouterr().out)["contacts"]
    assert [c["name"] for c in data] == ["point-with-friction"]
    assert data[0]["equivalent"] == "{S(C)}" and data[0]["dof"] == 3 and data[0]["steps"][-1]["rule"] == "gen-S-3R"


def test_contacts_command_unknown_name(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["contacts", "point-with-fricton"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().split("\n")
    assert len(err) == 1 and "unknown contact type 'point-with-fricton'" in err[0] and "point-with-friction" in err[0]
