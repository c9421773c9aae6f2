"""The numeric work runs its linear algebra on one thread, whatever the environment.

The certificate and the schemes survey solve many small dense problems (SVDs
and least squares of about 100×100). A multi-threaded BLAS spends more time
waking and spinning threads than computing on them: measured on a 2-core
machine under load, an `analyze` took 35 s with OpenBLAS's default threads and
2.6 s with one. So the numeric work limits the BLAS and OpenMP pools to one
thread for its duration (threadpoolctl), and restores them afterwards: the
user's own numpy code keeps its settings. threadpoolctl limits the pools of the
libraries loaded when the limit is set, so numpy is imported first: a caller
that may not compute at all (`analyze --no-certificate`) enters `one_thread()`
only where it does.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from functools import wraps


@contextmanager
def one_thread() -> Iterator[None]:
    """BLAS limited to one thread inside the block, numpy (and so its BLAS) loaded first."""
    import numpy  # noqa: F401  # its BLAS, loaded now, is what the limit holds
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):  # ~0.1 ms; nested limits restore theirs in turn
        yield


def single_threaded():
    """Decorator: run the function with BLAS limited to one thread."""

    def wrap(fn):
        @wraps(fn)
        def run(*args, **kwargs):
            with one_thread():
                return fn(*args, **kwargs)

        return run

    return wrap
