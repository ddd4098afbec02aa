"""Benchmark of the Chapter 5 dynamics: RK4 steps per second, tenseg against MuJoCo.

For the 3-bar prism, the 6-bar ball and towers of stacked prisms of 10 and
100 stages it builds the rod model (free rods, Theorem 5.1), starts from the
prestressed configuration perturbed by eps = 1e-3 (at rest, no gravity, no
damping) and times, on the same structure in the same run:

- tenseg: ``simulate(model, ..., integrator=RK4(dt))`` (numpy, vectorised), and
  ``CompiledRK4(dt)`` (the compiled core, numba: ``tenseg.dynamics.compiled``),
- MuJoCo: the same structure as an MJCF model (``peer_mujoco.py``: rods as
  free bodies, strings as spatial tendons with a dead-band spring that
  cannot push), RK4 at the same dt, ``mj_step`` looped in C and in Python,

and checks that both integrate the same motion: node positions after a short
verification run (2000 RK4 steps of dt / 4 from the same state) agree; their
difference, relative to the size of the structure, is printed with the
motion of the nodes over that run.  The whole comparison
runs twice, in fresh processes, with ``OPENBLAS_NUM_THREADS=1`` and with the
default threads.  MuJoCo runs in the peers' virtualenv
(``benchmarks/setup_peers.sh``); without it only tenseg is timed.  Usage::

    .venv/bin/python benchmarks/bench_dynamics.py [--dt 1e-4] [--only prism ball tower10]
        [--threads one default] [--json out.json]

Two constrained cases (no MuJoCo peer; compiled against numpy only) time the
constrained formulation (5.49)-(5.51): the pinned rod of ``pinned_rod()`` and the
prism of Example 5.8 (node 0 pinned, node 2 on a plane, node 4 on a line).  MuJoCo
runs in the peers' virtualenv when there is one, else in this interpreter when it
imports ``mujoco``.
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
PEER_PY = os.path.join(HERE, "..", ".venv-tnsgrt", "bin", "python")
sys.path.insert(0, HERE)

# name -> (label, builder, tenseg steps timed, MuJoCo steps timed)
CASES: dict[str, tuple[str, str, int, int]] = {
    "prism": ("3-bar prism", "regular_prism(3)", 20000, 50000),
    "ball": ("6-bar ball", "six_bar_ball()", 20000, 50000),
    "tower10": ("tower, 10 stages", "tower(10)", 5000, 20000),
    "tower100": ("tower, 100 stages", "tower(100)", 1000, 5000),
    "pinned": ("pinned rod (constrained)", "pinned_rod()", 20000, 0),
    "ex58": ("Example 5.8 prism (constrained)", "Example 5.8", 20000, 0),
}
# compiled RK4 steps timed: this many times the numpy steps (median of COMPILED_REPEAT)
COMPILED_FACTOR = 20
COMPILED_REPEAT = 3
VERIFY_STEPS = 2000   # of the verification run, at dt / VERIFY_REFINE
VERIFY_REFINE = 4
EPS = 1e-3


def _tower(n: int) -> Any:
    """A class-1 tower of n stacked prisms.

    ``prism_tower`` joins the stages at shared nodes (two bars at a node:
    class 2, which the free-rod model of Theorem 5.1 does not take); the
    Snelson-style tower stacks class-1 prisms with overlapping stages.
    """
    from tenseg.dynamics.model import rod_model
    from tenseg.errors import StructureError
    from tenseg.topologies import prism_tower, snelson_tower

    s = prism_tower(n=n)
    try:
        rod_model(s)
        return s, f"prism_tower(n={n})"
    except StructureError:
        return snelson_tower(n=n), f"snelson_tower(n={n}) (class 1)"


def build(name: str) -> tuple[Any, str]:
    from tenseg.topologies import class1_prism, pinned_rod, regular_prism, six_bar_ball

    if name == "prism":
        return regular_prism(3), "regular_prism(3)"
    if name == "ball":
        return six_bar_ball(), "six_bar_ball()"
    if name == "pinned":
        return pinned_rod(), "pinned_rod()"
    if name == "ex58":
        s = class1_prism().with_supports([(0, "xyz"), (2, "z"), (4, "xz")])
        return s, "class1_prism() with supports (0, xyz), (2, z), (4, xz)"
    return _tower(int(name.removeprefix("tower")))


def _peer_python() -> str | None:
    """The peers' virtualenv, else this interpreter where it imports mujoco."""
    if os.path.exists(PEER_PY):
        return PEER_PY
    import importlib.util

    return sys.executable if importlib.util.find_spec("mujoco") else None


