"""A contact type's derivation printed: as text (Unicode or ASCII) and as JSON."""

from __future__ import annotations

from ..algebra.terms import ASCII
from ..derivation.contacts import FIRST_ORDER, ContactDerivation
from ..derivation.steps import Step
from .analysis_json import rule_json
from .printers import TEXT, UNICODE, rules_footer, rules_used


def _why(s: Step) -> str:
    parts = [s.rule]
    if s.premises:
        parts.append("from " + ", ".join(f"({p})" for p in s.premises))
    if s.assumptions:
        parts.append("assuming " + "; ".join(s.assumptions))
    if s.dim is not None:
        parts.append(f"dim {s.dim}" + (" (numeric)" if s.dim_how == "numeric" else ""))
    return "; ".join(parts)


def text(d: ContactDerivation, ascii: bool = False) -> str:
    e = d.entry
    assert d.derived is not None and d.equivalent is not None, "a checked derivation (certificate.contacts)"
    aka = f" (also {', '.join(e.aliases)})" if e.aliases else ""
    out = [f"{e.name}{aka}: {e.fingertip} fingertip, {e.object} object, friction {e.friction}"]
    for s in d.steps:
        head = "K" if s.number == 1 else " "
        rhs = s.rhs if s.number > 1 else s.lhs
        rel = s.relation if s.number > 1 else "="
        line = f"  ({s.number}) {head} {rel} {rhs.render(ascii)}    [{_why(s)}]"
        out.append(line)
        if s.note and s.rule in ("curvature", "friction", "first-order"):
            out.append(f"        {s.note}")
    how = "exact" if d.relation == "=" else "to first order only"
    w = f", w = {d.names['w']}" if "w" in d.names else ""
    out.append(f"  equivalent: {d.equivalent.render(ascii)} (dof {d.dim}; {how}{w}); source: {e.source}")
    out += rules_footer(rules_used(d, d.steps), TEXT if ascii else UNICODE, "    ")
    body = "\n".join(out)
    return body.translate(ASCII | {ord("≃"): "~="}) if ascii else body


def to_json(d: ContactDerivation, ascii: bool = False) -> dict:
    e = d.entry
    assert d.derived is not None and d.equivalent is not None, "a checked derivation (certificate.contacts)"
    return {
        "name": e.name, "aliases": list(e.aliases), "fingertip": e.fingertip, "object": e.object,
        "friction": e.friction,
        "steps": [{"number": s.number, "lhs": s.lhs.render(ascii), "rhs": s.rhs.render(ascii),
                   "relation": "~=" if ascii and s.relation == FIRST_ORDER else s.relation,
                   "rule": s.rule, "premises": list(s.premises), "assumptions": list(s.assumptions), "note": s.note}
                  for s in d.steps],
        "derived": d.derived.render(ascii), "equivalent": d.equivalent.render(ascii), "catalog": e.equivalent,
        "equality": "exact" if d.relation == "=" else "first-order", "names": d.names, "dof": d.dim,
        "source": e.source,
        "rules_used": [rule_json(r) for r in rules_used(d, d.steps)],
    }
