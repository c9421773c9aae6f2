"""`dexgroup sweep`: a family's template, its members, and the SQLite table of their results,
which a rerun or an interrupted run's resumption completes without redoing a finished member.

The shipped family catalogs/families/planar-fingers.family has 8 members: two or three planar
fingers, a first joint revolute or prismatic, hard or soft contacts. Its three revolute
fingers with point contacts are the catalog's 3F-3RR-planar, whose set is {G(z)}."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest

import dexgroup
from dexgroup.cli import main
from dexgroup.design.family import parse_family
from dexgroup.design.hands import canonical_hash
from dexgroup.design.sweep import sweep, table
from dexgroup.errors import DexgroupError

PLANAR = Path("catalogs/families/planar-fingers.family")


def planar():
    return parse_family(PLANAR.read_text(), str(PLANAR))


def test_a_family_has_every_choice_of_its_slots_as_a_member():
    family = planar()
    assert family.slots == {"fingers": ("2", "3"), "first": ("revolute", "prismatic"),
                            "contact": ("point-with-friction", "soft-finger")}
    members = list(family.members())
    assert len(members) == len(family) == 8
    values, text = members[4]
    assert values == {"fingers": "3", "first": "revolute", "contact": "point-with-friction"}
    hand = dexgroup.loads(text)
    assert hand.name == "planar-3F-revolute" and len(hand.fingers) == 3
    stated = dexgroup.load("3F-3RR-planar")
    assert canonical_hash(hand) == canonical_hash(stated.model_copy({"actuations": stated.actuations[:1]}))


def test_an_empty_alternative_drops_its_text():
    family = parse_family('hand "h" {\n finger 1 {\n  revolute A along u\n  contact C point-with-friction\n }\n'
                          ' {axis: parallel u z | }\n}\n')
    texts = [t for _, t in family.members()]
    assert "parallel u z" in texts[0] and "parallel" not in texts[1]
    assert [len(dexgroup.loads(t).relations) for t in texts] == [1, 0]


@pytest.mark.parametrize("text, message, where", [
    ('hand "{x}" {\n}\n', "slot {x} has no alternatives", (1, 7)),
    ('hand "h" {\n  repeat {n: 2 | two} {\n  }\n}\n', "finger counts (1, 2, …), not 'two'", (2, 10)),
    ('hand "h" {\n  parallel {each: u{i}} z {d: x | y}\n}\n', "number the fingers of a repeat block", (2, 12)),
    ('hand "h" {\n  contact {c: a | b\n}\n', "slot 'c' is not closed", (2, 11)),
    ('hand "h" {\n}\n', "at least one slot", (1, 1)),
])
def test_a_template_error_is_located(text, message, where):
    with pytest.raises(DexgroupError, match=message.replace("(", r"\(").replace(")", r"\)")) as err:
        parse_family(text, "f.family")
    assert (err.value.span.line, err.value.span.column) == where and err.value.label == "bad-family"


def test_the_command_reports_a_template_error_with_exit_2(tmp_path, capsys):
    spec = tmp_path / "bad.family"
    spec.write_text('hand "{x}" {\n}\n')
    with pytest.raises(SystemExit) as exit:
        main(["sweep", str(spec)])
    err = capsys.readouterr().err
    assert exit.value.code == 2 and "bad.family:1:7" in err and "^" in err and "Traceback" not in err


def test_members_equal_up_to_names_are_analysed_once(tmp_path):
    family = parse_family('hand "{label: one | two}" {\n finger 1 {\n  revolute A along z\n'
                          '  contact C planar-without-friction normal z\n }\n}\n')
    result = sweep(family, tmp_path / "t.sqlite")
    assert (result.members, result.distinct, result.analysed) == (2, 1, 1)
    assert result.rows[0]["hash"] == result.rows[1]["hash"] and result.rows[1]["set"] == result.rows[0]["set"]


class Stop:
    """A progress callback that interrupts the sweep, as Ctrl-C does, once n results are in."""

    def __init__(self, n: int):
        self.n = n

    def __call__(self, stage, done, total):
        if done >= self.n and self.n:
            raise KeyboardInterrupt


@pytest.mark.slow
def test_a_sweep_interrupted_keeps_its_results_and_resumes_without_redoing_them(tmp_path):
    whole = sweep(planar(), tmp_path / "whole.sqlite")
    assert whole.complete and whole.analysed == whole.distinct == 8
    [g] = [r for r in whole.rows if r["params"] == {"fingers": "3", "first": "revolute",
                                                        "contact": "point-with-friction"}]
    assert (g["set"], g["status"], g["ok"], g["actuators"], g["uncontrolled"]) == ("{G(z)}", "proved", 1, 3, 0)

    db = tmp_path / "part.sqlite"
    part = sweep(planar(), db, progress=Stop(3))
    assert not part.complete and part.analysed == 3
    assert len(table(db)) == 3  # committed as they came
    rest = sweep(planar(), db)
    assert rest.complete and (rest.skipped, rest.analysed) == (3, 5)
    assert table(db) == table(tmp_path / "whole.sqlite")
    again = sweep(planar(), db)
    assert (again.skipped, again.analysed) == (8, 0)


@pytest.mark.slow
def test_the_command_writes_its_table_and_summarises_by_slot_value(tmp_path, capsys):
    db = tmp_path / "t.sqlite"
    main(["sweep", str(PLANAR), "--db", str(db), "--format", "json"])
    data = json.loads(capsys.readouterr().out)
    assert data["stats"]["analysed"] == 8 and len(data["members"]) == 8
    assert data["summary"]["fingers"]["3"]["sets"]["{G(z)}"] == 1
    assert data["summary"]["contact"]["point-with-friction"]["uncontrollable"] == 2  # two planar fingers: an axle
    with sqlite3.connect(db) as con:
        assert con.execute("select count(*) from results").fetchone() == (8,)


TWO = ('hand "{label: one | two}" {\n finger 1 {\n  {joint: revolute | prismatic} A along z\n'
       '  contact C planar-without-friction normal z\n }\n}\n')


@pytest.mark.parametrize("suffix", ["png", "svg"])
def test_the_summary_is_plotted_per_slot_value(tmp_path, capsys, suffix):
    pytest.importorskip("matplotlib")
    spec, plot = tmp_path / "two.family", tmp_path / f"summary.{suffix}"
    spec.write_text(TWO)
    main(["sweep", str(spec), "--plot", str(plot), "--format", "json"])
    out = capsys.readouterr()
    assert out.err.strip() == f"wrote {plot}" and json.loads(out.out)["stats"]["members"] == 4
    data = plot.read_bytes()
    if suffix == "png":
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and data[12:16] == b"IHDR"
    else:
        from xml.etree import ElementTree

        root = ElementTree.fromstring(data)
        texts = {t.text.strip() for t in root.iter("{http://www.w3.org/2000/svg}text") if t.text}
        assert root.tag == "{http://www.w3.org/2000/svg}svg" and {"label", "joint", "revolute", "prismatic"} <= texts
        assert any(t.startswith("k = ") for t in texts)


def test_a_plot_of_another_kind_is_refused_before_the_sweep(tmp_path, capsys):
    spec = tmp_path / "two.family"
    spec.write_text(TWO)
    with pytest.raises(SystemExit) as exit:
        main(["sweep", str(spec), "--plot", str(tmp_path / "summary.gif")])
    assert exit.value.code == 2 and "use .svg, .png or .pdf" in capsys.readouterr().err
    assert not (tmp_path / "two.sqlite").exists()


def models_folder(tmp_path) -> Path:
    """Two of the test models, a file that is no model, and one that is not XML at all."""
    folder = tmp_path / "models"
    folder.mkdir()
    for name in ("mimic_2f.urdf", "tendon_2f.xml"):
        (folder / name).write_text((Path("tests/models") / name).read_text())
    (folder / "broken.urdf").write_text("<robot")
    (folder / "notes.txt").write_text("not a model")
    return folder


@pytest.mark.slow
def test_a_folder_of_models_is_swept_model_by_model_at_each_posture_and_resumed(tmp_path):
    from dexgroup.design.models import model_family
    from dexgroup.models.importer import Options, import_model

    folder = models_folder(tmp_path)
    family = model_family(str(folder), postures=("reference", "random:1"))
    assert family.slots == {"model": ("broken.urdf", "mimic_2f.urdf", "tendon_2f.xml"),
                            "contact": ("point-with-friction",), "posture": ("reference", "random:1")}
    db = tmp_path / "models.sqlite"
    part = sweep(family, db, progress=Stop(2))
    assert not part.complete and part.analysed == 2 and len(table(db)) == 2
    whole = sweep(family, db)
    assert whole.complete
    assert (whole.members, whole.invalid, whole.distinct, whole.skipped, whole.analysed) == (6, 2, 4, 2, 2)
    for r in whole.rows:  # each row: the model imported at its posture and analysed, as `analyze` gives it
        if r["params"]["model"] == "broken.urdf":
            assert r["hash"] is None and "XML" in r["error"]
            continue
        imp = import_model(str(folder / r["params"]["model"]), Options(posture=r["params"]["posture"]))
        a = dexgroup.analyze(imp.hand, suggest=False)
        assert (r["set"], r["dim"], r["status"], r["hash"]) == (str(a.result), a.dim, a.status, canonical_hash(imp.hand))
    # one model at two postures is one architecture at two geometries: two rows
    assert len({r["hash"] for r in whole.rows if r["params"]["model"] == "mimic_2f.urdf"}) == 2
    done = table(db)
    again = sweep(family, db)
    assert (again.skipped, again.analysed) == (4, 0) and table(db) == done


@pytest.mark.slow
def test_the_command_sweeps_a_folder_with_its_import_options(tmp_path, capsys):
    folder = models_folder(tmp_path)
    db = tmp_path / "t.sqlite"
    main(["sweep", str(folder), "--contact", "point-with-friction", "--contact", "soft-finger", "--db", str(db),
          "--format", "json"])
    data = json.loads(capsys.readouterr().out)
    assert data["slots"]["contact"] == ["point-with-friction", "soft-finger"] and len(data["members"]) == 6
    assert data["stats"]["analysed"] == 4
    with sqlite3.connect(db) as con:
        hands = dict(con.execute("select hash, hand from results"))
    for m in data["members"]:  # each model imported with the member's contact type on every tip
        if m["hash"]:
            kinds = {f.contact.type for f in dexgroup.loads(hands[m["hash"]]).fingers}
            assert kinds == {m["params"]["contact"]}


def test_model_options_are_refused_with_a_template_and_an_empty_folder_is_an_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit:
        main(["sweep", str(PLANAR), "--posture", "random:1"])
    assert exit.value.code == 2 and "--posture read a folder of models" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    with pytest.raises(SystemExit) as exit:
        main(["sweep", str(tmp_path / "empty"), "--db", str(tmp_path / "t.sqlite")])
    assert exit.value.code == 2 and "holds no URDF or MJCF model" in capsys.readouterr().err
