"""The numeric work runs its linear algebra on one thread, whatever the environment.

The certificate and the schemes survey solve many small dense problems (SVDs
and least squares of about 100×100). A multi-threaded BLAS spends more time
waking and spinning threads than computing on them: measured on a 2-core
machine under load, an `analyze` took 35 s with OpenBLAS's default threads and
2.6 s with one. So the entry points of the numeric work limit the BLAS and
OpenMP pools to one thread for their duration (threadpoolctl), and restore
them afterwards: the user's own numpy code keeps its settings.
"""

from __future__ import annotations

from functools import wraps


def single_threaded():
    """Decorator: run the function with BLAS limited to one thread."""

    def wrap(fn):
        @wraps(fn)
        def run(*args, **kwargs):
            from threadpoolctl import threadpool_limits

            with threadpool_limits(limits=1):  # ~0.1 ms; nested limits restore theirs in turn
                return fn(*args, **kwargs)

        return run

    return wrap
