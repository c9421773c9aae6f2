"""Step 5: actuation schemes. Expected values by reasoning, confirmed by the numeric baseline."""

import io
import json
import subprocess
import sys
import tracemalloc
from itertools import combinations
from math import comb
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

from dexgroup.api import analyze
from dexgroup.certificate.certify import certify
from dexgroup.certificate.compare import verify_claim
from dexgroup.hand.mobility import mobility
from dexgroup.actuation.schemes import certify_failing, minimal, sizes, survey
from dexgroup.present.schemes import stream_failing
from dexgroup.language.expressions import parse_term
from support import HANDS_DIR, catalog_hand

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from baseline import numeric_baseline, scheme_masks  # noqa: E402  (the brute force lives with the benchmarks)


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


CATALOG_HANDS = sorted(p.stem for p in HANDS_DIR.glob("*.hand"))


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n == "5F-21axes" else n
                                  for n in CATALOG_HANDS])
def test_every_catalog_hand_agrees_with_the_numeric_baseline_at_k_equal_m(name):
    """The survey (counting programme, then the rules) against brute force: every
    scheme's rank at the witness. Every scheme is accounted for exactly once."""
    h = catalog_hand(name)
    m = mobility(h).M
    s = survey(h, m)
    dims = numeric_baseline(h, m)
    assert s.complete and s.total == len(dims) == comb(len(h.axes()), m)
    assert s.rigid + s.derived == s.total
    if not any(c.outcome.status == "unresolved" for c in s.classes):
        assert s.controlling == int(np.sum(dims == 0))
    else:  # an unreduced class counts as failing on its tangent space, as the baseline does
        assert s.controlling == int(np.sum(dims == 0)) - sum(c.count for c in s.classes if c.outcome.controls and c.outcome.status != "proved")


@pytest.mark.parametrize("size", range(0, 9))
def test_every_size_agrees_with_the_baseline_scheme_by_scheme(size):
    """All sizes of 3F-2UR1RR, scheme by scheme: the failing schemes the survey lists are
    exactly those the baseline finds mobile, with the same dimension."""
    h = catalog_hand("3F-2UR1RR")
    s = survey(h, size)
    names = [a.name for f in h.fingers for a in f.axes()]
    dims = numeric_baseline(h, size)
    masks = scheme_masks(len(names), size)
    baseline = {tuple(sorted(names[j] for j in range(len(names)) if int(x) >> j & 1)): int(d)
                for x, d in zip(masks, dims) if d}
    listed = {x: c.outcome.dim for c in s.classes if not c.outcome.controls for x in c.schemes()}
    assert listed == baseline


def test_dclaw_fails_exactly_when_two_whole_fingers_are_locked():
    """Three RRR fingers, six of nine axes actuated. A finger with a free axis and its
    contact give D (three rotations and S(C) span everything); a fully locked finger is
    S(Ci). Two fully locked fingers leave S(Ci) ∩ S(Cj), the rotation about their line;
    one or none leaves at most one S(C) inside D's, which is rigid with the others."""
    h = catalog_hand("3F-3RRR-dclaw")
    s = survey(h, 6)
    assert (s.total, s.controlling) == (84, 81)
    fingers = {f.name: {a.name for a in f.axes()} for f in h.fingers}
    expected = {}
    for i, j in combinations(sorted(fingers), 2):
        expected[tuple(sorted(fingers[i] | fingers[j]))] = parse_term(f"{{R(C{i}, line(C{i},C{j}))}}")
    listed = {x: t for t, cs in s.failing().items() for c in cs for x in c.schemes()}
    assert listed == expected
    assert all(c.outcome.status == "proved" for cs in s.failing().values() for c in cs)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["2F-2P-gripper", "2F-1CR1HR"])
def test_two_finger_hands_with_every_axis_actuated_leave_the_line_rotation(name):
    """K = M = J here: the one scheme locks everything, so each finger is its contact S(Ci)
    and what escapes is S(C1) ∩ S(C2), the rotation about the line through the contacts."""
    h = catalog_hand(name)
    s = survey(h, mobility(h).M)
    assert (s.total, s.controlling) == (1, 0)
    (term,) = s.failing()
    assert verify_claim(h, term, locked=frozenset(a.name for a in h.axes()))[0].verdict == "holds"
    assert term.dim == 1 and term.kind == "R"


