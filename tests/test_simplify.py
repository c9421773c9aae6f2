"""The calculator (issue 20): `dexgroup simplify EXPR [--given RELATION]… [--format …]` and
`dexgroup.simplify`: an expression reduced under given relations, step by step, with the rules
and lattice facts used, its status and dimension, and the numbers' verdict."""

from __future__ import annotations

import json

import pytest

import dexgroup
from dexgroup.cli import main


def exit_code(args, capsys):
    try:
        main(args)
    except SystemExit as e:
        return e.code, *capsys.readouterr()
    return 0, *capsys.readouterr()


def test_two_planar_glidings_meet_in_the_translation_along_both_planes():
    s = dexgroup.simplify("G(u) ∩ G(v)")
    assert (str(s.result), s.status, s.dim, s.subgroup) == ("{T(cross(u,v))}", "proved", 1, True)
    last = s.derivation.steps[-1]
    assert last.rule == "meet-G-G" and [str(a) for a in last.assumptions] == ["u ∦ v"]
    assert s.certificate.verdict == "holds"


def test_a_rotation_and_a_perpendicular_slider_stay_a_product():
    s = dexgroup.simplify("R(A,u)·T(v)", given=["perpendicular v u"])
    assert (str(s.result), s.status, s.dim, s.subgroup, str(s.generates)) == \
        ("{R(A, u)}·{T(v)}", "proved", 2, False, "{G(u)}")
    assert [st.rule for st in s.derivation.steps] == ["given", "prod-T-R-perp"]
    assert s.certificate.verdict == "holds" and s.turns is True  # the numbers: not a subgroup


def test_along_the_axis_the_product_is_the_cylindrical_subgroup():
    s = dexgroup.simplify("R(A,u)·T(v)", given=["parallel u v"], certificate=False)
    assert (str(s.result), s.status, s.subgroup) == ("{C(A, u)}", "proved", True)
    assert s.certificate is None


@pytest.mark.parametrize("expression,given,result,status", [
    ("C(N,u)·T(a)·T(b)", ["perpendicular a u", "perpendicular b u"], "{X(u)}", "proved"),  # issue 20
    ("T(v)·R(A,u)·R(B,u)", ["perpendicular v u"], "{G(u)}", "proved"),
    ("R(A,u)·T(v)·R(B,u)", ["perpendicular v u"], "{G(u)}", "proved"),
    ("S(O) ∩ S(A)", [], "{R(A, line(A,O))}", "proved"),
    ("R(A,u)·S(B)", ["parallel line(A, B) u"], "{S(B)}", "proved"),
    ("R(A,u)·R(B,v)·R(C,w)", [], "{R(A, u)}·{R(B, v)}·{R(C, w)}", "unreduced"),
    ("R(A,u)·T(v)·S(E) ∩ R(B,w)·T(y)·S(F)", [], "{R(A, u)}·{T(v)}·{S(E)} ∩ {R(B, w)}·{T(y)}·{S(F)}", "unresolved"),
    ("G(x) ∩ G(y)", [], "{T(z)}", "proved"),  # the palm's frame: x ⊥ y, and cross(x, y) ∥ z
])
def test_what_simplify_gives(expression, given, result, status):
    s = dexgroup.simplify(expression, given=given, certificate=False)
    assert (str(s.result), s.status) == (result, status), s.text()


def test_the_cli_prints_the_steps_and_the_rules_used(capsys):
    code, out, _ = exit_code(["simplify", "G(u) ∩ G(v)"], capsys)
    assert code == 0
    assert "(3) P1 = {G(u)} ∩ {G(v)} = {T(cross(u,v))}    [meet-G-G; from (1), (2); assuming u ∦ v; dim 1]" in out
    assert "result: {T(cross(u,v))} (dim 1; proved)" in out
    assert "rules used:" in out and "meet-G-G" in out.split("rules used:")[1]
    code, out, _ = exit_code(["simplify", "R(A,u)·T(v)", "--given", "perpendicular v u"], capsys)
    assert code == 0 and "is not a subgroup" in out and "[prod-T-R-perp; from (1)]" in out
    assert "result: {R(A, u)}·{T(v)} (dim 2; proved: a product, not a subgroup" in out


def test_json_has_the_expression_dim_status_and_steps(capsys):
    code, out, _ = exit_code(["simplify", "R(A,u)·T(v)", "--given", "perpendicular v u", "--format", "json"], capsys)
    data = json.loads(out)
    assert code == 0
    assert (data["expression"], data["dim"], data["status"], data["subgroup"]) == ("{R(A, u)}·{T(v)}", 2, "proved",
                                                                                    False)
    assert [s["rule"] for s in data["steps"]] == ["given", "prod-T-R-perp"]
    (fact,) = data["rules_used"]
    assert fact["id"] == "prod-T-R-perp" and fact["scope"] == "global" and "not a subgroup" in fact["statement"]
    assert data["certificate"]["verdict"] == "holds" and data["certificate"]["turns"] is True
    assert data["given"] == {"expression": "{R(A, u)}·{T(v)}", "relations": ["perpendicular v u"]}


def test_ascii_and_latex(capsys):
    code, out, _ = exit_code(["simplify", "G(u) & G(v)", "--ascii", "--no-certificate"], capsys)
    assert code == 0 and out.isascii() and "{T(cross(u,v))}" in out
    code, out, _ = exit_code(["simplify", "G(u) ∩ G(v)", "--format", "latex", "--no-certificate"], capsys)
    assert code == 0 and out.startswith("\\documentclass") and "\\begin{align}" in out and "\\cap" in out


@pytest.mark.parametrize("args,where,message", [
    (["G(u) ∩ G("], "<expression>:1:9", "cannot read the expression here"),
    (["G(u)", "--given", "perpendicular u"], "--given:1:16", "the relation ends too soon"),
    (["G(u)", "--given", "paralel u v"], "--given:1:1", "did you mean 'parallel'"),
    (["R(A,u)", "--given", "parallel A u"], "--given:1:10", "A is a point of the expression"),
    (["G(u)", "--given", "perpendicular u v", "--given", "parallel u v"], "--given", "contradictory relations"),
])
def test_bad_input_is_one_located_message_and_exit_2(args, where, message, capsys):
    code, _, err = exit_code(["simplify", *args], capsys)
    assert code == 2 and err.startswith(where) and message in err and "Traceback" not in err


def test_a_result_the_numbers_refute_exits_1(monkeypatch, capsys, tmp_path):
    """The guard: with a false rule in the table, the certificate disagrees and the exit code says so."""
    from dexgroup.rulebook.files import default_rules, parse_rules

    false = parse_rules('rule aaa-false "G(u) and G(v) share nothing (false)" {\n    family intersection\n'
                        '    match  G(u) ∩ G(v)\n    gives  I\n    when   nonparallel(u, v)\n'
                        '    cite   "a deliberately wrong rule"\n}\n', "false.rules")
    real = dexgroup.api.simplify
    monkeypatch.setattr(dexgroup.api, "simplify",
                        lambda e, g=(), rules=None, certificate=True: real(e, g, tuple(false) + tuple(default_rules()),
                                                                           certificate))
    code, out, _ = exit_code(["simplify", "G(u) ∩ G(v)"], capsys)
    assert code == 1 and "DISAGREES" in out
