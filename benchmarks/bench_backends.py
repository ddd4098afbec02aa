"""Which compiler for the dynamics core: numba against JAX on the fused RK4 step of the prism.

The choice of issue 21, by measurement, in one run: the regular 3-bar prism (free
rods, slack strings, dt = 1e-4 s, RK4) integrated

- by the compiled core (``CompiledRK4``, numba) and its batch (``simulate_batch``,
  1,000 copies),
- by a JAX prototype of the same fused step (``proto_jax.py``: the nodes, the strings
  with slack, the generalized forces and (5.37)-(5.40) in ``jax.numpy``, the loop a
  ``lax.fori_loop`` under ``jit``, the batch a ``vmap`` of it), in its two forms:
  scatter-adds (``.at[].add``) and dense incidence products,

from the same arrays and start (written to an ``.npz`` by this script).  JAX runs in
the interpreter given by ``--jax-python`` (it is not a dependency of tenseg)::

    .venv/bin/python benchmarks/bench_backends.py --jax-python /path/to/venv-with-jax/bin/python
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from typing import Any

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def export(path: str) -> dict[str, Any]:
    """The prism's arrays (packed for the kernels), its start, and the compiled figures."""
    from tenseg.dynamics import CompiledRK4, rod_model, simulate, simulate_batch
    from tenseg.dynamics.fast import packed
    from tenseg.topologies import regular_prism

    m = rod_model(regular_prism(3))
    P, eq = packed(m), m.equations
    x0 = m.perturbed_state(1e-3, seed=0)
    ref = simulate(m, 1000 * 1e-4, x0, integrator=CompiledRK4(1e-4), save_every=1000)
    np.savez(path, c1=P.c1.astype(np.int64), c2=P.c2.astype(np.int64), v1=P.psi1[:, 0],
             v2=P.psi2[:, 0], Y=P.Y[:, 0].reshape(-1, eq.d), sa=P.sa.astype(np.int64),
             sb=P.sb.astype(np.int64), kappa=eq.kappa, l0=eq.l0, FQ0=eq.FQ0,
             inv_m=eq.inv_m[:, 0], inv_J=eq.inv_J[:, 0], d=eq.d, k=eq.k, nc=eq.nc, x0=x0,
             xend=ref.states[-1])
    n = 200_000
    simulate(m, 10 * 1e-4, x0, integrator=CompiledRK4(1e-4))
    single = []
    for _ in range(3):
        r = simulate(m, n * 1e-4, x0, integrator=CompiledRK4(1e-4), save_every=n)
        single.append(r.steps / r.wall_s)
    batch = []
    for _ in range(3):
        t = time.perf_counter()
        b = simulate_batch(m, 1000 * 1e-4, perturb=1e-3, copies=1000, save_every=1000)
        batch.append(3 * 1000 * 1000 / (time.perf_counter() - t))
    return {"numba": numba_version(), "single_steps_per_s": float(np.median(single)),
            "batch_rod_steps_per_s": float(np.median(batch)), "threads": b.threads}


def numba_version() -> str:
    import numba

    return str(numba.__version__)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--jax-python", help="an interpreter with jax (and numpy)")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "prism.npz")
        out: dict[str, Any] = {"numba": export(path)}
        if args.jax_python:
            for form in ("scatter", "dense"):
                proc = subprocess.run([args.jax_python, os.path.join(HERE, "proto_jax.py"),
                                       path, form], capture_output=True, text=True,
                                      timeout=1800)
                if proc.returncode:
                    sys.exit(proc.stderr)
                out[f"jax ({form})"] = json.loads(proc.stdout.strip().splitlines()[-1])
    nb = out["numba"]
    print("| backend | single prism RK4 steps/s | 1,000 prisms, rod-RK4-steps/s |")
    print("|---|---|---|")
    print(f"| numba {nb['numba']} (CompiledRK4, simulate_batch, {nb['threads']} threads) | "
          f"{nb['single_steps_per_s']:,.0f} | {nb['batch_rod_steps_per_s']:.3g} |")
    for key, v in out.items():
        if key.startswith("jax"):
            print(f"| {key} {v['jax']} (jit + fori_loop, vmap; compile {v['compile_s']:.2f} s, "
                  f"import {v['import_s']:.2f} s; end state differs by {v['difference']:.1e}) |"
                  f" {v['single_steps_per_s']:,.0f} | {v['batch_rod_steps_per_s']:.3g} |")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
