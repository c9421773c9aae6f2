"""The staged graphs of kinematic constraints (engine/stages.py) and `dexgroup graph --stages`.

The expected structure of the paper's three hands comes from reasoning about each hand,
stage by stage (the comments say why), and the final edge's dimension is checked against
the numeric certificate, not copied from the paper's figures or equations.
"""

from __future__ import annotations

import json
from collections import Counter
import shutil
from xml.etree import ElementTree

import pytest

import dexgroup
from dexgroup.api import analyze
from dexgroup.cli import main
from dexgroup.derivation.engine import derive
from dexgroup.derivation.stages import stages
from dexgroup.present.stages import to_dot
from support import CATALOG, HANDS_DIR, catalog_hand


def _structure(stage):
    """Node numbers, and per edge (palm-side number, object-side number, name, subgroup)."""
    num = {n.id: n.number for n in stage.nodes}
    return sorted(num.values()), sorted((num[e.source], num[e.target], e.name, str(e.subgroup)) for e in stage.edges)


def _written(fingers, object_node):
    """The edges of a hand as written: each finger a path of links numbered from 2 on."""
    edges, n = [], 2
    for chain in fingers:
        previous = 1
        for name, subgroup in chain[:-1]:
            edges.append((previous, n, name, subgroup))
            previous, n = n, n + 1
        edges.append((previous, object_node, *chain[-1]))
    return sorted(edges)


def test_2F_2RR():
    hand = catalog_hand("2F-2RR")
    a, b, c = stages(hand, derive(hand))
    # (a) palm 1, two links per finger, object 6; revolute P along u is R(P, u), a point
    # contact with friction S(C)
    assert _structure(a) == (list(range(1, 7)), _written(
        [[("A1", "{R(A1, u1)}"), ("B1", "{R(B1, v1)}"), ("C1", "{S(C1)}")],
         [("A2", "{R(A2, u2)}"), ("B2", "{R(B2, v2)}"), ("C2", "{S(C2)}")]], 6))
    # (b) each finger: two rotations about parallels to y and S(C) contain three parallel
    # rotations, which generate the planar gliding G(y); S(C) stays
    assert _structure(b) == ([1, 6], [(1, 6, "S1", "{G(y)}·{S(C1)}"), (1, 6, "S2", "{G(y)}·{S(C2)}")])
    # (c) G(y) is common, and a displacement in both S(C1) and S(C2) fixes C1 and C2: the
    # rotation about the line through them
    assert _structure(c) == ([1, 6], [(1, 6, "P1", "{G(y)}·{R(C1, line(C1,C2))}")])
    assert c.edges[0].operands == ("S1", "S2") and c.edges[0].status == "proved"


def test_3F_2UR1RR():
    hand = catalog_hand("3F-2UR1RR")
    a, b, c, d = stages(hand, derive(hand))
    # (a) a universal joint is one edge, the product of its two rotations through A1
    assert _structure(a) == (list(range(1, 9)), _written(
        [[("A1", "{R(A1, z)}·{R(A1, u1)}"), ("B1", "{R(B1, v1)}"), ("C1", "{S(C1)}")],
         [("A2", "{R(A2, z)}·{R(A2, u2)}"), ("B2", "{R(B2, v2)}"), ("C2", "{S(C2)}")],
         [("A3", "{R(A3, u3)}"), ("B3", "{R(B3, v3)}"), ("C3", "{S(C3)}")]], 8))
    # (b) a UR finger has three rotations and S(C): six independent motions at generic
    # geometry, all of D; the RR thumb, like 2F-2RR's fingers, is G(x)·S(C3)
    assert _structure(b) == ([1, 8], [(1, 8, "S1", "{D}"), (1, 8, "S2", "{D}"), (1, 8, "S3", "{G(x)}·{S(C3)}")])
    # (c) D ∩ D = D; (d) D ∩ X = X, and G(x)·S(C3) written minimally with S2(C3)
    assert _structure(c) == ([1, 8], [(1, 8, "P1", "{D}"), (1, 8, "S3", "{G(x)}·{S(C3)}")])
    assert _structure(d) == ([1, 8], [(1, 8, "P2", "{G(x)}·{S2(C3)}")])
    assert d.edges[0].operands == ("P1", "S3")