def test_level_4f_no_pair_is_rigid_at_first_order_because_the_grasp_is_a_branch_point():
    """The level 4F grasp has a 3-dimensional tangent space (a branch point: the set is
    2-dimensional nearby). Locking two axes removes at most two tangent directions, so no
    scheme is rigid at first order; every one stays unreduced, tangent dimension ≥ 1."""
    h = catalog_hand("4F-4RRR-level")
    s = survey(h, 2)
    assert (s.total, s.rigid) == (66, 0)
    assert all(c.outcome.status == "unresolved" and c.outcome.dim >= 1 for c in s.classes)


def test_certify_failing_settles_a_branch_point_class_of_the_level_4f_hand():
    """The finite survey settles some of those classes: a 0-dimensional set near the grasp
    (controls, although the tangent space is 1-dimensional) or a stable positive dimension."""
    h = catalog_hand("4F-4RRR-level")
    s = survey(h, 2)
    s.classes = s.classes[:6]
    certify_failing(s)
    settled = [c for c in s.classes if c.outcome.status == "certified"]
    assert settled
    for c in settled:
        assert c.outcome.tangent >= c.outcome.dim
        assert certify(h, locked=frozenset(next(c.schemes()))).finite_dim == c.outcome.dim
        assert c.outcome.controls and c.outcome.identification is None  # it controls: nothing to name


# -- --certify names what escapes, as analyze does (identified, unnamed, unresolved) --------

# T(z)·R(A1, y)·S(C1) against G(y)·S(C4) (tests/test_identify.py): without the rule gen-GS-TRS
# nothing reduces it; T(z)·R(A1, y)·S(C1) lies in G(y)·S(C1) (z ⊥ y) with its dimension 5, so
# the set is G(y)·S(C1) ∩ G(y)·S(C4) = G(y)·R(C1, line(C1,C4)) near the grasp, dimension 4.
LIFTED = """hand "lifted" {
    finger 1 { prismatic E1 along z  revolute A1 along y  contact C1 point-with-friction }
    finger 4 { revolute A4 along y  revolute B4 along v4  revolute D4 along w4  contact C4 point-with-friction }
    parallel y v4 w4
}
"""


def test_certify_identifies_what_escapes_when_no_rule_reduces_it():
    import dexgroup
    from dexgroup.rulebook.files import default_rules
    from dexgroup.present.schemes import schemes_json, schemes_text

    h = dexgroup.parse_text(LIFTED, "lifted.hand")
    rules = tuple(r for r in default_rules() if r.id not in ("gen-GS-TRS", "gen-G-TRR"))  # none proves it
    s = survey(h, 0, rules)
    (c,) = s.classes
    assert c.outcome.status == "unresolved" and c.outcome.identification is None  # without --certify
    certify_failing(s)
    (c,) = s.classes
    o = c.outcome
    named = {parse_term("{G(y)}·{R(C1, line(C1,C4))}"), parse_term("{G(y)}·{R(C4, line(C1,C4))}")}
    assert (o.status, o.dim) == ("identified", 4) and o.identification.name in named
    assert o.term == parse_term("{G(y)}·{S(C4)} ∩ {T(z)}·{R(A1, y)}·{S(C1)}")  # the term stays what the rules left
    unc = schemes_json(h, s, mobility(h))["schemes"]["failing"][0]["uncontrollable"]
    assert unc["status"] == "identified" and parse_term(unc["named"]) in named and "not a proof" in unc["reason"]
    assert f"identified as {o.identification.name}" in schemes_text(h, s, mobility(h))


def test_certify_reports_the_eq_20_set_unnamed():
    """4F-4RRR with no axis actuated: what escapes is the object's whole set, the paper's
    eq. (20) intersection, 2-dimensional and not a subgroup (its tangent space, moved back
    from a finite motion, turns): `unnamed`, with no name in the JSON."""
    h = catalog_hand("4F-4RRR")
    s = survey(h, 0)
    certify_failing(s)
    (c,) = s.classes
    assert (c.outcome.status, c.outcome.dim) == ("unnamed", 2)
    assert "not a subgroup" in c.outcome.identification.drift
    unc = schemes_json_of(h, s)["uncontrollable"]
    assert unc["status"] == "unnamed" and "named" not in unc and "up to 3 factors" in unc["reason"]
    out = io.StringIO()
    assert stream_failing(s, out.write) == 1  # --list carries the same status
    assert json.loads(out.getvalue())["uncontrollable"]["status"] == "unnamed"


