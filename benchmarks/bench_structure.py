"""Benchmark of copies of a structure: the shared topology against full re-validation.

On towers of stacked 3-bar prisms it times, on the same structure in one
run, what a dynamics step, a design iterate or a form-finding step does to a
structure: new nodes (``with_nodes``), new force densities, new stiffnesses,
and the first stiffness assembly of the copy (which needs the sparsity
pattern).  The baseline is the code of an earlier commit, run by the same
script in a subprocess (``--baseline-src``: its ``src`` directory, e.g. from
``git worktree add /tmp/old 71fe7ce``); the reference of the issue is the
cost of building the new node array itself: by the formula of the tower's
generator, and as a bare perturbation ``N + dN``.  Usage::

    .venv/bin/python benchmarks/bench_structure.py [--stages 500 2000] \\
        [--baseline-src /tmp/old/src]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

import numpy as np
from _timing import timed


def _tower_nodes(n: int, p: int = 3) -> np.ndarray:
    """The tower's node matrix by the formula of its generator (rings of p nodes)."""
    k = np.repeat(np.arange(n + 1), p)
    i = np.tile(np.arange(p), n + 1)
    theta = 2 * np.pi * i / p + k * np.pi / 6
    return np.vstack([np.cos(theta), np.sin(theta), 1.0 * k])


def measure(stages: list[int], repeat: int) -> dict[str, dict[str, float]]:
    from tenseg.statics.stiffness import stiffness_matrix
    from tenseg.topologies import prism_tower

    out: dict[str, dict[str, float]] = {}
    rng = np.random.default_rng(0)
    for n in stages:
        t = prism_tower(n=n).with_stiffness(10.0)
        stiffness_matrix(t)  # pattern of the original built
        dN = 1e-3 * rng.standard_normal(t.nodes.shape)
        N2 = t.nodes + dN
        row: dict[str, float] = {}
        row["node array as the generator builds it"], _ = timed(
            lambda n=n: _tower_nodes(n), repeat * 20)
        row["node array N + dN"], _ = timed(lambda t=t, dN=dN: t.nodes + dN, repeat * 20)
        row["with_nodes"], _ = timed(lambda t=t, N2=N2: t.with_nodes(N2), repeat * 20)
        row["with_force_density"], _ = timed(
            lambda t=t: t.with_force_density(t.force_density), repeat * 20)
        row["with_stiffness"], _ = timed(lambda t=t: t.with_stiffness(5.0), repeat * 20)
        row["with_nodes + first K"], _ = timed(
            lambda t=t, N2=N2: stiffness_matrix(t.with_nodes(N2)), repeat)
        out[str(n)] = row
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--stages", type=int, nargs="+", default=[500, 2000])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--baseline-src", help="src directory of the baseline version")
    ap.add_argument("--json", action="store_true", help="print the raw figures as JSON")
    args = ap.parse_args()
    new = measure(args.stages, args.repeat)
    if args.json:
        print(json.dumps(new))
        return
    old = None
    if args.baseline_src:
        env = dict(os.environ, PYTHONPATH=args.baseline_src)
        res = subprocess.run([sys.executable, __file__, "--json", "--repeat", str(args.repeat),
                              "--stages", *map(str, args.stages)], env=env, check=True,
                             capture_output=True, text=True)
        old = json.loads(res.stdout)
    print("| stages | step | baseline (s) | tenseg (s) | ratio |")
    print("|---|---|---|---|---|")
    for n, row in new.items():
        for step, value in row.items():
            base = old[n][step] if old else None
            ratio = f"{base / value:.0f}x" if base else "-"
            btxt = f"{base:.3g}" if base else "-"
            print(f"| {n} | {step} | {btxt} | {value:.3g} | {ratio} |")


if __name__ == "__main__":
    main()
