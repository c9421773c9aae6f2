"""Step 2: structural mobility by eq. (2) of the paper (Chebychev–Grübler–Kutzbach).

The counting, for every hand below:
    links   L = palm + one per joint + object
    joints  J = joints + contacts (the contact is the last joint of each limb)
    F       = the joints' dofs (catalogs/joints.toml) + the contacts' dofs (catalogs/contacts.toml)
    loops   λ = J − L + 1
    M       = max(F − 6λ, 0)   (every loop is spatial, t = 6)
"""

from __future__ import annotations

import json
import tomllib

import pytest

import dexgroup
from dexgroup.cli import main
from support import HANDS_DIR, catalog_hand

# The dofs the counting below relies on, checked against the catalogs themselves.
JOINT_DOF = {"revolute": 1, "prismatic": 1, "helical": 1, "cylindrical": 2, "universal": 2, "spherical": 3}
CONTACT_DOF = {"point-with-friction": 3, "soft-finger": 2, "point-without-friction": 5, "planar-with-friction": 0}


def test_the_catalog_dofs_used_in_the_counting():
    catalogs = HANDS_DIR.parent
    joints = tomllib.loads((catalogs / "joints.toml").read_text(encoding="utf-8"))
    contacts = tomllib.loads((catalogs / "contacts.toml").read_text(encoding="utf-8"))
    assert {k: joints[k]["dof"] for k in JOINT_DOF} == JOINT_DOF
    assert {k: contacts[k]["dof"] for k in CONTACT_DOF} == CONTACT_DOF


CATALOG_MOBILITY = [
    # 4 revolutes, 2 point contacts with friction: L = 1+4+1 = 6, J = 4+2 = 6,
    # F = 4·1 + 2·3 = 10, λ = 6−6+1 = 1, M = 10−6 = 4 (the paper's values).
    pytest.param("2F-2RR", (6, 6, 10, 1, 4), id="2F-2RR"),
    # 2 universals + 4 revolutes = 6 joints, 3 point contacts: L = 1+6+1 = 8, J = 6+3 = 9,
    # F = 2·2 + 4·1 + 3·3 = 17, λ = 9−8+1 = 2, M = 17−12 = 5 (the paper's values).
    pytest.param("3F-2UR1RR", (8, 9, 17, 2, 5), id="3F-2UR1RR"),
    # 12 revolutes, 4 soft fingers: L = 1+12+1 = 14, J = 12+4 = 16, F = 12 + 4·2 = 20,
    # λ = 16−14+1 = 3, M = 20−18 = 2 (the paper's values).
    pytest.param("4F-4RRR", (14, 16, 20, 3, 2), id="4F-4RRR"),
    # The same joints and contacts as 4F-4RRR; its extra relations do not enter eq. (2).
    pytest.param("4F-4RRR-level", (14, 16, 20, 3, 2), id="4F-4RRR-level"),
    # 6 revolutes (all ∥ z), 3 point contacts: L = 1+6+1 = 8, J = 6+3 = 9,
    # F = 6 + 3·3 = 15, λ = 2, M = 15−12 = 3.
    pytest.param("3F-3RR-planar", (8, 9, 15, 2, 3), id="3F-3RR-planar"),
    # 2 prismatic jaws, 2 point contacts: L = 1+2+1 = 4, J = 2+2 = 4, F = 2 + 2·3 = 8,
    # λ = 1, M = 8−6 = 2.
    pytest.param("2F-2P-gripper", (4, 4, 8, 1, 2), id="2F-2P-gripper"),
    # 3+3+2 = 8 revolutes, 3 soft fingers: L = 1+8+1 = 10, J = 8+3 = 11,
    # F = 8 + 3·2 = 14, λ = 2, M = 14−12 = 2.
    pytest.param("3F-2RRR1RR-soft", (10, 11, 14, 2, 2), id="3F-2RRR1RR-soft"),
    # cylindrical (2) + revolute, helical (1) + revolute: 4 joints, 2 point contacts:
    # L = 1+4+1 = 6, J = 4+2 = 6, F = 2+1+1+1 + 2·3 = 11, λ = 1, M = 11−6 = 5.
    pytest.param("2F-1CR1HR", (6, 6, 11, 1, 5), id="2F-1CR1HR"),
    # 3 fingers × 3 revolutes, 3 point contacts: L = 1+9+1 = 11, J = 9+3 = 12,
    # F = 9 + 3·3 = 18, λ = 2, M = 18−12 = 6.
    pytest.param("3F-3RRR-dclaw", (11, 12, 18, 2, 6), id="3F-3RRR-dclaw"),
]

INLINE_MOBILITY = [
    # One finger, no loop: L = 1+1+1 = 3, J = 1+1 = 2, F = 1+3 = 4, λ = 2−3+1 = 0, M = 4.
    pytest.param(
        'hand "open" { finger 1 { revolute A1 along u  contact C1 pcwf } }', (3, 2, 4, 0, 4), id="open-chain"
    ),
    # spherical (3) + frictionless point (5); revolute (1) + rigid planar (0):
    # L = 1+2+1 = 4, J = 2+2 = 4, F = 3+5+1+0 = 9, λ = 1, M = 9−6 = 3.
    pytest.param(
        'hand "mixed" { finger 1 { spherical S1  contact C1 pc normal n }'
        " finger 2 { revolute A2 along u  contact C2 planar-with-friction } }",
        (4, 4, 9, 1, 3),
        id="spherical-frictionless",
    ),
    # Two revolutes with rigid planar contacts: F = 1+0+1+0 = 2, λ = 1, F − 6 = −4, so M = 0.
    pytest.param(
        'hand "rigid" { finger 1 { revolute A1 along u  contact C1 rigid }'
        " finger 2 { revolute A2 along v  contact C2 rigid } }",
        (4, 4, 2, 1, 0),
        id="clamped-at-zero",
    ),
]


def _values(m: dexgroup.Mobility) -> tuple[int, int, int, int, int]:
    return (m.L, m.J, m.F, m.loops, m.M)


@pytest.mark.parametrize("name, expected", CATALOG_MOBILITY)
def test_catalog_mobility(name, expected):
    assert _values(dexgroup.mobility(catalog_hand(name))) == expected


@pytest.mark.parametrize("text, expected", INLINE_MOBILITY)
def test_inline_mobility(text, expected):
    assert _values(dexgroup.mobility(dexgroup.parse_text(text))) == expected


def _check(capsys, *args) -> str:
    main(["check", *args])
    return capsys.readouterr().out


@pytest.mark.parametrize("name, expected", CATALOG_MOBILITY)
def test_check_json_mobility(capsys, name, expected):
    data = json.loads(_check(capsys, str(HANDS_DIR / f"{name}.hand"), "--format", "json"))
    assert data["mobility"] == dict(zip(["L", "J", "F", "loops", "M"], expected))


def test_check_text_mobility(capsys):
    out = _check(capsys, str(HANDS_DIR / "2F-2RR.hand"))
    assert "L = 6, J = 6, F = 10, λ = 1, M = 4" in out
