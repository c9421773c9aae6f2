"""The common-factor rule (docs: Mathematics, common factor): (H·A) ∩ (H·B) = H·((H·A) ∩ B) for a subgroup H.

The engine takes it where two finger constraints share their first factor and no
intersection rule reduces the pair, then tries the rules on the inner
intersection; an inner intersection no rule reduces stays inside the product,
and the certificate measures it (numeric.Linkage).
"""

import numpy as np
import pytest

import dexgroup
from dexgroup.certificate import lie
from dexgroup.api import analyze
from dexgroup.certificate.steps import certify_derivation
from dexgroup.rulebook.conditions import Context
from dexgroup.derivation.engine import derive
from dexgroup.derivation.matching import match_whole
from dexgroup.certificate.chains import Linkage, closed_chain
from dexgroup.certificate.numeric import NumericLimit, contains, generic_dim, sample_path, tangent_at_identity
from dexgroup.rulebook.files import default_rules
from dexgroup.algebra.terms import Meet, Product, Var
from dexgroup.language.expressions import parse_term
from dexgroup.language.validate import geometry
from dexgroup.certificate.witness import Valuation

from support import catalog_hand

# Both fingers ride a prismatic stage along z: their constraints share the factor T(z),
# and what follows it, T(z)·R(A1, u1)·S(C1) ∩ R(A2, u2)·S(C2), no rule reduces.
LIFT = """
hand "2F-lift" {
    finger 1 { prismatic along z  revolute A1 along u1  contact C1 point-with-friction }
    finger 2 { prismatic along z  revolute A2 along u2  contact C2 point-with-friction }
}
"""


def _valuation(seed=3):
    rng = np.random.default_rng(seed)
    unit = lambda v: v / np.linalg.norm(v)
    return Valuation(points={k: rng.normal(size=3) for k in "ABCN"},
                     directions={**{k: np.eye(3)[i] for i, k in enumerate("xyz")}, "u": unit(rng.normal(size=3))})


# -- the rule language: a term variable ending a product stands for the rest ----------

def test_a_trailing_term_variable_takes_the_rest_of_the_word():
    ctx = Context(geometry=geometry(catalog_hand("2F-2RR")), normals={})
    pat = Product((Var("_H"), Var("_A")))
    word = parse_term("G(y)·R(C1, y)·S(C1)")
    b = match_whole(pat, word, {}, ctx)
    assert b == {"_H": parse_term("G(y)"), "_A": parse_term("R(C1, y)·S(C1)")}
    assert match_whole(pat, parse_term("G(y)"), {}, ctx) is None  # one factor: nothing for _A


def test_the_rule_needs_a_subgroup():
    """Only H·H = H makes the rule true: S2(N)·S2(N) = S(N), so the soft-finger factor S2(N),
    or a product, is no common factor."""
    from dexgroup.rulebook.conditions import decide

    ctx = Context(geometry=geometry(catalog_hand("2F-2RR")), normals={})
    assert decide("subgroup", [parse_term("G(y)")], ctx) == (True, None)
    assert decide("subgroup", [parse_term("S2(C1)")], ctx)[0] is False
    assert decide("subgroup", [parse_term("G(y)·S(C1)")], ctx)[0] is False
    rule = next(r for r in default_rules() if r.id == "cf-H")
    assert [str(c) for c in rule.conditions] == ["subgroup(_H)"]


# -- numerics of an intersection inside a product --------------------------------------

def test_a_linkage_of_a_plain_intersection_is_the_closed_chain():
    val = _valuation()
    t = parse_term("G(u)·S(A) ∩ G(u)·S(B)")
    link, cc = Linkage(t, val), closed_chain(t, val)
    rng = np.random.default_rng(1)
    for Theta in [np.zeros(link.n)] + [cc.sample(rng, 0.3) for _ in range(3)]:
        assert lie.same_space(link.tangent(Theta), cc.object_tangent(Theta))