def test_4F_4RRR():
    hand = catalog_hand("4F-4RRR")
    a, b, c, d = stages(hand, derive(hand))
    fingers = [[(f"{p}{i}", f"{{R({p}{i}, {u}{i})}}") for p, u in (("A", "u"), ("B", "v"), ("D", "w"))]
               + [(f"C{i}", f"{{S2(C{i})}}")] for i in range(1, 5)]
    assert _structure(a) == (list(range(1, 15)), _written(fingers, 14))
    # (b) three rotations about parallels to u1 (fingers 1, 3) or u2 (2, 4) generate G,
    # and G(u)·S2(C) is G(u)·S(C) where u is not tangent to the touching surfaces
    assert _structure(b) == ([1, 14], [(1, 14, f"S{i}", f"{{G(u{2 - i % 2})}}·{{S(C{i})}}") for i in range(1, 5)])
    # (c) one round of two disjoint reductions: fingers 1 and 3 share G(u1), 2 and 4 G(u2)
    assert _structure(c) == ([1, 14], [(1, 14, "P1", "{G(u1)}·{R(C1, line(C1,C3))}"),
                                        (1, 14, "P2", "{G(u2)}·{R(C2, line(C2,C4))}")])
    assert c.caption == "after parallel reduction P1 = S1 ∩ S3, P2 = S2 ∩ S4"
    # (d) no rule reduces P1 ∩ P2: the edge keeps the intersection, marked unresolved
    (e,) = d.edges
    assert e.kind == "unreduced" and e.status == "unresolved" and set(e.operands) == {"P1", "P2"}


@pytest.mark.parametrize("name", ["2F-2RR", "3F-2UR1RR", "4F-4RRR"])
def test_last_stage_is_the_certified_set(name):
    """The final edge is the analysis's result, whose dimension the certificate confirms."""
    hand = catalog_hand(name)
    a = analyze(hand)
    last = stages(hand, a.derivation)[-1]
    assert len(last.edges) == 1 and last.edges[0].subgroup == a.result
    assert a.certificate.finite_dim == a.dim


@pytest.mark.parametrize("name", CATALOG)
def test_stages_every_catalog_hand(name):
    """Serial reduction leaves one palm–object edge per finger; every later stage has one
    edge fewer per reduction it made, and the last has one edge."""
    hand = catalog_hand(name)
    staged = stages(hand, derive(hand))
    assert [len(s.edges) for s in staged[:2]] == [sum(len(f.joints) + 1 for f in hand.fingers), len(hand.fingers)]
    for before, after in zip(staged[1:], staged[2:]):
        made = [e for e in after.edges if e.operands and e.name not in {x.name for x in before.edges}]
        assert len(after.edges) == len(before.edges) - sum(len(e.operands) - 1 for e in made)
    assert len(staged[-1].edges) == 1


def _graph(capsys, *args) -> str:
    main(["graph", *args])
    return capsys.readouterr().out


def test_stages_text_and_json(capsys):
    path = str(HANDS_DIR / "2F-2RR.hand")
    out = _graph(capsys, path, "--stages").splitlines()
    assert out[0] == 'graph of kinematic constraints of "2F-2RR": palm = node 1, object = node 6'
    assert "(c) after parallel reduction P1 = S1 ∩ S2: 2 nodes, 1 edge" in out
    data = json.loads(_graph(capsys, path, "--stages", "--format", "json"))
    assert [s["stage"] for s in data["stages"]] == ["a", "b", "c"]
    assert [e["subgroup"] for e in data["stages"][2]["edges"]] == ["{G(y)}·{R(C1, line(C1,C2))}"]
    ascii = _graph(capsys, path, "--stages", "--ascii")
    assert "{G(y)}*{R(C1, line(C1,C2))}" in ascii and "∩" not in ascii


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed (.ci/run installs it)")
@pytest.mark.parametrize("name", ["2F-2RR", "4F-4RRR"])
def test_stages_svg(capsys, tmp_path, name):
    out = tmp_path / "g.svg"
    _graph(capsys, str(HANDS_DIR / f"{name}.hand"), "--stages", "-o", str(out))
    svg = ElementTree.parse(out).getroot()  # well-formed XML
    texts = " ".join(t.text or "" for t in svg.iter("{http://www.w3.org/2000/svg}text"))
    hand = catalog_hand(name)
    staged = stages(hand, derive(hand))
    for st in staged:
        assert f"({st.letter})" in texts
    assert "S1 = " in texts and all(f.contact.name in texts for f in hand.fingers)


