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
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

from bench_startup import _once, interleaved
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
        interleaved([(label, name, [sys.executable, "-m", "dexgroup.cli", *args], envs[name])
                     for label, args in commands.items() for name in envs], repeat, "tree", 12)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
