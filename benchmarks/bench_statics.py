"""Self-stress count and stability verdict of prism towers: old methods against new, one run.

Run it twice to see the BLAS-thread effect::

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_statics.py
    python benchmarks/bench_statics.py            # the library's default threads

Columns: stages, members; the count by the certified sparse LU
(``self_stress(s, bases=False)``) and by the block inverse iteration kept as
``method="sparse"`` (skipped above ``--max-old`` stages, it grows as N^2.8);
the dense SVD of the same matrix (up to 500 stages) with the BLAS pool at 1
thread and unlimited (``TENSEG_BLAS_THREADS``); the stability verdict with the
deflated shift-invert solver and the old undeflated shift at -1e-9 ||K||; and
the peak RSS of the process.
"""

from __future__ import annotations

import argparse
import importlib
import os
import resource
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as sla

sys.path.insert(0, str(Path(__file__).parent))
from _timing import timed

from tenseg.statics.equilibrium import equilibrium_matrix
from tenseg.statics.feasibility import prestress
from tenseg.statics.rigid import rigid_body_motions
from tenseg.statics.selfstress import self_stress
from tenseg.statics.stability_check import stability
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.topologies import prism_tower

modes_mod = importlib.import_module("tenseg.statics.modal")  # the module, not the function


def _old_stability(t, sigma, k=6):
    """The former set-up: k + r + 5 pairs of K at shift -1e-9 ||K||, no deflation."""
    K = stiffness_matrix(t, force_density=sigma, stiffness=np.ones(t.n_members))
    r = rigid_body_motions(t).shape[1]
    return modes_mod.lowest_eigenpairs(K, k + r + 5, scale=modes_mod.norm_inf(K))


def _dense_svd(t, threads: str) -> float:
    os.environ["TENSEG_BLAS_THREADS"] = threads
    from tenseg._threads import blas_threads

    A = equilibrium_matrix(t, normalized=True).toarray()
    with blas_threads(max(A.shape)):
        dt, _ = timed(lambda: sla.svd(A, compute_uv=False), repeat=1)
    os.environ.pop("TENSEG_BLAS_THREADS")
    return dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stages", type=int, nargs="*", default=[50, 500, 2000, 11100])
    ap.add_argument("--max-old", type=int, default=500, help="largest tower for the old methods")
    ap.add_argument("--max-dense", type=int, default=500, help="largest tower for dense SVDs")
    args = ap.parse_args()
    print(f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', '(default)')}")
    print(f"{'stages':>6} {'members':>7} {'LU count':>9} {'block':>8} {'svd 1thr':>9} "
          f"{'svd dflt':>9} {'stab new':>9} {'stab old':>9} {'verdict':>8} {'margin':>8} "
          f"{'rss MB':>7}")
    for n in args.stages:
        t = prism_tower(n=n)
        # a fresh geometry each time: the shared cache would hide the second call
        t_lu, r = timed(lambda n=n: self_stress(prism_tower(n=n), bases=False), repeat=1)
        assert (r.n_self_stress, r.n_mechanisms) == (n, n + 6), (r.n_self_stress, r.n_mechanisms)
        old = "-"
        if n <= args.max_old:
            t_old, _ = timed(lambda n=n: self_stress(prism_tower(n=n), method="sparse"), repeat=1)
            old = f"{t_old:8.3f}"
        s1 = sd = "-"
        if n <= args.max_dense:
            s1 = f"{_dense_svd(t, '1'):8.3f}"
            sd = f"{_dense_svd(t, 'none'):8.3f}"
        stab_new = stab_old = verdict = margin = "-"
        if n <= 2000:
            sigma = prestress(t).force_density * 0.1
            dt, st = timed(lambda t=t, sigma=sigma: stability(
                t, k=6, force_density=sigma, stiffness=np.ones(t.n_members)), repeat=1)
            stab_new, verdict, margin = f"{dt:8.3f}", st.verdict, f"{st.margin:.3g}"
            if n <= args.max_old:
                dt, _ = timed(lambda t=t, sigma=sigma: _old_stability(t, sigma), repeat=1)
                stab_old = f"{dt:8.3f}"
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(f"{n:6d} {t.n_members:7d} {t_lu:9.3f} {old:>8} {s1:>9} {sd:>9} {stab_new:>9} "
              f"{stab_old:>9} {verdict[:8]:>8} {margin:>8} {rss:7.0f}", flush=True)


if __name__ == "__main__":
    t0 = time.perf_counter()
    main()
    print(f"total {time.perf_counter() - t0:.1f} s")
