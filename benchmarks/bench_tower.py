"""Benchmark of the Chapter 2 statics on towers of stacked 3-bar prisms.

For towers of 50 and 500 stages (500 stages: 1503 nodes, 4503 members) it
times, on the same structure in one run:

- building the tower,
- the self-stress / mechanism count (sparse block inverse iteration, and
  the dense SVD for comparison),
- a strictly feasible prestress (LP, HiGHS),
- stiffness assembly (first call, with the sparsity pattern, and repeated),
- the 20 lowest elastic modes with the stability verdict,

and, when the peer's virtualenv exists (``benchmarks/setup_peers.sh``), the
same steps in tnsgrt, reporting tenseg's speed-up as a ratio.  Usage::

    .venv/bin/python benchmarks/bench_tower.py [--stages 50 500] [--no-dense] [--no-peer]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from typing import Any

import numpy as np
from _timing import timed

from tenseg import Structure
from tenseg.statics.feasibility import prestress
from tenseg.statics.selfstress import self_stress
from tenseg.statics.stability_check import stability
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.topologies import prism_tower

HERE = os.path.dirname(os.path.abspath(__file__))
PEER_PY = os.path.join(HERE, "..", ".venv-tnsgrt", "bin", "python")


def run_peer(structure: Any) -> dict[str, Any] | None:
    if not os.path.exists(PEER_PY):
        return None
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "tower.npz")
        np.savez(path, nodes=structure.nodes, bars=structure.bars, strings=structure.strings)
        proc = subprocess.run([PEER_PY, os.path.join(HERE, "peer_tnsgrt.py"), path],
                              capture_output=True, text=True, timeout=1800)
    if proc.returncode != 0:
        return {"error": proc.stderr.strip().splitlines()[-1:]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def bench(stages: int, dense: bool, peer: bool) -> dict[str, Any]:
    row: dict[str, Any] = {"stages": stages}
    t_build, s = timed(lambda: prism_tower(n=stages), 5)
    row.update(nodes=s.n_nodes, members=s.n_members, build_s=t_build)
    sigma = s.force_density / np.abs(s.force_density).max()
    s = s.with_force_density(sigma).with_stiffness(np.ones(s.n_members))

    # Every timed call gets a copy with a fresh geometry cache (the analyses cache their
    # matrices and counts per geometry, so a repeat on the same object would time a lookup).
    def fresh() -> Any:
        return s.with_nodes(s.nodes)

    row["selfstress_lu_s"], sl = timed(lambda: self_stress(fresh(), bases=False), 5)
    row["lu_method"] = sl.method
    row["selfstress_sparse_s"], ss = timed(lambda: self_stress(fresh(), method="sparse"), 3)
    row.update(rank=ss.rank, self_stress=ss.n_self_stress, mechanisms=ss.n_mechanisms,
               rigid=ss.n_rigid_modes, gap=(ss.largest_zero_singular_value,
                                            ss.smallest_nonzero_singular_value))
    if dense:
        row["selfstress_dense_s"], sd = timed(lambda: self_stress(fresh(), method="dense"), 1)
        row["dense_agrees"] = (sd.rank, sd.n_self_stress, sd.n_mechanisms) == (
            ss.rank, ss.n_self_stress, ss.n_mechanisms)
    bare = s.replace(force_density=None)
    row["prestress_s"], ps = timed(lambda: prestress(bare.with_nodes(bare.nodes)), 5)
    row.update(prestress_feasible=ps.feasible, prestress_margin=ps.margin)

    def first_assembly() -> Any:
        # a new structure (new topology): its sparsity pattern is not cached yet
        new = Structure(s.nodes, s.bars, s.strings, force_density=s.force_density,
                        stiffness=s.stiffness)
        return stiffness_matrix(new)

    row["assembly_first_s"], _ = timed(first_assembly, 5)
    stiffness_matrix(s)
    row["assembly_s"], _ = timed(lambda: stiffness_matrix(s), 20)
    row["modes20_s"], st = timed(lambda: stability(fresh(), k=20), 3)
    row.update(verdict=st.verdict, lowest=float(st.smallest_elastic_eigenvalue))
    if peer:
        row["peer"] = run_peer(s)
    return row


def table(rows: list[dict[str, Any]]) -> str:
    out = ["| stages | nodes | members | rank | s | mech (rigid) | step | tenseg (s) | "
           "tnsgrt (s) | ratio |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        p = r.get("peer") or {}
        steps = [
            ("build", r["build_s"], p.get("build_s")),
            (f"self-stress count (certified LU: {r['lu_method']})", r["selfstress_lu_s"], None),
            ("self-stress count (block method, with bases)", r["selfstress_sparse_s"], None),
            ("self-stress count (dense SVD)", r.get("selfstress_dense_s"), None),
            ("prestress LP", r["prestress_s"], p.get("prestress_s")),
            ("stiffness assembly, first", r["assembly_first_s"], p.get("stiffness_s")),
            ("stiffness assembly, repeated", r["assembly_s"], None),
            ("20 lowest elastic modes + verdict", r["modes20_s"], p.get("modes_s")),
        ]
        head = (f"| {r['stages']} | {r['nodes']} | {r['members']} | {r['rank']} | "
                f"{r['self_stress']} | {r['mechanisms']} ({r['rigid']}) |")
        blank = "| | | | | | |"
        for k, (name, ours, theirs) in enumerate(steps):
            if ours is None:
                continue
            note = ""
            if name.startswith("20 lowest") and "modes_error" in p:
                note = " (no convergence)"
            t_peer = f"{theirs:.4g}{note}" if theirs is not None else "-"
            ratio = f"{theirs / ours:.0f}x" if theirs is not None and not note else "-"
            out.append(f"{head if k == 0 else blank} {name} | {ours:.4g} | {t_peer} | {ratio} |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stages", type=int, nargs="+", default=[50, 500])
    ap.add_argument("--no-dense", action="store_true", help="skip the dense SVD comparison")
    ap.add_argument("--no-peer", action="store_true", help="skip tnsgrt")
    ap.add_argument("--json", help="also write the raw figures to this file")
    args = ap.parse_args(argv)
    rows = []
    for n in args.stages:
        row = bench(n, dense=not args.no_dense, peer=not args.no_peer)
        rows.append(row)
        print(json.dumps(row, default=str), file=sys.stderr)
    print(table(rows))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1, default=str)


if __name__ == "__main__":
    main()
