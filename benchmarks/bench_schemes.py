"""Step 5 at scale: classify all C(21, 12) = 293,930 schemes of the 21-axis hand.

Prints the survey's time (the counting programme over the fingers, then the
rules on the schemes it finds mobile), the whole CLI run's time, the numeric
baseline's time (each finger's excluded twists cached per locked subset, then
one batched eigen-decomposition over all schemes) and their ratio. Both start
from the same warm state: hand parsed, rules loaded, witness drawn; neither
reuses the other's per-finger work. Each is the best of REPEAT runs, with its
caches cleared between runs. Goals (issue 5): enumeration under 0.5 s, CLI
under 1 s, at least 5× faster than the baseline. Then `--size all` (every K from 0 to 21)
as a whole CLI run: the median CPU of three fresh processes.

    python benchmarks/bench_schemes.py          # 5F-21axes, then the hands of 5 to 9 fingers
    python benchmarks/bench_schemes.py scale 9  # only the scale part, up to 9 fingers
    python benchmarks/bench_schemes.py graphs   # graph hands: a spread joint, loops, a mimic

Scale (issue 12): hands of n − 1 index-like fingers and a five-axis thumb
(`hands.scheme_hand`, 5F is 5F-21axes' structure and 9F the 37-axis hand),
each surveyed at K = M in a fresh process: CPU time and peak memory (max RSS)
per size, the number of classes, and the numeric baseline's where it fits.
Goals: the 37-axis hand under 2 s of CPU and 300 MB; the whole CLI on
5F-21axes under 0.5 s wall; the survey at least 5× the baseline. Peak memory is
the child's own high-water mark (VmHWM): its ru_maxrss would keep the
benchmark's own, inherited across fork and exec.
"""

from __future__ import annotations

import subprocess
import sys
import time
from importlib import resources
from pathlib import Path

import numpy as np

import dexgroup
from baseline import numeric_baseline
from dexgroup.actuation.schemes import survey

HAND = Path(str(resources.files("dexgroup.catalogs.hands"))) / "5F-21axes.hand"


REPEAT = 5


def _best(run, clear, clock=time.process_time) -> tuple[float, object]:
    """The best of REPEAT runs, in CPU time by default (the machine is shared: wall time
    measures the neighbours too)."""
    best, out = float("inf"), None
    for _ in range(REPEAT):
        clear()
        t = clock()
        out = run()
        best = min(best, clock() - t)
    return best, out


def _clear() -> None:
    """Forget every per-hand result the survey memoises, but not the witness or the rules
    (what each survey's own run keeps, its `_Rules`, goes with it)."""
    from dexgroup.derivation import hand_terms
    from dexgroup.actuation import programme

    for f in (programme._options, hand_terms.joint_term, hand_terms.contact_term):
        f.cache_clear()


_ONE = """
import resource, sys, time
sys.path.insert(0, {bench!r})
from hands import scheme_hand
import dexgroup
h = dexgroup.loads(scheme_hand({n}))
k = dexgroup.mobility(h).M
from dexgroup.actuation.schemes import survey
from dexgroup.rulebook.files import default_rules
from dexgroup.certificate.witness import make_witness
default_rules(), make_witness(h, 0)
def peak_kb():
    # this process image's own peak (VmHWM): ru_maxrss keeps the parent's from before exec
    try:
        with open("/proc/self/status") as f:
            return next(int(x.split()[1]) for x in f if x.startswith("VmHWM:"))
    except (OSError, StopIteration):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
rss0 = peak_kb()
t = time.process_time()
if {baseline}:
    from baseline import numeric_baseline
    dims = numeric_baseline(h, k)
    out = (int((dims == 0).sum()), 0, 0)
else:
    s = survey(h, k)
    out = (s.controlling, len(s.failing()), len(s.classes))
cpu = time.process_time() - t
print(len(h.axes()), k, cpu, rss0 / 1024, peak_kb() / 1024, *out)
"""