def run_peer(xml: str, steps: int, n_nodes: int, verify_dt: float) -> dict[str, Any] | None:
    peer = _peer_python()
    if peer is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "model.xml")
        with open(path, "w") as fh:
            fh.write(xml)
        proc = subprocess.run([peer, os.path.join(HERE, "peer_mujoco.py"), path,
                               "--steps", str(steps), "--verify", str(VERIFY_STEPS),
                               "--verify-dt", repr(verify_dt),
                               "--nodes", str(n_nodes)],
                              capture_output=True, text=True, timeout=1800)
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or ["?"])[-1]}
    out: dict[str, Any] = json.loads(proc.stdout.strip().splitlines()[-1])
    return out


def bench(name: str, dt: float, peer: bool) -> dict[str, Any]:
    from peer_mujoco import mjcf_from_structure

    from tenseg.dynamics import CompiledRK4
    from tenseg.dynamics.integrate import RK4, simulate
    from tenseg.dynamics.model import rod_model

    label, _, steps, peer_steps = CASES[name]
    s, built = build(name)
    t = time.perf_counter()
    model = rod_model(s)
    build_s = time.perf_counter() - t
    x0 = model.perturbed_state(EPS, seed=0)
    row: dict[str, Any] = {"case": name, "label": label, "structure": built, "dt": dt,
                           "rods": model.n_rods, "strings": int(s.n_strings),
                           "n_state": model.n_state, "formulation": model.formulation,
                           "model_build_s": build_s}
    # rhs alone
    model.rhs(0.0, x0)
    n_rhs = 4 * min(steps, 2000)
    t = time.perf_counter()
    for _ in range(n_rhs):
        model.rhs(0.0, x0)
    row["rhs_per_s"] = n_rhs / (time.perf_counter() - t)
    # RK4 steps: save rarely, so the time is the integration's
    run = simulate(model, (0.0, steps * dt), x0, integrator=RK4(dt), save_every=steps)
    row.update(steps=int(run.steps), wall_s=float(run.wall_s),
               steps_per_s=run.steps / run.wall_s, sim_s_per_wall_s=steps * dt / run.wall_s,
               energy_drift=float(run.energy_drift()),
               max_unit_error=float(np.max(run.unit_error)))
    row.update(_compiled(model, x0, dt, steps))
    # the verification run, compared with MuJoCo's
    dt_v = dt / VERIFY_REFINE
    ver = simulate(model, (0.0, VERIFY_STEPS * dt_v), x0, integrator=RK4(dt_v),
                   save_every=VERIFY_STEPS)
    fast = simulate(model, (0.0, VERIFY_STEPS * dt_v), x0, integrator=CompiledRK4(dt_v),
                    save_every=VERIFY_STEPS)
    row["verify_t"] = VERIFY_STEPS * dt_v
    row["compiled_difference"] = float(np.max(np.abs(fast.nodes[-1] - ver.nodes[-1]))) / float(
        np.max(np.abs(ver.nodes[0])))
    if peer and peer_steps:
        props = model.structure.member_properties
        kb = model.structure.n_bars
        nodes0 = model.nodes(x0)
        xml = mjcf_from_structure(model.structure, nodes=nodes0, masses=model.masses,
                                  rest_length=props.rest_length[kb:],
                                  stiffness=props.stiffness[kb:], dt=dt)
        p = run_peer(xml, peer_steps, s.n_nodes, dt_v)
        row["peer"] = p
        if p and "error" not in p:
            n_mj0 = np.asarray(p["nodes_initial"])[: s.dim]
            n_mj = np.asarray(p["nodes_final"])[: s.dim]
            scale = float(np.max(np.abs(nodes0)))
            row["start_difference"] = float(np.max(np.abs(n_mj0 - nodes0))) / scale
            row["node_difference"] = float(np.max(np.abs(n_mj - ver.nodes[-1]))) / scale
            row["node_motion"] = float(np.max(np.abs(ver.nodes[-1] - nodes0))) / scale
            row["ratio"] = p["steps_per_s"] / row["steps_per_s"]
            row["compiled_vs_mujoco"] = row["compiled_steps_per_s"] / p["steps_per_s"]
    return row


