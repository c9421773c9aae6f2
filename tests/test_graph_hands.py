"""Hands beyond serial fingers from the palm: named bodies, a joint several fingers share, closed
loops inside a finger. What the language reads, the graph it makes, and its errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import dexgroup
from dexgroup.algebra.terms import Dir
from dexgroup.certificate.certify import certify, closed_chain
from dexgroup.certificate.witness import make_witness
from dexgroup.hand.bodies import bodies, links
from dexgroup.hand.mobility import mobility
from test_new_user import run

GRAPHS = Path(__file__).parent / "models" / "graphs"


def hand(name: str) -> dexgroup.Hand:
    return dexgroup.load(GRAPHS / f"{name}.hand")


def test_a_shared_spread_joint_is_one_edge_that_both_fingers_start_from():
    h = hand("spread")
    assert [b.name for b in h.bodies] == ["base"] and [f.base for f in h.fingers] == ["base", "base"]
    (s,) = h.joints
    assert (s.point, s.source, s.target) == ("S", "palm", "base")
    ends = [(x.source, x.target) for x in links(h)]
    assert ends == [("base", "1.1"), ("1.1", "1.2"), ("1.2", "object"), ("base", "2.1"), ("2.1", "2.2"),
                    ("2.2", "object"), ("palm", "base")]
    assert [a.name for a in h.axes()] == ["A1:u1", "B1:v1", "A2:u2", "B2:v2", "S:z"]  # the shared joint: one axis
    m = mobility(h)  # palm, base, four links, object; seven joints and contacts; one loop
    assert (m.L, m.J, m.F, m.loops) == (7, 7, 11, 1)


@pytest.mark.parametrize("name, loops, F", [("four-bar", 2, 12), ("five-bar", 2, 13)])
def test_a_loop_inside_a_finger_adds_to_the_graph_s_cycle_rank(name, loops, F):
    h = hand(name)
    m = mobility(h)
    assert m.loops == loops == m.J - m.L + 1 and m.F == F
    assert "coupler" in bodies(h) and h.fingers[0].joints[-1].target == "coupler"
    # the coupler is joined by the finger's B, the loop's last joint, and the contact
    assert sum("coupler" in (x.source, x.target) for x in links(h)) == 3


def test_check_prints_the_bodies_and_the_hand_s_own_joints(capsys):
    code, out, _ = run(capsys, "check", GRAPHS / "four-bar.hand")
    lines = out.splitlines()
    assert code == 0 and lines[1] == "  bodies: coupler rocker"
    assert "  finger 1: 2 joints (2 dof), contact C1 point-with-friction: R(A, u) · R(B, u) (to coupler) · S(C1)" in lines
    assert lines[-3:-1] == ["  joint D from palm to rocker: R(D, u) (1 dof)", "  joint E from rocker to coupler: R(E, u) (1 dof)"]
    assert lines[-1] == "  structural mobility, eq. (2): L = 7, J = 8, F = 12, λ = 2, M = 0"


@pytest.mark.parametrize("fmt", ["dot", "text", "json"])
def test_graph_prints_a_body_that_fingers_start_from_before_the_joint_that_leads_to_it(capsys, fmt):
    # the fingers' links come first in file order, the hand's joint palm -> base last: base is a
    # node with its number all the same (it was a node without one, and `graph` a traceback)
    code, out, _ = run(capsys, "graph", GRAPHS / "spread.hand", "--format", fmt)
    assert code == 0
    if fmt == "dot":
        assert '"base" [label="2"];' in out and '"palm" -- "base" [label="R(S, z)"];' in out
    elif fmt == "text":
        assert "  1 – 2   R(S, z)" in out and "  2 – 3   R(A1, u1)" in out
    else:
        import json

        assert {"id": "base", "number": 2, "kind": "link"} in json.loads(out)["nodes"]


def test_a_serial_hand_has_no_bodies_and_its_graph_is_as_before():
    h = dexgroup.load("2F-2RR")
    assert h.serial and h.bodies == () and h.joints == ()
    assert bodies(h) == ["palm", "1.1", "1.2", "2.1", "2.2", "object"]


def _error(text: str) -> dexgroup.DexgroupError:
    with pytest.raises(dexgroup.DexgroupError) as info:
        dexgroup.loads(text, "t.hand")
    return info.value


FOUR_BAR = (GRAPHS / "four-bar.hand").read_text(encoding="utf-8")


def test_a_joint_naming_an_unknown_body_is_located_with_a_caret_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.hand"
    bad.write_text(FOUR_BAR.replace("from rocker to coupler", "from rokcer to coupler"), encoding="utf-8")
    code, out, err = run(capsys, "check", bad)
    assert code == 2 and out == ""
    line = next(i for i, x in enumerate(bad.read_text().splitlines(), 1) if "rokcer" in x)
    column = bad.read_text().splitlines()[line - 1].index("rokcer") + 1
    assert err.startswith(f"{bad}:{line}:{column}: error[unknown-body]: joint E comes from 'rokcer', which is no body"
                          " of the hand; did you mean 'rocker'?")
    shown = err.splitlines()
    assert shown[1].endswith("revolute E along u from rokcer to coupler")
    assert shown[2].index("^") == shown[1].index("rokcer") and shown[2].count("^") == len("rokcer")
    assert "Traceback" not in err


@pytest.mark.parametrize("old, new, label, at", [
    ("revolute B along u to coupler", "revolute B along u to copuler", "unknown-body", "copuler"),
    ("finger 2 {", "finger 2 from base {", "unknown-body", "base"),
    ("body coupler rocker", "body coupler rocker coupler", "duplicate-body", "coupler"),
    ("body coupler rocker", "body coupler rocker palm", "reserved-body", "palm"),
    ("body coupler rocker", "body coupler rocker spare", "dead-end-body", "spare"),
    ("from rocker to coupler", "from rocker to object", "object-body", "object"),
    ("from rocker to coupler", "from rocker to rocker", "self-joint", "rocker"),
])
def test_errors_in_a_hand_s_bodies_are_located(old, new, label, at):
    text = FOUR_BAR.replace(old, new, 1)
    err = _error(text)
    assert err.label == label
    line = text.splitlines()[err.span.line - 1]
    assert line[err.span.column - 1 : err.span.end_column - 1] == at


def test_a_body_the_palm_does_not_reach_is_refused():
    text = FOUR_BAR.replace("body coupler rocker", "body coupler rocker p q").replace(
        "    revolute E along u", "    revolute P1 along u from p to q\n    revolute P2 along u from q to p\n"
                                 "    revolute E along u")
    err = _error(text)
    assert err.label == "floating-body" and "p" in err.message


def test_the_schemes_survey_reads_a_graph_hand(capsys):
    code, out, _ = run(capsys, "schemes", GRAPHS / "spread.hand")  # tests/test_schemes_graph.py: the rest
    assert code == 0 and "1 scheme leaves {R(C1, line(C1,C2))} uncontrolled (dim 1, proved)" in out


# -- the derivation and the certificate over the graph ------------------------------------------


def _rotation(p: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The twist (ω, v) of a rotation about the axis through p along u."""
    return np.concatenate([u, np.cross(p, u)])


