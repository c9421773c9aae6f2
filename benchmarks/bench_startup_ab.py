"""Cold start of the command line, this work tree against another commit, in one run.

Each side is laid out as an installed package (the code with its data folders) in a temporary
directory from `git archive`, put first on PYTHONPATH, with its own bytecode folder
(PYTHONPYCACHEPREFIX, filled by a first run of each command) and PYTHONDONTWRITEBYTECODE unset,
so that both start as an installed package does, whatever the environment sets. The commands
run as fresh processes, the two sides in turn within each round, so that a change in the
machine's load touches both alike. Prints the median wall and CPU time (user + system of the
child) and the least CPU time of each. The commands: `check` and `analyze --no-certificate`
of catalog hands (goals under 0.25 s of CPU), and `check` of a synthetic file of 5,000
fingers (948 kB; goal under 2 s).

    .venv/bin/python benchmarks/bench_startup_ab.py REF [REPEAT]     # e.g. main, 7
"""

from __future__ import annotations

import io
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from hands import fingers_hand

ROOT = Path(__file__).resolve().parent.parent
HANDS = ROOT / "catalogs/hands"
DATA = ("grammar", "rules", "catalogs")  # the package's data subpackages (pyproject's package-dir)


def _tree(ref: str, into: Path) -> Path:
    """The package of commit `ref` laid out as installed: into/dexgroup."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", ref], check=True, capture_output=True).stdout
    src = into / "src"
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(src, filter="data")
    shutil.copytree(src / "engine", into / "pkg/dexgroup")
    for d in DATA:
        shutil.copytree(src / d, into / "pkg/dexgroup" / d)
    return into / "pkg"


def _once(args: list[str], env: dict) -> tuple[float, float]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(args, env=env, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    ref = sys.argv[1]
    repeat = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    folder = Path(tempfile.mkdtemp(prefix="dexgroup-ab-"))
    try:
        long_file = folder / "5000F.hand"
        long_file.write_text(fingers_hand(5000), encoding="utf-8")
        commands = {
            "check 5F-21axes": ["check", str(HANDS / "5F-21axes.hand")],
            **{f"analyze --no-certificate {h}": ["analyze", "--no-certificate", str(HANDS / f"{h}.hand")]
               for h in ("2F-2RR", "3F-2UR1RR", "5F-21axes")},
            f"check {long_file.stat().st_size / 1024:.0f} kB": ["check", str(long_file)],
        }
        base = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        stash = subprocess.run(["git", "-C", str(ROOT), "stash", "create"], check=True, capture_output=True,
                               text=True).stdout.strip()  # the work tree as it is, uncommitted changes too
        sides = {ref: ref, "this tree": stash or "HEAD"}
        envs = {}
        for k, (name, commit) in enumerate(sides.items()):
            pkg = _tree(commit, folder / f"side{k}")
            envs[name] = {**base, "PYTHONPATH": str(pkg), "PYTHONPYCACHEPREFIX": str(folder / f"bytecode{k}"),
                          "OPENBLAS_NUM_THREADS": "1"}
            for args in commands.values():  # writes the side's bytecode
                _once([sys.executable, "-m", "dexgroup.cli", *args], envs[name])
        rows = [(label, name) for label in commands for name in envs]
        runs: dict = {row: [] for row in rows}
        for _ in range(repeat):
            for label, name in rows:
                runs[(label, name)].append(_once([sys.executable, "-m", "dexgroup.cli", *commands[label]], envs[name]))
        print(f"{'command':40} {'tree':12} {'wall (s)':>9} {'CPU (s)':>8} {'best CPU':>9}")
        for label, name in rows:
            wall = statistics.median(w for w, _ in runs[(label, name)])
            cpu = [c for _, c in runs[(label, name)]]
            print(f"{label:40} {name:12} {wall:9.3f} {statistics.median(cpu):8.3f} {min(cpu):9.3f}")
        print(f"(medians of {repeat} runs; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the end)")
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