def test_graph_output_files(capsys, tmp_path):
    path = str(HANDS_DIR / "2F-2RR.hand")
    _graph(capsys, path, "--stages", "-o", str(tmp_path / "g.json"))
    assert json.loads((tmp_path / "g.json").read_text())["stages"][1]["caption"] == "after serial reduction"
    _graph(capsys, path, "-o", str(tmp_path / "g.txt"), "--format", "dot")
    assert (tmp_path / "g.txt").read_text().startswith('graph "2F-2RR" {')


def test_graph_output_unknown_suffix(capsys, tmp_path):
    with pytest.raises(SystemExit) as e:
        main(["graph", str(HANDS_DIR / "2F-2RR.hand"), "--stages", "-o", str(tmp_path / "g.gif")])
    assert e.value.code == 2 and "from its suffix" in capsys.readouterr().err
    assert not (tmp_path / "g.gif").exists()


def test_stages_of_coupled_joints_are_outer_bounds():
    """A finger with coupled joints reduces to an outer bound of its set (the derivation is of
    the uncoupled chain), and so does every edge made from it; the other finger's stays exact."""
    from pathlib import Path

    from dexgroup.models.importer import Options, import_model

    hand = import_model(Path(__file__).parent / "models" / "mimic_2f.urdf", Options()).hand
    staged = stages(hand, derive(hand))
    relations = {e.name: e.relation for st in staged[1:] for e in st.edges}
    assert relations == {"Sa_tip": "⊆", "Sb_tip": "=", "P1": "⊆"}  # finger a's distal joint mimics its proximal one
    assert "Sa_tip ⊆ {G(y)}" in to_dot(hand, staged) and "Sb_tip = {G(y)}" in to_dot(hand, staged)


@pytest.mark.parametrize("name", CATALOG)
def test_the_recorded_graph_is_the_derivation(name):
    """The stages are views of one record, the derivation's graph: each reduction's steps are
    the derivation's steps of its label, consecutive (the final edge's last may be the
    presentation's "result"); a parallel reduction's first step cites the last steps of the
    edges it replaced, a serial one replaces its finger's joints and contact as written; every
    edge is replaced once, at a later stage than it was made; the final edge carries the
    derivation's result."""
    import networkx as nx

    hand = catalog_hand(name)
    d = derive(hand)
    g = d.graph
    by_number = {s.number: s for s in d.steps}
    for e in g.edges:
        if e.kind in ("joint", "contact"):
            assert e.stage == 0 and not e.steps
            continue
        assert list(e.steps) == list(range(e.steps[0], e.steps[-1] + 1))
        labels = [by_number[n].label for n in e.steps]
        assert labels[0] == e.name and set(labels[:-1]) <= {e.name} and labels[-1] in (e.name, "result")
        replaced = [g.edges[i] for i in e.replaced]
        assert all(r.stage < e.stage and g.ended[r.id] == e.stage for r in replaced)
        if e.kind == "serial":
            f = hand.finger(e.finger)
            assert [r.part for r in replaced] == [*f.joints, f.contact]
        else:
            assert set(by_number[e.steps[0]].premises) == {r.steps[-1] for r in replaced}
            assert tuple(r.name for r in replaced) == e.operands
    (last,) = g.alive()
    assert last.subgroup == d.result
    # λ is the cycle rank of the graph as written: eq. (2)'s count, and networkx's cycle basis
    assert g.loops == dexgroup.mobility(hand).loops == len(nx.cycle_basis(nx.Graph(g.to_networkx()))) + sum(
        k - 1 for k in Counter(frozenset(e) for e in g.to_networkx().edges()).values())
