"""Classical parallel mechanisms, written as hands whose legs are rigidly attached to the platform
(tests/models/mechanisms/*.hand), are proved with their textbook motion sets (issue 20).

Each expected set comes from the legs' algebra, said in each file's comment and here: a leg of
three revolutes along u on axes not in one plane generates G(u); a slider not normal to u adds
the translation along u, X(u) = T(v)·G(u); three rotations about independent axes through O
give S(O); three sliders along independent directions T3. The platform moves as every leg
allows, the legs' intersection: idempotence where the legs agree, X(u1) ∩ X(u2) = T3 for
independent u1, u2. The certificate confirms each: its dimension agrees and the derived set
passes two-way membership. The 3-RPS stays a set no product of subgroups names.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import dexgroup

MECHANISMS = Path(__file__).parent / "models" / "mechanisms"

PROVED = [
    ("planar-3RRR", "{G(z)}", "gen-G-3R"),
    ("planar-3PRR", "{G(z)}", "gen-G-TRR"),
    ("planar-3RPR", "{G(z)}", "gen-G-RTR"),
    ("spherical-3RRR", "{S(O)}", "gen-S-3R"),
    ("schoenflies-4PRRR", "{X(z)}", "prod-T-G"),
    ("schoenflies-2leg", "{X(z)}", "prod-T-G"),
    ("translational-3PPP", "{T3}", "gen-T3-3T"),
    ("translational-3RRC", "{T3}", "meet-X-X"),
    ("translational-3CRR", "{T3}", "meet-X-X"),
    ("translational-3PRRR", "{T3}", "meet-X-X"),
]


@pytest.mark.slow  # the certificate and its membership check, per mechanism
@pytest.mark.parametrize("name,expected,uses", PROVED, ids=[p[0] for p in PROVED])
def test_a_classical_mechanism_is_proved_with_its_textbook_set(name, expected, uses):
    a = dexgroup.analyze(dexgroup.load(MECHANISMS / f"{name}.hand"))
    assert (a.status, str(a.result)) == ("proved", expected), a.text()
    assert a.agrees and a.membership[0] == "holds", a.text()
    assert uses in {s.rule for s in a.derivation.steps}
    assert not any(s.rule == "unreduced" for s in a.derivation.steps)


def test_the_legs_reduce_by_rules_and_the_lattice_alone():
    """Without the certificate: every leg to one subgroup, and the legs' intersection to the
    platform's set, each step a rule of the files or a fact of the lattice."""
    from dexgroup.algebra.terms import Sub
    from dexgroup.derivation.engine import derive
    from dexgroup.rulebook.files import default_rules

    ids = {r.id for r in default_rules()}
    for name, expected, _ in PROVED:
        d = derive(dexgroup.load(MECHANISMS / f"{name}.hand"))
        assert (d.status, str(d.result)) == ("proved", expected), name
        assert all(isinstance(t, Sub) for t in d.fingers.values()), name  # each leg one subgroup
        assert {s.rule for s in d.steps} <= ids | set(d.facts) | {"contact", "serial", "relations"}


@pytest.mark.slow
def test_the_3rps_stays_a_set_no_product_names():
    """R(A, u)·T(v)·S(E) per leg (v ⊥ u) is no subgroup; three legs leave a 3-dimensional set,
    two rotations and a coupled translation, that no product of Hervé's subgroups is."""
    a = dexgroup.analyze(dexgroup.load(MECHANISMS / "3-RPS.hand"))
    assert a.status == "unnamed" and a.dim == 3, a.text()
    assert a.derivation.status == "unresolved"
