"""Terms are canonical on construction, and print back in the paper's notation."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dexgroup.errors import DexgroupError
from dexgroup.algebra.terms import IDENTITY, Cross, Dir, LineDir, Meet, Product, Pt, Sub, meet, order, product, sub
from dexgroup.language.expressions import parse_term


@pytest.mark.parametrize(
    "text",
    ["{G(y)}·{R(C1, line(C1,C2))}", "{D} ∩ {G(x)}·{S2(C3)}", "{H(A1, u1, 0.5)}", "{T3}", "{Y(z, h)}"],
)
def test_round_trip(text):
    t = parse_term(text)
    assert parse_term(str(t)) == t
    assert parse_term(t.render(ascii=True)) == t


def test_products_flatten_and_drop_identity():
    a, b, c = sub("R", "A1", "u1"), sub("R", "B1", "u1"), sub("S", "C1")
    assert product(a, product(b, c)) == product(product(a, b), c) == Product((a, b, c))
    assert product(IDENTITY, a, IDENTITY) == a
    assert product() == IDENTITY
    assert parse_term("R(A1,u1)*I*R(B1,u1)") == product(a, b)


def test_meets_are_unordered_and_idempotent():
    a, b = sub("S", "C1"), sub("S", "C2")
    assert meet(a, b) == meet(b, a) == meet(a, meet(b, a))
    assert isinstance(meet(a, b), Meet) and meet(a, a) == a


@pytest.mark.parametrize(
    "text, words",
    [("{Q(y)}", "unknown subgroup"), ("{R(A1)}", "takes 2 arguments"), ("{S(u1, C1)}", "takes 1"),
     ("{G(y)}·", "cannot read")],
)
def test_bad_expressions(text, words):
    with pytest.raises(DexgroupError) as e:
        parse_term(text)
    assert words in e.value.message and e.value.label == "bad-expression"


def test_dimensions_by_definition():
    dims = {k: Sub(k).dim for k in ("I", "T3", "D")}
    assert dims == {"I": 0, "T3": 3, "D": 6}
    assert sub("G", "y").dim == 3 and sub("X", "z").dim == 4 and sub("S2", "C1").dim == 2


def test_lines_and_cross_products_are_canonical():
    """As directions of lines, line(Q, P) is line(P, Q) and cross(v, u) is cross(u, v)."""
    assert parse_term("R(C1, line(C2,C1))") == parse_term("R(C1, line(C1,C2))")
    assert str(parse_term("R(C1, line(C2,C1))")) == "{R(C1, line(C1,C2))}"
    assert parse_term("T(cross(v, u))") == parse_term("T(cross(u, v))")
    assert parse_term("R(C1, line(C10,C2))") == parse_term("R(C1, line(C2,C10))")  # natural order: C2 < C10
    assert str(parse_term("R(C1, line(C10,C2))")) == "{R(C1, line(C2,C10))}"
    assert parse_term("R(C1, line(C1,C2))") != parse_term("R(C1, line(C1,C3))")


def test_a_screw_of_pitch_zero_is_a_rotation():
    assert parse_term("H(A1, u1, 0)") == sub("R", "A1", "u1")
    assert sub("H", "A1", "u1", 0.0) == sub("R", "A1", "u1") and sub("H", "A1", "u1", -0.0).kind == "R"
    assert parse_term("Y(z, 0)") == sub("G", "z")
    assert parse_term("H(A1, u1, 0.5)").kind == "H" and parse_term("H(A1, u1, h)").kind == "H"


def test_a_pitch_variable_never_matches_a_zero_pitch(tmp_path):
    """A user's rule H(N, u, p)·G(u) = X(u) holds for p ≠ 0 (its property check draws nonzero
    pitches), but a joint of pitch 0 is the rotation R(N, u), and R(N, u)·G(u) = G(u): the rule
    must not fire there. With pitch 0.5 it does, so this test can fail."""
    import dexgroup
    from dexgroup.derivation.engine import derive
    from dexgroup.rulebook.files import default_rules, load_rules

    rules = tmp_path / "screw.rules"
    rules.write_text('rule my-HG "a screw and a planar gliding" {\n    family generation\n'
                     '    match H(N, u, p) · G(u)\n    gives X(u)\n    cite "mine"\n}\n', encoding="utf-8")
    table = default_rules() + load_rules([rules])

    def finger(pitch):
        path = tmp_path / f"h{pitch}.hand"
        path.write_text(f'hand "h" {{\n  finger 1 {{\n    helical A1 along z pitch {pitch}\n'
                        "    revolute B1 along z\n    revolute B2 along z\n    revolute B3 along z\n"
                        "    contact C1 point-with-friction\n  }\n}\n", encoding="utf-8")
        d = derive(dexgroup.load(path), table)
        return d.fingers["1"], {s.rule for s in d.steps}

    t, used = finger(0)
    assert "my-HG" not in used and "X" not in str(t)
    t, used = finger(0.5)
    assert "my-HG" in used


def test_a_rule_author_may_ask_for_a_nonzero_pitch(tmp_path):
    """`nonzero(p)`: a number decides it (a zero pitch never reaches a rule: H(N, u, 0) is
    R(N, u)), a named pitch holds generically and the step records `h ≠ 0`; the property
    check meets it by its measure, and the rule then holds."""
    from dexgroup.rulebook.conditions import decide
    from dexgroup.certificate.rulecheck import check_rule
    from dexgroup.certificate.conditions import holds
    from dexgroup.rulebook.files import load_rules
    from dexgroup.algebra.terms import Pitch
    from dexgroup.certificate.witness import Valuation

    path = tmp_path / "screw.rules"
    path.write_text('rule my-HG "a screw and a planar gliding" {\n    family generation\n'
                    '    match H(N, u, p) · G(u)\n    gives X(u)\n    when nonzero(p)\n    cite "mine"\n}\n',
                    encoding="utf-8")
    [rule] = load_rules([path])
    [c] = rule.conditions
    assert str(c) == "nonzero(p)" and c.args == (Pitch("p"),)
    assert decide("nonzero", [Pitch(0.5)], None) == (True, None)
    assert decide("nonzero", [Pitch(0.0)], None) == (False, None)
    assert decide("nonzero", [Pitch("h")], None) == (True, "h ≠ 0")
    assert holds(c, Valuation(points={}, directions={}, pitches={"p": 0.7}))
    assert not holds(c, Valuation(points={}, directions={}, pitches={"p": 0.01}))
    assert check_rule(rule).holds


# -- the canonical order is the terms' structure, not their printed text -----------------

_NAMES = st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,3}", fullmatch=True)


def _terms():
    """Terms over named points and directions (line(P, Q) and cross(u, v) among them), in
    products and meets nested as the engine makes them."""
    d = _NAMES.map(Dir) | st.tuples(_NAMES, _NAMES).map(lambda x: LineDir(*x)) | \
        st.tuples(_NAMES, _NAMES).map(lambda x: Cross(*x))
    subs = st.one_of(
        st.tuples(st.sampled_from("RC"), _NAMES, d).map(lambda x: Sub(x[0], (Pt(x[1]), x[2]))),
        st.tuples(st.sampled_from("TPGX"), d).map(lambda x: Sub(x[0], (x[1],))),
        st.tuples(st.sampled_from(["S", "S2"]), _NAMES).map(lambda x: Sub(x[0], (Pt(x[1]),))),
        st.sampled_from([Sub("T3"), Sub("D")]),
    )
    factor = subs | st.lists(subs, min_size=2, max_size=3).map(lambda ps: meet(*ps))
    return st.lists(factor, min_size=1, max_size=3).map(lambda fs: product(*fs)) | \
        st.lists(st.lists(subs, min_size=1, max_size=2).map(lambda fs: product(*fs)), min_size=2, max_size=3).map(
            lambda ps: meet(*ps))


@settings(max_examples=100, deadline=None)
@given(st.lists(_terms(), min_size=2, max_size=5))
def test_the_structural_order_is_the_order_the_text_gave(ts):
    """`order` replaced sorting by the printed text; for terms without numeric pitches it
    orders them as that text did, so no printed result moved."""
    assert sorted(ts, key=order) == sorted(ts, key=str)


def test_meets_are_ordered_without_printing_a_term(monkeypatch):
    a, b, c = parse_term("G(z)·S(C2)"), parse_term("R(A1, z)·S(C1)"), parse_term("D")
    printed = meet(a, b, c)

    def refuse(self, ascii=False):
        raise AssertionError("a printer was asked for the canonical order")

    for cls in (Sub, Product, Meet):
        monkeypatch.setattr(cls, "render", refuse)
    fresh = [parse_term(t) for t in ("R(A1, z)·S(C1)", "D", "G(z)·S(C2)")]
    assert meet(*fresh).parts == printed.parts == (c, a, b)


def test_numeric_pitches_order_by_value_before_named_ones():
    ts = [parse_term(t) for t in ("H(A, z, 10)", "H(A, z, h)", "H(A, z, 2)", "H(A, z, -1)")]
    assert [str(t.args[2]) for t in sorted(ts, key=order)] == ["-1", "2", "10", "h"]
