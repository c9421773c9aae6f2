"""Step 3: the graph of kinematic constraints (engine/graph.py) and `dexgroup graph`."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from collections import Counter

import pytest

import dexgroup
from dexgroup.cli import main
from dexgroup.derivation.graph import OBJECT, PALM, constraint_graph
from support import CATALOG, HANDS_DIR, catalog_hand


@pytest.mark.parametrize("name", CATALOG)
def test_graph_counts_match_mobility(name):
    """Bodies are the L links of eq. (2), joint and contact edges its J joints, their dofs sum to F."""
    hand = catalog_hand(name)
    g, m = constraint_graph(hand), dexgroup.mobility(hand)
    assert g.number_of_nodes() == m.L
    assert g.number_of_edges() == m.J
    assert sum(d["dof"] for *_, d in g.edges(data=True)) == m.F
    # the paper's numbering: palm 1, links finger by finger, object last
    assert g.nodes[PALM]["number"] == 1 and g.nodes[OBJECT]["number"] == m.L
    assert sorted(n["number"] for _, n in g.nodes(data=True)) == list(range(1, m.L + 1))
    # one contact edge per finger, each ending at the object
    contacts = [(a, b) for a, b, d in g.edges(data=True) if d["kind"] == "contact"]
    assert len(contacts) == len(hand.fingers) and all(OBJECT in e for e in contacts)


def _chain(g, finger: str) -> list[str]:
    """The subgroups along one finger, from the palm to the object."""
    out, node, seen = [], PALM, set()
    while node != OBJECT:
        (a, b, k, d), = [
            e for e in g.edges(node, keys=True, data=True) if e[3]["finger"] == finger and e[:3] not in seen
        ]
        seen.add((a, b, k))
        seen.add((b, a, k))
        out.append(d["subgroup"])
        node = b if a == node else a
    return out


@pytest.mark.parametrize(
    "name, finger, chain",
    [
        # revolute P along u is R(P, u); a point contact with friction at C is S(C) (sec. III.A)
        pytest.param("2F-2RR", "2", ["R(A2, u2)", "R(B2, v2)", "S(C2)"], id="2F-2RR"),
        # a universal joint is the product of its two rotations about lines through A1
        pytest.param("3F-2UR1RR", "1", ["R(A1, z)·R(A1, u1)", "R(B1, v1)", "S(C1)"], id="3F-universal"),
        # a soft finger is S2(C) (sec. IV.B)
        pytest.param("4F-4RRR", "3", ["R(A3, u3)", "R(B3, v3)", "R(D3, w3)", "S2(C3)"], id="4F-soft"),
        pytest.param("2F-2P-gripper", "right", ["T(x)", "S(C2)"], id="prismatic"),
        pytest.param("2F-1CR1HR", "1", ["C(A1, z)", "R(B1, u1)", "S(C1)"], id="cylindrical"),
        pytest.param("2F-1CR1HR", "2", ["H(A2, z, 0.004)", "R(B2, u2)", "S(C2)"], id="helical"),
        pytest.param("3F-2RRR1RR-soft", "thumb", ["R(A3, u3)", "R(B3, v3)", "S2(C3)"], id="named-finger"),
    ],
)
def test_edge_subgroups(name, finger, chain):
    assert _chain(constraint_graph(catalog_hand(name)), finger) == chain


@pytest.mark.parametrize(
    "finger, chain",
    [
        pytest.param("finger 1 { spherical S1  contact C1 pc normal n }", ["S(S1)", "P(n)·S(C1)"],
                     id="spherical-frictionless"),
        pytest.param("finger 1 { revolute A1 along u  contact C1 line-without-friction normal n along w }",
                     ["R(A1, u)", "R(C1, w)·G(n)"], id="line-contact"),
        pytest.param("finger 1 { prismatic along u  contact C1 planar-with-friction }", ["T(u)", "I"], id="rigid"),
    ],
)
def test_edge_subgroups_inline(finger, chain):
    assert _chain(constraint_graph(dexgroup.parse_text(f'hand "g" {{ {finger} }}')), "1") == chain


def _run(capsys, *args) -> str:
    main(["graph", *args])
    return capsys.readouterr().out


QUOTED = r'"(?:[^"\\]|\\.)*"'
NODE = re.compile(rf"^  ({QUOTED}) \[label=({QUOTED})(?:, shape=\w+)?\];$")
EDGE = re.compile(rf"^  ({QUOTED}) -- ({QUOTED}) \[label=({QUOTED})(, style=dashed)?\];$")


@pytest.mark.parametrize("name", CATALOG)
def test_dot(capsys, name):
    hand = catalog_hand(name)
    g = constraint_graph(hand)
    lines = _run(capsys, str(HANDS_DIR / name), "--format", "dot").splitlines()
    assert lines[0] == f'graph "{hand.name}" {{' and lines[-1] == "}"
    body = [line for line in lines[1:-1] if not re.match(r"^  (graph|node|edge) \[.*\];$", line)]
    nodes = [NODE.match(line) for line in body if NODE.match(line)]
    edges = [EDGE.match(line) for line in body if EDGE.match(line)]
    assert len(nodes) + len(edges) == len(body), "every statement is a node or an edge"
    assert {json.loads(m[1]) for m in nodes} == set(g.nodes)
    # every edge of the multigraph, once, with its subgroup; contacts dashed
    drawn = Counter((frozenset({json.loads(m[1]), json.loads(m[2])}), json.loads(m[3]), bool(m[4])) for m in edges)
    want = Counter((frozenset({a, b}), d["subgroup"], d["kind"] == "contact") for a, b, d in g.edges(data=True))
    assert drawn == want


@pytest.mark.parametrize("name", ["2F-2RR", "3F-2UR1RR"])
def test_graph_json(capsys, name):
    hand = catalog_hand(name)
    data = json.loads(_run(capsys, str(HANDS_DIR / f"{name}.hand"), "--format", "json"))
    m = dexgroup.mobility(hand)
    assert data["hand"] == hand.name
    assert [n["number"] for n in data["nodes"]] == list(range(1, m.L + 1))
    ids = {n["id"] for n in data["nodes"]}
    assert len(data["edges"]) == m.J and all({e["source"], e["target"]} <= ids for e in data["edges"])
    assert {e["subgroup"] for e in data["edges"] if e["kind"] == "contact"} == {f"S({f.contact.name})" for f in hand.fingers}


def test_graph_text(capsys):
    out = _run(capsys, str(HANDS_DIR / "2F-2RR.hand"), "--format", "text").splitlines()
    # a header naming the palm and object nodes, then one line per edge: 4 joints and 2 contacts
    assert out[0] == 'graph of kinematic constraints of "2F-2RR": palm = node 1, object = node 6; 6 nodes, 6 edges'
    assert len(out) == 7 and re.match(r"\s*1 – 2\s+R\(A1, u1\)$", out[1])


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed (.ci/run installs it)")
@pytest.mark.parametrize("name", ["2F-2RR.hand", "3F-2UR1RR.hand", "4F-4RRR.hand", "3F-2RRR1RR-soft.hand"])
def test_dot_layout(capsys, name):
    """Laid out by dot: the palm at the top, the object at the bottom, the fingers left to
    right in file order (each finger's first link)."""
    source = _run(capsys, str(HANDS_DIR / name), "--format", "dot")
    plain = subprocess.run(["dot", "-Tplain"], input=source, capture_output=True, text=True, check=True).stdout
    at = {json.loads(f[1]) if f[1].startswith('"') else f[1]: (float(f[2]), float(f[3]))
          for f in (line.split() for line in plain.splitlines()) if f[0] == "node"}
    ys = [y for _, y in at.values()]
    assert at[PALM][1] == max(ys) and at[OBJECT][1] == min(ys)  # plain's y grows upwards
    assert sum(y == max(ys) for y in ys) == 1 and sum(y == min(ys) for y in ys) == 1
    firsts = [at[f"{f.name}.1"][0] for f in catalog_hand(name).fingers]
    assert firsts == sorted(firsts) and len(set(firsts)) == len(firsts)
