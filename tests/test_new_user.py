"""What a new user hits first: output files that already exist, folders that do not, a robot
model given where a .hand file is expected, the Python API's `catalog()`. Each mistake is one
located message and exit code 2, and nothing the user wrote is lost."""

from __future__ import annotations

import json

import pytest

import dexgroup
from dexgroup.cli import main
from support import HANDS_DIR

HAND = str(HANDS_DIR / "2F-2RR.hand")


def run(capsys, *args) -> tuple[int, str, str]:
    try:
        main([str(a) for a in args])
        code = 0
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("args", [("graph", HAND, "-o", "{out}.json"),
                                  ("graph", HAND, "--stages", "-o", "{out}.dot"),
                                  ("graph", HAND, "-o", "{out}.txt", "--format", "text")])
def test_an_output_file_the_user_wrote_is_kept_unless_forced(tmp_path, capsys, args):
    out = tmp_path / "mine"
    args = [a.format(out=out) for a in args]
    target = next(a for a in args if a.startswith(str(out)))
    with open(target, "w", encoding="utf-8") as f:
        f.write("my notes\n")
    code, _, err = run(capsys, *args)
    assert code == 2 and "exists and differs" in err and "--force" in err and "Traceback" not in err
    assert open(target, encoding="utf-8").read() == "my notes\n"
    assert run(capsys, *args, "--force")[0] == 0
    written = open(target, encoding="utf-8").read()
    assert written != "my notes\n" and "2F-2RR" in written
    assert run(capsys, *args)[0] == 0  # the same content again: nothing to refuse
    assert open(target, encoding="utf-8").read() == written
    assert sorted(p.name for p in tmp_path.iterdir()) == [target.rsplit("/", 1)[1]]  # no temporary left behind


def test_a_refused_output_is_an_error_in_json_too(tmp_path, capsys):
    out = tmp_path / "g.json"
    out.write_text("{}", encoding="utf-8")
    code, printed, _ = run(capsys, "graph", HAND, "-o", out, "--format", "json")
    assert code == 2 and json.loads(printed)["error"] == "exists" and out.read_text(encoding="utf-8") == "{}"


@pytest.mark.parametrize("args", [("graph", HAND, "-o", "{d}/nowhere/g.json"),
                                  ("draw", HAND, "-o", "{d}/nowhere/h.svg"),
                                  ("schemes", HAND, "--size", "all", "--plot", "{d}/nowhere/p.svg")])
def test_an_output_in_a_folder_that_does_not_exist_is_one_message(tmp_path, capsys, args):
    code, _, err = run(capsys, *[a.format(d=tmp_path) for a in args])
    assert code == 2 and "there is no directory" in err and "nowhere" in err and "Traceback" not in err
    assert not (tmp_path / "nowhere").exists()


@pytest.mark.parametrize("args", [("draw", HAND, "-o", "{d}/h.gif"),
                                  ("schemes", HAND, "--size", "all", "--plot", "{d}/p.gif")])
def test_an_output_format_that_cannot_be_drawn_is_refused_before_any_work(tmp_path, capsys, args):
    code, _, err = run(capsys, *[a.format(d=tmp_path) for a in args])
    assert code == 2 and "error[bad-output]" in err and ".svg, .png or .pdf" in err
    assert list(tmp_path.iterdir()) == []


def test_a_drawing_or_plot_over_an_existing_file_needs_force(tmp_path, capsys):
    for args, name in [(("draw", HAND), "-o"), (("schemes", HAND, "--size", "all"), "--plot")]:
        out = tmp_path / f"{args[0]}.svg"
        out.write_text("<svg>mine</svg>", encoding="utf-8")
        code, _, err = run(capsys, *args, name, out)
        assert code == 2 and "exists and differs" in err and out.read_text(encoding="utf-8") == "<svg>mine</svg>"
        assert run(capsys, *args, name, out, "--force")[0] == 0
        drawn = out.read_bytes()
        assert drawn.startswith(b"<?xml") and b"2F-2RR" in drawn
        assert run(capsys, *args, name, out)[0] == 0 and out.read_bytes() == drawn  # the same picture each run


