"""Benchmark of the Chapter 6 closed loop: RK4 steps per second against the open loop.

For Example 6.1 (the pinned rod, 3 strings), Example 6.2 (the constrained
prism, 12 and 9 strings) and a class-1 tower of 10 stacked prisms (free rods;
the target is its own configuration, the start a perturbation of it) it times,
on the same model in the same run:

- the open loop: ``simulate(model, ..., integrator=RK4(dt))`` (the rod model's
  own right-hand side, strings with fixed rest lengths);
- the closed loop: ``simulate(ClosedLoop(model, law), ...)`` at the same dt
  (every right-hand side evaluates the law of Theorem 6.1, the inputs of
  Lemma 6.2 and (6.10)), with the law's pass compiled (numba, where installed)
  and on numpy (:class:`tenseg.control.fused.FusedLaw` with ``backend="numpy"``,
  what runs without numba);

and the cost of one right-hand side of each, of the law alone, and of the
closed loop's right-hand side on the book path (``LyapunovDesign.terms``,
Lemma 6.2 and ``AffineDynamics.rhs`` term by term, what the closed loop
evaluated before the fused pass).  Every time is the median of ``--repeat``
runs.  Usage::

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_control.py [--steps 2000]
        [--repeat 5] [--only rod prism12 prism9 tower10] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from _timing import timed  # noqa: E402

CASES = ("rod", "prism12", "prism9", "tower10")
#: RK4 step per case (s): the book's examples are slow motions; the tower's steel strings
#: on 1 kg rods oscillate at about 3700 1/s
DT = {"rod": 1e-3, "prism12": 1e-3, "prism9": 1e-3, "tower10": 1e-4}


def _case(name: str) -> tuple[str, Any, Any, Any]:
    """(label, model, x0, target state) of a case."""
    from tenseg.control import example_6_1, example_6_2
    from tenseg.dynamics import rod_model
    from tenseg.topologies import snelson_tower

    if name == "rod":
        p = example_6_1()
        return "Example 6.1 (1 rod, 3 strings)", p.model, p.x0, p.target
    if name.startswith("prism"):
        n = int(name.removeprefix("prism"))
        p = example_6_2(n)
        return f"Example 6.2 (3 rods, {n} strings)", p.model, p.x0, p.target
    s = snelson_tower(n=10)
    s = s.with_mass(np.r_[np.ones(s.n_bars), np.zeros(s.n_strings)])
    model = rod_model(s)
    return (f"snelson_tower(n=10) ({s.n_bars} rods, {s.n_strings} strings)", model,
            model.perturbed_state(1e-3), model.initial_state())


def _law(model: Any, target: Any) -> Any:
    from tenseg.control import AffineDynamics, LyapunovController, LyapunovDesign

    dyn = AffineDynamics(model)
    design = LyapunovDesign(dyn, target[:dyn.n_coordinates])
    # "hold": the timing must not stop at an infeasible instant of a made-up target
    return LyapunovController(design, delta=1.0, on_infeasible="hold")


def _book_rhs(loop: Any) -> Any:
    """The closed loop's right-hand side on the book path (term by term)."""
    from tenseg.control.allocation import allocate

    law, dyn = loop.controller, loop.dynamics

    def rhs(t: float, x: Any) -> Any:
        kin = dyn.kinematics(x)
        terms = law.design.terms(x, kin)
        alpha = terms.beta + law.delta * terms.V
        return dyn.rhs(x, allocate(terms.f, alpha, law.norm, law.u_min, law.band).u, kin)

    return rhs


def bench(name: str, steps: int, repeat: int) -> dict[str, Any]:
    from tenseg.control import ClosedLoop
    from tenseg.control.fused import FusedLaw
    from tenseg.dynamics import RK4, simulate

    label, model, x0, target = _case(name)
    loop = ClosedLoop(model, _law(model, target))
    numpy_law = _law(model, target)
    numpy_law.fused = FusedLaw(numpy_law.design, backend="numpy")
    numpy_loop = ClosedLoop(model, numpy_law)
    book = _book_rhs(loop)
    dt = DT[name]
    span = steps * dt

    def run(m: Any) -> Any:
        return simulate(m, span, x0, integrator=RK4(dt), save_every=steps)

    run(loop)  # the compiled kernels load (or compile, once per machine) here
    open_s, _ = timed(lambda: run(model), repeat=repeat)
    closed_s, sim = timed(lambda: run(loop), repeat=repeat)
    numpy_s, _ = timed(lambda: run(numpy_loop), repeat=repeat)
    calls = 2000
    ev = model.evaluation()

    def per_call(f: Any) -> float:
        return 1e6 * timed(lambda: [f() for _ in range(calls)], repeat=repeat)[0] / calls

    return {"case": name, "label": label, "n_state": int(model.n_state), "steps": steps,
            "dt": dt, "backend": loop.controller.fused.backend,
            "open_steps_per_s": steps / open_s, "closed_steps_per_s": steps / closed_s,
            "slowdown": closed_s / open_s, "numpy_steps_per_s": steps / numpy_s,
            "numpy_slowdown": numpy_s / open_s,
            "rhs_open_us": per_call(lambda: ev.rhs(0.0, x0)),
            "rhs_closed_us": per_call(lambda: loop.rhs(0.0, x0)),
            "law_us": per_call(lambda: loop.controller.step(0.0, x0, record=False)),
            "rhs_numpy_us": per_call(lambda: numpy_loop.rhs(0.0, x0)),
            "law_numpy_us": per_call(lambda: numpy_law.step(0.0, x0, record=False)),
            "rhs_book_us": per_call(lambda: book(0.0, x0)), "steps_run": int(sim.steps)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--only", nargs="*", default=list(CASES), choices=CASES)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    rows = []
    started = time.perf_counter()
    print(f"RK4, {args.steps} steps, medians of {args.repeat}; OPENBLAS_NUM_THREADS = "
          f"{os.environ.get('OPENBLAS_NUM_THREADS', 'default')}")
    print(f"{'case':<44} {'open/s':>7} {'closed':>7} {'x':>5} {'numpy':>7} {'x':>5} "
          f"{'rhs open':>8} {'closed':>6} {'law':>5} {'numpy':>6} {'law':>5} {'book':>6} (us)")
    for name in args.only:
        r = bench(name, args.steps, args.repeat)
        rows.append(r)
        print(f"{r['label']:<44} {r['open_steps_per_s']:>7,.0f} {r['closed_steps_per_s']:>7,.0f} "
              f"{r['slowdown']:>5.2f} {r['numpy_steps_per_s']:>7,.0f} {r['numpy_slowdown']:>5.2f} "
              f"{r['rhs_open_us']:>8.1f} {r['rhs_closed_us']:>6.1f} {r['law_us']:>5.1f} "
              f"{r['rhs_numpy_us']:>6.1f} {r['law_numpy_us']:>5.1f} {r['rhs_book_us']:>6.1f}")
    print(f"(closed: the law's pass on {rows[0]['backend'] if rows else '-'}; "
          f"{time.perf_counter() - started:.1f} s)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2, allow_nan=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
