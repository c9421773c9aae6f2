"""Printers for `design`: the designs found, cheapest first, and the search's figures; text,
Markdown and JSON; and each design as a `.hand` file headed by its derivation.

They only read a search's Result (`dexgroup.design.search`).
"""

from __future__ import annotations

from pathlib import Path

from ..design.hands import short_names
from ..design.search import Design, Result
from .schemes import plural, save_figure


def _finger(f) -> str:
    parts = []
    for j in f.joints:
        where = f" {j.point}" if j.point else ""
        along = f" along {', '.join(map(str, j.directions))}" if j.directions else ""
        pitch = f" pitch {j.pitch}" if j.pitch is not None else ""
        parts.append(f"{j.kind}{where}{along}{pitch}")
    c = f.contact
    opts = "".join(f" {k} {v}" for k, v in (("normal", c.normal), ("along", c.along)) if v is not None)
    parts.append(f"contact {c.name} {c.type}{opts}")
    return " · ".join(parts)


def _relations(hand) -> str:
    return "; ".join(str(r) for r in hand.relations)


def _control(d: Design) -> str:
    if d.actuators is None:
        return "no actuation controls the object"
    e = d.check["escapes"]
    how = "proved" if e["status"] == "proved" else (
        "rigid at first order; the certificate finds nothing escapes" if e["status"] in ("identified", "unnamed")
        else e["status"])
    short = short_names(d.spec.hand())
    return f"actuating {' '.join(short.get(a, a) for a in d.scheme)} controls the object ({how})"


def _vocabulary(result: Result) -> str:
    p = result.problem
    v = p.vocabulary
    lo, hi = p.fingers
    fingers = f"{lo} finger{'s' * (lo != 1)}" if lo == hi else f"{lo} to {hi} fingers"
    contacts = ", ".join(v.contacts) if v.contacts else "every contact type of the catalog"
    return (f"{fingers}, at most {v.max_joints} joint{'s' * (v.max_joints != 1)} each ({', '.join(v.kinds)}); "
            f"{contacts}")


def _stats_line(result: Result) -> str:
    s = result.stats
    return (f"searched {plural(s.fingers, 'finger')} ({s.fingers_pruned:,} dropped: their set cannot contain the"
            f" target, or no intersection rule takes it), {plural(s.candidates, 'candidate')} derived"
            f" ({s.matched:,} with the target's set), {s.pruned:,} designs pruned; {s.seconds:.1f} s"
            f" ({s.per_second:.0f} candidates/s), {result.where}")


def design_text(result: Result) -> str:
    p = result.problem
    lines = [f"design for {p.target}: {_vocabulary(result)}"]
    if not result.designs:
        lines.append("  no design found" + ("" if result.complete else " before the interruption"))
    else:
        lines.append(f"  {plural(len(result.designs), 'design')}, cheapest first (joints, then actuators, then contact"
                     f" simplicity, then control proved before certified); each analysed with its certificate:"
                     f" {p.target} proved, the certificate agrees")
    for n, d in enumerate(result.designs, 1):
        hand = d.spec.hand()
        k = "no actuation controls it" if d.actuators is None else plural(d.actuators, "actuator")
        lines.append(f"  {n}. {plural(d.joints, 'joint')}, {k}: design-{d.hash}")
        for f in hand.fingers:
            lines.append(f"       finger {f.name}: {_finger(f)}")
        if hand.relations:
            lines.append(f"       {_relations(hand)}")
        lines.append(f"       {_control(d)}")
    if result.more:
        lines.append(f"  … and {plural(result.more, 'more design')} derived with this set (not certified);"
                     " `--limit 0` lists every design")
    lines.append(_stats_line(result))
    return "\n".join(lines)


def design_markdown(result: Result) -> str:
    p = result.problem
    lines = [f"# Designs for {p.target}", "", _vocabulary(result).capitalize() + ".", "",
             "| # | design | joints | actuators | fingers | control |", "|---|---|---|---|---|---|"]
    for n, d in enumerate(result.designs, 1):
        hand = d.spec.hand()
        fingers = "<br>".join(f"{f.name}: {_finger(f)}" for f in hand.fingers)
        if hand.relations:
            fingers += f"<br>{_relations(hand)}"
        k = "—" if d.actuators is None else str(d.actuators)
        lines.append(f"| {n} | `design-{d.hash}` | {d.joints} | {k} | {fingers} | {_control(d)} |")
    lines += ["", _stats_line(result)]
    return "\n".join(lines)


