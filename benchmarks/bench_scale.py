"""Statics at scale: every phase of the pipeline on towers of 10^3-10^5 members, one run.

::

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_scale.py --json scale.json
    python benchmarks/bench_scale.py --stages 111 1111 11111 --baseline-max 11111

Towers of stacked minimal prisms (``prism_tower(n)``, 9 n + 3 members; 11,111 stages are
100,002 members) written as JSON *without* force densities, so that the pipeline runs the
prestress LP; the class-1 Snelson tower (``snelson_tower_geometry(n, 3)``, about 24
members a stage) for the LP alone (``--snelson``).  Each phase is timed in this process
on a fresh geometry (the analyses cache per geometry):

* ``load``: ``tenseg.load`` of the file;
* ``assembly``: the normalised equilibrium matrix;
* ``count``: ``self_stress(s, bases=False)`` (the certified sparse LU);
* ``prestress`` by each solver of ``tenseg.statics.lp_solvers``: ``auto`` (what
  analyze runs), ``simplex`` (HiGHS tuned past 5,000 members) and the baseline
  ``reference`` (HiGHS with its defaults at every size: the LP before issue 21; up to
  ``--baseline-max`` members, it grows as m^2);
* ``stiffness``: the first assembly of K;
* ``stability``: ``stability(s, k=20)``: the 20 lowest elastic modes and the verdict.

Then the whole ``tenseg analyze FILE --modes 20 --json`` in a fresh process, its wall
time and peak RSS (``resource.getrusage`` of the child).  The log-log slope of each
phase over the sizes is fitted by least squares.  ``--roofline`` adds the machine's
measured memory bandwidth and flop rate and the arithmetic of the dominant phase.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

import tenseg
from tenseg.statics import lp_solvers
from tenseg.statics.feasibility import prestress
from tenseg.statics.selfstress import normalized_equilibrium_matrix, self_stress
from tenseg.statics.stability_check import stability
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.topologies import prism_tower
from tenseg.topologies.snelson import snelson_tower_geometry


def _clock(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def _lp(s, how: str):
    """prestress of a fresh copy by one solver; ``reference`` is HiGHS's defaults at any size."""
    fresh = s.with_nodes(s.nodes)
    if how == "reference":
        keep = lp_solvers.TUNED_MEMBERS
        lp_solvers.TUNED_MEMBERS = 10**12
        try:
            return _clock(lambda: prestress(fresh, lp_method="simplex"))
        finally:
            lp_solvers.TUNED_MEMBERS = keep
    return _clock(lambda: prestress(fresh, lp_method=how))


def _phases(n: int, baseline_max: int, workdir: Path) -> dict:
    s = prism_tower(n=n).replace(force_density=None)
    path = workdir / f"tower{n}.json"
    tenseg.save(s, path)
    row: dict = {"stages": n, "members": s.n_members, "nodes": s.n_nodes}
    row["load"], loaded = _clock(lambda: tenseg.load(path))
    fresh = loaded.with_nodes(loaded.nodes)
    row["assembly"], _ = _clock(lambda: normalized_equilibrium_matrix(fresh))
    row["count"], ss = _clock(lambda: self_stress(fresh, bases=False))
    row["s"], row["count_method"] = int(ss.n_self_stress), ss.method
    hows = ["auto", "simplex"] + (["reference"] if s.n_members <= baseline_max else [])
    for how in hows:
        dt, ps = _lp(loaded, how)
        row[f"prestress_{how}"] = dt
        row[f"margin_{how}"] = float(ps.margin)
        row[f"solver_{how}"] = ps.solver
        row[f"residual_{how}"] = float(ps.residual)
    sigma = ps.force_density
    kappa = 10.0 * np.ones(s.n_members)  # analyze's default: 10 x max |sigma| = 10
    row["stiffness"], _ = _clock(lambda: stiffness_matrix(loaded.with_nodes(loaded.nodes),
                                                          force_density=sigma,
                                                          stiffness=kappa))
    row["stability"], st = _clock(lambda: stability(loaded.with_nodes(loaded.nodes), k=20,
                                                    force_density=sigma, stiffness=kappa))
    row["verdict"], row["stability_margin"] = st.verdict, float(st.margin)
    row.update(_whole(path))
    return row