def test_certify_leaves_a_branch_point_unresolved_with_the_local_dimension():
    """4F-4RRR-level with no axis actuated: the grasp is a branch point (tangent 3, two
    2-dimensional branches), so the tangent space names nothing: `unresolved`, but with the
    dimension the local analysis gives (2) and the tangent dimension it replaced (3)."""
    h = catalog_hand("4F-4RRR-level")
    s = survey(h, 0)
    assert (s.classes[0].outcome.status, s.classes[0].outcome.dim) == ("unresolved", 3)
    certify_failing(s)
    o = s.classes[0].outcome
    assert (o.status, o.dim, o.tangent) == ("unresolved", 2, 3)
    assert "branch point" in o.identification.reason
    unc = schemes_json_of(h, s)["uncontrollable"]
    assert (unc["status"], unc["dim"], unc["tangent_dim"]) == ("unresolved", 2, 3) and "named" not in unc


def schemes_json_of(h, s) -> dict:
    from dexgroup.present.schemes import schemes_json

    (failing,) = schemes_json(h, s, mobility(h))["schemes"]["failing"]
    return failing


@pytest.mark.slow
def test_schemes_certify_cli_reports_the_status_in_json():
    r = subprocess.run([sys.executable, "-m", "dexgroup.cli", "schemes", str(HANDS_DIR / "4F-4RRR.hand"),
                        "--size", "0", "--certify", "--format", "json"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    (failing,) = json.loads(r.stdout)["schemes"]["failing"]
    assert failing["uncontrollable"]["status"] == "unnamed" and failing["uncontrollable"]["dim"] == 2


@pytest.mark.slow
def test_5f_failing_schemes_lock_two_whole_fingers_and_free_their_line():
    """The 21-axis hand, K = M = 12. Two fully locked fingers i, j leave S(Ci) ∩ S(Cj), the
    rotation about their contacts' line; it escapes when every other finger is D. An index
    finger (U + 2R, four axes) is D with its abduction axis free and at most one other lock:
    3 of its 4 single locks (locking the abduction leaves G(u)·S(C), 5-dimensional). The
    thumb is D with three free axes unless they are its three parallel ones: 9 of its 10
    double locks. Two index fingers locked: 4 locks remain, one per other index finger and
    two on the thumb, 3 · 3 · 9 = 81 schemes per pair. An index finger and the thumb: one
    lock on each other index finger, 3 · 3 · 3 = 27. In all 6 · 81 + 4 · 27 = 594."""
    h = catalog_hand("5F-21axes")
    s = survey(h, 12)
    fingers = [{a.name for a in f.axes()} for f in h.fingers]
    contact = [f.contact.name for f in h.fingers]
    per_pair: dict[frozenset, int] = {}
    for term, classes in s.failing().items():
        assert term.kind == "R" and all(c.outcome.status == "proved" for c in classes)
        for c in classes:
            for x in c.schemes():
                full = [i for i, f in enumerate(fingers) if f <= set(x)]
                assert len(full) == 2
                assert {term.args[1].p, term.args[1].q} == {contact[i] for i in full}
                per_pair[frozenset(full)] = per_pair.get(frozenset(full), 0) + 1
    thumb = len(fingers) - 1
    assert per_pair == {frozenset(p): 27 if thumb in p else 81 for p in combinations(range(len(fingers)), 2)}
    assert s.controlling == s.total - 594 == int(np.sum(numeric_baseline(h, 12) == 0))


def test_progress_reaches_the_total():
    seen = []
    s = survey(catalog_hand("3F-2UR1RR"), 5, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (56, 56)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
    assert s.complete


def test_interrupt_returns_a_partial_survey():
    calls = []

    def stop(done, total):  # at the first class derived after the count (which finds 54 rigid)
        calls.append(done)
        if done > 54:
            raise KeyboardInterrupt

    s = survey(catalog_hand("3F-2UR1RR"), 5, progress=stop)
    assert not s.complete
    assert s.rigid == 54 and s.derived == 1 and s.rigid + s.derived < s.total


def _run_cli(args, monkeypatch, tty: bool):
    """Run the CLI in-process with stderr a terminal or not; (exit code, stdout, stderr)."""
    from dexgroup import cli

    class Stream(io.StringIO):
        def isatty(self):
            return tty

    out, err = Stream(), Stream()
    monkeypatch.setattr(sys, "stdout", out)
    monkeypatch.setattr(sys, "stderr", err)
    code = 0
    try:
        cli.main(args)
    except SystemExit as exc:
        code = exc.code or 0
    return code, out.getvalue(), err.getvalue()


def test_progress_bar_on_a_terminal_only(monkeypatch):
    hand = str(HANDS_DIR / "3F-2UR1RR.hand")
    code, out, err = _run_cli(["schemes", hand], monkeypatch, tty=True)
    assert code == 0 and "schemes" in err and "54 control the object" in out
    code, out, err = _run_cli(["schemes", hand], monkeypatch, tty=False)
    assert code == 0 and err == "" and "54 control the object" in out


def test_ctrl_c_prints_the_partial_summary_and_exits_130(monkeypatch):
    from dexgroup.actuation import schemes

    real = schemes.survey

    def interrupted(hand, size, rules=None, progress=None, **kw):
        def stop(done, total):
            raise KeyboardInterrupt

        return real(hand, size, rules, progress=stop, **kw)

    monkeypatch.setattr(schemes, "survey", interrupted)
    code, out, err = _run_cli(["schemes", str(HANDS_DIR / "3F-2UR1RR.hand")], monkeypatch, tty=False)
    assert code == 130
    assert "INTERRUPTED" in out and "interrupted" in err and "Traceback" not in err


def test_schemes_says_when_the_object_mobility_differs_from_m(monkeypatch):
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "5F-21axes.hand")], monkeypatch, tty=False)
    c = certify(catalog_hand("5F-21axes"))
    assert code == 0 and c.finite_dim == 6
    assert "the object's mobility is 6, not M = 12" in out
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "3F-2UR1RR.hand")], monkeypatch, tty=False)
    assert "mobility is" not in out