def first_order_dim(h: dexgroup.Hand, seed: int) -> int:
    """The object's twists at the grasp, computed here from the model alone: every body but the
    palm has an unknown twist, every joint and contact an unknown rate per generator, and each
    edge from body a to body b says V_b − V_a = Σ ξ θ̇. The hands here have revolute joints and
    point contacts with friction (three rotations about the contact point) only; a coupling ties
    its axes' rates."""
    w = make_witness(h, seed)
    edges = []  # (a, b, generators as columns, the axis of a joint's)
    for f in h.fingers:
        a = f.base
        for k, j in enumerate(f.joints, 1):
            assert j.kind == "revolute"
            b = j.target or f"{f.name}.{k}"
            edges.append((a, b, [_rotation(w.point(j.point), w.direction(Dir(j.directions[0].name)))], j))
            a = b
        assert f.contact.type == "point-with-friction"
        edges.append((a, "object", [_rotation(w.point(f.contact.name), e) for e in np.eye(3)], None))
    for j in h.joints:
        edges.append((j.source, j.target, [_rotation(w.point(j.point), w.direction(Dir(j.directions[0].name)))], j))
    bodies = sorted({b for _, b, _, _ in edges} | {a for a, _, _, _ in edges} - {"palm"})
    where = {b: 6 * i for i, b in enumerate(bodies)}
    rates = sum(len(g) for _, _, g, _ in edges)
    A = np.zeros((6 * len(edges) + len(h.couplings), 6 * len(bodies) + rates))
    col, rate = 6 * len(bodies), {}
    for r, (a, b, gens, j) in enumerate(edges):
        rows = slice(6 * r, 6 * r + 6)
        A[rows, where[b] : where[b] + 6] += np.eye(6)
        if a != "palm":
            A[rows, where[a] : where[a] + 6] -= np.eye(6)
        if j is not None:
            rate[j.axes()[0].name] = col
        for g in gens:
            A[rows, col] = -g
            col += 1
    for r, c in enumerate(h.couplings, 6 * len(edges)):  # θ̇ of the follower = Σ ratio · θ̇ of a leader
        A[r, rate[c.axis.text]] = 1.0
        for ratio, ref in c.terms:
            A[r, rate[ref.text]] -= ratio
    _, s, Vt = np.linalg.svd(A)
    N = Vt[int(np.sum(s > 1e-9 * s[0])) :].T  # the solutions
    return int(np.linalg.matrix_rank(N[where["object"] : where["object"] + 6], tol=1e-9))


