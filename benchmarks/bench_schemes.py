"""Step 5 at scale: classify all C(21, 12) = 293,930 schemes of the 21-axis hand.

Prints the symbolic enumeration's time, the whole CLI run's time, the numeric
baseline's time (per-finger cached spans of each locked subset, then one batched
SVD over all schemes) and their ratio. Goals (issue 5): enumeration under 0.5 s,
CLI under 1 s, at least 5× faster than the baseline.
"""

from __future__ import annotations

import subprocess
import sys
import time
from importlib import resources
from pathlib import Path

import numpy as np

import dexgroup
from dexgroup.schemes import numeric_baseline, survey

HAND = Path(str(resources.files("dexgroup.catalogs.hands"))) / "5F-21axes.hand"


def main() -> None:
    h = dexgroup.load(HAND)
    k = dexgroup.mobility(h).M
    t = time.perf_counter()
    s = survey(h, k)
    t_sym = time.perf_counter() - t
    t = time.perf_counter()
    dims = numeric_baseline(h, k)
    t_num = time.perf_counter() - t
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "dexgroup.cli", "schemes", str(HAND)], capture_output=True, check=True)
    t_cli = time.perf_counter() - t
    print(f"{HAND.name}: {s.total} schemes of {k} axes; {s.controlling} control the object "
          f"(numeric baseline: {int(np.sum(dims == 0))})")
    print(f"  symbolic enumeration   {t_sym:8.2f} s   (goal < 0.5 s)")
    print(f"  whole CLI run          {t_cli:8.2f} s   (goal < 1 s)")
    print(f"  numeric baseline       {t_num:8.2f} s")
    print(f"  ratio baseline/symbolic {t_num / t_sym:7.2f}×   (goal ≥ 5×)")


if __name__ == "__main__":
    main()
