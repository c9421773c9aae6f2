"""The model's own actuators as the `.hand` file's `actuate` line: an actuator on a joint drives
that joint's axis; one that pulls a fixed tendon over several joints is one actuator driving
their combination, `(c₁ * A + c₂ * B)`, with the tendon's coefficients. An actuator whose joints
are not all in the fingers (a wrist's, or a joint held or left out) is a note, not a guess."""

from __future__ import annotations

from .tree import Tree


def actuation(tree: Tree, in_fingers: set[str], axis_ref) -> tuple[list[str], list[dict], list[str]]:
    """(the actuators as the `actuate` line writes them, the report's entries, notes). `axis_ref`
    names a source joint's axis as the `.hand` file does."""
    written, report, notes = [], [], []
    seen: dict[str, str] = {}  # axis -> the actuator that drives it
    for a in tree.actuators:
        terms = [(c, j) for c, j in a.terms if c != 0]
        joints = [j for _, j in terms]
        outside = [j for j in joints if j not in in_fingers]
        if not joints or outside:
            notes.append(f"actuator {a.name} drives {', '.join(outside) or 'no joint'}, outside the fingers: left out")
            continue
        refs = [axis_ref(j) for j in joints]
        again = [r for r in refs if r in seen]
        if again:  # e.g. a position and a velocity servo on one joint: one actuator of the hand
            notes.append(f"actuator {a.name} drives {', '.join(again)} as {seen[again[0]]} does: counted once")
            continue
        seen.update({r: a.name for r in refs})
        if len(terms) == 1:
            item = refs[0]
        else:
            rhs = ""
            for (c, _), r in zip(terms, refs):
                rhs += f"{c:.6g} * {r}" if not rhs else f" {'-' if c < 0 else '+'} {abs(c):.6g} * {r}"
            item = f"({rhs})"
        written.append(item)
        report.append({"name": a.name, "kind": a.kind, "target": a.target, "axes": refs,
                       "terms": [{"coefficient": c, "joint": j} for c, j in terms], "source": a.source,
                       "line": a.line, "written": item})
    return written, report, notes
