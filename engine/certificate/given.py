"""The numbers' verdict on a simplification: the given expression against its result, at random
geometry meeting the given relations (and the palm's x, y, z orthonormal), as a rule's sides are
compared by its property check: same dimension, same tangent space at the identity, sampled
elements of each side in the other."""

from __future__ import annotations

from ..algebra.terms import Dir, LineDir, Term, args_of, note_names
from ..hand.model import DirectionName
from ..rulebook.ruleset import Condition
from .compare import Comparison, compare_at
from .conditions import Instance, Uninstantiable, valuation

SEEDS = (0, 1)
PALM = ("x", "y", "z")


def _arg(d):
    return Dir(d.name) if isinstance(d, DirectionName) else LineDir(d.p, d.q)


def conditions(relations, names: dict) -> list[Condition]:
    """The relations as conditions the property check meets, and the palm's frame."""
    out = []
    for r in relations:
        terms = [_arg(t) for t in r.terms]
        pairs = [(terms[0], t) for t in terms[1:]] if r.kind == "parallel" else \
            [(a, b) for i, a in enumerate(terms) for b in terms[i + 1:]]
        out += [Condition(r.kind, pair) for pair in pairs]
    palm = [Dir(n) for n in PALM if names.get(n) == "direction"]
    out += [Condition("perpendicular", (a, b)) for i, a in enumerate(palm) for b in palm[i + 1:]]
    return out


def _instance(expression: Term, result: Term, relations) -> Instance:
    names: dict = {}
    for a in (*args_of(expression), *args_of(result)):
        note_names(a, names)
    for r in relations:
        for t in r.terms:
            note_names(_arg(t), names)
    return Instance(expression, result, names, conditions(relations, names))


def check(expression: Term, result: Term, relations, seeds=SEEDS, samples: int = 1) -> Comparison | None:
    """The comparison of the two sides at one random geometry per seed, or None where no random
    geometry can be drawn to meet the relations (say, two lines declared parallel)."""
    import numpy as np

    inst = _instance(expression, result, relations)
    try:
        vals = [valuation(inst, np.random.default_rng(s)) for s in seeds]
    except Uninstantiable:
        return None
    return compare_at(expression, result, vals, list(seeds), samples=samples)


def turns(product: Term, relations, seed: int = 0, samples: int = 3) -> bool | None:
    """Does the left-translated tangent space g⁻¹·T_g of a product of subgroups turn along its own
    elements (then it is certifiably no subgroup: a subgroup's is fixed)? At sampled g = the
    product of random elements of its factors, at random geometry meeting the relations; None
    where no geometry can be drawn, or the product has a factor that is no serial chain."""
    import numpy as np

    from . import lie
    from .chains import chain

    rng = np.random.default_rng(seed)
    try:
        val = valuation(_instance(product, product, relations), rng)
        C = chain(product, val)
    except (Uninstantiable, TypeError):
        return None
    base = lie.span(C.T)
    for _ in range(samples):
        g, J = lie.forward(C, rng.uniform(-0.7, 0.7, size=(C.shape[0],)))
        if not lie.same_space(lie.span(lie.adjoint(lie.inverse(g)) @ J), base):
            return True
    return False
