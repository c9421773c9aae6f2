"""Step 5 at scale for every hand `analyze` reads: graph hands (a shared spread joint, four- and
five-bar loops, a bridge) and couplings across fingers. The survey and `--minimal` are checked,
scheme by scheme, against an independent first-order computation written here (each body's
twist, each link's twists, the loops closed as linear equations) and against `analyze --actuate`."""

from __future__ import annotations

import json
from functools import cache
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

import dexgroup
from dexgroup.actuation.schemes import actuable_axes, certify_failing, minimal, survey
from dexgroup.algebra.terms import Dir
from dexgroup.api import analyze
from dexgroup.certificate.witness import make_witness
from dexgroup.cli.main import main
from dexgroup.hand.units import units
from dexgroup.threads import single_threaded

GRAPHS = Path(__file__).parent / "models" / "graphs"

FINGER = """    finger %s {
        revolute A%s along u%s
        revolute B%s along v%s
        contact C%s point-with-friction
    }
"""
THIRD = FINGER % (("3",) * 6)
SPREAD3 = (GRAPHS / "spread3.hand").read_text()  # spread.hand and a third finger on the palm
FOUR_BAR3 = (GRAPHS / "four-bar.hand").read_text().rstrip().rstrip("}") + THIRD + "}\n"
FIVE_BAR3 = (GRAPHS / "five-bar.hand").read_text().rstrip().rstrip("}") + THIRD + "}\n"
# Three serial fingers, finger 2's first joint driven with finger 1's (one motor, two fingers).
COUPLED3 = 'hand "coupled3" {\n' + "".join(FINGER % ((n,) * 6) for n in "123") + "    couple A2:u2 = 1.0 * A1:u1\n}\n"
SPREAD_MIMIC = (GRAPHS / "spread-mimic.hand").read_text()  # its palm finger follows the spread joint
HANDS = {"spread3": SPREAD3, "four-bar3": FOUR_BAR3, "five-bar3": FIVE_BAR3, "coupled3": COUPLED3,
         "spread-mimic": SPREAD_MIMIC}


def _hand(name: str) -> dexgroup.Hand:
    return dexgroup.parse_text(HANDS[name], f"{name}.hand")


# -- the independent computation ------------------------------------------------------------------


def _twists(part, w) -> tuple[list[str | None], np.ndarray]:
    """A revolute joint's twist (ω, p × ω) and its axis name, or a point contact's three rotations
    about its point; the only parts these hands have."""
    if hasattr(part, "type"):  # a contact
        assert part.type == "point-with-friction"
        p = w.point(part.name)
        return [None] * 3, np.array([np.r_[e, np.cross(p, e)] for e in np.eye(3)])
    assert part.kind == "revolute"
    u, p = w.direction(Dir(part.directions[0].name)), w.point(part.point)
    return [part.axes()[0].name], np.array([np.r_[u, np.cross(p, u)]])


@single_threaded()  # many small SVDs: a threaded BLAS spends more time waking its threads
def numeric_dim(hand: dexgroup.Hand, locked: frozenset[str], seed: int = 0, held=()) -> int:
    """The dimension of the object's twists at the grasp: unknowns are each body's twist (the palm
    still) and each link's rates; a link from body a to body b makes V_b − V_a = T θ; a locked
    axis has θ = 0, a coupling θ_f = Σ r θ_l, a combined actuator held ((c, axis), …) Σ c θ = 0."""
    A, axis_col, o = _system(hand, seed)
    rows = [A]
    for terms in [[(1.0, name)] for name in locked] + list(held):
        r = np.zeros((1, A.shape[1]))
        for c, name in terms:
            r[0, axis_col[name]] += c
        rows.append(r)
    _, s, vt = np.linalg.svd(np.vstack(rows))
    null = vt[int((s > 1e-9 * s[0]).sum()) :].T
    return int(np.linalg.matrix_rank(null[o : o + 6], tol=1e-8)) if null.size else 0


