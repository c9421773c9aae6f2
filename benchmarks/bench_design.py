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
  after a warm-up run on each (imports, the finger sets cached in the workers), the REPEAT runs
  interleaved with those of this process: the wall time (median), and what depends less on the
  machine's other work, the CPU time (mean per run) of each worker process, of its tasks alone
  (their thread's), and of this process (client, scheduler, nannies). Two figures follow from
  the CPU: the ceiling of the speed-up on an idle machine (the CPU of the same tasks in this
  process, or on one worker, over the busiest of two workers': what the wall ratio is when
  each worker has a core), and the work (both workers' CPU over this process's: what
  distributing costs). Each is the median of the repetitions' ratios. Goal: two at least 1.6× one;
- the whole command, in a fresh process, with --workers 1 and --workers 2: wall and CPU time
  of the process (CPU of the parent only: the workers' is their own). Goal: within 30 s.

The machine is shared: the load average is printed with the figures.

    python benchmarks/bench_design.py          # everything
    python benchmarks/bench_design.py cluster  # without the whole command's runs (2 minutes idle)
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time
from collections import defaultdict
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
    """The rates per worker, in this process; the certificates' tasks."""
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


def timed(fn, *args):
    """fn(*args), with the thread's CPU time it took and the process it ran in."""
    t = time.thread_time()
    out = fn(*args)
    return out, time.thread_time() - t, os.getpid()


def speed_up(texts: list[str], certs: list[tuple]) -> None:
    """The repetitions interleave this process, one worker and two, so that a change of the
    machine's load between them touches all three alike; the ratios are medians of the
    repetitions' ratios."""
    jobs = [(work.evaluate, *a) for a in tasks(texts)] + [(work.certify, *a) for a in certs]
    runs: dict = {n: defaultdict(list) for n in (0, 1, 2)}
    with DaskExecutor(workers=1) as one, DaskExecutor(workers=2) as two:
        for ex in (one, two):
            ex.map(timed, jobs)  # warm-up: imports, the finger sets cached in the workers
        for _ in range(REPEAT):
            t = time.thread_time()  # this thread's: the clusters' threads here are not the tasks' work
            [fn(*a) for fn, *a in jobs]
            runs[0]["cpu"].append(time.thread_time() - t)
            for n, ex in ((1, one), (2, two)):
                before, p, t = ex.client.run(time.process_time), time.process_time(), time.perf_counter()
                out = ex.map(timed, jobs)
                runs[n]["wall"].append(time.perf_counter() - t)
                runs[n]["parent"].append(time.process_time() - p)
                runs[n]["workers"].append(sorted(c - before[w] for w, c in ex.client.run(time.process_time).items()))
                per: dict = defaultdict(float)
                for _, c, pid in out:
                    per[pid] += c
                runs[n]["tasks"].append(sorted(per.values()))
    here = statistics.median(runs[0]["cpu"])
    print(f"those tasks ({len(jobs)}) in this process: {here:.2f} s CPU (median of {REPEAT})")
    for n in (1, 2):
        r = runs[n]
        mean = [statistics.mean(x) for x in zip(*r["workers"])]
        inner = [statistics.mean(x) for x in zip(*r["tasks"])]
        print(f"  {n} worker{'s' * (n > 1)}: {statistics.median(r['wall']):.2f} s wall; CPU per worker "
              + ", ".join(f"{c:.2f} s" for c in mean) + " (in its tasks " + ", ".join(f"{c:.2f} s" for c in inner)
              + f"); {statistics.mean(r['parent']):.2f} s in this process (client, scheduler, nannies); means per run")

    def ratio(f) -> float:
        return statistics.median(f(k) for k in range(REPEAT))

    wall = ratio(lambda k: runs[1]["wall"][k] / runs[2]["wall"][k])
    print(f"two workers against one, wall: {wall:.2f}× at a load of {os.getloadavg()[0]:.1f} (goal 1.6×)")
    print(f"two workers, by CPU: ceiling {ratio(lambda k: runs[0]['cpu'][k] / runs[2]['workers'][k][-1]):.2f}× this "
          f"process and {ratio(lambda k: runs[1]['workers'][k][-1] / runs[2]['workers'][k][-1]):.2f}× one worker "
          f"(their CPU over the busiest worker's), work {ratio(lambda k: sum(runs[2]['workers'][k]) / runs[0]['cpu'][k]):.2f}× "
          f"this process's (both workers' CPU over it; in their tasks "
          f"{ratio(lambda k: sum(runs[2]['tasks'][k]) / runs[0]['cpu'][k]):.2f}×)")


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
