"""One actuator driving several axes, `(1 * A2 + 1 * A3)` in an `actuate` line (a tendon over
two joints), and an axis named by its direction's name.

Held still, a combined actuator holds Σ cᵢ θᵢ, one linear condition: the same hand as one with
that coupling written out, which the certificate computes independently of the derivation.
Expected values by reasoning: each planar finger A1-A2-A3 (parallel y axes) with A1 locked
and A2 + A3 held keeps one motion, and with its point contact (three rotations) spans 4 of
the 6 twists; two generic 4-dimensional twist spaces meet in 2.
"""

from __future__ import annotations

import pytest

import dexgroup
from dexgroup.api import analyze
from dexgroup.errors import DexgroupError

FINGERS = """
    finger a {
        revolute A1 along y
        revolute A2 along y
        revolute A3 along y
        contact CA point-with-friction
    }
    finger b {
        revolute B1 along y
        revolute B2 along y
        revolute B3 along y
        contact CB point-with-friction
    }
"""


def hand(*lines: str) -> dexgroup.Hand:
    return dexgroup.loads('hand "t" {' + FINGERS + "\n".join(lines) + "\n}\n")


def test_a_combined_actuator_is_one_actuator_holding_its_sum():
    h = hand("actuate A1 B1 (1 * A2 + 1 * A3) (1 * B2 + 0.5 * B3)")
    (act,) = h.actuations
    assert len(act.axes) == 4 and [c.text for c in act.combined] == ["(1 * A2:y + 1 * A3:y)",
                                                                      "(1 * B2:y + 0.5 * B3:y)"]
    a = analyze(h)
    (x,) = a.actuation
    assert x.actuated == ("A1:y", "B1:y", "(1 * A2:y + 1 * A3:y)", "(1 * B2:y + 0.5 * B3:y)")
    assert x.relation == "⊆" and x.analysis.certificate.finite_dim == 2
    # the same hand with the held sums written as couplings, by the certificate
    written = hand("couple A3 = -1 * A2", "couple B3 = -2 * B2")
    assert analyze(written, actuate=["A1", "B1"]).certificate.finite_dim == 2
    assert "the certificate finds dim 2 uncontrolled, inside the outer bound" in a.text()


def test_a_combined_actuator_over_a_coupled_axis():
    # B3 follows B2; the actuator over B2 and B3 holds 2·θ_B2 (B2 and B3 both), which
    # leaves finger b its B1 only: a 4-dimensional finger again, so still dim 2 with A's
    h = hand("couple B3 = 1 * B2", "actuate A1 (1 * A2 + 1 * A3) (1 * B2 + 1 * B3)")
    x = analyze(h).actuation[0]
    assert x.analysis.certificate.finite_dim == 2
    one = hand("couple B3 = 1 * B2", "actuate A1 (1 * A2 + 1 * A3) (1 * B3)")  # one axis: locked
    assert analyze(one).actuation[0].analysis.certificate.finite_dim == 2


@pytest.mark.parametrize("line, label", [
    ("actuate A1 (0 * A2 + 1 * A3)", "bad-number"),
    ("actuate A1 (1 * A1 + 1 * A3)", "duplicate-axis"),
    ("actuate (1 * A2 + 1 * Z9)", "unknown-axis"),
])
def test_bad_combined_actuators_are_located(line, label):
    with pytest.raises(DexgroupError) as exc:
        hand(line)
    assert exc.value.label == label and exc.value.span.line == FINGERS.count("\n") + 1


def test_an_axis_by_its_direction_name():
    h = dexgroup.loads('hand "u" {\n finger a {\n  universal K along u, v\n  revolute B along w\n'
                       '  contact C point-with-friction\n }\n actuate v B\n}\n')
    assert analyze(h).actuation[0].actuated == ("B:w", "K:v")
    with pytest.raises(DexgroupError) as exc:  # the palm's axes are everyone's: no alias
        dexgroup.loads('hand "u" {\n finger a {\n  universal K along y, v\n  revolute B along w\n'
                       '  contact C point-with-friction\n }\n actuate y\n}\n')
    assert exc.value.label == "unknown-axis"


def test_a_combined_actuator_on_the_command_line(tmp_path, capsys):
    import json

    from dexgroup.cli import main

    path = tmp_path / "t.hand"
    path.write_text('hand "t" {' + FINGERS + "}\n")
    main(["analyze", str(path), "--actuate", "A1,B1,(1 * A2 + 1 * A3), (1 * B2 + 0.5 * B3)", "--format", "json"])
    data = json.loads(capsys.readouterr().out)
    assert data["actuated"] == ["A1:y", "B1:y", "(1 * A2:y + 1 * A3:y)", "(1 * B2:y + 0.5 * B3:y)"]
    assert data["certificate"]["finite_dim"] == 2  # as the written couplings' hand, by the certificate
    assert data["displacement"]["relation"] == "⊆"  # held sums are couplings: the derivation bounds them
    # the API takes them too; with finger b free (5 dims: G(y)·S(CB)) and finger a's 4, they meet
    # in 3, as the coupling written out says
    a = analyze(hand(), actuate=["A1", "(1 * A2 + 1 * A3)"])
    assert a.actuators == ("A1:y", "(1 * A2:y + 1 * A3:y)") and a.certificate.finite_dim == 3
    assert analyze(hand("couple A3 = -1 * A2"), actuate=["A1"]).certificate.finite_dim == 3
    assert "with A1:y, (1 * A2:y + 1 * A3:y) actuated" in a.text()


@pytest.mark.parametrize("given, label", [("A1,(1 * A2 +", "bad-actuator"), ("A2,(1 * A2 + 1 * A3)", "duplicate-axis"),
                                          ("(1 * A2 + 1 * Z9)", "unknown-axis")])
def test_a_bad_combined_actuator_on_the_command_line(tmp_path, capsys, given, label):
    from dexgroup.cli import main

    path = tmp_path / "t.hand"
    path.write_text('hand "t" {' + FINGERS + "}\n")
    with pytest.raises(SystemExit) as info:
        main(["analyze", str(path), "--actuate", given, "--no-certificate"])
    assert info.value.code == 2 and f"--actuate: error[{label}]" in capsys.readouterr().err