def test_a_robot_model_is_read_as_import_reads_it(tmp_path, capsys):
    """`analyze` takes a URDF or MJCF model itself; one with no hand in it says so, located."""
    model = tmp_path / "arm.urdf"
    model.write_text('<?xml version="1.0"?>\n<robot name="arm"></robot>\n', encoding="utf-8")
    code, _, err = run(capsys, "analyze", model)
    assert code == 2 and "arm.urdf:1:1: error[bad-model]" in err and "no hand in it" in err
    assert "Traceback" not in err


def test_the_api_catalog_is_the_function_even_after_the_tables_are_read():
    dexgroup.load("2F-2RR")  # reads the contact and joint tables (module dexgroup.hand.catalog)
    hands = dexgroup.catalog()
    assert hands["2F-2RR"] == HANDS_DIR / "2F-2RR.hand" and set(hands) == {p.stem for p in HANDS_DIR.glob("*.hand")}


def test_catalog_and_mobility_are_the_functions_however_they_are_imported():
    import importlib.util
    import subprocess
    import sys

    from dexgroup import catalog, mobility

    assert callable(catalog) and callable(mobility) and catalog is dexgroup.catalog
    assert mobility(dexgroup.load("2F-2RR")).M == 4
    # no submodule of the same name, which `import dexgroup.catalog as m` would have bound to m
    assert importlib.util.find_spec("dexgroup.catalog") is None and importlib.util.find_spec("dexgroup.mobility") is None
    # and in a fresh process, where nothing has been imported yet, the attribute is the function
    code = "import dexgroup; dexgroup.load('2F-2RR'); print(callable(dexgroup.catalog), callable(dexgroup.mobility))"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout == "True True\n"


