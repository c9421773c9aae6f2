"""`couple` lines: their errors, the exact coupled certificate, the derivation as an outer bound,
and step 5 with an actuator driving its coupled group.

The reference hand is 2F-2RR (two planar RR fingers along y, point contacts), whose object
mobility is 4: each finger is G(y)·S(C), and their intersection G(y)·R(C1, line(C1,C2)).
Coupling finger 1's two joints (θ_B1 = r θ_A1) removes one joint parameter. The chain
had no idle motion (chain mobility 4 = object mobility), so the object loses exactly one
dimension: 3, at first order and nearby, whatever r ≠ 0.
"""

from __future__ import annotations

import numpy as np
import pytest

import dexgroup
from dexgroup.api import analyze
from dexgroup.certificate.certify import certify, closed_chain
from dexgroup.certificate.coupling import fixed_axes
from dexgroup.errors import DexgroupError
from dexgroup.certificate.witness import make_witness
from support import marked

BASE = """hand "c" {
    finger 1 {
        revolute A1 along u1
        revolute B1 along v1
        contact C1 point-with-friction
    }
    finger 2 {
        revolute A2 along u2
        revolute B2 along v2
        contact C2 point-with-friction
    }
    parallel u1 v1 u2 v2 y
    %s
}
"""


def coupled(line: str) -> dexgroup.Hand:
    return dexgroup.parse_text(BASE % line, "c.hand")


@pytest.mark.parametrize("ratio", ["1.0", "-2.5", "0.3"])
def test_coupled_certificate_loses_one_dimension(ratio):
    free, tied = dexgroup.parse_text(BASE % "", "f.hand"), coupled(f"couple B1 = {ratio} * A1")
    cf, ct = certify(free), certify(tied)
    assert (cf.tangent_dim, cf.finite_dim, cf.chain_mobility) == (4, 4, 4)
    assert (ct.tangent_dim, ct.finite_dim, ct.chain_mobility) == (3, 3, 3)
    assert not ct.unstable
    assert dexgroup.mobility(tied).M == dexgroup.mobility(free).M - 1 == 3


def test_coupled_samples_keep_the_coupling_and_the_closure():
    """Finite, not only first order: sampled configurations far from the grasp satisfy
    θ_B1 = 0.7 θ_A1 exactly and close the chain."""
    hand = coupled("couple B1 = 0.7 * A1")
    cc = closed_chain(hand, make_witness(hand, 0))
    rng = np.random.default_rng(3)
    found = 0
    for _ in range(10):
        psi = cc.sample(rng, 0.3)
        if psi is None:
            continue
        found += 1
        theta = cc.split(psi)[0]
        assert theta[1] == pytest.approx(0.7 * theta[0], abs=1e-12)
        assert np.linalg.norm(cc.residual(psi)) < 1e-9
        assert cc.object_tangent(psi).shape[1] == 3
    assert found >= 5


def test_derivation_is_an_outer_bound_never_an_equality():
    a = analyze(coupled("couple B1 = 1.0 * A1"))
    assert a.derivation.relation == "⊆"
    serial = [s for s in a.derivation.steps if s.label == "S1" and s.rule == "serial"]
    assert serial[0].relation == "⊆" and "outer bound" in serial[0].note
    text = a.text()
    assert ("displacement set of the object: dim 3 by the certificate, inside the outer bound"
            " {G(y)}·{R(C1, line(C1,C2))} (dim 4, proved") in text
    assert "S1 ⊆" in text
    # without the certificate, only the bound
    assert "displacement set of the object ⊆ {G(y)}·{R(C1, line(C1,C2))}" in analyze(a.hand, certificate=False).text()
    assert a.certificate.finite_dim == 3 < a.dim == 4
    assert a.to_json()["displacement"]["relation"] == "⊆"
    # an uncoupled hand keeps its equality
    assert analyze(dexgroup.parse_text(BASE % "", "f.hand")).derivation.relation == "="


def test_a_coupled_result_gives_the_certificates_dimension_first_in_every_format():
    """The certificate's own dimension (3, the coupled hand's), then the derivation's outer bound
    (4, the uncoupled chains'): never "within the bound with dim 4", which reads as 4."""
    a = analyze(coupled("couple B1 = 1.0 * A1"))
    said = "finds dim 3, inside the outer bound of dim 4"
    assert f"certificate (seeds 0, 1, 2) {said}" in a.text()
    assert said in a.markdown() and said in a.latex()
    data = a.to_json()["certificate"]
    assert (data["agreement"], data["agrees"], data["finite_dim"]) == (said, True, 3)
    plain = analyze(dexgroup.parse_text(BASE % "", "f.hand")).to_json()["certificate"]
    assert (plain["agreement"], plain["agrees"]) == ("agrees with dim 4", True)


