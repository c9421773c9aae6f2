"""A model's posture: the joint values at which its own geometry is taken (`--posture`).

`reference` is every joint at its reference value (URDF: zero; MJCF: `qpos0`); `random[:SEED]`
draws each joint uniformly within its limits (as `import` draws its samples, so `random:0` is the
import's first sample); `keyframe:NAME` is an MJCF `<key>`'s `qpos`; `JOINT=VALUE,…` sets those
joints (radians, metres) and leaves the others at their reference values. A model with closed
loops has its other joints moved to close them (engine/models/loops.py `close`: `random` from the
reference toward the draw, as far as the loops close within the limits).
"""

from __future__ import annotations

import re

import numpy as np

from ..errors import DexgroupError, did_you_mean
from .files import JointSpec, Tree
from .loops import close
from .relations import _random_config

FORMS = "reference, random[:SEED], keyframe:NAME or JOINT=VALUE,…"


def _bad(text: str, why: str) -> DexgroupError:
    return DexgroupError(f"posture '{text}': {why}; write {FORMS}", path="<posture>", label="bad-posture")


def posture_values(tree: Tree, joints: list[JointSpec], text: str | None) -> tuple[dict, str]:
    """The values of `joints` at the posture `text` (None: reference), and how it reads in
    full (`random:0`, not `random`)."""
    text = (text or "reference").strip()
    reference = {j.name: j.ref for j in joints}
    if text == "reference":
        return _follow(tree, reference, reference, set()), "reference"
    kind, _, arg = text.partition(":")
    if kind == "random" and "=" not in text:
        if arg and not re.fullmatch(r"\d+", arg):
            raise _bad(text, f"the seed '{arg}' is not a whole number")
        seed = int(arg or 0)
        drawn = _follow(tree, _random_config(joints, np.random.default_rng(seed)), reference, set())
        return _closed(tree, drawn, reference, set(), text), f"random:{seed}"
    if kind == "keyframe" and "=" not in text:
        keys = tree.keyframes
        if arg not in keys:
            raise _bad(text, ("the model has no keyframe" if not keys else
                              f"no keyframe is called '{arg}'{did_you_mean(arg, keys)} (it has {', '.join(keys)})"))
        return _closed(tree, {**reference, **{n: v for n, v in keys[arg].items() if n in reference}}, reference,
                       set(), text), f"keyframe:{arg}"
    values, given = dict(reference), set()
    known = {j.name for b in tree.bodies.values() for j in b.joints}
    for item in (x for x in re.split(r"\s*,\s*", text) if x):
        name, eq, value = (s.strip() for s in item.partition("="))
        try:
            number = float(value) if eq else None
        except ValueError:
            number = None
        if number is None or not np.isfinite(number):
            raise _bad(text, f"'{item}' is not JOINT=VALUE with a finite number VALUE")
        if name not in known:
            raise _bad(text, f"no joint is called '{name}'{did_you_mean(name, known)}")
        if name not in reference:
            raise _bad(text, f"joint '{name}' is not in a finger (it is fixed, held or outside the fingers)")
        values[name] = number
        given.add(name)
    return _closed(tree, _follow(tree, values, reference, given), reference, given, text), text


def _closed(tree: Tree, values: dict, reference: dict, given: set[str], text: str) -> dict:
    """The values with the model's loops closed (engine/models/loops.py): the joints given keep
    their values, and must then be ones the loops close at."""
    out, reached = close(tree, values, reference, given)
    if given and reached < 1.0:
        raise _bad(text, "the model's loops do not close with those values within the joint limits")
    return out


def _follow(tree: Tree, values: dict, reference: dict, given: set[str]) -> dict:
    """The values with each coupled joint (a mimic, a joint or tendon equality) where its leaders
    put it, unless it was given: θ_f = ref_f + offset + Σ r (θ_l − ref_l)."""
    out = dict(values)
    for c in tree.couplings:
        f = c.follower
        if c.terms and f in out and f not in given and all(j in out for _, j in c.terms):
            out[f] = reference[f] + c.offset + sum(r * (out[j] - reference[j]) for r, j in c.terms)
    return out
