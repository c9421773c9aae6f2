"""Printers for `schemes`: the summary first, then the classes; JSON; the table of sizes.

They only read surveys (`dexgroup.schemes`). A class is described, never
expanded: its count, what escapes, one example scheme, and per finger the
locked subsets it chooses from (`--list` streams the schemes themselves).
"""

from __future__ import annotations

import json

from ..actuation.actuators import actuators_of
from ..derivation.steps import Status
from ..errors import require
from ..hand.model import Hand
from ..hand.units import units
from .caveats import warned_json, warned_text

LIMIT = 20  # classes printed by default (`--limit N`)


def plural(n: int, word: str, many: str | None = None) -> str:
    """'1 scheme', '2 schemes', '1,234 schemes'."""
    return f"{n:,} {word if n == 1 else many or word + 's'}"


def _how(o) -> str:
    if o.status == Status.PROVED:
        return "proved"
    if o.status == Status.BOUND:
        return "an outer bound (⊆): derived from the coupled fingers' uncoupled chains"
    if o.status == Status.CERTIFIED and o.bound:
        return (f"the certificate's, by the finite survey near the grasp, inside the outer bound of dim {o.tangent} (⊆)"
                " derived from the coupled fingers' uncoupled chains")
    if o.status == Status.CERTIFIED:
        return f"{o.verdict}; tangent space {o.tangent}-dimensional"
    if o.status == Status.RIGID:
        return "rigid at first order at the grasp"
    ident = o.identification
    if ident is not None:  # --certify: what the identification found for a failing unreduced class
        dim = f"{o.verdict}; tangent space {o.tangent}-dimensional; " if o.tangent is not None else ""
        if ident.status == Status.IDENTIFIED:
            return f"{dim}identified as {ident.name} by the certificate: numeric evidence, not a proof"
        if ident.status == Status.UNNAMED:
            return f"{dim}unnamed: {ident.reason}"
        if o.tangent is None:
            dim = "the dimension of its tangent space at the grasp, an upper bound; "
        return f"{dim}unresolved: {ident.reason}"
    return "unreduced; the dimension of its tangent space at the grasp, an upper bound" + (
        f"; the local analysis did not settle it: {o.verdict}" if o.verdict else "")


def _actuating(axes) -> str:
    return f"actuating {' '.join(axes)}" if axes else "actuating no axis"


def passive_joints(hand: Hand) -> list[str]:
    """The joints with no actuable axis, as a phrase each: 'the spherical joint S1'."""
    return [f"the {j.kind} joint {j.point}" for f in hand.fingers for j in f.joints if not j.axes()]


def too_few_axes(hand: Hand, k: int, n: int, among=None) -> str:
    """K = M, but the hand has only n actuable axes (or the line `among` n actuators): said plainly."""
    if among is not None:
        return (f"K = M = {k}, but `actuate {among.name}:` has only {plural(n, 'actuator')}; no scheme of {k} of them"
                f" exists (`--minimal` finds the fewest that control the object, `--size all` counts every K)")
    passive = passive_joints(hand)
    why = ""
    if passive:
        why = f": {', '.join(passive)} {'is' if len(passive) == 1 else 'are'} passive"
    return (f"K = M = {k}, but only {plural(n, 'axis', 'axes')} can be actuated{why}; no scheme of {k} axes exists "
            f"(`--minimal` finds the fewest actuators that control the object, `--size all` counts every K)")


def _units(k: int, among, actuated: bool = False) -> str:
    """'3 axes' ('3 actuated axes'), or for a survey among an `actuate` line's actuators '3 of
    its actuators'."""
    if among is None:
        return plural(k, "actuated axis", "actuated axes") if actuated else plural(k, "axis", "axes")
    return f"{plural(k, 'actuator')} of `actuate {among.name}:`"


def _choices(subsets) -> str:
    """One finger's part of a class: its locked subsets, as alternatives."""
    shown = [" ".join(sorted(s)) or "none" for s in subsets]
    return shown[0] if len(shown) == 1 else "{" + " | ".join(shown) + "}"


