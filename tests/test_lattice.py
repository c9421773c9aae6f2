"""The lattice on instances: positions read from a knowledge base, answers in the pair's names.

The numbers check every entry of the table in tests/test_lattice_pairs.py; here, what the
engine asks of two instances: which fact answers, in which names, under which assumptions.
"""

from __future__ import annotations

import pytest

from dexgroup.algebra import instances as I, lattice as L, subgroups as sg
from dexgroup.algebra.geometry import Geometry
from dexgroup.rulebook.conditions import Context
from dexgroup.errors import Note
from dexgroup.hand.model import DirectionName, Line
from dexgroup.language.expressions import parse_term

GIVEN = frozenset({Note("given")})


def context(*relations, names="uvwab") -> Context:
    """A knowledge base over the palm x, y, z and `names`, with `relations` like
    ("perpendicular", "v", "u") or ("parallel", ("A", "B"), "u") for line(A, B) ∥ u."""
    g = Geometry.palm()

    def d(x):
        return Line(p=x[0], q=x[1]) if isinstance(x, tuple) else DirectionName(name=x)

    for n in names:
        g.add_term(DirectionName(name=n))
    for kind, a, b in relations:
        (g.add_parallel if kind == "parallel" else g.add_perpendicular)(d(a), d(b), GIVEN)
    return Context(geometry=g.freeze(), normals={})


def ask(op, a, b, ctx):
    return (I.meet if op == "meet" else I.product)(parse_term(a), parse_term(b), ctx)


@pytest.mark.parametrize("op,a,b,result,fact,assumed", [
    ("meet", "G(u)", "G(v)", "{T(cross(u,v))}", "meet-G-G", ["u ∦ v"]),
    ("meet", "G(x)", "G(y)", "{T(cross(x,y))}", "meet-G-G", []),  # x ⊥ y is known
    ("meet", "G(z)", "G(z)", "{G(z)}", "law-idempotence", []),
    ("meet", "S(A)", "S(B)", "{R(A, line(A,B))}", "meet-S-S", ["A ≠ B"]),
    ("meet", "S(B)", "S(A)", "{R(A, line(A,B))}", "meet-S-S", ["A ≠ B"]),
    ("meet", "R(A,u)", "S(B)", "{I}", "meet-R-S", ["A ≠ B", "B is not on the axis (A, u)"]),
    ("meet", "T(v)", "G(u)", "{I}", "meet-T-G", ["v not ⊥ u"]),
    ("meet", "X(u)", "X(v)", "{T3}", "meet-X-X", ["u ∦ v"]),
    ("meet", "T3", "X(w)", "{T3}", "incl-T3-X", []),
    ("meet", "C(A,u)", "G(u)", "{R(A, u)}", "meet-C-G-par", []),
    ("product", "R(A,u)", "T(u)", "{C(A, u)}", "prod-T-R-par", []),
    ("product", "T(v)", "G(u)", "{X(u)}", "prod-T-G", ["v not ⊥ u"]),
    ("product", "R(A,u)", "G(u)", "{G(u)}", "incl-R-G", []),
    ("product", "Y(u,p)", "S(C)", "{D}", "prod-Y-S", []),
    ("product", "H(A,u,0.3)", "H(A,u,0.5)", "{C(A, u)}", "prod-H-H-par-same", []),
    ("product", "H(A,u,p)", "H(A,u,q)", "{C(A, u)}", "prod-H-H-par-same", ["p ≠ q"]),
    ("product", "G(u)", "G(v)", "None", "prod-G-G", ["u ∦ v"]),
])
def test_an_instance_pair(op, a, b, result, fact, assumed):
    got = ask(op, a, b, context())
    assert (str(got.term), got.fact.id, [str(x) for x in got.assumptions]) == (result, fact, assumed)


def test_a_perpendicular_slider_and_a_rotation_generate_a_gliding_but_are_not_one():
    got = ask("product", "R(A,u)", "T(v)", context(("perpendicular", "v", "u")))
    assert got.term is None and str(got.generated) == "{G(u)}" and got.dim == 2
    assert got.fact.id == "prod-T-R-perp" and got.assumptions == ()


def test_a_point_on_an_axis_is_a_position_of_its_own():
    ctx = context(("parallel", ("A", "B"), "u"))
    assert str(ask("meet", "R(A,u)", "S(B)", ctx).term) == "{R(A, u)}"
    assert str(ask("product", "R(A,u)", "S(B)", ctx).term) == "{S(B)}"
    assert str(ask("meet", "C(A,u)", "C(B,u)", ctx).term) == "{C(A, u)}"
    assert str(ask("meet", "C(A,u)", "C(B,u)", context()).term) == "{T(u)}"


def test_a_factor_inside_a_subgroup():
    ctx = context()
    assert [f.id for f in I.within(parse_term("G(z)·S(C1)"), parse_term("D"), ctx)] == ["law-whole"]
    facts = I.within(parse_term("R(A,z)·T(x)"), parse_term("G(z)"), ctx)
    assert [f.id for f in facts] == ["incl-R-G", "incl-T-G"]
    assert I.within(parse_term("R(A,z)·T(x)"), parse_term("G(z)"), ctx) is not None
    assert I.within(parse_term("R(A,z)·T(z)"), parse_term("G(z)"), ctx) is None
    assert I.within(parse_term("S2(C)"), parse_term("S(C)"), ctx) is not None