@cache
def _system(hand: dexgroup.Hand, seed: int) -> tuple[np.ndarray, dict[str, int], int]:
    """The loops' and couplings' equations, the column of each axis's rate, the object's first column."""
    w = make_witness(hand, seed)
    edges = []  # (source, target, axis names, twists)
    for f in hand.fingers:
        at = f.base
        for k, j in enumerate(f.joints):
            to = j.target or f"{f.name}.{k}"
            edges.append((at, to, *_twists(j, w)))
            at = to
        edges.append((at, "object", *_twists(f.contact, w)))
    edges += [(j.source, j.target, *_twists(j, w)) for j in hand.joints]
    bodies = sorted({b for e in edges for b in e[:2]} - {"palm"})
    col = {b: 6 * i for i, b in enumerate(bodies)}
    n = 6 * len(bodies) + sum(len(e[2]) for e in edges)
    rows, axis_col, k = [], {}, 6 * len(bodies)
    for a, b, names, T in edges:
        block = np.zeros((6, n))
        block[:, col[b] : col[b] + 6] += np.eye(6)
        if a != "palm":
            block[:, col[a] : col[a] + 6] -= np.eye(6)
        block[:, k : k + len(names)] = -T.T
        rows.append(block)
        for i, name in enumerate(names):
            if name is not None:
                axis_col[name] = k + i
        k += len(names)
    for c in hand.couplings:
        r = np.zeros((1, n))
        r[0, axis_col[c.axis.text]] = 1
        for ratio, ref in c.terms:
            r[0, axis_col[ref.text]] -= ratio
        rows.append(r)
    return np.vstack(rows), axis_col, col["object"]


# -- the survey against it ------------------------------------------------------------------------


def _outcomes(hand, k: int) -> dict[frozenset[str], object]:
    s = survey(hand, k, controlling_classes=True)
    assert s.complete
    out = {}
    for c in s.controlling_classes() + s.classes:
        for x in c.schemes():
            out[frozenset(x)] = c.outcome
    assert len(out) == s.total
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", list(HANDS))
def test_every_scheme_agrees_with_an_independent_computation(name):
    """Every scheme of every size: a controlling one is rigid numerically, a failing one's
    dimension is the numeric one where the rules proved it, at least it where it is a bound.
    The fewest actuators are the least K with a numerically rigid scheme, and `--minimal`
    lists exactly those schemes."""
    hand = _hand(name)
    axes = actuable_axes(hand)
    rigid_by_size: dict[int, set[frozenset[str]]] = {}
    for k in range(len(axes) + 1):
        for scheme, o in _outcomes(hand, k).items():
            dim = numeric_dim(hand, scheme)
            if o.controls:
                assert dim == 0, (scheme, o)
                rigid_by_size.setdefault(k, set()).add(scheme)
            elif o.status == "proved":
                assert o.dim == dim, (scheme, o, dim)
            else:
                assert o.status in ("unresolved", "bound") and o.dim >= dim, (scheme, o, dim)
    fewest = minimal(hand)
    assert fewest is not None and fewest.size == min(rigid_by_size)
    listed = {frozenset(x) for c in fewest.controlling_classes() for x in c.schemes()}
    assert listed == rigid_by_size[fewest.size]
    assert {frozenset(x) for x in combinations(axes, fewest.size) if numeric_dim(hand, frozenset(x)) == 0} == listed


@pytest.mark.slow
@pytest.mark.parametrize("name", list(HANDS))
def test_schemes_agree_with_analyze_actuate(name):
    """At K = M and at the fewest K, the first schemes of each class: `analyze --actuate` derives
    the same set, of the same dimension, and its certificate finds the numeric dimension."""
    hand = _hand(name)
    m = dexgroup.api.mobility(hand).M
    fewest = minimal(hand)
    assert fewest is not None
    for k in {m, fewest.size}:
        s = survey(hand, k, controlling_classes=True)
        for c in (s.controlling_classes() + s.classes)[:6]:
            scheme = c.example()
            a = analyze(hand, actuate=list(scheme))
            assert a.certificate is not None and a.certificate.finite_dim == numeric_dim(hand, frozenset(scheme))
            if c.outcome.controls:
                assert a.certificate.finite_dim == 0
            if c.outcome.status in ("proved", "bound"):
                assert (str(a.result), a.dim) == (str(c.outcome.term), c.outcome.dim), scheme


def test_units_are_the_pieces_between_the_palm_and_the_object():
    """Fingers on a spread joint are one unit with it; a four-bar's loop is one with its finger;
    a coupling across fingers makes one unit of them; serial fingers stay one each."""
    assert [(u.name, u.axes) for u in units(_hand("spread3"))] == [
        ("1+2", ("A1:u1", "B1:v1", "A2:u2", "B2:v2", "S:z")), ("3", ("A3:u3", "B3:v3"))]
    assert [u.name for u in units(_hand("spread-mimic"))] == ["1+2+3"]
    assert "A3:u3" not in actuable_axes(_hand("spread-mimic"))  # it follows S
    four = units(_hand("four-bar3"))
    assert [(u.name, u.finger is None) for u in four] == [("1", True), ("2", False), ("3", False)]
    assert [u.name for u in units(_hand("coupled3"))] == ["1+2", "3"]
    assert [u.finger is not None for u in units(dexgroup.load("5F-21axes"))] == [True] * 5