def test_general_4f_every_pair_controls():
    """Contacts in general position: any two actuated axes make the 2-dimensional set rigid."""
    s = survey(catalog_hand("4F-4RRR"), 2)
    assert (s.total, s.controlling) == (66, 66)


def test_analyze_reports_the_files_actuation_lines():
    a = analyze(catalog_hand("2F-2RR"), certificate=False)
    assert a.to_json()["actuation"] == [{
        "name": None, "actuated": ["A1:u1", "A2:u2", "B1:v1", "B2:v2"],
        "uncontrollable": {"expression": "{R(C1, line(C1,C2))}", "dim": 1, "status": "proved", "scope": "global"},
    }]


def test_schemes_cli_json():
    r = subprocess.run([sys.executable, "-m", "dexgroup.cli", "schemes", str(HANDS_DIR / "3F-2UR1RR.hand"),
                        "--format", "json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)["schemes"]
    assert (data["size"], data["total"], data["controlling"], data["failing_total"]) == (5, 56, 54, 2)
    assert len(data["failing"]) == 2 and data["failing"][0]["uncontrollable"]["dim"] == 1
    for cls in data["failing"]:  # a class is described by its products, never expanded
        assert cls["count"] == 1 == sum(p["count"] for p in cls["products"])
        (product,) = cls["products"]
        assert sorted(a for f in product["fingers"] for (x,) in [f["choices"]] for a in x) == cls["example"]


def test_5f_json_classes_are_products_of_per_finger_choices(monkeypatch):
    """Ten classes (one per pair of fully locked fingers), 594 schemes; each product's count is
    the product of its fingers' numbers of choices, and the counts add up to failing_total."""
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "5F-21axes.hand"), "--format", "json"], monkeypatch, tty=False)
    data = json.loads(out)["schemes"]
    assert code == 0 and data["failing_total"] == 594 and len(data["failing"]) == 10
    assert sum(c["count"] for c in data["failing"]) == 594
    assert sorted(c["count"] for c in data["failing"]) == [27] * 4 + [81] * 6
    for c in data["failing"]:
        for p in c["products"]:
            n = 1
            for f in p["fingers"]:
                n *= len(f["choices"])
            assert n == p["count"]