def scale(up_to: int = 9) -> None:
    """Each size in a fresh process, so that its peak memory is its own."""
    bench = str(Path(__file__).resolve().parent)
    print("scale: n − 1 index fingers and a thumb, K = M; CPU of the survey (witness and rules warm), peak RSS")
    print(f"  {'n':>2} {'J':>3} {'K':>3} {'schemes':>16} {'control':>16} {'CPU':>8} {'peak':>8}"
          f" {'classes':>8} {'baseline':>9}")
    for n in range(5, up_to + 1):
        def run(baseline: bool):
            r = subprocess.run([sys.executable, "-c", _ONE.format(bench=bench, n=n, baseline=baseline)],
                               capture_output=True, text=True)
            return r.stdout.split() if r.returncode == 0 else None

        got = run(False)
        if got is None:
            print(f"  {n:>2} failed")
            continue
        J, K, cpu, _, rss, ctrl, classes, products = got
        base = run(True) if n <= 5 else None  # 6F already holds 2^25 masks: the baseline stops here
        ratio = f"{float(base[2]) / float(cpu):8.1f}×" if base else "       —"
        from math import comb

        print(f"  {n:>2} {J:>3} {K:>3} {comb(int(J), int(K)):>16,} {int(ctrl):>16,} {float(cpu):>7.2f}s"
              f" {float(rss):>6.0f}MB {classes:>8} {ratio:>9}")


def main() -> None:
    from dexgroup.rulebook.files import default_rules
    from dexgroup.certificate.witness import make_witness

    h = dexgroup.load(HAND)
    k = dexgroup.mobility(h).M
    default_rules(), make_witness(h, 0)
    t_sym, s = _best(lambda: survey(h, k), _clear)
    t_num, dims = _best(lambda: numeric_baseline(h, k), _clear)
    t_cli, _ = _best(lambda: subprocess.run([sys.executable, "-m", "dexgroup.cli", "schemes", str(HAND)],
                                            capture_output=True, check=True), lambda: None, time.perf_counter)
    print(f"{HAND.name}: {s.total} schemes of {k} axes; {s.controlling} control the object "
          f"(numeric baseline: {int(np.sum(dims == 0))})")
    print(f"  survey (enumeration)    {t_sym:8.3f} s CPU (goal < 0.5 s; {s.rigid} rigid at first order,"
          f" {len(s.classes)} classes derived by the rules)")
    print(f"  whole CLI run           {t_cli:8.3f} s   (goal < 0.5 s wall, start-up included)")
    print(f"  numeric baseline        {t_num:8.3f} s CPU")
    print(f"  ratio baseline/survey   {t_num / t_sym:8.2f}×   (goal ≥ 5×)")
    print(f"  --size all, whole CLI   {_size_all_cpu():8.3f} s CPU (median of 3; every K from 0 to 21)")


def _size_all_cpu(runs: int = 3) -> float:
    """`dexgroup schemes 5F-21axes.hand --size all` in fresh processes: the median of their CPU
    time (user + system of the child, start-up included)."""
    import resource
    from statistics import median

    def cpu() -> float:
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime

    out = []
    for _ in range(runs):
        t = cpu()
        subprocess.run([sys.executable, "-m", "dexgroup.cli", "schemes", str(HAND), "--size", "all"],
                       capture_output=True, check=True)
        out.append(cpu() - t)
    return median(out)


GRAPHS = Path(__file__).resolve().parent.parent / "tests" / "models" / "graphs"


def graphs() -> None:
    """Hands that are not serial fingers (a spread joint, a four-bar loop, a mimic across
    fingers): the survey at K = M and `--minimal`, CPU with the witness and rules warm, the
    best of REPEAT (each hand's caches, units included, cleared between runs)."""
    from dexgroup.actuation.schemes import minimal
    from dexgroup.certificate.witness import make_witness
    from dexgroup.hand.units import units
    from dexgroup.rulebook.files import default_rules

    def clear() -> None:
        _clear()
        units.cache_clear()

    print("graphs: survey at K = M and --minimal, CPU (witness and rules warm)")
    for name in ("spread3", "spread-mimic", "four-bar", "five-bar", "bridge"):
        h = dexgroup.load(GRAPHS / f"{name}.hand")
        k = dexgroup.mobility(h).M
        default_rules(), make_witness(h, 0)
        t_k, s = _best(lambda h=h, k=k: survey(h, k), clear)
        t_min, m = _best(lambda h=h: minimal(h), clear)
        fewest = f"K = {m.size}, {m.controlling} control" if m is not None else "none controls"
        print(f"  {name:<13} {len(units(h))} units  K = M = {k}: {s.total:>3} schemes {t_k:6.3f} s;"
              f"  --minimal ({fewest}) {t_min:6.3f} s")


if __name__ == "__main__":
    if sys.argv[1:2] == ["scale"]:
        scale(int(sys.argv[2]) if len(sys.argv) > 2 else 9)
    elif sys.argv[1:2] == ["graphs"]:
        graphs()
    else:
        main()
        scale()
        graphs()