def test_tangent_dimension_samples_and_membership_of_h_times_a_meet():
    """T(z)·(S(A) ∩ S(B)) = T(z)·R(A, line(A, B)): a 2-dimensional set."""
    val = _valuation()
    t, same = parse_term("T(z)·(S(A) ∩ S(B))"), parse_term("T(z)·R(A, line(A, B))")
    assert lie.same_space(tangent_at_identity(t, val), tangent_at_identity(same, val))
    rng = np.random.default_rng(2)
    assert generic_dim(t, val, rng) == 2
    path = sample_path(t, val, rng)
    assert contains(same, path, val, rng)
    assert contains(t, sample_path(same, val, rng), val, rng)
    assert not contains(t, sample_path(parse_term("T(z)·S(A)"), val, rng), val, rng)


def test_no_tangent_where_the_intersection_of_tangents_bounds_nothing():
    """R(A, x)·R(B, y)·R(A, x) has rank 2 at the identity and 3 nearby: its differential
    there misses tangent directions, and so would the intersection of tangents."""
    with pytest.raises(NumericLimit, match="singular at the identity"):
        tangent_at_identity(parse_term("T(z)·(R(A, x)·R(B, y)·R(A, x) ∩ S(N))"), _valuation())


# -- derivations -------------------------------------------------------------------------

def test_intersection_rules_come_first():
    """Where an intersection rule reduces the pair, the common factor is not taken:
    the catalog derivations (tests/golden) do not change."""
    for name in ("2F-2RR", "3F-3RR-planar", "4F-4RRR"):
        assert "cf-H" not in [s.rule for s in derive(catalog_hand(name)).steps]


@pytest.mark.slow
def test_common_factor_proves_eq7_without_the_point_invariants():
    """Without int-GS-GS: G(y)·S(C1) ∩ G(y)·S(C2) = G(y)·(G(y)·S(C1) ∩ S(C2)), the inner
    intersection by int-GS-S, then R(C2, y) ⊂ G(y): the paper's eq. (7) result, proved."""
    rules = tuple(r for r in default_rules() if r.id != "int-GS-GS")
    d = derive(catalog_hand("2F-2RR"), rules)
    used = [s.rule for s in d.steps if s.label == "P1"]
    assert used == ["cf-H", "int-GS-S", "incl-R-G"]
    assert d.status == "proved" and d.result == parse_term("{G(y)}·{R(C2, line(C1,C2))}")
    assert set(certify_derivation(d).values()) == {"holds"}


def test_an_inner_intersection_no_rule_reduces_stays_inside_the_product():
    a = analyze(dexgroup.parse_text(LIFT, "lift.hand"), certify_steps=True)
    assert a.derivation.status == "unresolved" and isinstance(a.result, Product)
    assert a.status == "unnamed"  # and the identification search names nothing either
    inner = [f for f in a.result.factors if isinstance(f, Meet)]
    assert a.result.factors[0] == parse_term("T(z)") and len(inner) == 1
    assert a.dim == a.certificate.finite_dim == 4 and a.dims[a.derivation.steps[-1].number][1].startswith("numeric")
    assert set(a.step_certificates.values()) == {"holds"}
    assert "no rule reduces the intersection inside it" in a.text()
    j = a.to_json()
    assert j["displacement"]["status"] == "unnamed" and parse_term(j["displacement"]["expression"]) == a.result


@pytest.mark.slow
def test_a_claim_with_an_intersection_inside_is_verified():
    hand = dexgroup.parse_text(LIFT, "lift.hand")
    _, _, cmp = dexgroup.verify(hand, "{T(z)}·({T(z)}·{R(A1, u1)}·{S(C1)} ∩ {R(A2, u2)}·{S(C2)})")
    assert cmp.verdict == "holds"
    _, _, cmp = dexgroup.verify(hand, "{T(z)}·({R(A1, u1)}·{S(C1)} ∩ {R(A2, u2)}·{S(C2)})")  # the paper's form
    assert cmp.verdict == "fails" and (cmp.lhs_dim, cmp.rhs_dim) == (4, 3)
