"""Real models answered at their own posture (issue 22's goals): `dexgroup analyze MODEL --posture
random:1` within 1 s of CPU, and `dexgroup schemes shadow_hand_right.urdf --minimal` within 5 s.

Each command runs as a fresh process (the user's time: start-up, the import, the derivation, the
certificate at the witnesses and at the model's geometry), interleaved over the models, N runs
after one that is not counted; the median CPU time of the process (user + system, `resource` of
the children) and its wall time. The processes write their bytecode to a private folder (as an
installed package has its own), even where PYTHONDONTWRITEBYTECODE is set: compiling dexgroup's
modules on every run costs half a second, which no installed copy pays.
Then, in this process, where the time of one analysis goes (warm: each stage once after a first
run that fills the caches).

    python benchmarks/bench_posture.py [N]      (default 3)"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
REAL = REPO / "tests" / "models" / "real"
MODELS = REPO / "tests" / "models"
ANALYZE = [REAL / "allegro_hand_right.urdf", REAL / "leap_hand_right.urdf", REAL / "robel_dclaw.urdf",
           REAL / "shadow_hand_right.urdf", MODELS / "allegro_like.xml",
           MODELS / "loops" / "adaptive_2f.xml", MODELS / "loops" / "weld_4bar.xml"]  # closed loops: graph hands


def run(args: list[str], env: dict) -> tuple[float, float]:
    """Wall and CPU seconds of `dexgroup ARGS` as a fresh process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "dexgroup.cli", *args], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 1):
        raise SystemExit(f"dexgroup {' '.join(args)} failed:\n{done.stderr}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def commands() -> list[tuple[str, list[str]]]:
    out = [(f"analyze {p.name} --posture random:1", ["analyze", str(p), "--posture", "random:1"]) for p in ANALYZE]
    out.append(("schemes shadow_hand_right.urdf --minimal", ["schemes", str(REAL / "shadow_hand_right.urdf"),
                                                            "--minimal"]))
    return out


def stages(path: Path) -> list[tuple[str, float]]:
    """CPU seconds of each stage of one analysis in this process, warm."""
    import dexgroup
    from dexgroup.analysis.model import at_model
    from dexgroup.certificate.certify import certify

    def cpu(f):
        c = time.process_time()
        out = f()
        return out, time.process_time() - c

    dexgroup.analyze(dexgroup.load(path, posture="random:1"))  # warm: the caches of the rules and the lattice
    hand, t_load = cpu(lambda: dexgroup.load(path, posture="random:1"))
    _, t_derive = cpu(lambda: dexgroup.analyze(hand, certificate=False))
    cert, t_cert = cpu(lambda: certify(hand))
    _, t_model = cpu(lambda: at_model(hand, frozenset(), cert))
    return [("import at the posture", t_load), ("derivation", t_derive), ("certificate at the witnesses", t_cert),
            ("certificate at the model", t_model)]


def main(n: int = 3) -> None:
    table = commands()
    times: dict[str, list[tuple[float, float]]] = {name: [] for name, _ in table}
    with tempfile.TemporaryDirectory() as cache:
        env = {**{k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"},
               "PYTHONPYCACHEPREFIX": cache, "OPENBLAS_NUM_THREADS": "1"}
        for name, args in table:
            run(args, env)  # not counted: writes the bytecode
        for _ in range(n):  # interleaved: a change of the machine's load falls on every command alike
            for name, args in table:
                times[name].append(run(args, env))
    for name, _ in table:
        wall = statistics.median(w for w, _ in times[name])
        cpu = statistics.median(c for _, c in times[name])
        print(f"{name:48s} CPU {cpu:6.2f} s  wall {wall:6.2f} s  (median of {n})")
    for p in ANALYZE:
        print(f"{p.name}: " + ", ".join(f"{what} {t:.3f} s" for what, t in stages(p)))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
