"""The compiled dynamics core against this machine's limits: roofline and growth with size.

Three parts, one run (``OPENBLAS_NUM_THREADS=1`` is set here: one core is measured):

1. *The machine*: the memory bandwidth of a triad ``a = b + s c`` (numpy and a numba
   loop, arrays sized for L1, L2, L3 and main memory) and the dense flop rate (numpy's
   DGEMM on one thread, and a numba loop of independent fused multiply-adds, the SIMD
   peak of one core).
2. *The kernel's work per RK4 step*: flops and bytes of the fused right-hand side
   (four per step) and of the RK4 combination, counted from the loops of
   ``tenseg.dynamics.compiled`` (see ``kernel_cost``), for Snelson towers of 10 to
   400 stages; the measured steps/s of ``CompiledRK4`` give the achieved flop rate and
   bandwidth, as fractions of the measured limits.
3. *Growth*: the log-log slope of the cost per step against the number of members,
   for the compiled and the numpy RK4 (same run, same towers).

Usage::

    .venv/bin/python benchmarks/bench_compiled.py [--stages 10 20 50 100 200 400] [--json f]
"""

from __future__ import annotations

import argparse
import json
import os
import time
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

FLOAT = 8


def _best(fn: Any, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def machine() -> dict[str, Any]:
    """Triad bandwidth (GB/s, numpy and numba) by array size, and dense flop rates."""
    import numba

    @numba.njit(cache=True, error_model="numpy")
    def triad(a: Any, b: Any, c: Any, s: float, reps: int) -> None:
        for _ in range(reps):
            for i in range(a.shape[0]):
                a[i] = b[i] + s * c[i]

    @numba.njit(cache=True, error_model="numpy", fastmath={"contract"})
    def fma_peak(x: Any, reps: int) -> float:
        # 16 independent accumulators of 4 lanes: enough to fill both FMA pipes
        acc = np.zeros(64)
        for _ in range(reps):
            for j in range(64):
                acc[j] = acc[j] * x[j] + x[j + 64]
        return acc.sum()

    out: dict[str, Any] = {"triad": []}
    for label, n in (("L1 (24 KB)", 1_000), ("L2 (240 KB)", 10_000),
                     ("L3 (7.2 MB)", 300_000), ("memory (240 MB)", 10_000_000)):
        a, b, c = np.zeros(n), np.ones(n), np.ones(n)
        reps = max(1, 30_000_000 // n)
        triad(a, b, c, 1.5, 1)
        t_nb = _best(lambda a=a, b=b, c=c, reps=reps: triad(a, b, c, 1.5, reps))

        def np_triad(a: Any = a, b: Any = b, c: Any = c, reps: int = reps) -> None:
            for _ in range(reps):
                np.multiply(c, 1.5, out=a)
                a += b

        t_np = _best(np_triad, 3)
        moved = 3 * n * FLOAT * reps  # read b, c; write a (no write-allocate counted)
        out["triad"].append({"arrays": label, "n": n, "numba_GBps": moved / t_nb / 1e9,
                             "numpy_GBps": moved / t_np / 1e9})
    A = np.random.default_rng(0).standard_normal((1000, 1000))
    A @ A
    out["dgemm_GFlops"] = 2e9 / _best(lambda: A @ A, 3) / 1e9
    x = np.full(128, 0.999)
    fma_peak(x, 1)
    reps = 2_000_000
    out["fma_GFlops"] = 2 * 64 * reps / _best(lambda: fma_peak(x, reps), 3) / 1e9
    return out


def kernel_cost(model: Any) -> tuple[float, float]:
    """(flops, bytes) of one RK4 step of the compiled core, counted from its loops.

    Per right-hand side, with d the dimension, n nodes, m strings, k rods, nq = nc d:
    nodes 4 n d flops (two multiply-adds a coordinate); strings 9 d + 6 (difference,
    square, sum, sqrt, stretch, tension, clip, division, the scatter of +- gamma s at
    both ends, the difference again); F_Q 4 n d; free rods 9 d + 5 a rod (three dots,
    xi, the two accelerations); the copy q' = qdot nq.  Four a step, plus 12 flops a
    state entry for the RK4 combination.  Bytes: every array element read or written
    once a pass (8 bytes; index arrays 8 bytes an entry), i.e. the traffic to the
    first-level cache; the arrays of the small structures stay in it.
    """
    eq = model.equations
    d, n, m, k = eq.d, model.Psi.shape[0], eq.m_s, eq.k
    nq, ns = eq.nq, eq.n_state
    flops_rhs = 4 * n * d + m * (9 * d + 6) + 4 * n * d + k * (9 * d + 5) + nq
    words_rhs = ((2 * n + 4 * n * d) + 2 * n  # nodes: psi, Z, Y, N; two node indices
                 + m * (8 * d + 5) + n * d  # strings: N twice, kappa, l0, stretch, F, ends
                 + (nq + 2 * n + n * d + 4 * n * d)  # F_Q: FQ0, psi, F, FQ read-modify-write
                 + k * 8 * d + 2 * nq)  # rods, and the velocity copy
    flops = 4 * flops_rhs + 12 * ns
    words = 4 * words_rhs + 18 * ns
    return float(flops), float(words * FLOAT)


def towers(stages: list[int]) -> list[dict[str, Any]]:
    """Steps/s of the compiled and the numpy RK4 on Snelson towers, with the work counts."""
    from tenseg.dynamics import RK4, CompiledRK4, rod_model, simulate
    from tenseg.topologies import snelson_tower

    rows = []
    for n in stages:
        model = rod_model(snelson_tower(n=n))
        x0 = model.perturbed_state(1e-3, seed=0)
        dt = 1e-4
        simulate(model, (0.0, 10 * dt), x0, integrator=CompiledRK4(dt))
        steps = max(200, int(2_000_000 / model.n_state))
        rates = []
        for _ in range(3):
            r = simulate(model, (0.0, steps * dt), x0, integrator=CompiledRK4(dt),
                         save_every=steps)
            rates.append(r.steps / r.wall_s)
        nsteps = max(20, steps // 200)
        num = simulate(model, (0.0, nsteps * dt), x0, integrator=RK4(dt), save_every=nsteps)
        flops, bytes_ = kernel_cost(model)
        rate = float(np.median(rates))
        rows.append({"stages": n, "rods": model.n_rods, "strings": model.equations.m_s,
                     "members": model.n_rods + model.equations.m_s,
                     "n_state": model.n_state, "compiled_steps_per_s": rate,
                     "numpy_steps_per_s": num.steps / num.wall_s, "flops_per_step": flops,
                     "bytes_per_step": bytes_, "GFlops": flops * rate / 1e9,
                     "GBps": bytes_ * rate / 1e9})
    return rows


def slope(rows: list[dict[str, Any]], key: str) -> float:
    """The log-log slope of the cost per step (1 / steps/s) against the members."""
    x = np.log([r["members"] for r in rows])
    y = np.log([1.0 / r[key] for r in rows])
    return float(np.polyfit(x, y, 1)[0])


def report(mach: dict[str, Any], rows: list[dict[str, Any]]) -> str:
    out = ["| arrays | triad numba (GB/s) | triad numpy (GB/s) |", "|---|---|---|"]
    out += [f"| {t['arrays']} | {t['numba_GBps']:.1f} | {t['numpy_GBps']:.1f} |"
            for t in mach["triad"]]
    out += ["", f"dense flop rate, one core: DGEMM {mach['dgemm_GFlops']:.1f} GFlop/s, "
                f"numba FMA loop {mach['fma_GFlops']:.1f} GFlop/s", ""]
    l1 = mach["triad"][0]["numba_GBps"]
    out += ["| stages | members | n_state | compiled steps/s | numpy steps/s | compiled / "
            "numpy | flops/step | bytes/step | GFlop/s | of FMA peak | GB/s | of L1 triad |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['stages']} | {r['members']:,} | {r['n_state']:,} | "
                   f"{r['compiled_steps_per_s']:,.0f} | {r['numpy_steps_per_s']:,.0f} | "
                   f"{r['compiled_steps_per_s'] / r['numpy_steps_per_s']:.1f}x | "
                   f"{r['flops_per_step']:.3g} | {r['bytes_per_step']:.3g} | "
                   f"{r['GFlops']:.2f} | {r['GFlops'] / mach['fma_GFlops']:.1%} | "
                   f"{r['GBps']:.1f} | {r['GBps'] / l1:.1%} |")
    out += ["", f"log-log slope of the cost per step against the members: compiled "
                f"{slope(rows, 'compiled_steps_per_s'):.2f}, numpy "
                f"{slope(rows, 'numpy_steps_per_s'):.2f}"]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--stages", nargs="+", type=int, default=[10, 20, 50, 100, 200, 400])
    ap.add_argument("--json", help="also write the raw figures to this file")
    args = ap.parse_args(argv)
    mach = machine()
    rows = towers(args.stages)
    print(report(mach, rows))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"machine": mach, "towers": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
