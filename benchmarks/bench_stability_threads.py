"""Stability and self-stress count of prism towers: BLAS threads as tenseg sets them against one.

    python benchmarks/bench_stability_threads.py            # 500 and 5,000 stages
    python benchmarks/bench_stability_threads.py --stages 500 2000 --repeat 5

One process, the settings interleaved in every repeat and rotated (so that the
load of a shared machine falls on all of them alike), with a pause before each
call (idle OpenBLAS threads spin for a while after a threaded call and would
slow the next one down):

- ``default``: nothing set; tenseg limits the BLAS pool itself
  (:mod:`tenseg._threads`: one thread for the sparse steps and narrow blocks);
- ``one``: the whole call under ``threadpoolctl.threadpool_limits(1)``, as
  ``OPENBLAS_NUM_THREADS=1`` would run it;
- ``unlimited``: ``TENSEG_BLAS_THREADS=none``, tenseg leaves the pool alone (the
  library's own threads, what the sparse path did before it was limited).

The towers are ``prism_tower(n=N)`` with the stiffness ``tenseg analyze`` uses
without a member model (10 x max |sigma| for every member); the stability is
``stability(s, k=20)``, the count ``self_stress(s, bases=False)`` (the
certified sparse LU).  Each call gets a fresh structure (the count is cached
per structure), built outside the timed call.  Each row gives the median and
the least time of the repeats; the ratio column is default / one.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from typing import Any

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

from tenseg._threads import ENV_VAR
from tenseg.statics.selfstress import self_stress
from tenseg.statics.stability_check import stability
from tenseg.topologies import prism_tower


def _tower(n: int) -> tuple[Any, np.ndarray, np.ndarray]:
    s = prism_tower(n=n)
    sigma = np.asarray(s.force_density, dtype=float)
    return s, sigma, np.full(s.n_members, 10.0 * np.abs(sigma).max())


def _stability(n: int) -> tuple[Callable[[], Any], Callable[[Any], Any]]:
    return (lambda: _tower(n),
            lambda t: stability(t[0], k=20, force_density=t[1], stiffness=t[2]))


def _count(n: int) -> tuple[Callable[[], Any], Callable[[Any], Any]]:
    return (lambda: prism_tower(n=n), lambda s: self_stress(s, bases=False))


def _setting(name: str) -> AbstractContextManager[Any]:
    os.environ.pop(ENV_VAR, None)
    if name == "one":
        return threadpool_limits(limits=1, user_api="blas")
    if name == "unlimited":
        os.environ[ENV_VAR] = "none"
    return nullcontext()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stages", type=int, nargs="+", default=[500, 5000])
    parser.add_argument("--repeat", type=int, default=3)  # a multiple of 3 rotates fully
    args = parser.parse_args(argv)
    pools = {i["filepath"].rsplit("/", 1)[-1]: i["num_threads"] for i in threadpool_info()
             if i["user_api"] == "blas"}
    print(f"BLAS pools at start: {pools}; {os.cpu_count()} CPUs", flush=True)
    settings = ("default", "one", "unlimited")
    print(f"{'stages':>7} {'step':>9} {'':>6} " + " ".join(f"{s:>10}" for s in settings)
          + f" {'dflt/one':>9}  result", flush=True)
    for n in args.stages:
        for step, make in (("stability", _stability), ("count", _count)):
            setup, fn = make(n)
            fn(setup())  # warm-up: imports, caches of the generator
            times: dict[str, list[float]] = {s: [] for s in settings}
            out = None
            for rep in range(args.repeat):
                for name in settings[rep % 3:] + settings[:rep % 3]:  # each one first once
                    arg = setup()  # a fresh structure, built outside the timing
                    time.sleep(0.5)  # let idle OpenBLAS threads of the previous call stop spinning
                    with _setting(name):
                        t = time.perf_counter()
                        out = fn(arg)
                        times[name].append(time.perf_counter() - t)
            os.environ.pop(ENV_VAR, None)
            med = {s: statistics.median(v) for s, v in times.items()}
            low = {s: min(v) for s, v in times.items()}
            what = (f"{out.verdict}, margin {out.margin:.3g}" if step == "stability"
                    else f"rank {out.rank}, {out.method}")
            for label, t in (("median", med), ("min", low)):
                print(f"{n:>7} {step:>9} {label:>6} " + " ".join(f"{t[s]:>9.3f}s" for s in settings)
                      + f" {t['default'] / t['one']:>9.2f}  {what if label == 'min' else ''}",
                      flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
