"""How `dexgroup import` scales: synthetic URDF hands of n fingers (4 revolute joints each,
fingers round the palm at distinct angles), median wall and CPU time of the import (parse,
kinematics at 8 configurations, relations, .hand text, parse back, witness check) per n,
and how the CPU time grew from the size before. Then the real hands of tests/models/real,
when it is beside the repository.

    python benchmarks/bench_import.py [N ...]      (default 2 4 8 16 32 64)"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

from dexgroup.models.importer import import_model

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "tests" / "models" / "real"  # the real hands' URDFs, with their licences (MANIFEST.md)


def synthetic(n: int) -> str:
    out = ['<robot name="synthetic">', '<link name="palm"/>']
    for f in range(n):
        parent = "palm"
        for k in range(4):
            link = f"f{f}_l{k}"
            axis = "0 0 1" if k == 0 else "0 1 0"
            origin = f'xyz="{0.05 * (f + 1):.3f} {0.01 * f:.3f} 0" rpy="0 0 {0.3 * f:.3f}"' if k == 0 else 'xyz="0 0 0.04"'
            out += [f'<link name="{link}"/>',
                    f'<joint name="f{f}_j{k}" type="revolute"><parent link="{parent}"/><child link="{link}"/>'
                    f'<origin {origin}/><axis xyz="{axis}"/><limit lower="-0.5" upper="1.2"/></joint>']
            parent = link
        out += [f'<link name="f{f}_tip"/>', f'<joint name="f{f}_tipj" type="fixed"><parent link="{parent}"/>'
                f'<child link="f{f}_tip"/><origin xyz="0.004 0 0.03"/></joint>']
    return "\n".join(out + ["</robot>"])


def timed(path: Path, repeats: int) -> tuple[float, float]:
    """Median wall and CPU seconds of importing `path`."""
    walls, cpus = [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        import_model(path)
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return statistics.median(walls), statistics.median(cpus)


def main(sizes=(2, 4, 8, 16, 32, 64), repeats=3) -> None:
    with tempfile.TemporaryDirectory() as d:
        before = None
        for n in sizes:
            walls, cpus = [], []
            for r in range(repeats):
                p = Path(d) / f"h{n}-{r}.urdf"  # a new path each time: no cache (witness, geometry) is reused
                p.write_text(synthetic(n))
                w, c = timed(p, 1)
                walls.append(w)
                cpus.append(c)
            wall, cpu = statistics.median(walls), statistics.median(cpus)
            growth = f", CPU ×{cpu / before[1]:.2f} for ×{n / before[0]:g} fingers" if before else ""
            print(f"{n:3d} fingers ({4 * n:3d} joints): wall {wall:6.3f} s, CPU {cpu:6.3f} s{growth}")
            before = (n, cpu)
    if REAL is not None:
        for p in sorted(REAL.glob("*.urdf")):
            wall, cpu = timed(p, repeats)
            print(f"{p.name:28s} wall {wall:6.3f} s, CPU {cpu:6.3f} s")


if __name__ == "__main__":
    main(tuple(int(a) for a in sys.argv[1:]) or (2, 4, 8, 16, 32, 64))
