"""Printers for the certificate: text tables and JSON. They only read results.

(The schemes survey has its own printers, in `schemes.py`.)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..certificate.verdicts import Verdict
from ..hand.mobility import mobility
from ..hand.model import Hand
from .caveats import warned_json, warned_text

if TYPE_CHECKING:  # annotations only: the certificate's modules need numpy, which `check` does not load
    from ..certificate.certify import Certificate
    from ..certificate.compare import Comparison


def _claim_verdict(c: Comparison) -> list[str]:
    if c.verdict == Verdict.HOLDS:
        return ["holds: same dimension, same tangent space at the grasp, sampled elements of each lie in the other"]
    out = ["does not hold:" if c.verdict == Verdict.FAILS else
           "inconclusive: same dimension and tangent space, but least squares did not find a sampled element, "
           "and did not settle (evidence, not a counterexample):"]
    if c.lhs_dim != c.rhs_dim:
        out.append(f"  the displacement set is {c.lhs_dim}-dimensional, the claim {c.rhs_dim}-dimensional")
    if not c.same_tangent:
        out.append("  their tangent spaces at the grasp differ")
    how = " (every solve settled away from it)" if c.definite else " (not found)"
    if not c.rhs_in_lhs:
        out.append("  the claim contains displacements the hand does not allow: a sampled element of the claim is not in"
                   " the set" + how)
    if not c.lhs_in_rhs:
        out.append("  the hand allows displacements outside the claim: a sampled element of the set is not in the claim"
                   + how)
    return out


@warned_text
def verify_text(hand: Hand, cert: Certificate, term, comparison: Comparison | None) -> str:
    m = mobility(hand)
    s = cert.summary()
    rows = [
        ("structural mobility M (eq. 2)", m.M),
        ("chain mobility (all joint motions)", s["chain_mobility"]),
        ("object mobility: tangent dim at the grasp", s["tangent_dim"]),
        ("object mobility: dim of the set near the grasp", s["finite_dim"]),
        ("branch point at the grasp", "yes" if s["branch_point"] else "no"),
    ]
    rows += [(f"idle motions of finger {f}", n) for f, n in s["idle"].items()]
    rows += [(f"grasp class: {k} (null-space dim)", v) for k, v in s["grasp_classes"].items()]
    width = max(len(r[0]) for r in rows)
    out = [f'certificate of hand "{hand.name}" at witness seeds {", ".join(map(str, s["seeds"]))}']
    out += [f"  {k:<{width}}  {v}" for k, v in rows]
    out += ["  " + line for line in cert.local_lines()]
    eps = s["finite_dim"] - m.M
    if eps:
        out.append(f"  ε = object mobility − M = {eps:+d}")
    if s["unstable"]:
        out.append(f"  UNSTABLE across seeds: {', '.join(s['unstable'])}")
    if comparison is not None:
        out.append(f"claim {term}:")
        out += ["  " + line for line in _claim_verdict(comparison)]
        if comparison.unstable:
            out.append("  UNSTABLE: the seeds disagree about this claim")
    return "\n".join(out)


@warned_json
def verify_json(hand: Hand, cert: Certificate, term, comparison: Comparison | None) -> dict:
    data = {"hand": hand.name, "mobility": mobility(hand).model_dump(), "certificate": cert.summary()}
    if comparison is not None:
        data["claim"] = {
            "expression": str(term),
            "holds": comparison.equal,
            "verdict": comparison.verdict,
            "set_dim": comparison.lhs_dim,
            "claim_dim": comparison.rhs_dim,
            "same_tangent": comparison.same_tangent,
            "claim_in_set": comparison.rhs_in_lhs,
            "set_in_claim": comparison.lhs_in_rhs,
            "unstable": comparison.unstable,
            "definite": comparison.definite,
        }
    return data