SLOW = pytest.mark.slow  # a closed loop's certificate: 0.7-1.4 s


@pytest.mark.parametrize("name, dim", [("spread", 5), pytest.param("four-bar", 3, marks=SLOW),
                                       pytest.param("five-bar", 4, marks=SLOW)])
def test_the_certificate_follows_the_graph_s_loops(name, dim):
    h = hand(name)
    cert = certify(h)
    assert not cert.unstable
    for report in cert.seeds:
        assert report.tangent_dim == report.finite_dim == first_order_dim(h, report.seed) == dim


def test_a_shared_spread_joint_moves_the_object_less_than_one_joint_for_each_finger():
    text = (GRAPHS / "spread.hand").read_text(encoding="utf-8")
    own = text.replace("    body base\n    revolute S along z from palm to base\n", "").replace(" from base", "")
    own = own.replace("revolute A1 along u1", "revolute S1 along z\n        revolute A1 along u1")
    own = own.replace("revolute A2 along u2", "revolute S2 along z\n        revolute A2 along u2")
    separate = dexgroup.loads(own, "own.hand")
    assert separate.serial and first_order_dim(separate, 0) == certify(separate).finite_dim == 6
    assert certify(hand("spread")).finite_dim == 5


@pytest.mark.parametrize("name", ["spread", pytest.param("four-bar", marks=SLOW), pytest.param("five-bar", marks=SLOW)])
def test_the_derivation_reduces_the_graph_and_its_certificate_agrees(name):
    a = dexgroup.analyze(hand(name))
    assert a.agrees and a.ok
    d = a.derivation
    edges = d.graph.alive()
    assert len(edges) == 1 and (edges[0].source, edges[0].target) == ("palm", "object")
    assert d.graph.loops == mobility(a.hand).loops