def _compiled(model: Any, x0: Any, dt: float, steps: int) -> dict[str, Any]:
    """CompiledRK4 on the same model and start: steps/s (median), against numpy."""
    from tenseg.dynamics import CompiledRK4, simulate

    t = time.perf_counter()
    simulate(model, (0.0, 10 * dt), x0, integrator=CompiledRK4(dt))  # compile or load
    first = time.perf_counter() - t
    n = COMPILED_FACTOR * steps
    rates = []
    for _ in range(COMPILED_REPEAT):
        run = simulate(model, (0.0, n * dt), x0, integrator=CompiledRK4(dt), save_every=n)
        rates.append(run.steps / run.wall_s)
    return {"compiled_first_call_s": first, "compiled_steps": n,
            "compiled_steps_per_s": float(np.median(rates))}


def child(args: argparse.Namespace) -> None:
    import threadpoolctl

    rows = [bench(name, args.dt, peer=not args.no_peer) for name in args.only]
    for r in rows:
        r["compiled_vs_numpy"] = r["compiled_steps_per_s"] / r["steps_per_s"]
    info = threadpoolctl.threadpool_info()
    out = {"openblas_num_threads": os.environ.get("OPENBLAS_NUM_THREADS", "default"),
           "blas": [(i.get("internal_api"), i.get("num_threads")) for i in info],
           "rows": rows}
    print(json.dumps(out, default=str))


def table(runs: list[dict[str, Any]]) -> str:
    out = ["| structure | rods | strings | BLAS threads | numpy RK4 steps/s | compiled RK4 steps/s"
           " | compiled / numpy | MuJoCo RK4 steps/s (C loop) | compiled / MuJoCo | numpy / MuJoCo"
           " | compiled - numpy nodes | MuJoCo - numpy nodes |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for run in runs:
        th = run["openblas_num_threads"]
        for r in run["rows"]:
            p = r.get("peer") or {}
            mj = f"{p['steps_per_s']:,.0f}" if "steps_per_s" in p else "-"
            cm = f"{r['compiled_vs_mujoco']:.1f}x" if "compiled_vs_mujoco" in r else "-"
            nm = f"{1 / r['ratio']:.2f}x" if "ratio" in r else "-"
            diff = (f"{r['node_difference']:.1e} (motion {r['node_motion']:.1e})"
                    if "node_difference" in r else "-")
            out.append(f"| {r['label']} | {r['rods']} | {r['strings']} | {th} | "
                       f"{r['steps_per_s']:,.0f} | {r['compiled_steps_per_s']:,.0f} | "
                       f"{r['compiled_vs_numpy']:.0f}x | {mj} | {cm} | {nm} | "
                       f"{r['compiled_difference']:.1e} | {diff} |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--dt", type=float, default=1e-4)
    ap.add_argument("--only", nargs="+", default=list(CASES), choices=list(CASES))
    ap.add_argument("--threads", nargs="+", default=["one", "default"],
                    choices=["one", "default"])
    ap.add_argument("--no-peer", action="store_true", help="skip MuJoCo")
    ap.add_argument("--json", help="also write the raw figures to this file")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(args)
        return
    runs = []
    for threads in args.threads:
        env = dict(os.environ)
        env.pop("OPENBLAS_NUM_THREADS", None)
        if threads == "one":
            env["OPENBLAS_NUM_THREADS"] = "1"
        cmd = [sys.executable, os.path.abspath(__file__), "--child", "--dt", str(args.dt),
               "--only", *args.only] + (["--no-peer"] if args.no_peer else [])
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=3600)
        if proc.returncode != 0:
            sys.exit(proc.stderr)
        run = json.loads(proc.stdout.strip().splitlines()[-1])
        print(f"BLAS threads {run['openblas_num_threads']}: done", file=sys.stderr)
        runs.append(run)
    print(table(runs))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(runs, fh, indent=1, default=str)


if __name__ == "__main__":
    main()
