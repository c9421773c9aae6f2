"""Caches do not grow with the number of hands analysed: what is memoised per hand lives in the
run (the Engine, a survey's memo) or in a bounded cache, so a process that analyses many hands,
as a design sweep does, keeps a bounded amount of them."""

from __future__ import annotations

import gc
import sys
import tracemalloc
from pathlib import Path

import pytest

import dexgroup

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from random_hands import random_hand  # noqa: E402  (the generated hands live with the benchmarks)

WARM, HALF = 1000, 500  # hands analysed before tracing (the bounded caches fill), then twice HALF traced


def _analyse(first: int, count: int) -> float:
    """Analyse hands first, … of the generated corpus; the memory allocated while tracing and
    still alive after them, in MB."""
    for i in range(first, first + count):
        a = dexgroup.analyze(dexgroup.loads(random_hand(19, i)), certificate=False)
        assert a.result is not None
    gc.collect()
    return tracemalloc.get_traced_memory()[0] / 1e6 if tracemalloc.is_tracing() else 0.0


@pytest.mark.slow
def test_two_thousand_generated_hands_leave_a_bounded_amount_behind():
    """After the bounded caches have filled, the next 500 hands leave about as much as they
    replace (measured: 7.5 MB after 300 hands, 7.7 MB after 1,000; a cache that kept every hand,
    as the knowledge base's did, left about 40 kB a hand)."""
    _analyse(0, WARM)
    tracemalloc.start()
    try:
        first = _analyse(WARM, HALF)
        second = _analyse(WARM + HALF, HALF)
    finally:
        tracemalloc.stop()
    assert second - first < 2.0 and second < 15.0, f"{first:.1f} MB after {HALF} hands, {second:.1f} MB after {2 * HALF}"