def design_json(result: Result) -> dict:
    s = result.stats
    return {
        "target": result.problem.target,
        "designs": [
            {
                "rank": n,
                "hash": d.hash,
                "hand": d.check["hand"],
                "joints": d.joints,
                "actuators": d.actuators,
                "scheme": list(d.scheme),
                "set": d.check["set"],
                "status": d.check["status"],
                "dim": d.check["dim"],
                "control": d.check["escapes"],
                "contact_simplicity": d.contact_cost,
            }
            for n, d in enumerate(result.designs, 1)
        ],
        "more": result.more,
        "complete": result.complete,
        "stats": {"candidates": s.candidates, "pruned": s.pruned, "seconds": round(s.seconds, 3),
                  "per_second": round(s.per_second, 1), "fingers": s.fingers, "fingers_pruned": s.fingers_pruned,
                  "derived": s.derived, "matched": s.matched, "certified": s.certified, "rejected": s.rejected,
                  "where": result.where},
    }


def hand_file(d: Design) -> str:
    """The design's `.hand` text, headed by its analysis (as comments: the file stays a hand)."""
    head = [f"# design-{d.hash}: found by `dexgroup design`; its analysis:"]
    head += [f"# {line}".rstrip() for line in (d.check.get("analysis") or "").splitlines()]
    return "\n".join(head) + "\n" + d.check["hand"]


# -- repair ---------------------------------------------------------------------------------

def _goal(result) -> str:
    return f"the object's set {result.target}" if result.target else "nothing left uncontrolled by its actuate lines"


def _before(result) -> str:
    b = result.before
    if result.target:
        return f"its set is {b['set']} (dim {b['dim']}, {b['status']})"
    left = [f"`actuate {' '.join(x['axes'])}` leaves {x['set']} uncontrolled (dim {x['dim']}, {x['status']})"
            for x in b["actuations"] if x["dim"]]
    return "; ".join(left) or "its actuate lines leave nothing uncontrolled"


def _after(r) -> list[str]:
    c = r.check
    out = [f"the object's set: {c['set']} (dim {c['dim']}, {c['status']})"]
    for x in c["actuations"]:
        how = "proved" if x["status"] == "proved" else "the certificate finds nothing escapes, at first order and beyond"
        out.append(f"actuate {' '.join(x['axes'])}: " + ("nothing escapes" if x["dim"] == 0 else
                                                          f"leaves {x['set']} uncontrolled (dim {x['dim']})")
                   + (f" ({how})" if x["dim"] == 0 else ""))
    return out


def repair_text(result) -> str:
    lines = [f'repair of "{result.hand.name}" for {_goal(result)}: {_before(result)}']
    if result.before["repaired"]:
        lines.append("  nothing to repair")
    elif not result.repairs:
        lines.append("  no repair found" + (" before the interruption" if not result.complete else
                                           f" within {result.tried:,} edited hands"))
    else:
        lines.append(f"  {plural(len(result.repairs), 'repair')} of {plural(result.edits, 'edit')}, each verified by"
                     " its analysis and certificate:")
        for n, r in enumerate(result.repairs, 1):
            lines.append(f"  {n}. " + "; ".join(r.edits))
            lines += [f"       {x}" for x in _after(r)]
    lines.append(f"searched {plural(result.tried, 'edited hand')} ({result.valid:,} valid, {result.screened:,} passing"
                 f" the first screen); {result.seconds:.1f} s, {result.where}")
    return "\n".join(lines)


def repair_json(result) -> dict:
    return {
        "hand": result.hand.name,
        "target": result.target,
        "before": {k: v for k, v in result.before.items() if k != "analysis"},
        "edits": result.edits,
        "repairs": [{"edit": "; ".join(r.edits), "edits": list(r.edits), "hand": r.text,
                     **{k: v for k, v in r.check.items() if k not in ("analysis", "repaired")}}
                    for r in result.repairs],
        "complete": result.complete,
        "stats": {"tried": result.tried, "valid": result.valid, "screened": result.screened,
                  "seconds": round(result.seconds, 3), "where": result.where},
    }


def repair_markdown(result) -> str:
    lines = [f"# Repairs of {result.hand.name}", "", f"Goal: {_goal(result)}. Before: {_before(result)}.", ""]
    for n, r in enumerate(result.repairs, 1):
        lines += [f"{n}. {'; '.join(r.edits)}: " + "; ".join(_after(r))]
    return "\n".join(lines)


# -- sweep ----------------------------------------------------------------------------------

def _member(r: dict) -> str:
    values = ", ".join(f"{k}={v}" for k, v in r["params"].items())
    if r["error"]:
        return f"{values}: not a hand: {r['error'].splitlines()[0]}"
    if r.get("set") is None:
        return f"{values}: not analysed yet"
    k = "no actuation controls it" if r["actuators"] is None else f"fewest actuators {r['actuators']}"
    left = "" if r["uncontrolled"] is None else f"; its actuate lines leave dim {r['uncontrolled']} uncontrolled"
    flag = "" if r["ok"] else "; CONTRADICTED by the certificate"
    return f"{values}: {r['set']} (dim {r['dim']}, {r['status']}); {k}{left}{flag}  [{r['hash']}]"


