"""Benchmarks: analysis per catalog hand (warm), the CLI's cold start, and verify per hand.

    python benchmarks/bench.py            # all
    python benchmarks/bench.py analyze    # one part

Goals (issue 3): under 50 ms per hand for the derivation, warm; under 0.5 s for
the CLI's cold start, on a 2-core machine. Numbers, not assertions: the test
suite never times anything.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from importlib import resources
from pathlib import Path

import dexgroup
from dexgroup.analysis import analyze
from dexgroup.certificate import certify
from dexgroup.derive import derive

HANDS = sorted(Path(str(resources.files("dexgroup.catalogs.hands"))).glob("*.hand"))


def best_of(fn, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def bench_analyze() -> None:
    print("analysis per hand (derivation with step dimensions; warm = after one run)")
    print(f"  {'hand':<22} {'derive':>10} {'analyze':>10} {'goal':>8}")
    for p in HANDS:
        h = dexgroup.load(p)
        analyze(h, certificate=False)  # warm: imports, grammar, witness and dimension caches
        d = best_of(lambda: derive(h))
        a = best_of(lambda: analyze(h, certificate=False))
        print(f"  {p.stem:<22} {d * 1e3:>8.1f}ms {a * 1e3:>8.1f}ms {'ok' if a < 0.05 else 'MISSED':>8}")


def bench_cold_start() -> None:
    hand = str(HANDS[0])
    for args in (["--help"], ["check", hand]):
        times = []
        for _ in range(5):
            t = time.perf_counter()
            subprocess.run([sys.executable, "-m", "dexgroup.cli", *args], capture_output=True, check=True)
            times.append(time.perf_counter() - t)
        print(f"CLI cold start, dexgroup {' '.join(args[:1])}: median {statistics.median(times):.3f} s (goal < 0.5 s)")


def bench_verify() -> None:
    print("verify per hand (certificate: 3 seeds, witness, survey, grasp classes; cold caches)")
    for p in HANDS:
        h = dexgroup.load(p)
        t = time.perf_counter()
        c = certify(h)
        print(f"  {p.stem:<22} {time.perf_counter() - t:>7.2f} s   finite dim {c.finite_dim}")


PARTS = {"analyze": bench_analyze, "cold": bench_cold_start, "verify": bench_verify}

if __name__ == "__main__":
    for name in sys.argv[1:] or list(PARTS):
        PARTS[name]()
