"""Benchmarks: analysis per catalog hand (warm), the CLI's cold start, verify per hand,
analyze with its certificate per hand (and where its time goes), analysis of many fingers,
and check of long files.

    python benchmarks/bench.py            # all
    python benchmarks/bench.py analyze    # one part: analyze cold verify certified fingers files

Goals (issue 3): under 50 ms per hand for the derivation, warm; under 0.5 s for
the CLI's cold start, on a 2-core machine. Issue 12: `analyze` with its
certificate under 1 s per catalog hand; `analyze --no-certificate` of N fingers
(four revolutes, the last three parallel, a point contact) polynomial in N and
under 1 s at 20; `check` linear in the file's size, a 1 MB file under 2 s.
Numbers, not assertions: the test suite never times anything. CPU time is
reported beside wall time, since the machine is shared.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from importlib import resources
from pathlib import Path

import dexgroup
from dexgroup.api import analyze
from dexgroup.certificate.certify import certify
from dexgroup.derivation.engine import derive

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


def _timed(fn):
    """(wall, CPU) seconds of one call."""
    w, c = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w, time.process_time() - c


def _cli(*args) -> tuple[float, float]:
    """(wall, CPU) seconds of one cold CLI run in a fresh process (median of 3 by wall)."""
    runs = []
    for _ in range(3):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        w = time.perf_counter()
        subprocess.run([sys.executable, "-m", "dexgroup.cli", *args], capture_output=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        runs.append((time.perf_counter() - w, after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime))
    return sorted(runs)[1]


def bench_certified() -> None:
    """`dexgroup analyze FILE` with its certificate, cold, per catalog hand (goal < 1 s)."""
    print("analyze with its certificate per hand (whole CLI, cold; median of 3)")
    print(f"  {'hand':<22} {'wall':>8} {'CPU':>8} {'goal':>8}")
    for p in HANDS:
        wall, cpu = _cli("analyze", str(p))
        print(f"  {p.stem:<22} {wall:>7.2f}s {cpu:>7.2f}s {'ok' if cpu < 1 else 'MISSED':>8}")
    print("where its CPU time goes, in a fresh process per hand: start-up (imports, rule tables), then analyze;")
    print("member: the two-way membership by sampling, the identification's (part of identify) or a proved set's:")
    print(f"  {'hand':<22} {'start-up':>9} {'analyze':>8} {'certify':>8} {'identify':>9} {'member':>8} {'rest':>6}")
    for p in HANDS:
        out = subprocess.run([sys.executable, __file__, "_split", str(p)], capture_output=True, text=True, check=True)
        print(out.stdout, end="")


def _split(path: str) -> None:
    """One hand's analyze with its certificate, split: the certificate, the identification, the
    two-way membership by sampling (the identification's, identify._membership, which is part of
    `identify`, and a proved set's, certificate.membership.check_membership, which is not), and the rest
    (derivation, step dimensions, actuation lines)."""
    from dexgroup import cli  # noqa: F401  (lazy in analyze)
    from dexgroup.naming import identify, learn
    from dexgroup.certificate import certify as certificate, membership
    from dexgroup.rulebook.files import default_rules

    default_rules()
    start = time.process_time()  # the process's CPU time so far: interpreter, imports, rule tables
    spent = {"certify": 0.0, "identify": 0.0, "membership": 0.0, "proved membership": 0.0}

    def timed(module, name, key):
        real = getattr(module, name)

        def run(*a, **kw):
            t = time.process_time()
            try:
                return real(*a, **kw)
            finally:
                spent[key] += time.process_time() - t

        setattr(module, name, run)

    timed(certificate, "certify", "certify")
    timed(identify, "identify", "identify")
    timed(identify, "_membership", "membership")
    timed(membership, "check_membership", "proved membership")
    h = dexgroup.load(path)
    t = time.process_time()
    analyze(h)
    total = time.process_time() - t
    rest = total - spent["certify"] - spent["identify"] - spent["proved membership"]
    member = spent["membership"] + spent["proved membership"]
    print(f"  {Path(path).stem:<22} {start:>8.2f}s {total:>7.2f}s {spent['certify']:>7.2f}s {spent['identify']:>8.2f}s"
          f" {member:>7.2f}s {rest:>5.2f}s")


def _finger_files(sizes):
    """(N, path) of a hand of N four-revolute fingers each, written to a temporary folder."""
    from hands import fingers_hand

    with tempfile.TemporaryDirectory() as d:
        for n in sizes:
            path = os.path.join(d, f"{n}F.hand")
            with open(path, "w") as f:
                f.write(fingers_hand(n))
            yield n, path


def bench_fingers(sizes=(4, 6, 8, 10, 12, 16, 20)) -> None:
    """analyze --no-certificate of N fingers of four revolutes (goal: polynomial, < 1 s at 20)."""
    print("analyze --no-certificate of N fingers (four revolutes, last three parallel, point contact; cold caches)")
    for n, path in _finger_files(sizes):
        h = dexgroup.load(path)
        wall, cpu = _timed(lambda: analyze(h, certificate=False))
        print(f"  {n:>3} fingers {wall:>7.2f}s wall {cpu:>7.2f}s CPU")


def bench_files(sizes=(500, 1000, 2500, 5000)) -> None:
    """`dexgroup check` of long files (goal: linear in the size, 1 MB under 2 s)."""
    print("dexgroup check of long files (whole CLI, cold; median of 3)")
    for n, path in _finger_files(sizes):
        wall, cpu = _cli("check", path)
        kb = os.path.getsize(path) / 1024
        goal = ("ok" if cpu < 2 else "MISSED") if kb > 900 else ""  # the goal: about 1 MB in under 2 s
        print(f"  {n:>5} fingers {kb:>7.0f} kB {wall:>7.2f}s wall {cpu:>7.2f}s CPU  {cpu / kb * 1e3:6.2f} ms/kB  {goal}")


PARTS = {"analyze": bench_analyze, "cold": bench_cold_start, "verify": bench_verify, "certified": bench_certified,
         "fingers": bench_fingers, "files": bench_files}

if __name__ == "__main__":
    if sys.argv[1:2] == ["_split"]:
        _split(sys.argv[2])
    else:
        for name in sys.argv[1:] or list(PARTS):
            PARTS[name]()