def _summary_lines(result) -> list[str]:
    lines = []
    for name, per in result.summary().items():
        lines.append(f"  {name}:")
        for value, s in per.items():
            sets = ", ".join(f"{k} ×{n}" for k, n in s["sets"].items()) or "none analysed"
            k = "—" if s["fewest_actuators"] is None else str(s["fewest_actuators"])
            extra = "".join(f"; {s[x]} {x}" for x in ("uncontrollable", "invalid") if s[x])
            lines.append(f"    {value or '(empty)'}: {sets}; fewest actuators {k}{extra}")
    return lines


def sweep_text(result) -> str:
    f = result.family
    lines = [f"sweep of {f.path}: {plural(result.members, 'member')} over "
             + ", ".join(f"{n} ({len(a)})" for n, a in f.slots.items())]
    lines += [f"  {_member(r)}" for r in result.rows]
    lines.append("by slot value (object's sets, how many members; fewest actuators):")
    lines += _summary_lines(result)
    lines.append(f"{plural(result.distinct, 'distinct hand')}: {result.analysed:,} analysed now, {result.skipped:,} "
                 f"found in {result.db}" + (f", {result.invalid:,} not hands" if result.invalid else "")
                 + f"; {result.seconds:.1f} s, {result.where}")
    return "\n".join(lines)


def sweep_json(result) -> dict:
    return {
        "family": result.family.path,
        "slots": {k: list(v) for k, v in result.family.slots.items()},
        "members": result.rows,
        "summary": result.summary(),
        "complete": result.complete,
        "table": str(result.db),
        "stats": {"members": result.members, "distinct": result.distinct, "analysed": result.analysed,
                  "skipped": result.skipped, "invalid": result.invalid, "seconds": round(result.seconds, 3),
                  "where": result.where},
    }


def sweep_markdown(result) -> str:
    names = list(result.family.slots)
    lines = [f"# Sweep of {result.family.path}", "", "| " + " | ".join([*names, "set", "dim", "status",
                                                                        "fewest actuators", "hash"]) + " |",
             "|" + "---|" * (len(names) + 5)]
    for r in result.rows:
        cells = [r["params"][n] for n in names]
        cells += ([r["error"].splitlines()[0], "", "not a hand", "", ""] if r["error"] else
                  [f"`{r.get('set')}`", str(r.get("dim")), str(r.get("status")),
                   "—" if r.get("actuators") is None else str(r["actuators"]), r["hash"]])
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join([*lines, "", "By slot value:", "", *(x.strip() and f"- {x.strip()}" for x in _summary_lines(result))])


def sweep_plot(result, path: str) -> None:
    """The summary drawn (SVG, PNG or PDF): one panel per slot, a bar per value stacked by the
    object's sets among its members (one colour per set throughout), the fewest actuators that
    control the object written over each bar ('k = —' where no member is controlled)."""
    from ..errors import require

    require("matplotlib", "--plot", path)
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    summary = result.summary()
    sets = list(dict.fromkeys(k for per in summary.values() for s in per.values() for k in s["sets"]))
    colours = [colormaps["tab20"](i) for i in range(20)]
    rows = max(1, len(sets))  # the legend, one set a line, below the panels
    fig = Figure(figsize=(max(5.0, 2.6 * len(summary)), 3.4 + 0.2 * rows))
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(2, len(summary), height_ratios=[3.0, 0.2 * rows + 0.2])
    axes = [fig.add_subplot(grid[0, i]) for i in range(len(summary))]
    top = max((s["members"] for per in summary.values() for s in per.values()), default=1) or 1
    for ax, (name, per) in zip(axes, summary.items()):
        values = list(per)
        xs = range(len(values))
        bottom = [0] * len(values)
        for i, key in enumerate(sets):
            heights = [per[v]["sets"].get(key, 0) for v in values]
            ax.bar(xs, heights, bottom=bottom, color=colours[i % len(colours)], label=key)
            bottom = [b + h for b, h in zip(bottom, heights)]
        for x, v in zip(xs, values):
            k = per[v]["fewest_actuators"]
            ax.annotate(f"k = {'—' if k is None else k}", (x, bottom[x]), xytext=(0, 2), textcoords="offset points",
                        ha="center", va="bottom", fontsize=8)
        ax.set_xticks(list(xs), [v or "(empty)" for v in values], fontsize=8)
        ax.set_ylim(0, top * 1.25)
        ax.set_title(name, fontsize=9)
    axes[0].set_ylabel("members, by the object's set")
    legend = fig.add_subplot(grid[1, :])
    legend.axis("off")
    if sets:
        legend.legend(*axes[0].get_legend_handles_labels(), loc="upper left", fontsize=7, frameon=False,
                      title="the object's set; k over a bar: the fewest actuators that control one of its members",
                      title_fontsize=7.5)
    fig.suptitle(f"sweep of {Path(result.family.path).name}: object sets and fewest actuators k by slot value",
                 fontsize=10)
    save_figure(fig, path)
