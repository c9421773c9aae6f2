"""Step 5: actuation schemes. Expected values by reasoning, confirmed by the numeric baseline."""

import json
import subprocess
import sys

import numpy as np
import pytest

from dexgroup.analysis import analyze
from dexgroup.certificate import certify
from dexgroup.schemes import numeric_baseline, survey
from dexgroup.terms import parse_term
from support import HANDS_DIR, catalog_hand


def test_2f_2rr_all_four_actuated_leaves_the_rotation_about_the_contact_line():
    """With every joint locked each finger is S(Ci); S(C1) ∩ S(C2) is the rotation about the
    line through both contacts, which no actuator moves (the paper's sec. III.C agrees)."""
    s = survey(catalog_hand("2F-2RR"), 4)
    assert (s.total, s.controlling) == (1, 0)
    assert list(s.failing()) == [parse_term("{R(C1, line(C1,C2))}")]


def test_3f_2ur1rr_two_schemes_of_five_fail_contrary_to_the_paper():
    """Sec. IV.A claims every choice of five of the eight axes controls the object. Locking all
    three axes of finger 1 (or 2) and both of the thumb makes those fingers S(C1) and S(C3),
    whose intersection is the rotation about line C1C3, and finger 2 (D) does not stop it."""
    s = survey(catalog_hand("3F-2UR1RR"), 5)
    assert (s.total, s.controlling) == (56, 54)
    failing = {t: [x for c in cs for x in c.schemes()] for t, cs in s.failing().items()}
    assert failing == {
        parse_term("{R(C1, line(C1,C3))}"): [("A1:u1", "A1:z", "A3:u3", "B1:v1", "B3:v3")],
        parse_term("{R(C2, line(C2,C3))}"): [("A2:u2", "A2:z", "A3:u3", "B2:v2", "B3:v3")],
    }
    # the certificate agrees: one free rotation, at the grasp and nearby
    c = certify(catalog_hand("3F-2UR1RR"), locked=frozenset(failing[parse_term("{R(C1, line(C1,C3))}")][0]))
    assert (c.tangent_dim, c.finite_dim) == (1, 1)


@pytest.mark.parametrize("name, size", [("2F-2RR", 4), ("3F-2UR1RR", 5), ("4F-4RRR", 2), ("3F-3RR-planar", 3)])
def test_symbolic_classification_agrees_with_the_numeric_baseline(name, size):
    h = catalog_hand(name)
    s = survey(h, size)
    dims = numeric_baseline(h, size)
    assert s.total == len(dims)
    assert s.controlling == int(np.sum(dims == 0))


def test_general_4f_every_pair_controls():
    """Contacts in general position: any two actuated axes make the 2-dimensional set rigid."""
    s = survey(catalog_hand("4F-4RRR"), 2)
    assert (s.total, s.controlling) == (66, 66)


def test_analyze_reports_the_files_actuation_lines():
    a = analyze(catalog_hand("2F-2RR"), certificate=False)
    assert a.to_json()["actuation"] == [{
        "name": None, "actuated": ["A1:u1", "A2:u2", "B1:v1", "B2:v2"],
        "uncontrollable": {"expression": "{R(C1, line(C1,C2))}", "dim": 1, "status": "proved"},
    }]


def test_schemes_cli_json():
    r = subprocess.run([sys.executable, "-m", "dexgroup.cli", "schemes", str(HANDS_DIR / "3F-2UR1RR.hand"),
                        "--format", "json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)["schemes"]
    assert (data["size"], data["total"], data["controlling"]) == (5, 56, 54)
    assert len(data["failing"]) == 2 and data["failing"][0]["uncontrollable"]["dim"] == 1


def test_unknown_actuated_axis_is_an_error():
    r = subprocess.run([sys.executable, "-m", "dexgroup.cli", "analyze", str(HANDS_DIR / "2F-2RR.hand"),
                        "--actuate", "A1,Q9"], capture_output=True, text=True)
    assert r.returncode == 2 and "Q9" in r.stderr and "Traceback" not in r.stderr
