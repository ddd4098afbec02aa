"""Batched rollouts: rod-RK4-steps per second over many prisms, against its baselines.

In one run, on the same 1,000 regular 3-bar prisms (steel defaults, each released at
rest from its own random displacement of relative size 1e-3, seed = copy index, dt =
1e-4 s, RK4, no saving but the first and the last state):

- ``simulate_batch`` (the compiled core, copies as SIMD lanes in blocks on threads),
  with 1 thread and with every core;
- the same copies as one model: the prisms merged into one structure
  (``tenseg.topologies.merge``, 3,000 rods), ``CompiledRK4`` and the numpy ``RK4``;
- a Python loop of ``simulate(..., CompiledRK4)`` over single copies and of the numpy
  ``RK4`` (a few copies, per copy).

and the largest difference between copy 0 of the batch and its single run.  No GPU
is used (the compiled core runs on the CPU; see benchmarks/README.md).

``--gains`` times instead a batch under the law of Theorem 6.1 with a decay rate per
copy (Example 6.2, ``batch_controllers``, dt = 1 ms) against the loop of the single
closed-loop runs ``control(..., delta=d, integrator=RK4(dt))`` it stands for, in the
same run (median of three each), and the largest difference between the two.  Usage::

    .venv/bin/python benchmarks/bench_batch.py [--copies 1000] [--steps 2000] [--json f]
    .venv/bin/python benchmarks/bench_batch.py --gains [--copies 8] [--steps 200]
"""

from __future__ import annotations

import argparse
import json
import os
import time
from typing import Any

import numpy as np

EPS, DT = 1e-3, 1e-4


def run(copies: int, steps: int) -> dict[str, Any]:
    from tenseg.dynamics import RK4, CompiledRK4, rod_model, simulate, simulate_batch
    from tenseg.topologies import merge, regular_prism

    model = rod_model(regular_prism(3))
    rods = model.n_rods
    out: dict[str, Any] = {"copies": copies, "steps": steps, "rods_per_copy": rods,
                           "cores": len(os.sched_getaffinity(0))}
    simulate_batch(model, 10 * DT, perturb=EPS, copies=8)  # compile or load
    for label, threads in (("batch, 1 thread", 1), ("batch, all cores", None)):
        rates = []
        for _ in range(3):
            b = simulate_batch(model, steps * DT, perturb=EPS, copies=copies,
                               save_every=steps, threads=threads)
            rates.append(b.rod_steps_per_s)
        out[label] = {"rod_steps_per_s": float(np.median(rates)), "lanes": b.lanes,
                      "threads": b.threads}
    single = simulate(model, steps * DT, model.perturbed_state(EPS, seed=0),
                      integrator=CompiledRK4(DT), save_every=steps)
    out["copy 0 - single run"] = float(np.max(np.abs(b.states[0] - single.states)))
    # the copies merged into one structure (one model of 3,000 rods)
    shift = np.zeros((3, 1))
    parts = []
    for i in range(copies):
        shift[0, 0] = 3.0 * i
        p = regular_prism(3)
        parts.append(p.with_nodes(p.nodes + shift))
    big = rod_model(merge(*parts))
    x0 = big.perturbed_state(EPS, seed=0)
    simulate(big, 10 * DT, x0, integrator=CompiledRK4(DT))
    n = max(20, steps // 10)
    r = simulate(big, n * DT, x0, integrator=CompiledRK4(DT), save_every=n)
    out["merged model, compiled"] = {"rod_steps_per_s": big.n_rods * r.steps / r.wall_s}
    n = max(5, steps // 200)
    r = simulate(big, n * DT, x0, integrator=RK4(DT), save_every=n)
    out["merged model, numpy"] = {"rod_steps_per_s": big.n_rods * r.steps / r.wall_s}
    # a Python loop over single copies
    few = 20
    t = time.perf_counter()
    for i in range(few):
        simulate(model, steps * DT, model.perturbed_state(EPS, seed=i),
                 integrator=CompiledRK4(DT), save_every=steps)
    out["loop of single compiled runs"] = {
        "rod_steps_per_s": few * rods * steps / (time.perf_counter() - t)}
    n = max(20, steps // 20)
    t = time.perf_counter()
    for i in range(3):
        simulate(model, n * DT, model.perturbed_state(EPS, seed=i), integrator=RK4(DT),
                 save_every=n)
    out["loop of single numpy runs"] = {"rod_steps_per_s": 3 * rods * n / (time.perf_counter()
                                                                           - t)}
    return out


def gains(copies: int, steps: int) -> dict[str, Any]:
    """The controlled batch with per-copy gains against the loop of its single runs."""
    from tenseg.control import batch_controllers, control, example_6_2
    from tenseg.dynamics import RK4, simulate_batch

    p, dt = example_6_2(), 1e-3
    deltas = list(np.linspace(0.25, 4.0, copies))
    laws = batch_controllers(p.model, p.target, delta=deltas)
    simulate_batch(p.model, 2 * dt, perturb=EPS, controller=laws[:1], dt=dt)  # load
    batch_s, loop_s, diff = [], [], 0.0
    for _ in range(3):
        t = time.perf_counter()
        b = simulate_batch(p.model, steps * dt, perturb=EPS, controller=laws, dt=dt,
                           save_every=steps)
        batch_s.append(time.perf_counter() - t)
        t = time.perf_counter()
        runs = [control(p.model, p.target, x0=p.model.perturbed_state(EPS, seed=k),
                        t=steps * dt, delta=d, integrator=RK4(dt), save_every=steps)
                for k, d in enumerate(deltas)]
        loop_s.append(time.perf_counter() - t)
        diff = max(float(np.max(np.abs(b.states[k] - r.states))) for k, r in enumerate(runs))
    return {"copies": copies, "steps": steps, "core": b.core,
            "batch_s": float(np.median(batch_s)), "loop_s": float(np.median(loop_s)),
            "loop / batch": float(np.median(loop_s) / np.median(batch_s)),
            "batch - single runs": diff}


def table(out: dict[str, Any]) -> str:
    base = out["batch, all cores"]["rod_steps_per_s"]
    lines = ["| how | rod-RK4-steps/s | batch (all cores) / this |", "|---|---|---|"]
    for key, value in out.items():
        if isinstance(value, dict):
            extra = (f" ({value['lanes']} lanes a block, {value['threads']} threads)"
                     if "lanes" in value else "")
            lines.append(f"| {key}{extra} | {value['rod_steps_per_s']:.3g} | "
                         f"{base / value['rod_steps_per_s']:.1f}x |")
    lines.append(f"\n{out['copies']} prisms x {out['steps']} steps, {out['cores']} cores; "
                 f"copy 0 against its single run: {out['copy 0 - single run']:.1e}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--copies", type=int, default=1000)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--json")
    ap.add_argument("--gains", action="store_true",
                    help="time a batch under per-copy controller gains instead")
    args = ap.parse_args(argv)
    if args.gains:
        out = gains(args.copies if args.copies != 1000 else 8,
                    args.steps if args.steps != 2000 else 200)
        print(json.dumps(out, indent=1))
    else:
        out = run(args.copies, args.steps)
        print(table(out))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
