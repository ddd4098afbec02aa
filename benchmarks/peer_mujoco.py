"""MuJoCo as the peer of the Chapter 5 dynamics benchmark (``bench_dynamics.py``).

Two halves:

- :func:`mjcf_from_structure` (plain numpy, no MuJoCo needed; imported by the
  benchmark under tenseg's own virtualenv) turns a class-1 tenseg structure
  into an MJCF model: each bar a capsule body with a free joint, the rod's
  mass and the inertia of a thin rod about its centre, J = m l^2 / 12 about
  the two transverse axes; each string a spatial tendon between two sites,
  a linear spring of stiffness k with the dead band ``springlength="0 l0"``
  so that it pulls when longer than its rest length l0 and never pushes
  (MuJoCo's spring force is zero while the tendon length lies in the band);
  a node on no bar is a site fixed in the world.  No gravity, no contacts,
  the RK4 integrator at the benchmark's dt.
- :func:`main` (run under the peers' virtualenv, which has ``mujoco``:
  ``benchmarks/setup_peers.sh``) loads such a model, times ``mj_step`` and
  reports the node positions after a verification run, as one JSON line::

      .venv-tnsgrt/bin/python benchmarks/peer_mujoco.py model.xml --steps 20000 --verify 2000

The rod's axial moment of inertia is not zero in MuJoCo (a body needs a
positive definite inertia); it is set to 1e-4 of the transverse one.  The
strings are attached on the rod's axis, so they exert no torque about it and
the spin about the axis, zero at the start, stays zero: the motion of the
nodes is the motion of the book's rods (5 degrees of freedom each).
MuJoCo's tendon damping acts whether the string is taut or slack, unlike
tenseg's (taut only), so the benchmark compares undamped runs.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import numpy as np

__all__ = ["main", "mjcf_from_arrays", "mjcf_from_structure"]

AXIAL_INERTIA = 1e-4  # axial / transverse moment of inertia of a MuJoCo rod (see above)


def _v(x: Any) -> str:
    return " ".join(f"{float(c):.17g}" for c in np.ravel(x))


def mjcf_from_arrays(nodes: Any, bars: Any, strings: Any, masses: Any, rest_length: Any,
                     stiffness: Any, *, dt: float = 1e-4, gravity: Any = (0.0, 0.0, 0.0),
                     damping: float = 0.0, radius: float = 0.01, name: str = "tensegrity") -> str:
    """MJCF text of a class-1 tensegrity: rods as free bodies, strings as one-sided tendons.

    Parameters
    ----------
    nodes : array_like, shape (d, n)
        Node positions (columns), d = 2 (padded with z = 0) or 3.  The rods
        take the lengths they have here.
    bars : array_like of int, shape (k, 2)
        Rod end nodes (i, j); the rod vector is n_j - n_i.  No node may be on
        two bars (class 1).
    strings : array_like of int, shape (m_s, 2)
    masses : array_like, shape (k,)
        Rod masses (kg), uniformly distributed.
    rest_length, stiffness : array_like, shape (m_s,)
        String rest lengths l0 (m) and stiffnesses k (N/m) of (5.18).
    dt : float
        Time step of the RK4 integrator (s).
    gravity : array_like, shape (3,)
    damping : float
        Tendon damping (N s/m), active whether taut or slack (MuJoCo's law).
    radius : float
        Capsule radius (m), for pictures only: the inertia is given.
    """
    N = np.asarray(nodes, dtype=float)
    if N.shape[0] == 2:
        N = np.vstack([N, np.zeros(N.shape[1])])
    B = np.asarray(bars, dtype=int).reshape(-1, 2)
    S = np.asarray(strings, dtype=int).reshape(-1, 2)
    m = np.asarray(masses, dtype=float)
    l0 = np.asarray(rest_length, dtype=float)
    k = np.asarray(stiffness, dtype=float)
    if np.bincount(B.ravel(), minlength=N.shape[1]).max(initial=0) > 1:
        raise ValueError("a node is on two bars: MuJoCo's free rods model class 1 only")
    if B.shape[0] != m.size or S.shape[0] != l0.size or S.shape[0] != k.size:
        raise ValueError("one mass per bar and one rest length and stiffness per string")
    vec = N[:, B[:, 1]] - N[:, B[:, 0]]
    length = np.linalg.norm(vec, axis=0)
    centre = 0.5 * (N[:, B[:, 0]] + N[:, B[:, 1]])
    J = m * length**2 / 12.0
    on_rod = np.full(N.shape[1], -1)
    on_rod[B.ravel()] = np.repeat(np.arange(B.shape[0]), 2)
    out = [f'<mujoco model="{name}">',
           '  <compiler inertiafromgeom="false" angle="radian"/>',
           f'  <option timestep="{float(dt):.17g}" integrator="RK4" gravity="{_v(gravity)}">',
           '    <flag contact="disable"/>',
           '  </option>',
           '  <worldbody>']
    for i in np.flatnonzero(on_rod < 0):
        out.append(f'    <site name="n{i}" pos="{_v(N[:, i])}"/>')
    for r in range(B.shape[0]):
        i, j = B[r]
        h = 0.5 * length[r]
        # body z axis along the rod: node j at +l/2, node i at -l/2
        out += [f'    <body name="rod{r}" pos="{_v(centre[:, r])}" zaxis="{_v(vec[:, r])}">',
                '      <freejoint/>',
                f'      <inertial pos="0 0 0" mass="{m[r]:.17g}" '
                f'diaginertia="{J[r]:.17g} {J[r]:.17g} {AXIAL_INERTIA * J[r]:.17g}"/>',
                f'      <geom type="capsule" size="{radius:.6g}" fromto="0 0 {-h:.17g} 0 0 '
                f'{h:.17g}" contype="0" conaffinity="0"/>',
                f'      <site name="n{i}" pos="0 0 {-h:.17g}"/>',
                f'      <site name="n{j}" pos="0 0 {h:.17g}"/>',
                '    </body>']
    out += ['  </worldbody>', '  <tendon>']
    for s in range(S.shape[0]):
        a, b = S[s]
        out += [f'    <spatial name="s{s}" stiffness="{k[s]:.17g}" damping="{float(damping):.17g}" '
                f'springlength="0 {l0[s]:.17g}">',
                f'      <site site="n{a}"/>', f'      <site site="n{b}"/>',
                '    </spatial>']
    out += ['  </tendon>', '</mujoco>']
    return "\n".join(out) + "\n"


def mjcf_from_structure(structure: Any, *, nodes: Any = None, masses: Any = None,
                        rest_length: Any = None, stiffness: Any = None, dt: float = 1e-4,
                        gravity: Any = (0.0, 0.0, 0.0), damping: float = 0.0) -> str:
    """MJCF text of a tenseg Structure (duck-typed: nodes, bars, strings, member_properties).

    Member data not given are read from ``structure.member_properties``
    (bars first): bar masses, string rest lengths and stiffnesses.  Pass the
    values a dynamics model actually uses (``RodModel.structure``,
    ``RodModel.masses``) to simulate the same system; ``nodes`` places the
    rods (default: the structure's own nodes, e.g. a perturbed state's).
    """
    props = structure.member_properties
    kb = structure.n_bars
    return mjcf_from_arrays(
        structure.nodes if nodes is None else nodes, structure.bars, structure.strings,
        props.mass[:kb] if masses is None else masses,
        props.rest_length[kb:] if rest_length is None else rest_length,
        props.stiffness[kb:] if stiffness is None else stiffness,
        dt=dt, gravity=gravity, damping=damping)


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