@pytest.mark.parametrize("before", ["    finger 2 {", "    parallel u1 v1 u2 v2 y"])
def test_a_finger_left_open_is_named_where_the_next_statement_begins(before):
    """A forgotten '}' of a finger: the parser stops at the next hand-level word, and says which
    '{' is still open."""
    text = (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8")
    lines = text.split("\n")
    at = lines.index(before)
    opened = max(i for i in range(at) if lines[i].lstrip().startswith("finger"))
    del lines[at - 1]  # the "    }" that closes the finger before it
    assert lines[at - 2].strip() != "}"
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.loads("\n".join(lines), "open.hand")
    err = info.value
    assert err.label == "syntax" and err.span.line == at  # the line of `before`, one up after the deletion
    assert f"is a '}}' missing before it, to close the '{{' of line {opened + 1}?" in err.message
    assert err.notes[0].span.line == opened + 1 and err.notes[0].span.column == lines[opened].index("{") + 1


@pytest.mark.parametrize("given, suggested", [("jsn", "json"), ("markdwn", "markdown"), ("latx", "latex")])
def test_a_misspelt_format_is_refused_with_a_suggestion(capsys, given, suggested):
    code, out, err = run(capsys, "analyze", HAND, "--no-certificate", "--format", given)
    assert code == 2 and out == "" and f"did you mean '{suggested}'?" in err and "Traceback" not in err


def test_a_format_in_capitals_is_the_format(capsys):
    code, out, _ = run(capsys, "check", HAND, "--format", "JSON")
    assert code == 0 and json.loads(out)["hand"] == "2F-2RR"
    code, out, _ = run(capsys, "check", "no-such.hand", "--format", "JSON")
    assert code == 2 and json.loads(out)["error"] == "no-file"  # the error comes as JSON too


def _error(text: str) -> dexgroup.DexgroupError:
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.loads(text, "t.hand")
    return info.value


def test_a_misspelt_short_name_gets_the_name_one_character_off():
    text = (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8")
    err = _error(text.replace("actuate A1 B1 A2 B2", "actuate A1 B1 A2 B3"))
    assert err.label == "unknown-axis" and err.message.endswith("no joint axis is called 'B3'; did you mean 'B2'?")
    err = _error(text.replace("parallel u1 v1 u2 v2 y", "parallel u1 v1 u2 v3 y"))
    assert err.label == "undeclared" and err.message.endswith("did you mean 'v2'?")


def test_a_word_that_begins_one_option_suggests_it():
    from dexgroup.errors import did_you_mean

    assert did_you_mean("soft", ["sf", "soft-finger", "point-with-friction"]) == "; did you mean 'soft-finger'?"
    assert did_you_mean("2F-2", ["2F-2P-gripper", "2F-2RR", "3F-2UR1RR"]) == "; did you mean '2F-2P-gripper' or '2F-2RR'?"
    assert did_you_mean("2F-2", [f"2F-2{c * 8}" for c in "ABCD"]) == ""  # too many to list, none close
    assert did_you_mean("zz", ["A1:u1", "B1"]) == ""


def test_actuated_axes_may_be_separated_by_spaces_as_well_as_commas(capsys):
    code, out, _ = run(capsys, "analyze", HAND, "--no-certificate", "--format", "json", "--actuate", "A1 B1, A2")
    assert code == 0 and json.loads(out)["actuated"] == ["A1:u1", "A2:u2", "B1:v1"]


def test_suggested_rules_are_never_appended_to_a_file_that_is_not_a_rule_file(tmp_path, capsys):
    mine = tmp_path / "mine.hand"
    mine.write_text((HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8"), encoding="utf-8")
    before = mine.read_bytes()
    code, out, err = run(capsys, "analyze", "3F-3RR-planar", "--suggest-rules", mine)
    assert code == 2 and out == "" and "error[bad-rule]" in err and f"nothing was written to {mine}" in err
    assert mine.read_bytes() == before
    code, out, err = run(capsys, "analyze", "3F-3RR-planar", "--suggest-rules", tmp_path / "nowhere" / "x.rules")
    assert code == 2 and out == "" and "there is no directory" in err and "Traceback" not in err


@pytest.mark.parametrize("command", [("check-rules", "{f}"), ("analyze", HAND, "--rules", "{f}")])
def test_a_rule_file_that_is_not_utf8_is_an_error_at_its_byte(tmp_path, capsys, command):
    bad = tmp_path / "latin1.rules"
    bad.write_bytes("# r\u00e8gle\n".encode("latin-1"))
    code, _, err = run(capsys, *[a.format(f=bad) for a in command])
    assert code == 2 and f"{bad}:1:4: error[not-utf8]" in err and "byte 0xe8 at offset 3" in err


@pytest.mark.parametrize("claim, column, message", [
    ("{H(C1, y, p)}", 11, "the claim names 'p', which is not a named pitch of hand \"2F-2RR\""),
    ("{T(cross(u1, q))}", 14, "the claim names 'q', which is not a direction of hand \"2F-2RR\""),
    ("{T(cross(u1, v2))}", 4, "cross(u1,v2) names no direction: u1 and v2 are parallel in hand \"2F-2RR\""),
    ("{R(C1, line(C1, C1))}", 8, "line(C1, C1) has no direction: its two points are the same"),
])
def test_a_claim_that_names_nothing_of_the_hand_is_refused_before_any_numbers(capsys, claim, column, message):
    code, out, err = run(capsys, "verify", HAND, "--claim", claim)
    assert code == 2 and out == "" and "Traceback" not in err
    assert err.startswith(f"--claim:1:{column}: error[") and message in err


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1e308"])
def test_a_drawing_at_a_value_no_chain_can_follow_is_one_message(tmp_path, capsys, value):
    code, _, err = run(capsys, "draw", HAND, "-o", tmp_path / "h.svg", "--at", f"A1={value}")
    assert code == 2 and "--at" in err and "Traceback" not in err and "Warning" not in err
    assert not (tmp_path / "h.svg").exists()


def test_a_negative_seed_is_refused(capsys):
    code, _, err = run(capsys, "verify", HAND, "--seed", "-1")
    assert code == 2 and "'--seed': -1 is not in the range x>=0" in err


@pytest.mark.parametrize("line, message", [
    ("helical A1 along u1 pitch 1e999", "the pitch of A1 is not a finite number"),
    ("revolute A1 along u1 revolute B1 along v1", None),
])
def test_a_number_too_large_to_be_finite_is_an_error_at_its_line(line, message):
    text = ('hand "x" {\n    finger 1 {\n        ' + line + '\n        contact C1 point-with-friction\n    }\n'
            '    finger 2 {\n        revolute A2 along u2\n        contact C2 point-with-friction\n    }\n')
    if message is None:  # the coupling's ratio
        text, message = text + "    couple A1 = 1e999 * B1\n", "the ratio of B1:v1 is not a finite number"
    err = _error(text + "}\n")
    assert err.label == "bad-number" and err.message == message
    assert err.span.line == (3 if "pitch" in line else 10)


def test_an_empty_robot_model_says_there_is_no_hand_in_it(tmp_path, capsys):
    model = tmp_path / "bare.urdf"
    model.write_text('<robot name="r"/>\n', encoding="utf-8")
    code, _, err = run(capsys, "import", model)
    assert code == 2 and err.startswith(f"{model}:1:1: error[bad-model]: the model has no links or bodies")


@pytest.mark.parametrize("args", [("analyze", HAND, "--no-certificate", "--actuate", "A1,C1"),
                                  ("draw", HAND, "-o", "{d}/h.svg", "--at", "C1=0.1")])
def test_a_contact_named_as_an_axis_is_called_a_contact(tmp_path, capsys, args):
    code, _, err = run(capsys, *[a.format(d=tmp_path) for a in args])
    assert code == 2 and "error[unknown-axis]: C1 is the contact of finger 1, not a joint: it has no axis" in err
    text = (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8").replace("actuate A1 B1 A2 B2", "actuate A1 C2")
    err = _error(text)
    assert err.message == "C2 is the contact of finger 2, not a joint: it has no axis" and err.span.column == 16


@pytest.mark.parametrize("args", [("graph", HAND, "--format", "text"), ("graph", HAND, "--stages"),
                                  ("schemes", "3F-2UR1RR", "--minimal", "--limit", "1"),
                                  ("schemes", "3F-2UR1RR", "--size", "all"), ("schemes", "3F-2UR1RR", "--limit", "1"),
                                  ("analyze", "4F-4RRR-level", "--no-certificate", "--actuate", "A1,A3"),
                                  ("contacts", "planar-without-friction")])
def test_ascii_output_is_ascii_throughout(capsys, args):
    code, out, _ = run(capsys, *args, "--ascii")
    assert code == 0 and out.strip() and out.isascii(), [c for c in out if not c.isascii()]


@pytest.mark.parametrize("args, where", [(("schemes", HAND, "--size", "9"), "--size"),
                                         (("verify", HAND, "--seed", "-1"), "--seed"),
                                         (("analyze", HAND, "--actuat", "A1"), "<command line>")])
def test_a_bad_option_is_a_json_error_where_json_was_asked_for(capsys, args, where):
    code, out, err = run(capsys, *args, "--format", "json")
    data = json.loads(out)
    assert code == 2 and data["error"] == "usage" and data["file"] == where and data["message"] in err


@pytest.mark.parametrize("args, option", [(("analyze", HAND, "--figures"), "--figures"),
                                          (("schemes", HAND, "--minimal", "--size", "2"), "--size"),
                                          (("schemes", HAND, "--size", "all", "--certify"), "--certify"),
                                          (("schemes", HAND, "--minimal", "--list"), "--list"),
                                          (("schemes", HAND, "--list", "--limit", "1"), "--limit"),
                                          (("schemes", HAND, "--size", "all", "--limit", "1"), "--limit")])
def test_an_option_that_would_be_ignored_is_refused(capsys, args, option):
    code, out, err = run(capsys, *args)
    assert code == 2 and out == "" and f"Invalid value for {option}:" in err


@pytest.mark.parametrize("old, new, form", [
    ("revolute A1 along u1", "revolute along u1", "revolute is written `revolute P along u`"),
    ("contact C1 point-with-friction", "contact point-with-friction", "contact is written `contact C TYPE"),
    ("actuate A1 B1 A2 B2", "actuate A1, B1, A2, B2", "(axes separated by spaces)"),
    ("parallel u1 v1 u2 v2 y", "parallel(u1, v1)", "parallel is written `parallel a b …"),
])
def test_a_syntax_error_inside_a_statement_shows_how_it_is_written(old, new, form):
    text = (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8")
    err = _error(text.replace(old, new, 1))
    assert err.label == "syntax" and any(n.message.startswith(form) or form in n.message for n in err.notes)


def test_a_syntax_error_at_a_statement_s_first_word_gets_no_form():
    text = (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8")
    err = _error(text.replace("finger 1 {", "finger 1", 1))  # the error is at the next line's `revolute`
    assert err.message == "unexpected 'revolute'; expected 'from' or '{'"
    assert [n.message for n in err.notes if "is written" in n.message] == []


@pytest.mark.parametrize("args", [("check", "{d}"), ("graph", "{d}"), ("draw", "{d}", "-o", "{d}/h.svg"),
                                  ("analyze", "{d}"), ("schemes", "{d}"), ("verify", "{d}"), ("import", "{d}"),
                                  ("check-rules", "{d}"), ("analyze", HAND, "--rules", "{d}"),
                                  ("check", "{d}", "--format", "json")])
def test_a_folder_given_as_an_input_file_is_one_message(tmp_path, capsys, args):
    code, out, err = run(capsys, *[a.format(d=tmp_path) for a in args])
    assert code == 2 and err.startswith(f"{tmp_path}: error[unreadable]: {tmp_path} is a directory, not a file")
    assert "Usage:" not in err and "Traceback" not in err
    if "json" in args:
        assert json.loads(out)["error"] == "unreadable"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args", [("graph", HAND, "-o", "{d}"), ("draw", HAND, "-o", "{d}"),
                                  ("analyze", HAND, "--no-certificate", "--suggest-rules", "{d}")])
def test_a_folder_given_as_an_output_file_is_one_message(tmp_path, capsys, args):
    code, _, err = run(capsys, *[a.format(d=tmp_path) for a in args])
    assert code == 2 and f"{tmp_path}: error[bad-output]" in err and "Usage:" not in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def _helical(pitch: str) -> str:
    return ('hand "x" {\n    finger 1 {\n        helical A1 along u1 pitch ' + pitch + '\n'
            '        contact C1 point-with-friction\n    }\n'
            '    finger 2 {\n        revolute A2 along u2\n        contact C2 point-with-friction\n    }\n}\n')


@pytest.mark.parametrize("pitch", ["1e300", "-1e300", "1.5e6"])
def test_a_pitch_too_large_for_the_numeric_checks_is_an_error_at_its_line(pitch):
    err = _error(_helical(pitch))
    assert err.label == "bad-number" and err.span.line == 3
    assert err.message.startswith("the pitch of A1 is") and "above 1e+06" in err.message


@pytest.mark.parametrize("pitch", [pytest.param("1e6", marks=pytest.mark.slow),
                                   pytest.param("-1e6", marks=pytest.mark.slow), "1e-12"])
def test_a_pitch_up_to_the_bound_is_analysed_like_any_other_without_warnings(tmp_path, capsys, pitch):
    import warnings

    path = tmp_path / "h.hand"
    path.write_text(_helical(pitch), encoding="utf-8")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code, out, err = run(capsys, "analyze", path)
    assert code == 0 and err == "" and not caught
    # any nonzero pitch: the helical finger and the revolute one leave the object two motions
    assert "object mobility 2" in out and "certificate (seeds 0, 1, 2): agrees with dim 2" in out


@pytest.mark.parametrize("ratio", ["1e300", "-2e6"])
def test_a_coupling_ratio_too_large_for_the_numeric_checks_is_an_error_at_its_term(ratio):
    text = ('hand "x" {\n    finger 1 {\n        revolute A1 along u1\n        revolute B1 along v1\n'
            '        contact C1 point-with-friction\n    }\n'
            '    finger 2 {\n        revolute A2 along u2\n        contact C2 point-with-friction\n    }\n'
            f'    couple A1 = {ratio} * B1\n}}\n')
    err = _error(text)
    assert err.label == "bad-number" and (err.span.line, err.span.column) == (11, 17 + len(ratio) + 3)
    assert err.message.startswith("the ratio of B1:v1 is") and "above 1e+06" in err.message
    assert dexgroup.loads(text.replace(ratio, "1e6")).couplings  # the bound itself is accepted
