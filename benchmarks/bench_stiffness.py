"""Benchmark: stiffness assembly, lowest modes and stability of prism towers.

Run with ``.venv/bin/python benchmarks/bench_stiffness.py``.  Towers of 50 and
500 stages (``tenseg.topologies.prism_tower``), force densities scaled to
max |sigma| = 1 and unit stiffness, as in the stability requirement.

Columns: first assembly (fresh structure: sparsity pattern and cached geometry
included), repeated assembly (median), the 20 lowest modes of K
(``modes(k=20)``), and ``stability(k=20)`` (20 lowest elastic modes, rigid
modes removed), each with the method ``"auto"`` picks and, for the 50-stage
tower, also forced sparse.  Times are medians of a few runs, in milliseconds.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from tenseg import Structure
from tenseg.statics.modal import modes
from tenseg.statics.stability_check import stability
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.topologies import prism_tower


def tower(n: int) -> Structure:
    t = prism_tower(n=n)
    sigma = t.force_density / np.abs(t.force_density).max()
    return t.with_force_density(sigma).with_stiffness(np.ones(t.n_members))


def median_ms(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def first_assembly_ms(n: int, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        s = tower(n)  # fresh: no cached pattern, lengths or directions
        t0 = time.perf_counter()
        stiffness_matrix(s)
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def main() -> None:
    rows = []
    for n in (50, 500):
        s = tower(n)
        stiffness_matrix(s)
        first = first_assembly_ms(n)
        again = median_ms(lambda s=s: stiffness_matrix(s), 50)
        for method in (("auto", "sparse") if n == 50 else ("auto",)):
            m_res = modes(s, k=20, method=method)
            st_res = stability(s, k=20, method=method)
            t_modes = median_ms(lambda s=s, m=method: modes(s, k=20, method=m), 3)
            t_stab = median_ms(lambda s=s, m=method: stability(s, k=20, method=m), 3)
            rows.append((n, s.n_nodes, s.n_members, first, again, m_res.method, t_modes,
                         st_res.method, t_stab, st_res.verdict,
                         st_res.smallest_elastic_eigenvalue))
    head = (f"{'stages':>6} {'nodes':>6} {'members':>7} {'K first':>8} {'K again':>8} "
            f"{'modes(20)':>16} {'stability(20)':>16} {'verdict':>7} {'min xi_E':>9}")
    print(head)
    print("-" * len(head))
    for n, nn, m, first, again, mm, tm, sm, ts, verdict, xi in rows:
        print(f"{n:>6} {nn:>6} {m:>7} {first:>8.2f} {again:>8.2f} "
              f"{tm:>9.1f} {mm:>6} {ts:>9.1f} {sm:>6} {verdict:>7} {xi:>9.3g}")
    print("times in ms (median); modes/stability columns: time and solver used")


if __name__ == "__main__":
    main()
