"""One test per error class: label, key words, line and column, notes, the rendered excerpt.

Each case writes `«` where the error must point and `‹` where each located note
must point (support.marked removes the marks before parsing).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import dexgroup
from dexgroup.hand.catalog import load_contacts
from dexgroup.cli import main
from support import HANDS_DIR, caret_columns, marked

F1 = "finger 1 { revolute A1 along u1  revolute B1 along v1  contact C1 pcwf }"
F2 = "finger 2 { revolute A2 along u2  contact C2 pcwf }"
UNIVERSAL = "finger 1 { universal A1 along z, u1  revolute B1 along v1  contact C1 pcwf }"


def hand(*body: str) -> str:
    return 'hand "e" {\n    ' + "\n    ".join(body) + "\n}"


CASES = [
    # -- syntax ------------------------------------------------------------------------------
    pytest.param(hand("finger 1 { revolute A1 «u1  contact C1 pcwf }"),
                 "syntax", ["unexpected 'u1'", "expected 'along'"], id="unexpected-token"),
    pytest.param(hand("finger 1 { revolute A1 along u1«;  contact C1 pcwf }"),
                 "syntax", ["unexpected character ';'"], id="unexpected-character"),
    pytest.param(hand("finger 1 { «revolut A1 along u1  contact C1 pcwf }"),
                 "syntax", ["unexpected 'revolut'", "did you mean 'revolute'"], id="misspelled-keyword"),
    # A keyword run into the next word is one word, not the keyword and a name.
    pytest.param(hand("finger 1 { revolute A1 «alongu1  contact C1 pcwf }"),
                 "syntax", ["unexpected 'alongu1'", "did you mean 'along'"], id="keyword-run-on"),
    pytest.param('hand «e { ' + F1 + " }", "syntax", ["unexpected 'e'", "quoted hand name"], id="unquoted-name"),
    pytest.param('hand "e" ‹{\n    ' + F1 + "«", "missing-brace", ["missing closing brace", "end of the file"],
                 id="missing-brace-at-eof"),
    pytest.param('hand "e" {\n    finger 1 ‹{ revolute A1 along u1«\n', "missing-brace", ["missing closing brace"],
                 id="missing-brace-inner"),
    pytest.param('hand "e" {\n    finger 1 { revolute A1 along«', "unexpected-eof", ["end of file", "a name"],
                 id="unexpected-eof"),
    # -- contacts ------------------------------------------------------------------------------
    pytest.param(hand("finger 1 { revolute A1 along u1  contact C1 «point-with-fricton }"),
                 "unknown-contact", ["unknown contact type 'point-with-fricton'", "did you mean 'point-with-friction'"],
                 id="unknown-contact"),
    pytest.param(hand("finger 1 { revolute A1 along u1  «contact C1 point-without-friction }"),
                 "contact-needs", ["'point-without-friction' needs the contact normal", "normal"],
                 id="contact-needs-normal"),
    pytest.param(hand("finger 1 { revolute A1 along u1  «contact C1 line-with-friction normal n }"),
                 "contact-needs", ["needs the direction of the contact line", "along"], id="contact-needs-along"),
    # -- names ---------------------------------------------------------------------------------
    pytest.param(hand(F1, "parallel u1 «q7"), "undeclared", ["direction 'q7'", "used only in a relation"],
                 id="direction-only-in-relation"),
    pytest.param(hand(F1, "parallel u1 «v"), "undeclared", ["direction 'v'", "did you mean 'v1'"],
                 id="direction-only-in-relation-did-you-mean"),
    pytest.param(hand(F1, "parallel «line(C1, C9) u1"), "undeclared", ["point 'C9'", "used only in a relation"],
                 id="point-only-in-line"),
    pytest.param(hand(F1, "parallel «C1 u1"), "name-kind", ["'C1' is a point", "line(P, Q)"],
                 id="point-as-direction-in-relation"),
    pytest.param(hand("finger 1 { revolute A1 along ‹B1  revolute «B1 along v1  contact C1 pcwf }"),
                 "name-kind", ["'B1'", "both as a point and as a direction"], id="direction-then-point"),
    pytest.param(hand("finger 1 { revolute ‹A1 along u1  contact C1 pc normal «A1 }"),
                 "name-kind", ["'A1'", "both as a point and as a direction"], id="point-then-direction"),
    pytest.param(hand(F1, "parallel «line(C1, u1) v1"), "name-kind", ["'u1' is a direction", "joins two points"],
                 id="direction-as-point-in-line"),
    pytest.param(hand("finger 1 { revolute «x along u1  contact C1 pcwf }"), "name-kind",
                 ["'x' is a palm direction"], id="palm-direction-as-point"),
    pytest.param(hand(F1, "parallel «line(C1, C1) u1"), "degenerate-line", ["line(C1, C1)", "same"],
                 id="line-of-one-point"),
    # -- geometry ------------------------------------------------------------------------------
    pytest.param(hand(F1, "‹parallel u1 v1", "«perpendicular v1 u1"), "contradiction",
                 ["both parallel and perpendicular"], id="contradiction-direct"),
    # u1 ⊥ x and (through v1 ∥ u1) u1 ⊥ y give u1 ∥ z; then u1 ⊥ z.
    pytest.param(hand(F1, "‹perpendicular u1 x", "‹perpendicular v1 y", "‹parallel u1 v1", "«perpendicular u1 z"),
                 "contradiction", ["both parallel and perpendicular", "z"], id="contradiction-through-closure"),
    pytest.param(hand(F1, "‹parallel u1 x", "«parallel v1 y u1"), "contradiction",
                 ["both parallel and perpendicular"], id="contradiction-with-the-palm"),
    pytest.param(hand("finger 1 { universal A1 along u1, «u1  contact C1 pcwf }"), "degenerate-joint",
                 ["universal joint A1", "same direction"], id="universal-identical-axes"),
    pytest.param(hand("finger 1 { «universal A1 along u1, v1  contact C1 pcwf }", "‹parallel v1 u1"),
                 "degenerate-joint", ["universal joint A1", "parallel"], id="universal-parallel-axes"),
    pytest.param(hand("finger 1 { «universal A1 along u1, v1  contact C1 pcwf }", "‹parallel u1 y", "‹parallel y v1"),
                 "degenerate-joint", ["universal joint A1", "parallel"], id="universal-parallel-through-closure"),
    # -- fingers -------------------------------------------------------------------------------
    pytest.param(hand("«finger 1 { revolute A1 along u1 }"), "no-contact", ["finger 1 has no contact"],
                 id="finger-without-contact"),
    pytest.param(hand("finger 1 { ‹contact C1 pcwf  «contact C2 pcwf }"), "two-contacts",
                 ["finger 1 has 2 contacts", "exactly one"], id="finger-with-two-contacts"),
    pytest.param(hand("finger 1 { revolute A1 along u1  ‹contact C1 pcwf  «revolute B1 along v1 }"),
                 "joint-after-contact", ["joint after its contact", "comes last"], id="joint-after-contact"),
    pytest.param(hand("finger ‹thumb { revolute A1 along u1  contact C1 pcwf }",
                      "finger «thumb { revolute A2 along u2  contact C2 pcwf }"),
                 "duplicate-finger", ["finger thumb", "declared twice"], id="duplicate-finger"),
    pytest.param(hand("finger 1 { revolute A1 along u1  ‹contact C1 pcwf }",
                      "finger 2 { revolute A2 along u2  «contact C1 pcwf }"),
                 "duplicate-contact", ["contact point C1", "declared twice"], id="duplicate-contact-point"),
    pytest.param('«hand "e" { parallel x x }', "no-fingers", ['hand "e" has no fingers'], id="no-fingers"),
    # -- actuation -------------------------------------------------------------------------------
    pytest.param(hand(F1, "actuate A1 «A1:u2"), "unknown-axis", ["no joint axis is called 'A1:u2'",
                 "did you mean 'A1:u1'"], id="unknown-axis"),
    pytest.param(hand(F1, "actuate «Q1"), "unknown-axis", ["no joint axis is called 'Q1'"], id="unknown-point"),
    pytest.param(hand("finger 1 { spherical S1  contact C1 pcwf }", "actuate «S1"), "unknown-axis",
                 ["spherical joint S1 is passive"], id="spherical-is-passive"),
    pytest.param(hand(UNIVERSAL, "actuate «A1"), "ambiguous-axis", ["'A1' carries 2 axes", "A1:z", "A1:u1"],
                 id="ambiguous-axis"),
    pytest.param(hand("finger 1 { prismatic along x  contact C1 pcwf }", "finger 2 { prismatic along x  contact C2 pcwf }",
                      "actuate «x"), "ambiguous-axis", ["'x' names 2 joint axes"], id="same-named-axes"),
    pytest.param(hand(F1, "actuate ‹A1 B1 «A1"), "duplicate-axis", ["axis A1:u1 is actuated twice"],
                 id="axis-twice"),
    # B1 and B1:v1 are one axis, written two ways.
    pytest.param(hand(F1, "actuate ‹B1 «B1:v1"), "duplicate-axis", ["axis B1:v1 is actuated twice"],
                 id="axis-twice-two-spellings"),
    pytest.param(hand(F1, "‹actuate s: A1", "«actuate s: B1"), "duplicate-actuation",
                 ["scheme 's' is declared twice"], id="duplicate-scheme"),
]


@pytest.mark.parametrize("source, label, words", CASES)
def test_error(source, label, words):
    text, (line, column), notes = marked(source)
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.parse_text(text, "case.hand")
    err = info.value
    assert err.label == label
    for word in words:
        assert word in err.message
    assert (err.span.line, err.span.column) == (line, column)
    assert sorted((n.span.line, n.span.column) for n in err.notes if n.span.line > 0) == sorted(notes)

    rendered = err.render()
    assert rendered.startswith(f"case.hand:{line}:{column}: error[{label}]: {err.message}")
    # the first excerpt is the offending line with the caret under the error's column
    assert caret_columns(rendered)[0] == (text.split("\n")[line - 1], column)
    # and each located note shows its own line with its caret
    assert sorted(caret_columns(rendered)[1:]) == sorted((text.split("\n")[n - 1], c) for n, c in notes)


def test_caret_lines_up_under_tabs():
    text = 'hand "e" {\n\tfinger 1 {\n\t\trevolute A1 along u1  contact C1 pcwf }\n\tactuate\tQ1\n}'
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.parse_text(text)
    caret = info.value.render().split("\n")[2]
    # the source's tabs stay in the caret line, so a terminal shows the caret under Q1
    assert caret.endswith("| \t       \t^^")


@pytest.mark.parametrize(
    "text, line",
    [
        # "\r" and "\f" are whitespace inside a line: the line shown is the parser's line 3.
        pytest.param('hand "e" {\r\n finger 1 { revolute A1 along u1 \f contact C1 pcwf }\r\n actuate Q1\r\n}', 3,
                     id="crlf-and-formfeed"),
        pytest.param('hand "e" {\n finger 1 { revolute A1 along u1 \r contact C1 pcwf }\n actuate Q1\n}', 3,
                     id="lone-cr"),
    ],
)
def test_excerpt_shows_the_parsers_line(text, line):
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.parse_text(text)
    assert info.value.span.line == line
    assert " actuate Q1" in caret_columns(info.value.render())[0][0]


# -- catalogs and files -------------------------------------------------------------------
BAD_CATALOGS = [
    pytest.param('[sticky]\nfingertip = "point"\nobject = "any\n', ["Illegal character"], (3, 14),
                 id="toml-syntax"),
    pytest.param('# a comment\n[sticky]\nfingertip = "point"\nobject = "any"\nfriction = "glue"\n'
                 'equivalent = "S(C)"\ndof = 3\nsource = "x"\n', ["entry 'sticky'", "friction"], (5, 1),
                 id="bad-value"),
    pytest.param('[sticky]\nfingertip = "point"\n', ["entry 'sticky'", "Field required"], (1, 1),
                 id="missing-field"),
]


@pytest.mark.parametrize("toml, words, where", BAD_CATALOGS)
def test_bad_catalog(tmp_path, toml, words, where):
    path = tmp_path / "contacts.toml"
    path.write_text(toml, encoding="utf-8")
    with pytest.raises(dexgroup.DexgroupError) as info:
        load_contacts(path)
    err = info.value
    assert err.label == "bad-catalog" and err.path == str(path)
    assert all(w in err.message for w in words)
    assert (err.span.line, err.span.column) == where
    assert caret_columns(err.render())[0] == (toml.split("\n")[where[0] - 1], where[1])


@pytest.mark.parametrize(
    "make, label, words",
    [
        pytest.param(lambda tmp: tmp / "missing.hand", "no-file", ["no such file"], id="missing-file"),
        pytest.param(lambda tmp: tmp, "unreadable", ["is a directory, not a file"], id="directory"),
        pytest.param(lambda tmp: tmp / ("a" * 300 + ".hand"), "unreadable", ["cannot read"], id="name-too-long"),
    ],
)
def test_unreadable_files(tmp_path, make, label, words):
    path = make(tmp_path)
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.load(path)
    assert info.value.label == label and all(w in info.value.message for w in words)
    assert info.value.path == str(path)


# -- the command line ------------------------------------------------------------------------
BROKEN = hand("finger 1 { revolute A1 along u1  contact C1 «point-with-fricton }")


def _broken(tmp_path: Path) -> Path:
    path = tmp_path / "broken.hand"
    path.write_text(marked(BROKEN)[0], encoding="utf-8")
    return path


@pytest.mark.parametrize(
    "args",
    [
        pytest.param(["check", "{broken}"], id="check"),
        pytest.param(["check", "{broken}", "--format", "json"], id="check-json"),
        pytest.param(["graph", "{broken}"], id="graph"),
        pytest.param(["check", "{missing}"], id="missing-file"),
    ],
)
def test_cli_exit_code_and_stderr(tmp_path, args):
    """The installed entry point's code, run as a program: exit code 2, no traceback."""
    files = {"broken": _broken(tmp_path), "missing": tmp_path / "nope.hand"}
    argv = [a.format(**files) for a in args]
    run = subprocess.run([sys.executable, "-m", "dexgroup.cli", *argv], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert "Traceback" not in run.stdout + run.stderr
    assert "error[" in run.stderr
    if "{broken}" in args:
        line, column = marked(BROKEN)[1]
        assert f"broken.hand:{line}:{column}: error[unknown-contact]" in run.stderr
        assert "point-with-fricton" in run.stderr.split("\n")[1]  # the offending line
    if "json" in args:
        data = json.loads(run.stdout)
        assert (data["error"], data["line"], data["column"]) == ("unknown-contact", *marked(BROKEN)[1])


# Every command that reads a FILE, with an empty name (`''`, which `Path` reads as the current
# folder) and with a missing file of each kind, even with a model's option given.
FILE_COMMANDS = [["check"], ["analyze"], ["analyze", "--posture", "random:1"], ["schemes", "--posture", "random:1"],
                 ["verify"], ["graph"], ["draw", "-o", "{out}.svg"], ["report", "-o", "{out}.html"], ["import"],
                 ["repair"], ["sweep"], ["check-rules"]]


@pytest.mark.parametrize("name", ["", "missing.hand", "missing.urdf", "missing.xml"])
@pytest.mark.parametrize("command", FILE_COMMANDS, ids=lambda c: "-".join(c).strip("-{}"))
def test_an_empty_or_missing_file_is_no_such_file(tmp_path, capsys, command, name):
    path = str(tmp_path / name) if name else ""
    argv = [command[0], path, *(a.format(out=tmp_path / "out") for a in command[1:])]
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    assert info.value.code == 2 and out == "" and "Traceback" not in err
    shown = "''" if not name else path
    assert err.startswith(f"{shown}: error[no-file]: no such ")  # the name, never the folder it is in
    assert ("the file's name is empty" in err) if not name else (path in err.split(": ", 1)[1])
    assert "directory" not in err and " is a .hand file" not in err


def test_main_exits_2_in_process(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["check", str(_broken(tmp_path))])
    assert info.value.code == 2
    out, err = capsys.readouterr()
    assert out == "" and "error[unknown-contact]" in err and "did you mean 'point-with-friction'" in err


def test_main_succeeds_on_a_catalog_hand(capsys):
    main(["check", str(HANDS_DIR / "2F-2RR.hand")])  # returns: no SystemExit on success
    assert 'hand "2F-2RR"' in capsys.readouterr().out


# -- input: encodings, Unicode names, several errors, long lines -----------------------------
def test_undecodable_file_points_at_the_first_bad_byte(tmp_path):
    # Latin-1 "é" (0xe9) after UTF-8 "été": the column counts characters, not bytes.
    data = 'hand "x" {\n  # été '.encode() + b"caf\xe9 \xff\n  finger 1 { contact C1 pcwf }\n}\n"
    path = tmp_path / "latin1.hand"
    path.write_bytes(data)
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.load(path)
    err = info.value
    offset = data.index(b"\xe9")
    assert err.label == "not-utf8" and (err.span.line, err.span.column) == (2, 12)
    assert f"byte 0xe9 at offset {offset} is not UTF-8" in err.message and "save the file as UTF-8" in err.message
    assert caret_columns(err.render())[0] == ("  # été caf\ufffd \ufffd", 12)
    assert err.render().startswith(f"{path}:2:12: error[not-utf8]")


def test_a_byte_order_mark_is_skipped(tmp_path):
    text = (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8")
    path = tmp_path / "bom.hand"
    path.write_bytes(b"\xef\xbb\xbf" + text.encode())
    assert dexgroup.load(path).fingers == dexgroup.load(HANDS_DIR / "2F-2RR.hand").fingers
    assert dexgroup.loads("\ufeff" + text).fingers == dexgroup.loads(text).fingers
    # and positions on the first line are those of the text after it
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.loads("\ufeffhand e { }")
    assert (info.value.span.line, info.value.span.column) == (1, 6)


UNICODE = """hand "ω" {
    finger 1 { revolute Á1 along ω1  revolute B1 along v1  contact C1 pcwf }
    finger 2 { revolute A2 along ω2  revolute B2 along v2  contact C2 pcwf }
    parallel ω1 v1 ω2 v2 y
    actuate Á1 B1 A2 B2
}"""


def test_names_in_any_script():
    hand = dexgroup.loads(UNICODE)
    assert hand.fingers[0].joints[0].point == "Á1" and str(hand.fingers[0].joints[0].directions[0]) == "ω1"
    a = dexgroup.analyze(hand, certificate=False)
    assert str(a.derivation.steps[2].lhs) == "{R(Á1, ω1)}·{R(B1, v1)}·{S(C1)}"
    assert str(a.result) == "{G(y)}·{R(C1, line(C1,C2))}" and a.status == "proved"
    # a composed and a decomposed Á are one name
    assert dexgroup.loads(UNICODE.replace("Á1", "A\u03011")) == hand
    # and a misspelled one is found like any other
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.loads(UNICODE.replace("parallel ω1", "parallel ω11"))
    assert "direction 'ω11'" in info.value.message and "did you mean 'ω1'" in info.value.message
    # a claim may name them too
    cert, term, comparison = dexgroup.verify(hand, "{R(Á1, ω1)}·{R(B1, ω1)}", seeds=(0,))
    assert str(term) == "{R(Á1, ω1)}·{R(B1, ω1)}"


SEVERAL = hand(
    "finger 1 { revolute A1 along u1  contact C1 «point-with-fricton }",
    "finger 2 { revolute A2 along u2  contact C2 ‹pcfw }",
    "parallel u1 ‹q7",
    "actuate A1 ‹Q2",
)


def test_several_independent_errors_are_all_reported(tmp_path):
    text, first, others = marked(SEVERAL)
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.parse_text(text, "case.hand")
    err = info.value
    found = [err, *err.also]
    assert [e.label for e in found] == ["unknown-contact", "unknown-contact", "undeclared", "unknown-axis"]
    assert [(e.span.line, e.span.column) for e in found] == [first, *others]  # in the order of the text
    rendered = err.render()
    assert rendered.count("error[") == 4 and rendered.endswith("4 errors in case.hand")
    assert [c for _, c in caret_columns(rendered)] == [c for _, c in [first, *others]]
    data = err.to_json()
    assert [e["error"] for e in data["also"]] == ["unknown-contact", "undeclared", "unknown-axis"]
    path = tmp_path / "several.hand"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SystemExit) as exit_info:
        main(["check", str(path)])
    assert exit_info.value.code == 2


def test_errors_stop_at_the_limit():
    from dexgroup.errors import ERROR_LIMIT

    text = hand(F1, "actuate " + " ".join(f"Q{i}" for i in range(ERROR_LIMIT + 5)))
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.parse_text(text, "case.hand")
    assert 1 + len(info.value.also) == ERROR_LIMIT and info.value.stopped
    assert info.value.render().endswith(f"{ERROR_LIMIT} errors in case.hand; the checks stopped after {ERROR_LIMIT},"
                                        " so there may be more")


def test_a_check_that_depends_on_a_failed_one_does_not_run():
    # 'C1' used as a direction is wrong; the contradiction the geometry would then find is not reported
    text = hand(F1, "parallel u1 C1", "perpendicular u1 v1", "parallel u1 v1")
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.parse_text(text)
    assert info.value.label == "name-kind" and info.value.also == []


def test_a_syntax_error_says_that_reading_stops_there():
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.parse_text(hand("finger 1 { revolute A1 u1  contact C1 pcwf }", "actuate ; Q9"))
    assert info.value.label == "syntax" and info.value.also == []
    assert "note: reading stops at a syntax error" in info.value.render()


def test_a_very_long_line_is_shown_as_a_window_around_the_caret():
    from dexgroup.errors import EXCERPT_WIDTH

    long = "parallel u1 " + "v1 " * 1000 + "q7 " + "v1 " * 1000
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.parse_text(hand(F1, long))
    err = info.value
    assert err.label == "undeclared" and err.span.column == len("    parallel u1 " + "v1 " * 1000) + 1
    [(shown, column)] = caret_columns(err.render())
    assert len(shown) <= EXCERPT_WIDTH + 2 and shown.startswith("…") and shown.endswith("…")
    assert shown[column - 1 : column + 1] == "q7"
    assert max(map(len, err.render().split("\n")[1:])) < EXCERPT_WIDTH + 12


def test_a_deeply_nested_claim_is_an_error_with_a_window():
    claim = "(" * 2000 + "{G(y)}" + ")" * 2000
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.verify(dexgroup.load(HANDS_DIR / "2F-2RR.hand"), claim)
    assert info.value.label == "bad-expression" and "2002 brackets deep" in info.value.message
    [(shown, column)] = caret_columns(info.value.render())
    assert len(shown) <= 102 and shown[column - 1] == "("


def test_catalog_validation_is_cached_as_data_and_rechecked_when_the_file_changes(tmp_path, monkeypatch):
    """A catalog is validated (pydantic) once per text: read back from the JSON cache it gives
    equal entries; an edited file is validated again, so a new mistake is still reported."""
    import json

    import importlib

    catalog = importlib.import_module("dexgroup.hand.catalog")

    monkeypatch.setenv("DEXGROUP_CACHE_DIR", str(tmp_path / "cache"))
    shipped = catalog.data_file("catalogs", "contacts.toml").read_text(encoding="utf-8")
    path = tmp_path / "contacts.toml"
    path.write_text(shipped, encoding="utf-8")
    first = catalog._load(path, catalog.ContactType)
    [cached] = list((tmp_path / "cache").glob("catalog-*.json"))
    assert isinstance(json.loads(cached.read_text(encoding="utf-8"))["data"], dict)
    again = catalog._load(path, catalog.ContactType)
    assert again == first and all(type(e) is catalog.ContactType for e in again.values())
    assert all(isinstance(e.aliases, tuple) and isinstance(e.needs, tuple) for e in again.values())
    path.write_text(shipped + '\n[sticky]\nfingertip = "point"\n', encoding="utf-8")
    with pytest.raises(dexgroup.DexgroupError, match="Field required"):
        catalog._load(path, catalog.ContactType)


@pytest.mark.parametrize("field, value, words", [
    ("dof", '"3"', "valid integer"),     # a number written as text is refused, not converted
    ("dof", "3.0", "valid integer"),
    ("colour", '"red"', "Unexpected keyword argument"),  # a misspelt or unknown field
])
def test_catalog_entries_are_checked_strictly(tmp_path, field, value, words):
    toml = ('[sticky]\nfingertip = "point"\nobject = "any"\nfriction = "sliding"\nequivalent = "S(C)"\n'
            'source = "x"\n' + ("" if field == "dof" else "dof = 3\n") + f"{field} = {value}\n")
    path = tmp_path / "contacts.toml"
    path.write_text(toml, encoding="utf-8")
    with pytest.raises(dexgroup.DexgroupError) as info:
        load_contacts(path)
    assert words in info.value.message and f"entry 'sticky': {field}" in info.value.message
    assert info.value.span.line == toml.count("\n")  # the field's own line