def test_every_entry_has_a_fact_and_inclusions_agree_with_the_algebra():
    """Symbolic consistency of the whole table (the numbers: test_lattice_pairs.py)."""
    for e in L.table():
        k1, k2, pos = e.a.kind, e.b.kind, e.position
        o = L.Template(pos)
        assert (e.inside is not None) == sg.inside(sg.shape(e.a), sg.shape(e.b), o), (e.a, e.b, pos)
        for op in ("meet", "product"):
            f = L.fact(op, k1, k2, pos)
            assert f.scope in ("global", "local") and f.proof and f.statement
            if f.id.startswith("incl-"):
                assert e.inside is not None or e.outside is not None


def test_facts_with_one_id_say_one_thing():
    seen = {}
    for e in L.table():
        for op in ("meet", "product"):
            f = L.fact(op, e.a.kind, e.b.kind, e.position)
            assert seen.setdefault(f.id, f) == f, f.id


def test_the_hasse_diagram():
    edges = set(L.hasse())
    assert ("R", "G") in edges and ("G", "X") in edges and ("S", "D") in edges and ("X", "D") in edges
    assert ("R", "X") not in edges  # R ⊆ G ⊆ X: not a covering
    assert ("T", "P") in edges and ("P", "T3") in edges and ("T3", "X") in edges


class _Counting:
    """A knowledge base that counts the searches over its directions (what `_meets` does)."""

    def __init__(self, ctx):
        self.ctx, self.searches = ctx, 0

    def parallel(self, a, b):
        return self.ctx.parallel(a, b)

    def perpendicular(self, a, b):
        return self.ctx.perpendicular(a, b)

    def directions(self):
        self.searches += 1
        return self.ctx.directions()


def test_whether_two_axes_meet_is_asked_only_where_an_answer_depends_on_it():
    """Do two axes meet? A search over every known direction (one normal to both and to the line
    joining their points), for every pair of axes the engine looks at. The table says where the
    answer depends on it: two rotations, which generate S at the point where they meet. Elsewhere
    the general position's answer, fact and assumptions are those at meeting axes, so the pair is
    read as general without the search."""
    from dataclasses import replace

    matters = set()
    for k1, k2 in L.pairs():
        for p in L.positions(k1, k2):
            if p.points != "meet":
                continue
            if L.meeting_matters(k1, k2, p.dirs):
                matters.add((k1, k2, p.dirs))
                continue
            g = replace(p, points="general")
            for op in ("meet", "product"):
                assert L.answer(op, k1, k2, g) == L.answer(op, k1, k2, p), (op, k1, k2, p)
                (fg, needs), (fm, _) = I._basis(op, k1, k2, g), I._basis(op, k1, k2, p)
                assert fg == fm and ("points", "meet") not in needs, (op, k1, k2, p)
    assert matters == {("R", "R", "general"), ("R", "R", "perpendicular")}
    meeting = context(*[("perpendicular", "w", d) for d in ("u", "v", ("A", "B"))])
    kb = _Counting(meeting)
    assert I.classify(parse_term("C(A,u)"), parse_term("C(B,v)"), kb).position.points == "general"
    assert ask("meet", "C(A,u)", "C(B,v)", kb).fact.id == ask("meet", "C(A,u)", "C(B,v)", context()).fact.id
    assert kb.searches == 0
    got = ask("product", "R(A,u)", "R(B,v)", kb)
    assert kb.searches == 1 and got.fact.id == "prod-R-R-meet" and got.term is None and got.generated is None
    assert ask("product", "R(A,u)", "R(B,v)", context()).fact.id == "prod-R-R"


def test_every_position_the_relations_can_state_is_in_the_table():
    """From the language's side: two instances of every pair of kinds, their points the same or
    not, their pitches the same name or not, under each relation a hand can state between their
    directions and points (none, parallel, perpendicular, one point on the other's axis, the axes
    meeting at a point no name gives). The position `classify` reads is one of the table's
    (`positions`, which the numbers check), and each such position of the table is read, but for
    meeting axes where no answer depends on it."""
    from dexgroup.algebra.subgroups import KINDS
    from dexgroup.algebra.terms import Dir, Pitch, Pt, Sub

    def make(kind, point, direction, pitch):
        arg = {"p": Pt(point), "d": Dir(direction), "h": Pitch(pitch)}
        return Sub(kind, tuple(arg[k] for k in KINDS[kind].args))

    relations = [(), (("parallel", "u", "v"),), (("perpendicular", "u", "v"),),
                 (("parallel", ("A", "B"), "u"),), (("parallel", ("A", "B"), "v"),),
                 (("parallel", "u", "v"), ("parallel", ("A", "B"), "u")),
                 (("perpendicular", "u", "v"), ("parallel", ("A", "B"), "u")),
                 (("perpendicular", "u", "v"), ("parallel", ("A", "B"), "v")),
                 tuple(("perpendicular", "w", d) for d in ("u", "v", ("A", "B"))),
                 tuple(("perpendicular", "w", d) for d in ("u", "v", ("A", "B"))) + (("perpendicular", "u", "v"),)]
    contexts = [context(*rel) for rel in relations]
    for k1, k2 in L.pairs():
        read = set()
        for ctx in contexts:
            for b_point in ("A", "B"):
                for b_pitch in ("p", "q"):
                    r = I.classify(make(k1, "A", "u", "p"), make(k2, b_point, "v", b_pitch), ctx)
                    if (r.a.kind, r.b.kind) == (k1, k2):
                        read.add(r.position)
        table = {p for p in L.positions(k1, k2) if p.points != "meet" or L.meeting_matters(k1, k2, p.dirs)}
        assert read == table, (k1, k2, read ^ table)  # meeting axes read as general where nothing depends on it
