"""An Analysis as JSON: the same content as the printers' (`printers.content`), as data, with
each expression in the notation asked for (Unicode, or ASCII), the rules used with their
statements and scope, and the certificate at a model's own geometry."""

from __future__ import annotations

from ..certificate.verdicts import Verdict
from ..derivation.steps import Status
from ..language.degenerate import degenerate_contacts
from .printers import TEXT, UNICODE, agreement, rules_used


def model_json(a) -> dict:
    """`certificate.model`: the certificate at the model's own geometry, its free screws (with
    `--actuate`, what escapes those axes) and, per `actuate` line, what its actuators leave
    uncontrolled there."""
    m = a.model.to_json()
    out = {k: v for k, v in m.items() if k != "screws"}
    out["free"] = m["screws"]
    lines = [(None, a.actuators, a.model)] if a.actuators else []
    lines += [(x.name, x.actuated, x.analysis.model) for x in a.actuation
              if x.analysis is not None and x.analysis.model is not None]
    out["uncontrolled"] = [{"name": name, "actuated": list(axes),
                            **{k: v for k, v in at.to_json().items() if k not in ("posture", "source", "frame")}}
                           for name, axes, at in lines]
    return out


def to_json(a, ascii: bool = False) -> dict:
    p = TEXT if ascii else UNICODE
    c = a.certificate
    data = {
        "hand": a.hand.name,
        "file": a.hand.path,
        "steps": [
            {
                "number": s.number,
                "label": s.label,
                "lhs": p.doprint(s.lhs),
                "rhs": p.doprint(s.rhs),
                "relation": s.relation,
                "rule": s.rule,
                "premises": list(s.premises),
                "assumptions": list(map(str, s.assumptions)),
                "dim": a.dims[s.number][0],
                "dim_how": a.dims[s.number][1],
                "note": s.note,
                **({"certificate": a.step_certificates[s.number]} if s.number in a.step_certificates else {}),
            }
            for s in a.derivation.steps
        ],
        "mobility": {**a.mobility.model_dump(), **({"chain": c.chain_mobility, "object": c.finite_dim} if c else {})},
        "displacement": a.displacement(ascii),
        "warnings": degenerate_contacts(a.hand),
    }
    if a.identification is not None:
        data["identification"] = a.identification.to_json()
    if c is not None:
        certified = sum(1 for v in a.step_certificates.values() if v == Verdict.HOLDS)
        data["certificate"] = {
            "tangent_dim": c.tangent_dim,
            "finite_dim": c.finite_dim,
            "branch_point": c.branch_point,
            "steps_certified": certified,
            "steps_total": len(a.step_certificates) if a.step_certificates else 0,
            # the certificate against the derivation, as the text says it (an outer bound: its dimension first)
            "agrees": a.agrees,
            "agreement": agreement(a).removeprefix(": ").strip(),
            "unstable": c.unstable,
            "singular": c.singular,
            "local": c.local.to_json() if c.local is not None else None,
            "unstable_why": c.explain(),
            # a proved set's two-way membership by sampling; null where it was not checked
            "membership": ({"verdict": a.membership[0], "detail": a.membership[1]}
                           if a.membership is not None else None),
        }
        if a.model is not None:  # at the model's own geometry in its posture
            data["certificate"]["model"] = model_json(a)
    if a.actuators:
        data["actuated"] = list(a.actuators)
    data["actuation"] = [
        {"name": x.name, "actuated": list(x.actuated),
         "uncontrollable": {"expression": p.doprint(x.result), "dim": x.dim, "status": x.status,
                            **({"scope": x.analysis.scope} if x.analysis is not None else {}),
                            **({"named": p.doprint(x.identification.name)} if x.identification is not None
                               and x.identification.name is not None else {}),
                            **({"relation": x.relation} if x.relation != "=" else {}),
                            **({"contradicted_at": x.contradicted_at} if x.status == Status.CONTRADICTED else {})}}
        for x in a.actuation
    ]
    data["rules_used"] = [rule_json(r) for r in rules_used(a)]
    return data


def statement(r) -> str:
    """What a rule or a lattice fact states, with its conditions, "near the identity" where local."""
    if hasattr(r, "statement") and hasattr(r, "lhs"):
        return r.statement
    near = " (near the identity)" if r.scope == "local" else ""
    return r.statement + near + (f" if {', '.join(r.conditions)}" if r.conditions else "")


def rule_json(r) -> dict:
    """A rule or lattice fact used by a derivation: id, title, statement, scope, citations."""
    from ..rulebook.bibliography import refs_of

    return {"id": r.id, "title": r.name, "statement": statement(r), "scope": r.scope, "cite": r.cite,
            "refs": [{"key": k, "locator": n} if k else {"text": n} for k, n in refs_of(r)]}