def test_list_streams_every_failing_scheme_once(monkeypatch):
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "5F-21axes.hand"), "--list"], monkeypatch, tty=False)
    lines = [json.loads(x) for x in out.splitlines()]
    assert code == 0 and len(lines) == 594 == len({tuple(x["actuated"]) for x in lines})
    assert all(len(x["actuated"]) == 12 and x["uncontrollable"]["dim"] == 1 for x in lines)


@pytest.mark.slow
def test_list_streams_in_constant_memory():
    """5F-21axes with 5 of its 21 axes actuated: the object's set is 6-dimensional and each lock
    removes at most one direction, so all C(21, 5) = 20,349 schemes fail. Streaming them all to
    a sink must not hold them: the peak of traced memory stays that of a few lines, not of the
    list (which would take ~200 bytes a scheme)."""
    s = survey(catalog_hand("5F-21axes"), 5)
    n_fail = s.failing_total
    assert n_fail == comb(21, 5) == s.total
    count = [0]

    def sink(line):
        count[0] += 1

    tracemalloc.start()
    try:
        stream_failing(s, sink)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert count[0] == n_fail
    assert peak < 64 * 1024 < 200 * n_fail


# -- the fewest actuators, and every size ------------------------------------------------
# Locking one more axis removes at most one direction of the object's tangent space, so no
# scheme of fewer axes than the object's mobility controls it; and a superset of a controlling
# scheme controls too (more locks, a smaller set). The expected tables follow from these two
# facts and the failing schemes found above.


def _controlling(surveys):
    return [s.controlling for s in surveys]


def test_sizes_and_minimal_of_the_paper_three_finger_hand():
    """Object mobility 5 (= M): nothing below K = 5; 54 of 56 at K = 5. A 6-scheme fails only
    if all six of its 5-subsets fail, and only two 5-schemes fail: every 6, 7, 8-scheme controls."""
    h = catalog_hand("3F-2UR1RR")
    table = sizes(h)
    assert [s.total for s in table] == [comb(8, k) for k in range(9)]
    assert _controlling(table) == [0, 0, 0, 0, 0, 54, 28, 8, 1]
    s = minimal(h)
    assert (s.size, s.controlling) == (5, 54)
    classes = s.controlling_classes()
    assert sum(c.count for c in classes) == 54
    schemes = [x for c in classes for x in c.schemes()]
    failing = {x for c in survey(h, 5).classes if not c.outcome.controls for x in c.schemes()}
    assert len(set(schemes)) == 54 and not set(schemes) & failing


def test_sizes_and_minimal_of_the_dclaw():
    """Object mobility 6 (= M): 81 of 84 at K = 6 (the 3 failing lock two whole fingers); a
    7-scheme would need all seven 6-subsets failing, so every larger scheme controls."""
    h = catalog_hand("3F-3RRR-dclaw")
    assert _controlling(sizes(h)) == [0] * 6 + [81, 36, 9, 1]
    s = minimal(h)
    assert (s.size, s.controlling) == (6, 81) and sum(c.count for c in s.controlling_classes()) == 81


def test_sizes_and_minimal_of_the_general_4f():
    """A 2-dimensional set: one axis cannot control it, any two do (test above), and so do
    all larger schemes."""
    h = catalog_hand("4F-4RRR")
    table = sizes(h)
    assert _controlling(table) == [0, 0] + [comb(12, k) for k in range(2, 13)]
    s = minimal(h)
    assert (s.size, s.controlling) == (2, 66)


def _summary(s):
    """A survey's counts and its failing classes (what escapes, how many schemes, which)."""
    failing = {str(t): sorted(x for c in cs for x in c.schemes()) for t, cs in s.failing().items()}
    return s.size, s.total, s.rigid, s.controlling, s.failing_total, failing


def _sizes_agree_with_each_survey(name, ks):
    """`sizes` shares the rules' memoised work between its surveys (`schemes._Rules`); each K
    surveyed alone, with a fresh memo, must give the same counts and the same classes."""
    h = catalog_hand(name)
    table = sizes(h)
    assert [s.size for s in table] == list(range(len(h.axes()) + 1))
    for k in ks:
        assert _summary(table[k]) == _summary(survey(h, k))


