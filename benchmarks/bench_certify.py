"""Settling a singular grasp: `schemes --certify` on 4F-4RRR-level (issue 15).

Prints, as medians of REPEAT runs with wall and CPU time:
- the local analysis (`higher_order.analyze_chains`) of one locked pair at one witness,
  against the sampling survey it replaces (SURVEY_POINTS Gauss–Newton projections);
- `certify_failing` over the 66 pairs (three seeds each, with the grasp classes);
- the whole CLI run `dexgroup schemes 4F-4RRR-level.hand --certify`.
Goal: the CLI run in seconds (under 10 s), where the sampling survey took minutes.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from importlib import resources
from pathlib import Path

import numpy as np

import dexgroup
from dexgroup.certificate.certify import SURVEY_POINTS, closed_chain
from dexgroup.certificate.higher_order import analyze_chains
from dexgroup.certificate.numeric import SURVEY_SCALE
from dexgroup.actuation.schemes import certify_failing, survey
from dexgroup.certificate.witness import make_witness

HAND = Path(str(resources.files("dexgroup.catalogs.hands"))) / "4F-4RRR-level.hand"
REPEAT = 3


def timed(run) -> tuple[float, float]:
    walls, cpus = [], []
    for _ in range(REPEAT):
        w, c = time.perf_counter(), time.process_time()
        run()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return statistics.median(walls), statistics.median(cpus)


def main() -> None:
    hand = dexgroup.load(HAND)
    cc = closed_chain(hand, make_witness(hand, 0), frozenset({"A1:u1", "A3:u3"}))

    def sampling():
        rng = np.random.default_rng(1000)
        for _ in range(SURVEY_POINTS):
            theta = cc.sample(rng, SURVEY_SCALE)
            if theta is not None:
                cc.object_tangent(theta)

    for label, run in [("local analysis, one pair, one seed", lambda: analyze_chains(cc.chains)),
                       ("sampling survey it replaces", sampling)]:
        wall, cpu = timed(run)
        print(f"{label:<40} {wall * 1e3:8.1f} ms wall {cpu * 1e3:8.1f} ms CPU")

    def settle():
        s = survey(hand, 2)
        certify_failing(s)
        assert s.controlling == 66

    wall, cpu = timed(settle)
    print(f"{'survey + certify_failing, 66 pairs':<40} {wall:8.2f} s wall  {cpu:8.2f} s CPU")

    def cli():
        subprocess.run([sys.executable, "-m", "dexgroup.cli", "schemes", str(HAND), "--certify"],
                       check=True, capture_output=True)

    walls = []
    for _ in range(REPEAT):
        t = time.perf_counter()
        cli()
        walls.append(time.perf_counter() - t)
    print(f"{'dexgroup schemes --certify (CLI)':<40} {statistics.median(walls):8.2f} s wall (goal < 10 s)")


if __name__ == "__main__":
    main()
