"""gen-D-TSS, gen-D-STS, gen-D-SST: a translation T(u) and two spherical subgroups S(A), S(B)
fill D near the grasp exactly when u is not normal to line(A, B) (proof in
rules/generation.rules).

The hands here are a prismatic joint and a spherical joint ending in a point contact with
friction (the finger of the imported MJCF `tests/models/kinds.xml`), beside a one-hinge
finger. With z not ⊥ line(A1, C1) the first finger is D and the object moves as the second
finger allows; with `perpendicular z line(A1, C1)` no rule may say D, and none does. The
degenerate case is checked also without the engine: for u ⊥ line(A, B) the translation by
ε·(B − A) is outside every one of the three products, by the invariant that proves it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import dexgroup
from dexgroup.api import analyze
from dexgroup.certificate.steps import certify_derivation

FINGER = {
    "TSS": "prismatic along z\n        spherical A1",
    "STS": "spherical A1\n        prismatic along z",
}
RULE = {"TSS": "gen-D-TSS", "STS": "gen-D-STS"}


def hand(order: str, relation: str = "") -> dexgroup.Hand:
    relation = f"    {relation} z line(A1, C1)\n" if relation else ""
    return dexgroup.loads(f'''hand "{order}" {{
    finger 1 {{
        {FINGER[order]}
        contact C1 point-with-friction
    }}
    finger 2 {{
        revolute A2 along y
        contact C2 point-with-friction
    }}
{relation}}}
''')


@pytest.mark.parametrize("relation", ["", "parallel"])
@pytest.mark.parametrize("order", ["TSS", "STS"])
def test_a_translation_and_two_spheres_are_proved_D(order, relation):
    """Generic, or with the translation along line(A1, C1) (the imported MJCF finger's real
    geometry: the tip straight above the ball, along the slide), which the rule covers."""
    a = analyze(hand(order, relation))
    used = [s for s in a.derivation.steps if s.rule == RULE[order]]
    assert len(used) == 1 and str(used[0].rhs) == "{D}"
    generic = any("not ⊥ line(A1,C1)" in str(x) for x in used[0].assumptions)
    assert generic == (relation == "")  # the genericity recorded, or known from the relations
    # D ∩ (the hinge finger) is the hinge finger: R(A2, y)·S(C2), of dimension 1 + 3.
    assert (str(a.result), a.dim, a.status) == ("{R(A2, y)}·{S(C2)}", 4, "proved")
    assert a.certificate.finite_dim == 4 and a.agrees and a.ok
    assert set(certify_derivation(a.derivation).values()) == {"holds"}


@pytest.mark.parametrize("order", ["TSS", "STS"])
def test_a_translation_normal_to_line_AB_is_not_rewritten(order):
    a = analyze(hand(order, "perpendicular"))
    assert not any(s.rule.startswith("gen-D-") for s in a.derivation.steps)
    assert "{D}" not in {str(s.rhs) for s in a.derivation.steps}
    assert a.derivation.status == "unresolved" and a.status != "proved"
    assert a.ok  # the unreduced intersection is not contradicted: nothing false was said


def test_the_imported_mjcf_finger_is_proved():
    from dexgroup.models.importer import import_model

    imp = import_model(Path(__file__).parent / "models" / "kinds.xml")
    a = analyze(imp.hand)
    assert "gen-D-TSS" in {s.rule for s in a.derivation.steps}
    assert (str(a.result), a.status, a.dim) == ("{R(b_hinge, y)}·{S(C_b_tip)}", "proved", 4)
    assert a.agrees


# -- the degenerate case without the engine ------------------------------------------------


def _rot(w: np.ndarray) -> np.ndarray:
    """The rotation exp([w]) (Rodrigues)."""
    t = np.linalg.norm(w)
    k = w / t
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def _sphere(R: np.ndarray, N: np.ndarray):
    """The rotation R about N, as (rotation, translation): x ↦ R(x − N) + N."""
    return R, N - R @ N


def _compose(*gs):
    R, p = np.eye(3), np.zeros(3)
    for Q, q in gs:  # (R, p)·(Q, q) = (RQ, Rq + p)
        R, p = R @ Q, R @ q + p
    return R, p


def _invariant(order: str, g, A, B, u) -> float:
    """≤ 0 on the product (the characterisation in the proof), for |u| = 1:
    TSS: dist(A, the line g(B) + R·u)² − |AB|²; STS: |AB|² − |g(B) − A|²;
    SST: dist(A, the line g(B) + R·(g's rotation of u))² − |AB|²."""
    R, p = g
    gB, r2 = R @ B + p, float(np.dot(B - A, B - A))
    if order == "STS":
        return r2 - float(np.dot(gB - A, gB - A))
    d = u if order == "TSS" else R @ u
    x = gB - A
    return float(np.dot(x, x) - np.dot(x, d) ** 2) - r2


@pytest.mark.parametrize("order", ["TSS", "STS", "SST"])
def test_where_u_is_normal_to_line_AB_a_translation_outward_is_not_in_the_product(order):
    rng = np.random.default_rng(3)
    A, B = rng.normal(size=3), rng.normal(size=3)
    u = np.cross(B - A, rng.normal(size=3))
    u /= np.linalg.norm(u)  # u ⊥ line(A, B)
    for _ in range(200):  # the invariant holds on the product, near the identity and farther
        s, a, b = rng.normal(), _sphere(_rot(rng.normal(size=3)), A), _sphere(_rot(rng.normal(size=3)), B)
        t = (np.eye(3), s * u)
        g = _compose(*{"TSS": (t, a, b), "STS": (a, t, b), "SST": (a, b, t)}[order])
        assert _invariant(order, g, A, B, u) <= 1e-9
    for eps in (1e-2, 1e-4):  # but not for small translations along ±(B − A): D is not reached
        sign = -1 if order == "STS" else 1
        g = (np.eye(3), sign * eps * (B - A))
        assert _invariant(order, g, A, B, u) > 0