@pytest.mark.slow
def test_sizes_agree_with_each_size_surveyed_alone():
    _sizes_agree_with_each_survey("3F-3RRR-dclaw", range(10))
    _sizes_agree_with_each_survey("3F-2UR1RR", range(9))


@pytest.mark.slow
def test_sizes_agree_with_each_size_surveyed_alone_on_5f_21axes():
    """The 21-axis hand: failing classes from K = 0 to 12, sharing finger constraints."""
    _sizes_agree_with_each_survey("5F-21axes", (3, 7, 12))


def test_2f_2rr_is_never_controlled():
    """Even with all four axes locked the rotation about the contact line escapes, and fewer
    locks leave a larger set: no K controls, and --minimal says so."""
    h = catalog_hand("2F-2RR")
    assert _controlling(sizes(h)) == [0] * 5
    assert minimal(h) is None


def test_minimal_and_sizes_cli(monkeypatch, tmp_path):
    hand = str(HANDS_DIR / "3F-2UR1RR.hand")
    code, out, _ = _run_cli(["schemes", hand, "--minimal"], monkeypatch, tty=False)
    assert code == 0 and "the fewest actuators that control the object: K = 5" in out and "54 of the 56 schemes" in out
    code, out, _ = _run_cli(["schemes", hand, "--minimal", "--format", "json"], monkeypatch, tty=False)
    data = json.loads(out)["schemes"]["minimal"]
    assert (data["size"], data["controlling"]) == (5, 54) and sum(c["count"] for c in data["classes"]) == 54
    plot = tmp_path / "sizes.svg"
    code, out, _ = _run_cli(["schemes", hand, "--size", "all", "--plot", str(plot), "--format", "json"],
                            monkeypatch, tty=False)
    rows = json.loads(out)["schemes"]["sizes"]
    assert code == 0 and [r["controlling"] for r in rows] == [0, 0, 0, 0, 0, 54, 28, 8, 1]
    assert rows[5] == {"size": 5, "total": 56, "controlling": 54}
    assert plot.read_text().lstrip().startswith("<?xml") and "<svg" in plot.read_text()
    code, out, _ = _run_cli(["schemes", hand, "--size", "all"], monkeypatch, tty=False)
    assert code == 0 and "← the fewest" in out.splitlines()[7]
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "2F-2RR.hand"), "--minimal"], monkeypatch, tty=False)
    assert code == 0 and "no choice of actuated axes controls the object" in out


# -- messages (issue 13) -------------------------------------------------------------------


def test_summary_first_and_plurals(monkeypatch):
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "3F-2UR1RR.hand")], monkeypatch, tty=False)
    lines = out.splitlines()
    assert lines[0] == 'hand "3F-2UR1RR": 56 schemes of 5 actuated axes (K = M, the structural mobility, as step 5 prescribes)'
    assert lines[1] == "  summary: 54 control the object, 2 do not, in 2 classes by what escapes"
    assert "1 scheme leaves {R(C1, line(C1,C3))} uncontrolled" in out and "1 schemes" not in out
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "2F-2RR.hand")], monkeypatch, tty=False)
    assert out.splitlines()[0] == 'hand "2F-2RR": 1 scheme of 4 actuated axes (K = M, the structural mobility, as step 5 prescribes)'
    assert "in 1 class by what escapes" in out


def test_no_axis_actuated_says_so(monkeypatch):
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "2F-2RR.hand"), "--size", "0"], monkeypatch, tty=False)
    assert code == 0 and "1 scheme of 0 actuated axes" in out
    assert "e.g. actuating no axis" in out and "e.g. actuating \n" not in out + "\n" and "actuating ;" not in out


def test_limit_caps_the_classes_and_says_how_many_more(monkeypatch):
    code, out, _ = _run_cli(["schemes", str(HANDS_DIR / "5F-21axes.hand"), "--limit", "3"], monkeypatch, tty=False)
    listed = [x for x in out.splitlines() if "uncontrolled" in x]
    assert code == 0 and len(listed) == 3
    assert "… and 7 more classes (" in out and "`--limit 10` shows them all" in out
    rest = int(out.split("… and 7 more classes (")[1].split(" ")[0].replace(",", ""))
    assert rest + sum(int(x.split()[0]) for x in listed) == 594


