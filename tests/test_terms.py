"""Terms are canonical on construction, and print back in the paper's notation."""

import pytest

from dexgroup.errors import DexgroupError
from dexgroup.terms import IDENTITY, Meet, Product, Sub, meet, parse_term, product, sub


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
