"""Benchmark of form-finding and nonlinear statics at scale (issue 22, the Scale acceptance).

(a) *The force density method on a tensegrity grid* of at least 10^4 members
(:func:`tenseg.topologies.tensegrity_grid`, perimeter fixed): the whole
:func:`tenseg.formfind.force_density_method` (checks, the force density matrix, the
factorisation, the solves, the residual, the new structure) against ONE SuperLU
factorisation (:func:`scipy.sparse.linalg.splu`, the factoriser the code uses) of the
free-node block :math:`\\mathbf D_{ff}` of the same structure, in the same run.
Acceptance: at most 10 x.

(b) *Newton's method* (:func:`tenseg.statics.nonlinear.newton`, the line search
included) on structures of about 10^3 to 2 10^4 members, its cost per iteration
against the linear solve :func:`tenseg.statics.static_displacements` of the same
structure and load, in the same run, and the log-log slope of each against the
members.  Two families: prism towers (:func:`tenseg.topologies.prism_tower`, base
fixed, a lateral and downward load at the top; a banded stiffness) and tensegrity
grids (perimeter fixed, a downward load on the top layer; a 2-D mesh, whose sparse
factorisation grows faster than the members for any fill-reducing order).  The
whole load-controlled path (:func:`~tenseg.statics.nonlinear.nonlinear_statics`,
2 steps, no verdicts) per iteration is printed too: it adds the limit-point checks
(the tangent's determinant sign on each step's segment, four factorisations a step).

Each time is the median of ``--repeat`` runs (the whole path: one run).  The script
runs itself twice, with ``OPENBLAS_NUM_THREADS=1`` and with the default thread count,
and prints both.
The machine is shared and noisy: read the ratios, not the seconds.

Usage: ``.venv/bin/python benchmarks/bench_formfind.py [--repeat 5] [--quick]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from typing import Any

import numpy as np
from _timing import timed

from tenseg.errors import TensegError

GRID_FDM = (41, 58)                      # 10,333 and 20,533 members
GRID_NEWTON = (13, 23, 41, 58)           # 1,093 to 20,533 members
# 1,002 to 15,003 members (at 2,222 stages the tower's stiffness is singular to rounding)
TOWER_NEWTON = (111, 333, 1111, 1667)


def _grid(nx: int) -> Any:
    from tenseg.topologies import tensegrity_grid

    s = tensegrity_grid(nx).with_stiffness(bars=1e4, strings=1e3)
    W = np.zeros(s.nodes.shape)
    W[2, :(nx + 1) ** 2] = -0.05  # the top layer, N per node (the fixed ones take none)
    return s, W


def _tower(n: int) -> Any:
    from tenseg.topologies import prism_tower

    s = prism_tower(n)
    # prestress 100 x the generator's: a tall tower is soft in bending (its mechanisms are
    # held by the prestress only), and Newton from the start at the full load needs it
    s = s.replace(force_density=100 * s.force_density).with_stiffness(bars=1e5, strings=1e4)
    s = s.with_supports([(i, "xyz") for i in range(3)])
    W = np.zeros(s.nodes.shape)
    top = np.flatnonzero(np.isclose(s.nodes[2], s.nodes[2].max()))
    W[2, top], W[0, top[0]] = -1.0, 0.3
    return s, W


def fdm_case(nx: int, repeat: int) -> dict[str, Any]:
    """(a): the force density method against one factorisation of D_ff."""
    import scipy.sparse.linalg as spla

    from tenseg.formfind import force_density_matrix, force_density_method

    s, _ = _grid(nx)
    q = s.force_density
    free = ~np.asarray(s.supports, dtype=bool).all(axis=0)
    D = force_density_matrix(s.members, s.n_nodes, q).tocsc()
    Dff = D[free][:, free].tocsc()
    t_lu, _ = timed(lambda: spla.splu(Dff), repeat)
    t_fdm, res = timed(lambda: force_density_method(s, q), repeat)
    return {"members": s.n_members, "free_nodes": int(free.sum()), "splu_s": t_lu,
            "fdm_s": t_fdm, "ratio": t_fdm / t_lu, "residual": res.residual}


def newton_case(family: str, size: int, repeat: int) -> dict[str, Any]:
    """(b): one Newton solve at the full load, per iteration, against the linear solve."""
    from tenseg.statics import static_displacements
    from tenseg.statics.nonlinear import newton, nonlinear_statics
    from tenseg.statics.nonlinear_model import elastic_model

    s, W = (_grid if family == "grid" else _tower)(size)
    # the load scaled so that the linear response is a fixed share of the structure's size
    # (2 % for a grid, 0.2 % for a tower, whose tip rotates): the same moderate nonlinearity
    # at every size (a fixed load would bend a tall tower over)
    extent = float(np.ptp(s.nodes, axis=1).max())
    share = 0.02 if family == "grid" else 0.002
    W = W * (share * extent / np.abs(static_displacements(s, loads=W).displacements).max())
    t_lin, lin = timed(lambda: static_displacements(s, loads=W), repeat)
    model = elastic_model(s, loads=W)
    z0 = np.zeros(model.n_free)
    ev0 = model.evaluate(z0, 1.0)
    t_factor, _ = timed(lambda: model.factor(ev0), repeat)

    def solve() -> Any:
        return newton(model, z0, 1.0, model.sigma_rigid0)

    t_newton, out = timed(solve, repeat)
    # the whole path once (it is the secondary number and the longest)
    t_path, path = timed(lambda: nonlinear_statics(s, loads=W, steps=2, verdicts="none"), 1)
    per_it = t_newton / out.iterations
    per_path = t_path / path.iterations
    return {"members": s.n_members, "dofs": model.n_free, "linear_s": t_lin,
            "converged": bool(out.converged and path.converged),
            "factor_s": t_factor, "newton_iterations": out.iterations,
            "newton_per_iteration_s": per_it, "ratio_iteration_linear": per_it / t_lin,
            "path_iterations": path.iterations, "path_per_iteration_s": per_path,
            "ratio_path_linear": per_path / t_lin,
            "max_displacement_over_linear": float(
                np.abs(out.ev.nodes - s.nodes).max() / np.abs(lin.displacements).max())}


def _slope(rows: list[dict[str, Any]], key: str) -> float:
    m = np.log([r["members"] for r in rows])
    return float(np.polyfit(m, np.log([r[key] for r in rows]), 1)[0])


def child(repeat: int, quick: bool) -> dict[str, Any]:
    grids = GRID_NEWTON[:2] if quick else GRID_NEWTON
    towers = TOWER_NEWTON[:2] if quick else TOWER_NEWTON
    fdm = [fdm_case(nx, repeat) for nx in (GRID_FDM[:1] if quick else GRID_FDM)]
    out: dict[str, Any] = {"fdm": fdm}
    for family, sizes in (("tower", towers), ("grid", grids)):
        rows = []
        for k in sizes:
            try:
                rows.append(newton_case(family, k, repeat))
            except TensegError as exc:  # recorded, not hidden: the table says which size
                print(f"{family} {k}: {exc}", file=sys.stderr)
        out[family] = {"rows": rows, "slopes": {
            key: _slope(rows, key) for key in ("linear_s", "factor_s",
                                               "newton_per_iteration_s",
                                               "path_per_iteration_s")}}
    return out


def _print(label: str, out: dict[str, Any]) -> None:
    print(f"\n== {label}")
    print("(a) FDM on the tensegrity grid vs ONE splu of D_ff (acceptance <= 10 x)")
    print(f"{'members':>8} {'free n':>7} {'splu (s)':>9} {'fdm (s)':>9} {'ratio':>6} "
          f"{'residual':>9}")
    for r in out["fdm"]:
        print(f"{r['members']:8d} {r['free_nodes']:7d} {r['splu_s']:9.4f} {r['fdm_s']:9.4f} "
              f"{r['ratio']:6.2f} {r['residual']:9.1e}")
    for family in ("tower", "grid"):
        print(f"(b) Newton per iteration vs the linear solve: {family}s")
        print(f"{'members':>8} {'dofs':>6} {'linear':>8} {'factor':>8} {'its':>4} "
              f"{'per it':>8} {'it/lin':>7} {'path its':>8} {'path/it':>8} {'p/lin':>6}")
        for r in out[family]["rows"]:
            print(f"{r['members']:8d} {r['dofs']:6d} {r['linear_s']:8.4f} "
                  f"{r['factor_s']:8.4f} {r['newton_iterations']:4d} "
                  f"{r['newton_per_iteration_s']:8.4f} {r['ratio_iteration_linear']:7.2f} "
                  f"{r['path_iterations']:8d} {r['path_per_iteration_s']:8.4f} "
                  f"{r['ratio_path_linear']:6.2f}")
        sl = out[family]["slopes"]
        print("log-log slopes against members: " + ", ".join(
            f"{k.removesuffix('_s')} {v:.2f}" for k, v in sl.items()))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="the smaller sizes only")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.repeat, args.quick)))
        return
    for label, threads in (("OPENBLAS_NUM_THREADS=1", "1"), ("default threads", None)):
        env = dict(os.environ)
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            env.pop(var, None)
            if threads is not None:
                env[var] = threads
        cmd = [sys.executable, __file__, "--child", "--repeat", str(args.repeat)]
        proc = subprocess.run(cmd + (["--quick"] if args.quick else []), env=env,
                              stdout=subprocess.PIPE, text=True, check=True)
        _print(label, json.loads(proc.stdout.strip().splitlines()[-1]))


if __name__ == "__main__":
    main()
