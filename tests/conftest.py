"""The quick loop, `pytest -m "not slow"`, leaves out the cases marked `slow` where they are
defined (`@pytest.mark.slow`, or `pytest.param(..., marks=pytest.mark.slow)` for some of a
test's parameters); the default `pytest` (what CI runs) runs them all.

A case is slow when it takes about half a second or more on the idle machine, as a full run
measures it (`pytest --durations=0`). So that the marks cannot go stale silently, a run ends
with a line for each case its own timing contradicts: not marked, yet over SLOW_CPU seconds of
CPU; marked, yet under QUICK_CPU. A report, never a failure: timings on a shared machine are
noise. CPU time (the process's and its children's), because the wall time under load is two
to three times the idle one, and the CPU time less so; a case's own, without the fixtures it
shares with others (module- or session-scoped), which whichever case comes first sets up.
"Unmark it?" is asked only of a case marked on its own: a module marked slow as a whole
(`pytestmark`) is slow by what its cases share, a browser or a cluster, whose CPU runs in a
process that outlives the case and that no clock here sees.

The run keeps its JSON caches (parsed rule files, the contact catalog) in a folder of its own,
removed at its end: no test depends on what another checkout or an earlier run cached, and the
user's cache does not gain a file for every temporary rule file of every run.
"""

import os
import shutil
import tempfile

import pytest

SLOW_CPU = 2.0  # four times the mark's half second: a loaded machine and a case that warms a cache cost more
QUICK_CPU = 0.1

_cpu: dict[str, float] = {}
_shared: dict[str, float] = {}  # of that, in setting up fixtures it shares with other cases
_cache: dict[str, str | None] = {}
_marked: set[str] = set()
_own: set[str] = set()  # marked on the case itself, not through its module or class
_passed: set[str] = set()


def pytest_configure(config):
    _cache["was"] = os.environ.get("DEXGROUP_CACHE_DIR")
    _cache["dir"] = os.environ["DEXGROUP_CACHE_DIR"] = tempfile.mkdtemp(prefix="dexgroup-tests-cache-")


def pytest_unconfigure(config):
    shutil.rmtree(_cache.pop("dir"), ignore_errors=True)
    was = _cache.pop("was")
    if was is None:
        os.environ.pop("DEXGROUP_CACHE_DIR", None)
    else:
        os.environ["DEXGROUP_CACHE_DIR"] = was


def _now() -> float:
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    _shared[item.nodeid] = 0.0
    start = _now()
    yield
    _cpu[item.nodeid] = _now() - start - _shared[item.nodeid]
    if item.get_closest_marker("slow"):
        _marked.add(item.nodeid)
    if any(m.name == "slow" for m in item.own_markers):
        _own.add(item.nodeid)


@pytest.hookimpl(hookwrapper=True)
def pytest_fixture_setup(fixturedef, request):
    start = _now()
    yield
    if fixturedef.scope != "function" and _shared:
        _shared[next(reversed(_shared))] += _now() - start  # the case being set up is the last one keyed


def pytest_runtest_logreport(report):
    if report.when == "call" and report.passed:
        _passed.add(report.nodeid)


def pytest_terminal_summary(terminalreporter):
    ran = {k: v for k, v in _cpu.items() if k in _passed}
    unmarked = [k for k, v in ran.items() if k not in _marked and v > SLOW_CPU]
    marked = [k for k, v in ran.items() if k in _own and v < QUICK_CPU]
    for cases, what in ((unmarked, f"not marked slow, took over {SLOW_CPU} s of CPU: mark it?"),
                        (marked, f"marked slow, took under {QUICK_CPU} s of CPU: unmark it?")):
        for k in sorted(cases, key=lambda k: -ran[k]):
            terminalreporter.write_line(f"slow mark: {k} {what} ({ran[k]:.2f} s)")
