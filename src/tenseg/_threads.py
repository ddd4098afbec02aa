"""How many BLAS threads the dense LAPACK calls of the statics may use.

Dense factorisations of a few hundred or thousand rows run slower, not
faster, with several BLAS threads on a small or shared machine: the threads
fight over the cores and the caches (measured in ``benchmarks/bench_statics.py``:
a dense SVD of the 500-stage tower took 8-17x longer with 2 OpenBLAS threads
than with 1 on a shared 2-core machine).  :func:`blas_threads` limits the BLAS
pool to one thread for problems of at most :data:`SINGLE_THREAD_MAX_SIZE`
rows and leaves it alone above.

The environment variable ``TENSEG_BLAS_THREADS`` overrides the choice:
``TENSEG_BLAS_THREADS=0`` (or ``auto``) keeps the rule above, a positive
integer fixes the number of threads for every statics call, and ``none``
never touches the BLAS pool (the library's own setting, e.g.
``OPENBLAS_NUM_THREADS``, applies).  The limit is set with ``threadpoolctl``
for the duration of one call and restored afterwards.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext

__all__ = ["ENV_VAR", "SINGLE_THREAD_MAX_SIZE", "blas_threads", "thread_limit"]

#: Environment variable that overrides the thread choice (see the module notes).
ENV_VAR = "TENSEG_BLAS_THREADS"

#: Largest matrix dimension factored with a single BLAS thread under the default rule.
SINGLE_THREAD_MAX_SIZE = 8000


def thread_limit(size: int) -> int | None:
    """Number of BLAS threads for a dense problem with ``size`` rows (``None``: no limit)."""
    raw = os.environ.get(ENV_VAR, "").strip().lower()
    if raw == "none":
        return None
    if raw not in ("", "0", "auto"):
        try:
            value = int(raw)
        except ValueError:
            value = 0
        if value > 0:
            return value
    return 1 if size <= SINGLE_THREAD_MAX_SIZE else None


@contextmanager
def blas_threads(size: int) -> Iterator[None]:
    """Context in which BLAS uses :func:`thread_limit` ``(size)`` threads."""
    limit = thread_limit(size)
    if limit is None:
        yield
        return
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        ctx = nullcontext()
    else:
        ctx = threadpool_limits(limits=limit, user_api="blas")
    with ctx:
        yield