def _whole(path: Path) -> dict:
    """``tenseg analyze FILE --modes 20 --json`` in a child: wall time, peak RSS, verdicts."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t = time.perf_counter()
    res = subprocess.run([sys.executable, "-m", "tenseg.cli", "analyze", str(path), "--modes",
                          "20", "--json"], capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    out = json.loads(res.stdout)
    return {"analyze_wall": wall, "analyze_peak_mb": max(peak, before) / 1024,
            "analyze_stable": out["stable"], "analyze_prestress": out["prestress_status"],
            "analyze_margin": out["prestress_margin"]}


PEER_PY = Path(__file__).parent.parent / ".venv-tnsgrt" / "bin" / "python"


def _peer(n: int, workdir: Path) -> dict:
    """tnsgrt (``benchmarks/setup_peers.sh``) on the same tower: build, its prestress LP
    (cvxpy), its stiffness; its eigensolver is left out (no convergence from 500 stages)."""
    if not PEER_PY.exists():
        return {}
    s = prism_tower(n=n)
    path = workdir / f"peer{n}.npz"
    np.savez(path, nodes=s.nodes, bars=s.bars, strings=s.strings)
    t = time.perf_counter()
    proc = subprocess.run([str(PEER_PY), str(Path(__file__).parent / "peer_tnsgrt.py"),
                           str(path), "--no-modes"], capture_output=True, text=True,
                          timeout=3600)
    wall = time.perf_counter() - t
    if proc.returncode != 0:
        return {"peer_error": proc.stderr.strip().splitlines()[-1:]}
    got = json.loads(proc.stdout.strip().splitlines()[-1])
    return {"peer_" + k: v for k, v in got.items()} | {"peer_wall": wall}


def _slope(rows: list[dict], key: str) -> float | None:
    pts = [(r["members"], r[key]) for r in rows if r.get(key)]
    if len(pts) < 2:
        return None
    x, y = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def _snelson(stages: list[int], baseline_max: int) -> list[dict]:
    rows = []
    for n in stages:
        s = snelson_tower_geometry(n, 3)
        row: dict = {"stages": n, "members": s.n_members}
        hows = ["auto"] + (["simplex", "reference"] if s.n_members <= baseline_max else [])
        for how in hows:
            dt, ps = _lp(s, how)
            row[f"prestress_{how}"], row[f"margin_{how}"] = dt, float(ps.margin)
            row[f"solver_{how}"] = ps.solver
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def _machine() -> dict:
    """Measured memory bandwidth (a 400 MB triad, best of 3) and dgemm flop rate (best of
    3; one thread under OPENBLAS_NUM_THREADS=1)."""
    rng = np.random.default_rng(0)
    a, b = rng.random(50_000_000), rng.random(50_000_000)
    c = np.empty_like(a)
    best = math.inf
    for _ in range(3):
        t = time.perf_counter()
        np.multiply(b, 2.0, out=c)
        np.add(c, a, out=c)
        best = min(best, time.perf_counter() - t)
    bandwidth = 5 * 8 * a.size / best  # read b, write c, read c and a, write c
    M = rng.random((2000, 2000))
    fastest = math.inf
    for _ in range(3):
        t = time.perf_counter()
        M @ M
        fastest = min(fastest, time.perf_counter() - t)
    flops = 2 * 2000**3 / fastest
    return {"bandwidth_GBs": bandwidth / 1e9, "dgemm_GFLOPs": flops / 1e9}


def _roofline(n: int) -> dict:
    """The arithmetic of one IPM iteration of the margin LP at n stages: the sparse LDL
    factorisation of its KKT matrix (estimated with SuperLU on the same pattern, symmetric
    ordering), flops = sum over columns of |L col|^2, bytes = 12 per factor entry."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    from tenseg.statics import feasibility as F

    s = prism_tower(n=n)
    lp = F._scaled(s.resolved(), np.zeros((3, s.n_nodes)))
    m, A, ell = lp.ell.size, lp.A_signed, lp.ell
    nf = A.shape[0]
    G = sp.vstack([sp.hstack([A, sp.csr_matrix((A @ ell)[:, None])]),
                   sp.hstack([sp.identity(m), sp.csr_matrix(ell[:, None])]),
                   sp.hstack([sp.identity(m), sp.csr_matrix((m, 1))])], format="csc")
    kkt = sp.bmat([[sp.identity(m + 1) * 1e-8, G.T], [G, -sp.identity(G.shape[0])]],
                  format="csc")
    t = time.perf_counter()
    lu = spla.splu(kkt, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    factor_s = time.perf_counter() - t
    L = lu.L.tocsc()
    counts = np.diff(L.indptr).astype(float)
    flops = float(np.sum(counts**2))
    nnz = float(L.nnz + lu.U.nnz)
    out = {"kkt_order": int(kkt.shape[0]), "nnz_factor": nnz, "flops_per_factor": flops,
           "bytes_per_factor": 12 * nnz, "superlu_factor_s": factor_s,
           "kkt_rows": int(nf + 2 * m), "members": m}
    # the modes: shift-invert Lanczos applies the LU of K (modal._factor) once a step
    from tenseg.statics.modal import _factor

    K = stiffness_matrix(s, force_density=s.force_density / np.abs(s.force_density).max(),
                         stiffness=10.0 * np.ones(m))
    t = time.perf_counter()
    luk, _ = _factor(K - 1e-9 * sp.identity(K.shape[0]))
    out["K_factor_s"] = time.perf_counter() - t
    nnz_k = float(luk.L.nnz + luk.U.nnz)
    x = np.random.default_rng(0).standard_normal(K.shape[0])
    t = time.perf_counter()
    for _ in range(20):
        luk.solve(x)
    solve = (time.perf_counter() - t) / 20
    out.update(K_order=int(K.shape[0]), K_nnz_factor=nnz_k, K_solve_s=solve,
               K_bytes_per_solve=12 * nnz_k, K_flops_per_solve=4 * nnz_k,
               K_solve_GBs=12 * nnz_k / solve / 1e9)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stages", type=int, nargs="*", default=[111, 333, 1111, 3333, 11111])
    ap.add_argument("--baseline-max", type=int, default=35_000,
                    help="most members for the reference LP (HiGHS defaults, ~m^2)")
    ap.add_argument("--snelson-baseline-max", type=int, default=35_000,
                    help="most members of a Snelson tower for the simplex and the reference")
    ap.add_argument("--snelson", type=int, nargs="*", default=[],
                    help="stages of class-1 Snelson towers for the LP alone")
    ap.add_argument("--peer-max", type=int, default=0,
                    help="most stages for tnsgrt (its LP through cvxpy), 0: none")
    ap.add_argument("--roofline", action="store_true")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "(default)")
    print(f"OPENBLAS_NUM_THREADS={threads}, clarabel {lp_solvers.available('clarabel')}",
          flush=True)
    prestress(prism_tower(n=2), lp_method="simplex")  # imports scipy.optimize, untimed
    rows: list[dict] = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.stages:
            row = _phases(n, args.baseline_max, Path(tmp))
            if n <= args.peer_max:
                row.update(_peer(n, Path(tmp)))
            rows.append(row)
            print(json.dumps(row), flush=True)
    keys = ["load", "assembly", "count", "prestress_auto", "prestress_simplex",
            "prestress_reference", "stiffness", "stability", "analyze_wall",
            "peer_prestress_s", "peer_stiffness_s"]
    slopes = {k: _slope(rows, k) for k in keys}
    print("log-log slopes:", json.dumps(slopes), flush=True)
    out = {"threads": threads, "rows": rows, "slopes": slopes}
    if args.snelson:
        out["snelson"] = srows = _snelson(args.snelson, args.snelson_baseline_max)
        out["snelson_slopes"] = {k: _slope(srows, k) for k in
                                 ["prestress_auto", "prestress_simplex", "prestress_reference"]}
        print("snelson slopes:", json.dumps(out["snelson_slopes"]), flush=True)
    if args.roofline:
        out["machine"] = _machine()
        if not args.stages:
            args.stages = [11111]
        out["roofline"] = _roofline(args.stages[-1])
        print(json.dumps(out["machine"]), json.dumps(out["roofline"]), flush=True)
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