PASSIVE = """hand "passive" {
    finger 1 { spherical A1  contact C1 soft-finger }
    finger 2 { revolute A2 along u2  revolute B2 along v2  contact C2 point-with-friction }
}
"""


def test_fewer_actuable_axes_than_m_is_said_plainly(monkeypatch, tmp_path):
    """Finger 1 is a spherical joint (3, passive) and a soft finger (2, rolling about the tangent
    axes), finger 2 two revolutes and a point (5): M = 5 + 5 − 6 = 4, with 2 actuable axes.
    K = M cannot be met: say why."""
    p = tmp_path / "passive.hand"
    p.write_text(PASSIVE)
    h = __import__("dexgroup").load(p)
    assert (mobility(h).M, len(h.axes())) == (4, 2)
    code, out, err = _run_cli(["schemes", str(p)], monkeypatch, tty=False)
    assert code == 0 and "--size must" not in out + err
    assert "K = M = 4, but only 2 axes can be actuated: the spherical joint A1 is passive" in out


def test_unknown_actuated_axis_is_an_error():
    r = subprocess.run([sys.executable, "-m", "dexgroup.cli", "analyze", str(HANDS_DIR / "2F-2RR.hand"),
                        "--actuate", "A1,Q9"], capture_output=True, text=True)
    assert r.returncode == 2 and "Q9" in r.stderr and "Traceback" not in r.stderr


def test_ctrl_c_during_size_all_and_minimal_keeps_what_is_done_and_exits_130(monkeypatch):
    from dexgroup.actuation import schemes

    real = schemes.survey

    def interrupted_at(k_stop):
        def survey_(hand, size, rules=None, progress=None, controlling_classes=False, memo=None, **kw):
            if size == k_stop:
                def stop(done, total):
                    raise KeyboardInterrupt

                progress = stop
            return real(hand, size, rules, progress, controlling_classes, memo, **kw)

        return survey_

    hand = str(HANDS_DIR / "3F-2UR1RR.hand")
    monkeypatch.setattr(schemes, "survey", interrupted_at(3))
    code, out, err = _run_cli(["schemes", hand, "--size", "all", "--format", "json"], monkeypatch, tty=False)
    rows = json.loads(out)["schemes"]["sizes"]
    assert code == 130 and "interrupted" in err and "Traceback" not in err
    assert [r["size"] for r in rows] == [0, 1, 2, 3] and [r["total"] for r in rows[:3]] == [1, 8, 28]
    monkeypatch.setattr(schemes, "survey", interrupted_at(5))
    code, out, err = _run_cli(["schemes", hand, "--minimal"], monkeypatch, tty=False)
    assert code == 130 and "INTERRUPTED" in out and "interrupted" in err


def test_the_sizes_plot_marks_M_and_the_fewest_K_on_a_log_scale(monkeypatch, tmp_path):
    """3F-3RRR-dclaw: 1 to 126 schemes a size, so the counts span decades and the axis is
    logarithmic; M and the fewest K that control are marked, each controlling count written
    over its bar, and the command says where it wrote the file."""
    plot = tmp_path / "sizes.svg"
    code, _, err = _run_cli(["schemes", str(HANDS_DIR / "3F-3RRR-dclaw.hand"), "--size", "all", "--plot", str(plot)],
                              monkeypatch, tty=False)
    assert code == 0 and err.strip() == f"wrote {plot}"
    texts = {t.text.strip() for t in ElementTree.parse(plot).getroot().iter("{http://www.w3.org/2000/svg}text")
             if t.text}
    assert "schemes (log scale)" in texts
    assert "M = 6, the structural mobility" in texts
    assert "fewest K = 6: 81 of its 84 schemes control" in texts
    assert {"81", "36", "9", "1"} <= texts  # the controlling counts of K = 6 … 9
    linear = tmp_path / "linear.svg"
    _run_cli(["schemes", str(HANDS_DIR / "3F-2UR1RR.hand"), "--size", "all", "--plot", str(linear)], monkeypatch,
             tty=False)
    assert "schemes" in {t.text.strip() for t in ElementTree.parse(linear).getroot().iter(
        "{http://www.w3.org/2000/svg}text") if t.text}  # 1 to 70 schemes a size: a linear axis
