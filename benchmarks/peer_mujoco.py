"""MuJoCo as the peer of the Chapter 5 dynamics benchmark (``bench_dynamics.py``).

Two halves:

- :func:`mjcf_from_structure` (imported by the benchmark under tenseg's own
  virtualenv; no MuJoCo needed) turns a class-1 tenseg structure into an MJCF
  model with tenseg's exporter, :func:`tenseg.export.to_mjcf`: each bar a
  capsule body with a free joint, the rod's mass and the inertia of a thin
  rod about its centre, J = m l^2 / 12 about the two transverse axes; each
  string a spatial tendon between two sites, a linear spring of stiffness k
  with the dead band ``springlength="0 l0"`` so that it pulls when longer
  than its rest length l0 and never pushes (MuJoCo's spring force is zero
  while the tendon length lies in the band).  No gravity, no contacts, the
  RK4 integrator at the benchmark's dt.
- :func:`main` (run under the peers' virtualenv, which has ``mujoco``:
  ``benchmarks/setup_peers.sh``) loads such a model, times ``mj_step`` and
  reports the node positions after a verification run, as one JSON line::

      .venv-tnsgrt/bin/python benchmarks/peer_mujoco.py model.xml --steps 20000 --verify 2000

The strings are attached on the rod's axis, so they exert no torque about it
and the spin about the axis, zero at the start, stays zero: the motion of the
nodes is the motion of the book's rods (5 degrees of freedom each), whatever
the axial moment of inertia the exporter gives the rod.  MuJoCo's tendon
damping acts whether the string is taut or slack, unlike tenseg's (taut
only), so the benchmark compares undamped runs.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import numpy as np

__all__ = ["main", "mjcf_from_structure"]


def mjcf_from_structure(structure: Any, *, nodes: Any = None, masses: Any = None,
                        rest_length: Any = None, stiffness: Any = None, dt: float = 1e-4,
                        gravity: Any = (0.0, 0.0, 0.0), damping: float = 0.0) -> str:
    """MJCF text of a tenseg Structure, through :func:`tenseg.export.to_mjcf`.

    Member data not given are the structure's (its elastic law): bar masses,
    string rest lengths and stiffnesses.  Pass the values a dynamics model
    actually uses (``RodModel.structure``, ``RodModel.masses``) to simulate
    the same system; ``nodes`` places the rods (default: the structure's own
    nodes, e.g. a perturbed state's) and the strings keep their rest lengths.
    """
    from tenseg.export import to_mjcf

    kb = structure.n_bars
    props = structure.member_properties
    l0 = props.rest_length[kb:] if rest_length is None else np.asarray(rest_length, float)
    k = props.stiffness[kb:] if stiffness is None else np.asarray(stiffness, float)
    # bars are rigid rods in MuJoCo: unstressed values only fill the structure's arrays
    s = structure.replace(force_density=None, rest_length=np.r_[structure.bar_lengths, l0],
                          stiffness=np.r_[np.ones(kb), k])
    if nodes is not None:
        s = s.with_nodes(nodes)
    return to_mjcf(s, rod_mass=props.mass[:kb] if masses is None else masses, timestep=dt,
                   gravity=np.asarray(gravity, float)[: s.dim], damping=damping)


def main(argv: list[str] | None = None) -> None:
    """Time MuJoCo's RK4 on an MJCF file and print one JSON object (peers' virtualenv)."""
    import mujoco

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("xml")
    ap.add_argument("--steps", type=int, default=20000, help="steps of each timed run")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs (median)")
    ap.add_argument("--verify", type=int, default=0,
                    help="steps of a verification run from the initial state; its node "
                         "positions and energies are reported")
    ap.add_argument("--verify-dt", type=float, default=0.0,
                    help="time step of the verification run (default: the model's)")
    ap.add_argument("--nodes", type=int, default=0, help="number of nodes n0..n{N-1} to report")
    args = ap.parse_args(argv)
    model = mujoco.MjModel.from_xml_path(args.xml)
    data = mujoco.MjData(model)
    out: dict[str, Any] = {"mujoco": mujoco.__version__, "nbody": int(model.nbody) - 1,
                           "ntendon": int(model.ntendon), "nq": int(model.nq),
                           "dt": float(model.opt.timestep)}

    def run_c(steps: int) -> float:
        mujoco.mj_resetData(model, data)
        t = time.perf_counter()
        mujoco.mj_step(model, data, steps)  # the loop in C
        return time.perf_counter() - t

    def run_py(steps: int) -> float:
        mujoco.mj_resetData(model, data)
        step = mujoco.mj_step
        t = time.perf_counter()
        for _ in range(steps):
            step(model, data)
        return time.perf_counter() - t

    run_c(min(args.steps, 1000))  # warm up
    c = sorted(run_c(args.steps) for _ in range(args.repeat))[args.repeat // 2]
    p = sorted(run_py(args.steps) for _ in range(args.repeat))[args.repeat // 2]
    out.update(steps=args.steps, wall_s=c, steps_per_s=args.steps / c,
               python_loop_wall_s=p, python_loop_steps_per_s=args.steps / p)
    if args.verify:
        if args.verify_dt > 0:
            model.opt.timestep = args.verify_dt
        model.opt.enableflags |= int(mujoco.mjtEnableBit.mjENBL_ENERGY)
        mujoco.mj_resetData(model, data)
        mujoco.mj_forward(model, data)
        e0 = [float(x) for x in data.energy]
        ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"n{i}")
               for i in range(args.nodes)]
        x0 = data.site_xpos[ids].T.copy()
        mujoco.mj_step(model, data, args.verify)
        mujoco.mj_forward(model, data)
        out.update(verify_steps=args.verify, verify_dt=float(model.opt.timestep),
                   time=float(data.time),
                   nodes_initial=x0.tolist(), nodes_final=data.site_xpos[ids].T.tolist(),
                   energy_initial=e0, energy_final=[float(x) for x in data.energy],
                   tendon_length=data.ten_length.tolist())
    print(json.dumps(out))


if __name__ == "__main__":
    main()
