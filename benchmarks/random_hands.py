"""Random structured hands, and the share of each status dexgroup gives them.

    python benchmarks/random_hands.py                 # the fixed corpus: 300 hands, seed 2026
    python benchmarks/random_hands.py --count 40      # its first 40 hands
    python benchmarks/random_hands.py --show 17       # print hand 17's .hand text
    python benchmarks/random_hands.py --json out.json # every hand's status, expression, dimension

The hands are drawn in the style of real ones, not uniformly: each finger is one of

- a planar finger: two or three flexion revolutes about parallel axes;
- a knuckle plus flexion: a revolute about the palm normal z (or a spread direction), then
  two flexion revolutes about parallel axes perpendicular to it;
- a finger on a screw base: a prismatic, helical or cylindrical joint along z, then one or
  two flexion revolutes;
- a spherical-base finger: a universal knuckle then a flexion revolute;

with a point contact with friction, a soft finger, or (sometimes) a frictionless point
contact with its normal. Two fingers are often opposed (their flexion axes declared
parallel), or share the palm's x or y. The corpus is fixed by its seed: hand i is drawn
from `numpy.random.default_rng((seed, i))`, so a subset is the start of the whole.

Each hand is analysed as `dexgroup analyze` does (derivation, certificate, and where
no rule proves the set, the identification of `dexgroup.naming.identify`); the script prints the
share of each status, the median time per hand, and the hands that failed to load.
Numbers, not assertions: the test suite never runs this.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections import Counter

import numpy as np

CONTACTS = (("point-with-friction", 0.45), ("soft-finger", 0.4), ("point-without-friction", 0.15))


def _finger(rng, i: int, flex: str, decl: list[str]) -> list[str]:
    """The lines of finger i, whose flexion axes are along `flex` (declared by the caller)."""
    kind = rng.choice(["planar", "knuckle", "screw", "universal"], p=[0.35, 0.35, 0.2, 0.1])
    lines = []
    if kind == "planar":
        n = int(rng.integers(2, 4))
        names = ["A", "B", "D"][:n]
        for k, p in enumerate(names):
            d = flex if k == 0 else f"{'vw'[k - 1]}{i}"
            lines.append(f"revolute {p}{i} along {d}")
            if k:
                decl.append(f"parallel {flex} {d}")
    elif kind == "knuckle":
        knuckle = "z" if rng.random() < 0.7 else f"k{i}"
        lines.append(f"revolute K{i} along {knuckle}")
        lines.append(f"revolute A{i} along {flex}")
        lines.append(f"revolute B{i} along v{i}")
        decl += [f"parallel {flex} v{i}", f"perpendicular {flex} {knuckle}"]
    elif kind == "screw":
        base = rng.choice(["prismatic", "helical", "cylindrical"])
        if base == "prismatic":
            lines.append(f"prismatic E{i} along z")
        elif base == "helical":
            lines.append(f"helical E{i} along z pitch {rng.choice(['0.004', '0.01', f'h{i}'])}")
        else:
            lines.append(f"cylindrical E{i} along z")
        lines.append(f"revolute A{i} along {flex}")
        if rng.random() < 0.5:
            lines.append(f"revolute B{i} along v{i}")
            decl.append(f"parallel {flex} v{i}")
        if rng.random() < 0.7:
            decl.append(f"perpendicular {flex} z")
    else:
        lines.append(f"universal A{i} along z, {flex}")
        lines.append(f"revolute B{i} along v{i}")
        decl += [f"parallel {flex} v{i}", f"perpendicular {flex} z"]
    names, weights = zip(*CONTACTS)
    contact = rng.choice(names, p=weights)
    if contact == "point-without-friction":
        normal = rng.choice([f"n{i}", "z", flex])
        lines.append(f"contact C{i} {contact} normal {normal}")
    else:
        lines.append(f"contact C{i} {contact}")
    return lines


def random_hand(seed: int, i: int) -> str:
    """Hand i of the corpus drawn with `seed`, as `.hand` text."""
    rng = np.random.default_rng((seed, i))
    n = int(rng.choice([2, 3, 4], p=[0.3, 0.45, 0.25]))
    decl: list[str] = []
    fingers, flexes = [], []
    for k in range(1, n + 1):
        r = rng.random()
        if k > 1 and r < 0.4:  # opposed to (or beside) an earlier finger: parallel flexion axes
            flex = f"u{k}"
            decl.append(f"parallel u{k} {flexes[int(rng.integers(len(flexes)))]}")
        elif r < 0.55:
            flex = str(rng.choice(["x", "y"]))
        else:
            flex = f"u{k}"
        flexes.append(flex)
        fingers.append(_finger(rng, k, flex, decl))
    # Drop relations made trivial by a palm direction (`parallel x x`), keep the order.
    seen, rels = set(), []
    for d in decl:
        words = d.split()
        if words[0] == "parallel" and words[1] == words[2]:
            continue
        if words[0] == "perpendicular" and words[1] == words[2]:
            continue
        if d not in seen:
            seen.add(d)
            rels.append(d)
    body = [f'hand "random-{seed}-{i}" {{']
    for k, lines in enumerate(fingers, 1):
        body.append(f"    finger {k} {{ " + "  ".join(lines) + " }")
    body += [f"    {r}" for r in rels]
    body.append("}")
    return "\n".join(body) + "\n"


def run(seed: int, count: int, verbose: bool = False, refute: bool = False) -> list[dict]:
    from dexgroup.api import analyze
    from dexgroup.errors import DexgroupError
    from dexgroup.language.parser import parse_text

    out = []
    for i in range(count):
        text = random_hand(seed, i)
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            hand = parse_text(text, f"random-{seed}-{i}.hand")
            a = analyze(hand)
        except DexgroupError as e:
            out.append({"index": i, "status": "invalid", "error": str(e).splitlines()[0]})
            continue
        row = {"index": i, "status": a.status, "expression": str(a.result), "dim": a.dim,
               "finite_dim": a.certificate.finite_dim, "tangent_dim": a.certificate.tangent_dim,
               "wall": time.perf_counter() - t0, "cpu": time.process_time() - c0}
        ident = getattr(a, "identification", None)
        if ident is not None:
            row["named"] = str(ident.name) if ident.name is not None else None
            row["searched"] = ident.searched
            if ident.suggestion is not None:
                row["suggested"] = ident.suggestion.verdict
            if refute and ident.status == "identified":
                # A finer finite check than the identification's: other seeds, more samples.
                from dexgroup.certificate.compare import compare
                from dexgroup.certificate.certify import object_term

                c = compare(object_term(hand), ident.name, hand, seeds=(5, 6), samples=5)
                row["finer_check"] = c.verdict
        out.append(row)
        if verbose:
            print(f"  {i:4d} {row['status']:<11} dim {row['dim']}  {row.get('named') or row['expression']}"
                  f"{'  finer check: ' + row['finer_check'] if 'finer_check' in row else ''}", flush=True)
    return out


def report(rows: list[dict]) -> str:
    shares = Counter(r["status"] for r in rows)
    n = len(rows)
    lines = [f"{n} random hands"]
    for status in ("proved", "identified", "unnamed", "unresolved", "contradicted", "invalid"):
        if shares.get(status):
            lines.append(f"  {status:<12} {shares[status]:4d}  {100 * shares[status] / n:5.1f}%")
    for status, k in shares.items():
        if status not in ("proved", "identified", "unnamed", "unresolved", "contradicted", "invalid"):
            lines.append(f"  {status:<12} {k:4d}  {100 * k / n:5.1f}%")
    timed = [r for r in rows if "wall" in r]
    if timed:
        lines.append(f"  per hand: median {statistics.median(r['wall'] for r in timed):.2f} s wall, "
                     f"{statistics.median(r['cpu'] for r in timed):.2f} s CPU; worst {max(r['wall'] for r in timed):.1f} s")
    finer = Counter(r["finer_check"] for r in rows if "finer_check" in r)
    if finer:
        lines.append("  identified, against a finer finite check (seeds 5, 6; 5 samples each way): "
                     + ", ".join(f"{k} {v}" for k, v in sorted(finer.items())))
    sugg = Counter(r["suggested"] for r in rows if "suggested" in r)
    if sugg:
        lines.append("  rules proposed for identified sets, property-checked: " + ", ".join(f"{k} {v}" for k, v in sorted(sugg.items())))
    dims = Counter((r["status"], r["dim"]) for r in timed if r["status"] != "proved")
    if dims:
        lines.append("  not proved, by dimension: " + ", ".join(f"{s} dim {d}: {k}" for (s, d), k in sorted(dims.items())))
    return "\n".join(lines)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--show", type=int, help="print one hand's text and stop")
    ap.add_argument("--json", help="write every hand's row to this file")
    ap.add_argument("-v", "--verbose", action="store_true")
    ap.add_argument("--refute", action="store_true", help="check every identified set again, finer (slower)")
    args = ap.parse_args(argv)
    if args.show is not None:
        sys.stdout.write(random_hand(args.seed, args.show))
        return
    rows = run(args.seed, args.count, args.verbose, args.refute)
    print(report(rows))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
