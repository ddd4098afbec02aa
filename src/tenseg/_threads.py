"""How many BLAS threads the dense LAPACK calls of the statics may use.

Dense factorisations of a few hundred or thousand rows run slower, not
faster, with several BLAS threads on a small or shared machine: the threads
fight over the cores and the caches (measured in ``benchmarks/bench_statics.py``:
a dense SVD of the 500-stage tower took 8-17x longer with 2 OpenBLAS threads
than with 1 on a shared 2-core machine).  :func:`blas_threads` limits the BLAS
pool to one thread for problems of at most :data:`SINGLE_THREAD_MAX_SIZE`
rows and leaves it alone above.

``size`` is the order of the dense square problem, or, for the tall blocks
of the sparse methods (``n x p`` with ``p`` a few dozen columns: the Lanczos
basis of ARPACK, the Ritz vectors, the QR and SVD of a block), its width
``p``: such a block is memory-bound whatever its height, and threads only add
overhead (``benchmarks/bench_stability_threads.py``: the sparse stability of the
500-stage tower took 4-14x longer with 2 threads than with 1).
:func:`sparse_blas_threads` is the limit for sparse factorisations and
solves (SuperLU's dense kernels work on supernodes a few dozen wide) and for
the iterations around them: one thread.

The environment variable ``TENSEG_BLAS_THREADS`` overrides the choice:
``TENSEG_BLAS_THREADS=0`` (or ``auto``) keeps the rule above, a positive
integer fixes the number of threads for every statics call, and ``none``
never touches the BLAS pool (the library's own setting, e.g.
``OPENBLAS_NUM_THREADS``, applies).  The limit is set with ``threadpoolctl``
for the duration of one call and restored afterwards; the BLAS libraries are
found once (a :class:`threadpoolctl.ThreadpoolController` made on first use,
so that entering the limit costs microseconds, not the milliseconds of a
fresh library scan).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["ENV_VAR", "SINGLE_THREAD_MAX_SIZE", "blas_threads", "sparse_blas_threads",
           "thread_limit"]

#: Environment variable that overrides the thread choice (see the module notes).
ENV_VAR = "TENSEG_BLAS_THREADS"

#: Largest matrix dimension (or block width) run with a single BLAS thread under the default
#: rule.
SINGLE_THREAD_MAX_SIZE = 8000

_CONTROLLER: list[Any] = []  # the ThreadpoolController, made on first use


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


def _controller() -> Any:
    if not _CONTROLLER:
        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:  # pragma: no cover - threadpoolctl is a dependency
            _CONTROLLER.append(None)
        else:
            # numpy's and scipy's BLAS are loaded by now (the statics import scipy.linalg)
            import scipy.linalg  # noqa: F401

            _CONTROLLER.append(ThreadpoolController())
    return _CONTROLLER[0]


@contextmanager
def blas_threads(size: int) -> Iterator[None]:
    """Context in which BLAS uses :func:`thread_limit` ``(size)`` threads."""
    limit = thread_limit(size)
    controller = None if limit is None else _controller()
    if controller is None:
        yield
        return
    with controller.limit(limits=limit, user_api="blas"):
        yield


def sparse_blas_threads() -> Any:
    """Context for sparse factorisations, solves and the block iterations around them.

    One BLAS thread (unless ``TENSEG_BLAS_THREADS`` says otherwise): their
    dense work is a few dozen columns wide.
    """
    return blas_threads(1)
