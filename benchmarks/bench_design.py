"""`dexgroup design`'s speed (issue 23): the search's two kinds of work per worker, the speed-up
of two Dask workers over one, and the whole command.

Prints, for the problem `design --target 'G(z)' --fingers 3 --max-joints 2` (the whole joint
and contact vocabulary):
- candidates per second per worker: `work.evaluate` (first-order checks, the set by the rules
  from the shared finger sets, the fewest actuators of a match) over the search's first
  CANDIDATES candidates, in this process, finger sets derived beforehand (as the search does,
  once per bucket); CPU time, median of REPEAT;
- certified designs per second: `work.certify` (the analysis with its scheme, certificate
  included) over the first CERTIFIED matches; CPU time, median of REPEAT;
- one worker against two: the same tasks (the candidates in tasks of `search.TASK`, then the
  certificates) on a LocalCluster of one worker and of two, one process and one thread each,
  after a warm-up run on each (imports, the finger sets cached in the workers); wall time,
  median of REPEAT, and the workers' CPU time (mean per run): where the machine's other work
  leaves the workers less than a core each, the cores they got say why. Goal: two at least
  1.6× one;
- the whole command, in a fresh process, with --workers 1 and --workers 2: wall and CPU time
  of the process (CPU of the parent only: the workers' is their own). Goal: within 30 s.

The machine is shared: the load average is printed with the figures.

    python benchmarks/bench_design.py          # everything
    python benchmarks/bench_design.py cluster  # without the whole command's runs
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time
from itertools import islice

from dexgroup.design import work
from dexgroup.design.cluster import DaskExecutor, Executor
from dexgroup.design.search import TASK, Problem, Search, palm_directions
from dexgroup.design.space import Vocabulary

TARGET = "G(z)"
CANDIDATES = 192  # two rounds of the search
CERTIFIED = 12
REPEAT = 3


def candidates() -> list[str]:
    """The search's first CANDIDATES candidates, finger sets derived (as `Search.run` does)."""
    voc = Vocabulary(max_joints=2, palm=palm_directions(work.target_term(TARGET)))
    s = Search(Problem(TARGET, (3, 3), voc))
    s._survey()
    return [text for text, _, _ in islice(s._candidates(), CANDIDATES)]


def median_time(run, clock) -> float:
    times = []
    for _ in range(REPEAT):
        t = clock()
        run()
        times.append(clock() - t)
    return statistics.median(times)


def tasks(texts: list[str]) -> list[tuple]:
    return [(texts[i : i + TASK], TARGET, True) for i in range(0, len(texts), TASK)]


def per_worker(texts: list[str]) -> list[tuple]:
    ex = Executor()
    cpu = median_time(lambda: ex.map(work.evaluate, tasks(texts)), time.process_time)
    outcomes = [o for out in ex.map(work.evaluate, tasks(texts)) for o in out]
    matched = [(t, o) for t, o in zip(texts, outcomes) if o[0] == "target" and o[1] is not None][:CERTIFIED]
    certs = [(t, TARGET, tuple(o[2]), None) for t, o in matched]
    cert_cpu = median_time(lambda: ex.map(work.certify, certs), time.process_time)
    print(f"candidates per second per worker: {len(texts) / cpu:.0f} ({len(texts)} candidates, {cpu:.2f} s CPU, "
          f"{sum(o[0] == 'target' for o in outcomes)} matching the target)")
    print(f"certified designs per second: {len(certs) / cert_cpu:.1f} ({len(certs)} designs, {cert_cpu:.2f} s CPU)")
    return certs


def speed_up(texts: list[str], certs: list[tuple]) -> None:
    walls = {}
    for n in (1, 2):
        with DaskExecutor(workers=n) as ex:
            def run(ex=ex):
                ex.map(work.evaluate, tasks(texts))
                ex.map(work.certify, certs)

            run()  # warm-up: imports, finger sets cached in the workers
            before = sum(ex.client.run(time.process_time).values())
            walls[n] = median_time(run, time.perf_counter)
            cpu = (sum(ex.client.run(time.process_time).values()) - before) / REPEAT
        print(f"  {n} worker{'s' * (n > 1)}: {walls[n]:.2f} s wall, {cpu:.2f} s CPU in the workers "
              f"({cpu / walls[n]:.2f} cores busy)")
    print(f"two workers against one: {walls[1] / walls[2]:.2f}× (goal 1.6×)")


def command() -> None:
    for n in (1, 2):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "dexgroup.cli", "design", "--target", TARGET, "--fingers", "3",
                        "--max-joints", "2", "--workers", str(n), "--format", "json"], check=True,
                       stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
        print(f"design --target '{TARGET}' --fingers 3 --max-joints 2 --workers {n}: {wall:.1f} s wall, "
              f"{cpu:.1f} s CPU (goal 30 s)")


def main() -> None:
    sys.stdout.reconfigure(line_buffering=True)
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    texts = candidates()
    certs = per_worker(texts)
    speed_up(texts, certs)
    if "cluster" not in sys.argv[1:]:
        command()
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
