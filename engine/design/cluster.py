"""Where the search's batches run: in this process, or on a Dask cluster.

One code path for one machine and many: the search hands `Executor.map` a function of this
package and a list of argument tuples (texts and numbers), and gets the results back in order.
`workers=1` runs them here, one after the other, without importing Dask; `workers=N` starts a
`distributed.LocalCluster` of N worker processes with one thread each (the engine is pure
Python: threads would share one interpreter lock; Dask's workers limit BLAS to one thread),
without Dask's statistical profiler and memory monitor, whose threads wake every 10 and 100 ms
and cost each worker about 2 % of a core for the whole of its wall time, busy or not (measured:
3.3 % with both, 1.6 % without, at a load of 7; under load that time is long, so they cost a
worker several per cent more CPU than its tasks); `scheduler="tcp://HOST:8786"` uses a running
cluster, as it is configured. Dask is imported only here, and only then: it is an extra (`pip install
dexgroup[design]`), and the command line starts without it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any


class Executor:
    """Runs batches in this process."""

    workers = 1

    def map(self, fn: Callable, args: list[tuple]) -> list:
        return [fn(*a) for a in args]

    def as_completed(self, fn: Callable, args: list[tuple]) -> Iterator[tuple[int, Any]]:
        """(index, result) of each batch as it finishes (here: in order)."""
        for i, a in enumerate(args):
            yield i, fn(*a)

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def describe(self) -> str:
        return "in this process"


class DaskExecutor(Executor):
    """Runs batches on a Dask cluster: its own LocalCluster, or a running scheduler's."""

    def __init__(self, workers: int = 2, scheduler: str | None = None):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            from ..errors import DexgroupError

            raise DexgroupError("--workers and --scheduler run on Dask, which is not installed: "
                                "pip install 'dexgroup[design]'", label="missing-extra") from None
        self.cluster = None
        if scheduler is None:
            import dask

            with dask.config.set({"distributed.worker.profile.enabled": False}):  # the workers take the config
                # no dashboard; the scheduler's own HTTP routes on a free local port, not 8787, which
                # another cluster may hold (Dask would warn that it moved)
                self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                            memory_limit=0, dashboard_address=None, silence_logs=50,
                                            scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})
            self.client = Client(self.cluster)
        else:
            self.client = Client(scheduler, timeout=30)
        self.scheduler = scheduler
        self.workers = max(1, len(self.client.scheduler_info().get("workers", {})) or workers)

    def map(self, fn: Callable, args: list[tuple]) -> list:
        if not args:
            return []
        return self.client.gather(self._submit(fn, args))

    def as_completed(self, fn: Callable, args: list[tuple]):
        from distributed import as_completed

        futures = self._submit(fn, args)
        index = {f.key: i for i, f in enumerate(futures)}
        try:
            for f in as_completed(futures):
                yield index[f.key], f.result()
        finally:
            self.client.cancel([f for f in futures if not f.done()])

    def _submit(self, fn, args):
        return [self.client.submit(fn, *a, pure=False) for a in args]

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def describe(self) -> str:
        where = self.scheduler or "a local cluster"
        return f"{self.workers} worker{'s' * (self.workers != 1)} on {where}"


def executor(workers: int = 1, scheduler: str | None = None) -> Executor:
    """In this process for one worker and no scheduler, else on Dask."""
    if scheduler is None and workers <= 1:
        return Executor()
    return DaskExecutor(workers, scheduler)
