"""A real Dask cluster for the tests that distribute work: two worker processes, one thread
each, started once per module that asks for it and always closed (no process is left behind)."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed", reason="the design extra (Dask) is not installed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=50) as c:
        yield c