def describe(hand: Hand, c) -> str:
    """A class as the product it is: per finger (per unit of fingers that a coupling or a shared
    joint ties, "1+2") that locks something, what it locks."""
    parts = [f"{u.name}: {_choices(s)}" for u, s in zip(units(hand), c.per_finger) if any(s)]
    return "; ".join(parts) or "no axis locked"


def _header(hand: Hand, s, m, obj) -> list[str]:
    out = [f'hand "{hand.name}": {plural(s.total, "scheme")} of {_units(s.size, s.among, actuated=True)}'
           + (" (K = M, the structural mobility, as step 5 prescribes)" if s.size == m.M else "")]
    if obj is not None and obj != m.M:
        out.append(f"  note: the object's mobility is {obj}, not M = {m.M} (ε = {obj - m.M:+d}); "
                   + (f"the fingers have {m.M - obj} idle motions, so fewer than M actuators may control it"
                      " (`--minimal` finds how few)" if obj < m.M else "the grasp is more mobile than eq. (2) predicts"))
    if not s.complete:
        out.append(f"  INTERRUPTED: {s.rigid + s.derived:,} of {s.total:,} schemes classified; the counts below are partial")
    return out


@warned_text
def schemes_text(hand: Hand, s, m, obj: int | None = None, ascii: bool = False, limit: int = LIMIT) -> str:
    out = _header(hand, s, m, obj)
    failing = s.failing()
    fails = s.failing_total
    out.append(f"  summary: {s.controlling:,} control the object, {fails:,} do not"
               + (f", in {plural(len(failing), 'class', 'classes')} by what escapes" if failing else ""))
    derived_ok = s.controlling - s.rigid
    if s.controlling:
        out.append(f"  {s.controlling:,} control the object: {s.rigid:,} rigid at first order at the grasp (the fingers'"
                   f" excluded twists span all six directions)"
                   + (f", {derived_ok:,} more by the rules or the local analysis at the grasp" if derived_ok else ""))
    settled: dict[str, int] = {}
    for c in s.classes:
        if c.outcome.controls and c.outcome.status == Status.CERTIFIED:
            why = c.outcome.verdict.split(" (obstruction")[0]  # the numbers differ from class to class
            settled[why] = settled.get(why, 0) + c.count
    out += [f"    {n:,} by the local analysis at the grasp: {why}" for why, n in settled.items()]
    out.append(f"  {fails:,} do not" + (":" if failing else ""))
    items = list(failing.items())
    for term, classes in items[:limit]:
        count = sum(c.count for c in classes)
        o = classes[0].outcome
        verb = "leaves" if count == 1 else "leave"
        bound = "at most " if o.bound else ""
        out.append(f"    {plural(count, 'scheme')} {verb} {bound}{term.render(ascii)} uncontrolled (dim {o.dim}, {_how(o)}); "
                   f"e.g. {_actuating(classes[0].example())}")
    if len(items) > limit:
        rest = items[limit:]
        n = sum(c.count for _, cs in rest for c in cs)
        out.append(f"    … and {plural(len(rest), 'more class', 'more classes')} ({plural(n, 'scheme')});"
                   f" `--limit {len(items)}` shows them all")
    return "\n".join(out)


def _unc(o, ascii: bool) -> dict:
    unc = {"expression": o.term.render(ascii), "dim": o.dim, "status": o.status, **({"relation": "⊆"} if o.bound else {})}
    if o.tangent is not None:
        unc["tangent_dim"] = o.tangent
    if o.verdict:
        unc["verdict"] = o.verdict
    ident = o.identification
    if ident is not None:
        if ident.name is not None:
            unc["named"] = ident.name.render(ascii)
        unc["reason"] = ident.reason
    return unc


def _product(hand: Hand, c) -> dict:
    return {"count": c.count,
            "fingers": [{"finger": u.name, "choices": [sorted(x) for x in subsets]}
                        for u, subsets in zip(units(hand), c.per_finger)]}