def test_an_actuation_of_a_coupled_hand_gives_the_certificates_dimension_first():
    """Actuating A2 and B2 leaves finger 1's coupled motion: the certificate finds 1 where the
    uncoupled chain's bound is 2 (as `test_schemes_drive_coupled_groups`)."""
    a = analyze(coupled("couple B1 = 1.0 * A1\n    actuate A2 B2"))
    line = next(x for x in a.text().splitlines() if x.startswith("actuate"))
    assert "the certificate finds dim 1 uncontrolled, inside the outer bound" in line and "(dim 2," in line


def test_an_actuator_drives_its_coupled_group():
    hand = coupled("couple B1 = 1.0 * A1")
    assert fixed_axes(hand, frozenset({"A1:u1"})) == {"A1:u1", "B1:v1"}
    assert fixed_axes(hand, frozenset({"B1:v1"})) == {"A1:u1", "B1:v1"}  # the follower's actuator is the group's
    # Actuating A1 and A2 holds finger 1 still (S(C1)) and leaves finger 2 one joint: what
    # escapes is exactly that set, no coupling left moving, so an equality again.
    a = analyze(hand, actuate=["A1", "A2"])
    assert a.derivation.relation == "="
    assert a.certificate.finite_dim == a.dim == 1


def test_a_coupling_with_two_leaders_fixes_only_what_the_locks_force():
    hand = coupled("couple B1 = 1.0 * A1 - 0.5 * A2")
    assert fixed_axes(hand, frozenset({"A1:u1"})) == {"A1:u1"}  # B1 still follows A2
    assert fixed_axes(hand, frozenset({"A1:u1", "A2:u2"})) == {"A1:u1", "A2:u2", "B1:v1"}
    assert certify(hand).finite_dim == 3


CASES = [
    ("couple B1 = 1.0 * «Q1", "unknown-axis", "no joint axis is called 'Q1'"),
    ("couple B1 = 1.0 * «B1", "self-coupling", "coupled to itself"),
    ("couple B1 = 0 * «A1", "zero-coupling", "ratio of A1:u1 is 0"),
    ("‹couple B1 = 1 * A1  couple «B1 = 2 * A2", "duplicate-coupling", "coupled twice"),
    ("‹couple B1 = 1 * A1  couple A2 = 1 * «B1", "chained-coupling", "is itself coupled"),
    ("couple B1 = 1 * A1 + 2 * ‹A2 - 1 * «A2", "duplicate-axis", "appears twice"),
    ("couple B1 = 1.0 «A1", "syntax", "expected '*'"),
    ("couple «= 1 * A1", "syntax", "unexpected '='"),
]


@pytest.mark.parametrize("line,label,words", CASES, ids=[c[1] + str(i) for i, c in enumerate(CASES)])
def test_coupling_errors_are_located(line, label, words):
    text, primary, notes = marked(BASE % line)
    with pytest.raises(DexgroupError) as exc:
        dexgroup.parse_text(text, "c.hand")
    err = exc.value
    assert err.label == label and words in err.message
    assert (err.span.line, err.span.column) == primary
    assert [(n.span.line, n.span.column) for n in err.notes if n.span.line > 0] == notes  # located notes


def test_schemes_drive_coupled_groups():
    """With B1 following A1, the actuable axes are A1, A2, B2: C(3, 2) = 3 schemes of two.
    Actuating A2 and B2 holds finger 2 at S(C2) while finger 1 (A1 and B1 moving as one)
    stays free: the derivation bounds what escapes by its uncoupled chain (dim 2), and the
    finite survey finds 1: C1 stays on its curve at its distance from C2, so only the
    rotation about the line C1C2 is left."""
    from dexgroup.actuation.schemes import certify_failing, survey

    hand = coupled("couple B1 = 1.0 * A1")
    s = survey(hand, 2)
    assert s.total == 3 and s.controlling == 0
    by_scheme = {frozenset(next(c.schemes())): c.outcome for c in s.classes}
    o = by_scheme[frozenset({"A2:u2", "B2:v2"})]
    assert (o.status, o.bound, o.dim) == ("bound", True, 2)
    certify_failing(s)
    o = {frozenset(next(c.schemes())): c.outcome for c in s.classes}[frozenset({"A2:u2", "B2:v2"})]
    assert (o.status, o.bound, o.dim) == ("certified", True, 1)
    assert certify(hand, locked=frozenset({"A2:u2", "B2:v2"})).finite_dim == 1


def test_schemes_hold_a_coupling_across_fingers():
    """B2 following A1 ties the fingers into one unit of the survey: its actuable axes are A1,
    B1, A2, and each scheme's class agrees with the certificate of one of its schemes."""
    from dexgroup.actuation.schemes import actuable_axes, certify_failing, survey

    hand = coupled("couple B2 = 1.0 * A1")
    assert actuable_axes(hand) == ["A1:u1", "B1:v1", "A2:u2"]
    s = survey(hand, 2)
    certify_failing(s)
    for c in s.classes:
        assert c.outcome.dim == certify(hand, locked=frozenset(c.example())).finite_dim
