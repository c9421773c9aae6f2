"""A frictionless point contact slides on the object's face: the certificate's finite model.

On a planar face Π through C (normal n) the object's displacements relative to the fingertip
are {h : C ∈ h(Π)} = S(C)·P(n) (hand_terms.FINITE_CONTACTS). A fingertip that can itself slide
in the tangent plane (a prismatic joint along t ⊥ n) meets the turned face along the line
C + s·t wherever that line is not parallel to it, so the finger reaches every displacement
near the grasp (dimension 6), though its tangent space at the grasp is 5-dimensional. The
catalog's first-order equivalent P(n)·S(C) would absorb T(t) and say 5.
"""

from __future__ import annotations

import dexgroup
from dexgroup.api import analyze
from dexgroup.certificate.certify import certify


def _hand(joint: str, relation: str = "") -> dexgroup.Hand:
    return dexgroup.parse_text(f"""hand "slide" {{
    finger 1 {{ {joint} contact C1 point-without-friction normal n1 }}
    {relation}
}}
""", "slide.hand")


def test_sliding_in_the_tangent_plane_reaches_every_displacement():
    c = certify(_hand("prismatic E1 along t1", "perpendicular t1 n1"))
    assert c.tangent_dim == 5 and c.finite_dim == 6 and not c.unstable


def test_the_contact_alone_is_five_dimensional():
    c = certify(_hand(""))
    assert c.tangent_dim == c.finite_dim == 5


def test_the_derivation_uses_the_finite_model_and_agrees():
    a = analyze(_hand("prismatic E1 along t1", "perpendicular t1 n1"))
    assert a.dim == 6 and a.agrees and a.status != "contradicted"
    assert "planar object face" in a.derivation.steps[0].note


def test_a_planar_finger_with_a_frictionless_contact_is_d():
    """G(y)·S(C1)·P(n1) = D (rule gen-D-GSP), so the other finger's constraint is the set."""
    from dexgroup.language.expressions import parse_term

    hand = dexgroup.parse_text("""hand "r10" {
    finger 1 { revolute A1 along y  revolute B1 along v1  contact C1 point-without-friction normal n1 }
    finger 2 { prismatic E2 along z  revolute A2 along u2  revolute B2 along v2  contact C2 point-with-friction }
    parallel y v1 u2 v2
}
""", "r10.hand")
    a = analyze(hand)
    assert a.status == "proved" and a.agrees
    assert "gen-D-GSP" in [s.rule for s in a.derivation.steps] and a.derivation.fingers["1"] == parse_term("D")