def _mobility(m, obj) -> dict:
    return {**m.model_dump(), **({"object": obj} if obj is not None else {})}


@warned_json
def schemes_json(hand: Hand, s, m, obj: int | None = None, ascii: bool = False) -> dict:
    failing = [{"count": sum(c.count for c in classes),
                "uncontrollable": _unc(classes[0].outcome, ascii),
                "example": list(classes[0].example()),
                "products": [_product(hand, c) for c in classes]}
               for _, classes in s.failing().items()]
    return {
        "hand": hand.name,
        "mobility": _mobility(m, obj),
        "schemes": {
            "size": s.size,
            "total": s.total,
            "controlling": s.controlling,
            "rigid_at_first_order": s.rigid,
            "complete": s.complete,
            "failing": failing,
            "failing_total": s.failing_total,
            "settled": [{"actuated": list(c.example()), "count": c.count, "verdict": c.outcome.verdict}
                        for c in s.classes if c.outcome.controls and c.outcome.status == Status.CERTIFIED],
        },
    }


def stream_failing(s, write, ascii: bool = False) -> int:
    """`--list`: every failing scheme as one JSON line, in constant memory; returns how many."""
    n, last, unc = 0, None, ""
    for axes, o in s.failing_schemes():
        if o is not last:  # a class's schemes come together: its outcome is written out once
            last, unc = o, json.dumps(_unc(o, ascii), ensure_ascii=ascii)
        write('{"actuated": ' + json.dumps(list(axes)) + ', "uncontrollable": ' + unc + "}\n")
        n += 1
    return n


# -- the fewest actuators, and every size --------------------------------------------


@warned_text
def minimal_text(hand: Hand, s, m, obj, limit: int = LIMIT, among=None) -> str:
    if s is None and among is not None:
        return (f'hand "{hand.name}": no choice of the actuators of `actuate {among.name}:` controls the object, not'
                f' even all {len(among.axes)}')
    if s is None:
        return (f'hand "{hand.name}": no choice of actuated axes controls the object, not even all '
                f'{plural(len(hand.axes()), "axis", "axes")}')
    classes = sorted(s.controlling_classes(), key=lambda c: -c.count)
    of = "" if among is None else f" of `actuate {among.name}:` ({len(among.axes)}; a combined one counts as one)"
    out = [f'hand "{hand.name}": the fewest actuators{of} that control the object: K = {s.size}'
           f' (M = {m.M}{"" if obj is None else f", object mobility {obj}"})']
    out.append(f"  summary: {s.controlling:,} of the {plural(s.total, 'scheme')} of {_units(s.size, among)}"
               f" control it, in {plural(len(classes), 'class', 'classes')} (products of per-finger choices)")
    if not s.complete:
        out.append("  INTERRUPTED: the classes below are partial")
    for c in classes[:limit]:
        out.append(f"    {plural(c.count, 'scheme')} ({_how(c.outcome)}): {describe(hand, c)}; "
                   f"e.g. {_actuating(c.example())}")
    if len(classes) > limit:
        rest = classes[limit:]
        out.append(f"    … and {plural(len(rest), 'more class', 'more classes')}"
                   f" ({plural(sum(c.count for c in rest), 'scheme')}); `--limit {len(classes)}` shows them all")
    return "\n".join(out)


@warned_json
def minimal_json(hand: Hand, s, m, obj, among=None) -> dict:
    data = None
    if s is not None:
        classes = sorted(s.controlling_classes(), key=lambda c: -c.count)
        data = {"size": s.size, "controlling": s.controlling,
                "classes": [{**_product(hand, c), "outcome": c.outcome.status, "example": list(c.example())}
                            for c in classes]}
    return {"hand": hand.name, "mobility": _mobility(m, obj), "schemes": {"minimal": data},
            **({"among": among.name} if among is not None else {})}


