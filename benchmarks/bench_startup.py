"""Cold start of the command line: `dexgroup check` and `analyze --no-certificate` of
catalog hands, and the whole `dexgroup schemes 5F-21axes.hand`, each a fresh process, as a
user types them.

Prints, per command, the median wall time and the median CPU time (user + system of the
child) over REPEAT runs, and the least CPU time (the run the machine's other work disturbed
least), the rows taken in turn within each round so that a change in the
machine's load touches them all alike. Each command runs

- with Python's bytecode of every module at hand (`bytecode`), as an installed package
  runs: pip compiles it at install time, and an editable install writes it at first use;
- with dexgroup's own modules compiled from source at every start (`source`), as an
  editable install runs where PYTHONDONTWRITEBYTECODE is set; the libraries keep their
  bytecode.

Each uses a private bytecode folder (PYTHONPYCACHEPREFIX) in a temporary directory, so the
work tree is left as it is. `analyze` also runs with the parsed rule tables' JSON cache
turned off (DEXGROUP_CACHE_DIR=""), which parses the tables with Lark every run. The goals
(issue 12): check and analyze --no-certificate under 0.25 s, schemes 5F-21axes under 0.5 s
wall. The machine is shared, so compare figures of one run, and read CPU time as well as
wall time.

    .venv/bin/python benchmarks/bench_startup.py [REPEAT]
"""

from __future__ import annotations

import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HANDS = ["2F-2RR", "3F-2UR1RR", "5F-21axes"]
DEXGROUP = [sys.executable, "-m", "dexgroup.cli"]


def _once(args: list[str], env: dict) -> tuple[float, float]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(args, env=env, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def interleaved(rows: list[tuple[str, str, list[str], dict]], repeat: int, kind: str, width: int) -> None:
    """Run the rows (label, kind, command, environment) in turn, `repeat` rounds, and print each
    one's median wall and CPU time and its least CPU time."""
    runs: dict[int, list[tuple[float, float]]] = {i: [] for i in range(len(rows))}
    for _ in range(repeat):
        for i, (_, _, args, env) in enumerate(rows):
            runs[i].append(_once(args, env))
    print(f"{'command':40} {kind:{width}} {'wall (s)':>9} {'CPU (s)':>8} {'best CPU':>9}")
    for i, (label, mode, _, _) in enumerate(rows):
        wall = statistics.median(w for w, _ in runs[i])
        cpu = [c for _, c in runs[i]]
        print(f"{label:40} {mode:{width}} {wall:9.3f} {statistics.median(cpu):8.3f} {min(cpu):9.3f}")
    print(f"(medians of {repeat} runs; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the end)")


def _environments(folder: str) -> dict[str, dict]:
    """`bytecode` and `source` (see the module's docstring), each with its own bytecode
    folder under `folder`, filled by a first run of the commands."""
    import dexgroup

    own = str(Path(dexgroup.__file__).resolve().parent)
    base = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    envs = {}
    for mode in ("bytecode", "source"):
        prefix = os.path.join(folder, mode)
        env = {**base, "OPENBLAS_NUM_THREADS": "1", "PYTHONPYCACHEPREFIX": prefix}
        for command in (["analyze", "--no-certificate"], ["schemes"]):  # writes the modules' bytecode
            _once(DEXGROUP + command + [str(ROOT / "catalogs/hands/5F-21axes.hand")], env)
        if mode == "source":  # dexgroup's own bytecode removed, and never written again
            shutil.rmtree(prefix + own)
            env["PYTHONDONTWRITEBYTECODE"] = "1"
        envs[mode] = env
    return envs


def main() -> None:
    repeat = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    folder = tempfile.mkdtemp(prefix="dexgroup-bytecode-")
    try:
        envs = _environments(folder)
        rows = [("python -c pass (the interpreter alone)", "", [sys.executable, "-c", "pass"], envs["bytecode"])]
        for mode, env in envs.items():
            for hand in HANDS:
                path = str(ROOT / "catalogs/hands" / f"{hand}.hand")
                rows.append((f"check {hand}", mode, DEXGROUP + ["check", path], env))
                for cache, e in (("", env), (", rule cache off", {**env, "DEXGROUP_CACHE_DIR": ""})):
                    rows.append((f"analyze --no-certificate {hand}", mode + cache,
                                 DEXGROUP + ["analyze", "--no-certificate", path], e))
            rows.append(("schemes 5F-21axes (whole CLI)", mode,
                         DEXGROUP + ["schemes", str(ROOT / "catalogs/hands/5F-21axes.hand")], env))
        interleaved(rows, repeat, "modules", 28)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