@pytest.mark.slow
def test_a_cross_finger_coupling_is_held_where_it_holds():
    """With A2 following A1, one motor moves two fingers: a scheme of one axis leaves one
    motion, not the two it leaves without the coupling (the survey's bound, then the local
    analysis, finds the numeric dimension), and every scheme of two controls the object."""
    hand = _hand("coupled3")
    free = dexgroup.parse_text(COUPLED3.replace("    couple A2:u2 = 1.0 * A1:u1\n", ""), "free.hand")
    s = survey(hand, 1)
    assert {c.example() for c in s.classes} == {(a,) for a in ("A1:u1", "B1:v1", "B2:v2", "A3:u3", "B3:v3")}
    certify_failing(s)
    for c in s.classes:
        locked = frozenset(c.example())
        assert c.outcome.dim == numeric_dim(hand, locked) == 1 < numeric_dim(free, locked) == 2
    two = survey(hand, 2)
    assert two.controlling == two.total == 10
    assert all(numeric_dim(hand, frozenset(x)) == 0 for x in combinations(actuable_axes(hand), 2))


@pytest.mark.slow
def test_schemes_cli_reads_graph_hands_and_couplings_across_fingers(tmp_path, capsys):
    """The CLI no longer refuses them (`not-serial`, `cross-finger-coupling`): the survey, the
    fewest actuators and the JSON name each unit."""
    for name in ("spread-mimic", "four-bar3"):
        path = tmp_path / f"{name}.hand"
        path.write_text(HANDS[name])
        assert main(["schemes", str(path), "--minimal", "--format", "json"]) is None
        data = json.loads(capsys.readouterr().out)
        fewest = data["schemes"]["minimal"]
        assert fewest["size"] >= 1 and fewest["controlling"] >= 1
    assert main(["schemes", str(GRAPHS / "spread.hand")]) is None
    assert "R(C1, line(C1,C2))" in capsys.readouterr().out  # two point contacts: the line through them
    assert main(["schemes", str(GRAPHS / "bridge.hand")]) is None  # its derivation only bounds the object's
    assert "the object's mobility is 2, not M = 0" in capsys.readouterr().out  # the certificate's, not 4


@pytest.mark.slow
def test_a_bridge_is_bounded_and_certified():
    """Not series-parallel: the survey keeps the outer bound unreduced (its tangent dimension
    an upper bound), and `--certify` gives the certificate's dimension, the numeric one."""
    hand = dexgroup.parse_text((GRAPHS / "bridge.hand").read_text(), "bridge.hand")
    s = survey(hand, 0)
    (c,) = s.classes
    assert c.outcome.status == "unresolved" and c.outcome.dim >= numeric_dim(hand, frozenset())
    certify_failing(s)
    assert s.classes[0].outcome.dim == numeric_dim(hand, frozenset()) == 2


TENDON = 'hand "tendon3" {\n' + "".join(FINGER % ((n,) * 6) for n in "123") + \
    "    actuate t: (1 * A1:u1 + 1 * A2:u2) B1:v1 B2:v2 A3:u3 B3:v3\n}\n"


@pytest.mark.slow
def test_a_combined_actuator_across_fingers_is_one_actuator():
    """A tendon over finger 1's and finger 2's first joints, one actuator of `actuate t:`: it ties
    the two fingers into one unit, as a coupling would. Every choice of t's actuators, held,
    leaves what the numeric computation (the tendon held: θ_A1 + θ_A2 = 0) leaves, and
    `--minimal --among t` lists exactly the numerically rigid choices of the fewest."""
    hand = dexgroup.parse_text(TENDON, "tendon3.hand")
    (t,) = hand.actuations
    assert [u.name for u in units(hand)] == ["1+2", "3"]
    (tendon,) = t.combined
    pull = [(c, ref.text) for c, ref in tendon.terms]
    rigid: dict[int, set[frozenset[str]]] = {}
    for k in range(6):
        s = survey(hand, k, among=t, controlling_classes=True)
        certify_failing(s)
        for c in s.controlling_classes() + s.classes:
            for x in c.schemes():
                held = [pull] if tendon.text in x else []
                dim = numeric_dim(hand, frozenset(x) - {tendon.text}, held=held)
                assert (c.outcome.dim == dim) if c.outcome.status != "unresolved" else c.outcome.dim >= dim, (x, c.outcome)
                if c.outcome.controls:
                    rigid.setdefault(k, set()).add(frozenset(x))
    fewest = minimal(hand, among=t)
    assert fewest is not None and fewest.size == min(rigid)
    assert {frozenset(x) for c in fewest.controlling_classes() for x in c.schemes()} == rigid[fewest.size]