@warned_text
def sizes_text(hand: Hand, surveys, m) -> str:
    among = surveys[0].among if surveys else None
    J = sum(len(actuators_of(hand, i, among)) for i in range(len(units(hand))))  # a coupled follower is none
    of = "actuated axes" if among is None else f"actuators of `actuate {among.name}:`"
    out = [f'hand "{hand.name}": how many schemes of K {of} control the object, K = 0 … {J} (M = {m.M})',
           f"  {'K':>3}  {'schemes':>14}  {'control':>14}  {'share':>7}"]
    for s in surveys:
        share = f"{s.controlling / s.total:7.1%}" if s.total else "      —"
        out.append(f"  {s.size:>3}  {s.total:>14,}  {s.controlling:>14,}  {share}"
                   + ("  ← the fewest" if s.controlling and not any(t.controlling for t in surveys[: s.size]) else ""))
    if surveys and not surveys[-1].complete:
        out.append("  INTERRUPTED: the table stops at the size being surveyed")
    return "\n".join(out)


@warned_json
def sizes_json(hand: Hand, surveys, m, obj) -> dict:
    return {"hand": hand.name, "mobility": _mobility(m, obj),
            "schemes": {"sizes": [{"size": s.size, "total": s.total, "controlling": s.controlling} for s in surveys]}}


def sizes_plot(hand: Hand, surveys, path: str, M: int | None = None) -> None:
    """How many schemes there are of each K and how many control the object, as bars (SVG, PNG or
    PDF): on a log scale where the counts span decades (a fewest K of 4 controlling schemes in
    116,280 has no height on a linear one), each controlling count written over its bar, the
    structural mobility M and the fewest K that control marked."""
    require("matplotlib", "--plot", path)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    ks = [s.size for s in surveys]
    total = [s.total for s in surveys]
    control = [s.controlling for s in surveys]
    fig = Figure(figsize=(7, 4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.bar([k - 0.2 for k in ks], total, width=0.4, color="#bbbbbb", label="schemes of K axes")
    ax.bar([k + 0.2 for k in ks], control, width=0.4, color="#4477aa", label="that control the object")
    positive = [n for n in total + control if n > 0]
    log = bool(positive) and max(positive) / min(positive) >= 100
    top = max(positive, default=1)
    if log:
        ax.set_yscale("log")
        ax.set_ylim(0.5, top * 40)  # room above the bars for their counts
    else:
        ax.set_ylim(0, top * 1.35)
    for k, n in zip(ks, control):
        if n:
            ax.annotate(f"{n:,}", (k + 0.2, n), xytext=(0, 2), textcoords="offset points", ha="center", va="bottom",
                        rotation=90, fontsize=7, color="#224466")
    fewest = next((s for s in surveys if s.controlling), None)
    if M is not None:
        ax.axvline(M, color="0.3", linestyle="--", linewidth=1, label=f"M = {M}, the structural mobility")
    if fewest is not None:
        ax.axvline(fewest.size, color="#aa3377", linestyle=":", linewidth=1.5,
                   label=f"fewest K = {fewest.size}: {fewest.controlling:,} of its {fewest.total:,} schemes control")
    ax.set_xlabel("K, actuated axes")
    ax.set_ylabel("schemes" + (" (log scale)" if log else ""))
    ax.set_xticks(ks)
    ax.legend(loc="upper left", fontsize=7.5, framealpha=0.9)
    ax.set_title(f"{hand.name}: schemes that control the object, by K", fontsize=10)
    save_figure(fig, path)


def save_figure(fig, path: str) -> None:
    """Write a figure of a `--plot` (SVG, PNG or PDF, by the suffix): laid out tight, SVG ids stable
    from run to run and its text kept as text, no date in its metadata."""
    from matplotlib import rc_context

    fig.tight_layout()
    with rc_context({"svg.hashsalt": "dexgroup", "svg.fonttype": "none"}):  # stable ids; text stays text
        fig.savefig(path, metadata={"Date": None} if path.endswith(".svg") else None)
