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
    d = derive(dexgroup.load(MECHANISMS / "3-RPS.hand"))  # and no rule names the 3-RPS's set
    assert d.status == "unresolved" and not any(isinstance(t, Sub) for t in d.fingers.values())


@pytest.mark.slow
def test_the_3rps_stays_a_set_no_product_names():
    """R(A, u)·T(v)·S(E) per leg (v ⊥ u) is no subgroup; three legs leave a 3-dimensional set,
    two rotations and a coupled translation, that no product of Hervé's subgroups is."""
    a = dexgroup.analyze(dexgroup.load(MECHANISMS / "3-RPS.hand"))
    assert a.status == "unnamed" and a.dim == 3, a.text()
    assert a.derivation.status == "unresolved"


def _cpp_hand(first: str, second: str):
    return dexgroup.loads(f"""hand "cpp-schoenflies" {{
    finger 1 {{ {first}  contact E1 rigid }}
    finger 2 {{ {second}  contact E2 rigid }}
}}""")


def test_a_cylinder_and_two_sliders_against_a_schoenflies_finger():
    """The issue's hand that ended in a traceback from the learner: C(A1, z)·T(x)·T(y) is
    C(A1, z)·P(z) = X(z), the Schoenflies finger T(z)·G(z) = X(z), and X(z) ∩ X(z) = X(z) by
    idempotence; with the sliders along a, b and the Schoenflies finger along v, X(u) ∩ X(v) = T3."""
    from dexgroup.derivation.engine import derive

    schoenflies = "prismatic along z  revolute A2 along z  revolute B2 along z  revolute E2 along z"
    d = derive(_cpp_hand("cylindrical A1 along z  prismatic along x  prismatic along y", schoenflies))
    assert (d.status, str(d.result)) == ("proved", "{X(z)}")
    assert [s.rule for s in d.steps if s.rule not in ("contact", "serial")] == [
        "prod-T-T", "prod-P-C", "gen-G-3R", "prod-T-G", "law-idempotence"]
    d = derive(_cpp_hand("cylindrical A1 along u  prismatic along a  prismatic along b",
                         "prismatic along w  revolute A2 along v  revolute B2 along v  revolute E2 along v"))
    assert (d.status, str(d.result)) == ("proved", "{T3}") and d.steps[-1].rule == "meet-X-X"


@pytest.mark.slow  # the certificate, the identification and the learner's property check
def test_where_the_sliders_straddle_the_cylinder_the_learner_proposes_without_a_traceback(tmp_path, capsys):
    """T(x)·C(A1, z)·T(y) is left a product (no rule of two factors reduces it); against X(v) the
    intersection is identified as T3, and the learner's proposal is property-checked and written."""
    from dexgroup.cli import main

    hand = tmp_path / "cpp.hand"
    hand.write_text("""hand "cpp-straddle" {
    finger 1 { prismatic along x  cylindrical A1 along z  prismatic along y  contact E1 rigid }
    finger 2 { revolute A2 along v  revolute B2 along v  revolute E2 along v  prismatic along w  contact E2 rigid }
}
""", encoding="utf-8")
    rules = tmp_path / "learned.rules"
    main(["analyze", str(hand), "--suggest-rules", str(rules)])
    out = capsys.readouterr().out
    assert "identified as {T3} by the certificate" in out and "Traceback" not in out
    assert "gives  T3" in rules.read_text(encoding="utf-8")
