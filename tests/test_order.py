"""The derived set does not depend on the order of the rules (issue 21, item 5).

A helical joint followed by three prismatic ones: T(y)·T(z)·T(w) may become T3 first (then
H·T3 = X(z)), or T(y)·T(z) a plane of translations first (then H·P, C·T, …): whichever rule
fires first, the finger's set is X(z), and the hand's G(z). The table is shuffled, with a user's
file that adds a true rule the shipped table and the lattice already cover (`Y(u, p)·T(v)`).
"""

import random

import pytest

import dexgroup
from dexgroup.certificate.rulecheck import trusted_rules
from dexgroup.rulebook.ruleset import RuleSet

HAND = """hand "helical-3P" {
    finger 1 {
        helical A1 along z pitch 0.3
        prismatic J2 along y
        prismatic J3 along z
        prismatic J4 along w
        contact C1 planar-with-friction normal z
    }
    finger 2 {
        revolute A2 along z
        revolute B2 along z
        revolute D2 along z
        contact C2 planar-with-friction normal z
    }
}
"""

MINE = """rule my-YT "a screw gliding and a translation out of its plane" {
    family generation
    match  Y(u, p) · T(v)
    gives  X(u)
    when   nonperpendicular(u, v)
    scope  global
    cite   herve1978
    proof  "Y(u, p) holds the translations normal to u; T(v), v not normal to u, adds the third."
}
"""


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    path = tmp_path_factory.mktemp("order") / "mine.rules"
    path.write_text(MINE, encoding="utf-8")
    return trusted_rules([path])  # checked: the user's rule holds


@pytest.mark.parametrize("seed", range(6))
def test_the_helical_and_three_prismatic_hand_is_proved_whatever_the_rule_order(table, seed):
    rules = list(table)
    random.Random(seed).shuffle(rules)
    a = dexgroup.analyze(dexgroup.parse_text(HAND, "helical-3P.hand"), rules=RuleSet(tuple(rules)),
                         certificate=False)
    assert (str(a.result), a.status, a.dim) == ("{G(z)}", "proved", 3)
    assert "{X(z)}" in str(a.derivation.steps[-1].lhs)  # the helical finger's set, met with G(z)