def test_a_loop_s_serial_and_parallel_reductions_come_in_the_graph_s_order():
    d = dexgroup.analyze(hand("five-bar"), certificate=False).derivation
    made = [(e.kind, e.name, e.source, e.target) for e in d.graph.edges if e.kind not in ("joint", "contact")]
    assert made == [("serial", "S(A, B)", "palm", "coupler"), ("serial", "S2", "palm", "object"),
                    ("serial", "S(D, E, F)", "palm", "coupler"), ("parallel", "P1", "palm", "coupler"),
                    ("serial", "S(P1, C1)", "palm", "object"), ("unreduced", "P", "palm", "object")]
    # three parallel rotations generate the planar gliding G(u), which holds the finger's R(A, u)·R(B, u)
    assert [s.rule for s in d.steps if s.label == "P1"] == ["law-within"]
    assert str(d.result) == "{G(u)}·{S(C1)} ∩ {R(A2, u2)}·{R(B2, v2)}·{S(C2)}"


@SLOW
def test_a_graph_that_is_not_series_parallel_is_left_unreduced_inside_an_outer_bound(capsys):
    h = hand("bridge")
    a = dexgroup.analyze(h)
    d = a.derivation
    assert d.relation == "⊆" and d.status == "unresolved"
    (last,) = [s for s in d.steps if s.rule == "unreduced"]
    assert "not series-parallel: bodies a, b" in last.note
    # palm–a–object, palm–a–b–object, palm–b–object, palm–b–a–object: four paths, each carrying the object
    assert len(d.result.parts) == 4
    dim = first_order_dim(h, 0)
    assert dim == 2 and a.certificate.finite_dim == dim < a.dim and a.agrees
    code, _, err = run(capsys, "verify", GRAPHS / "bridge.hand", "--claim", "{D}")
    assert code == 2 and "error[not-series-parallel]" in err


@pytest.mark.parametrize("name, axis, dim", [("spread", "S:z", 4), ("four-bar", "A:u", 2)])
def test_a_graph_hand_drawn_away_from_the_grasp_keeps_its_contacts_on_the_object(name, axis, dim):
    from dexgroup.render.pose import Pose, object_twists

    h = hand(name)
    w = make_witness(h, 0)
    cc = closed_chain(h, w)
    Theta = cc.sample(np.random.default_rng(1), 0.2)
    assert Theta is not None and np.linalg.norm(Theta) > 0.05
    pose, g = Pose(h, w, Theta), cc.displacement(Theta)
    for f in h.fingers:  # each finger carried from its own base reaches the point the object carries
        c = w.point(f.contact.name)
        assert np.allclose(pose.point(f.contact.name), g[:3, :3] @ c + g[:3, 3], atol=1e-9)
    # holding one axis still: the spread joint stills one twist of five, the crank the four-bar's loop
    assert object_twists(h, w, Theta, frozenset({axis})).shape[1] == dim


@SLOW
def test_the_drawing_shows_a_loop_s_joints_and_links():
    pytest.importorskip("matplotlib")
    from dexgroup.render.drawing import drawing

    d = drawing(hand("four-bar"))
    joints = {e.name for e in d.elements if e.kind == "joint"}
    assert {"A:u", "B:u", "D:u", "E:u", "A2:u2", "B2:v2"} <= joints
    (e,) = [e for e in d.elements if e.kind == "link" and e.name == "joint E"]
    b = next(x for x in d.elements if x.kind == "joint" and x.name == "B:u")
    assert np.allclose(e.point(-1), (b.point(0) + b.point(1)) / 2)  # E's link ends at the coupler, where B is


@SLOW
@pytest.mark.parametrize("name, coupling, dim", [("spread", "couple A2:u2 = 1.0 * A1:u1", 4),
                                                 ("four-bar", "couple E = -1.0 * A", 2)])
def test_a_coupled_graph_hand_is_an_outer_bound_its_certificate_counts(name, coupling, dim):
    text = (GRAPHS / f"{name}.hand").read_text(encoding="utf-8").rstrip().removesuffix("}") + f"    {coupling}\n}}\n"
    h = dexgroup.loads(text, f"{name}-coupled.hand")
    a = dexgroup.analyze(h)
    assert a.derivation.relation == "⊆" and a.agrees
    assert a.certificate.finite_dim == first_order_dim(h, 0) == dim < a.dim
