"""Benchmark of loading large structure files: ``tenseg.load`` of 10^5 members and scaling.

The structures are random valid ones on a jittered cubic grid of nodes, members
joining grid neighbours (no duplicates), a quarter of them bars, written with
:func:`tenseg.save`.  Two kinds of file:

- *plain*: nodes, members, force densities, node names and one support (a
  generator's output);
- *full*: also a load on every node, a support on every seventh node, a
  stiffness, a mass and a material per member and names for every member.

For each size and format the median of ``--repeat`` loads (after one untimed
load, which imports the modules) is printed with the time per member, so that
linear scaling shows as a constant column.  The acceptance of the file-format
work: a 10^5-member JSON file loads in at most 1 s.

Usage: ``.venv/bin/python benchmarks/bench_load.py [--members 25000 50000 100000]
[--repeat 5] [--formats json yaml]``; set ``OPENBLAS_NUM_THREADS=1`` for one BLAS
thread (loading uses none: the numbers should not change).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import timed

import tenseg
from tenseg import Material, Structure


def grid_structure(m: int, *, full: bool, seed: int = 0) -> Structure:
    """A valid structure of ``m`` members (see the module docstring)."""
    rng = np.random.default_rng(seed)
    n = m // 3 + 2000
    side = int(np.ceil(n ** (1 / 3)))
    grid = np.stack(np.meshgrid(*[np.arange(side)] * 3, indexing="ij"), 0).reshape(3, -1)
    nodes = grid[:, :n] + rng.uniform(-0.2, 0.2, (3, n))
    idx = np.arange(n)
    pairs = np.concatenate([np.stack([idx[:-o], idx[o:]], 1) for o in (1, side, side * side)])
    pairs = pairs[rng.permutation(len(pairs))[:m]]
    mb = m // 4
    extra = {}
    if full:
        steel = Material("steel", density=7862.0, youngs_modulus=2.06e11, yield_strength=6.9e8)
        extra = {"loads": rng.normal(size=(3, n)), "stiffness": rng.uniform(1e3, 2e3, m),
                 "mass": rng.uniform(1.0, 2.0, m), "materials": [steel] * m,
                 "supports": [(i, "xyz") for i in range(0, n, 7)],
                 "bar_names": [f"b{k}" for k in range(mb)],
                 "string_names": [f"s{k}" for k in range(m - mb)]}
    else:
        extra = {"supports": [(0, "xyz")]}
    return Structure(nodes, bars=pairs[:mb], strings=pairs[mb:],
                     force_density=np.r_[-np.ones(mb), np.ones(m - mb)],
                     node_names=[f"n{i}" for i in range(n)], **extra)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--members", type=int, nargs="+", default=[25_000, 50_000, 100_000])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--formats", nargs="+", default=["json", "yaml"])
    args = parser.parse_args()
    print("| file | format | members | size MB | save s | load s (median) | us per member |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ("plain", "full"):
            for fmt in args.formats:
                for m in args.members:
                    s = grid_structure(m, full=kind == "full")
                    path = Path(tmp) / f"{kind}{m}.{fmt}"
                    t0 = time.perf_counter()
                    tenseg.save(s, path)
                    saved = time.perf_counter() - t0
                    tenseg.load(path)  # imports, caches
                    repeat = args.repeat if fmt == "json" else max(1, args.repeat // 2)
                    t, back = timed(lambda path=path: tenseg.load(path), repeat)
                    assert back.n_members == m
                    print(f"| {kind} | {fmt} | {m:,} | {path.stat().st_size / 1e6:.1f} | "
                          f"{saved:.2f} | {t:.3f} | {t / m * 1e6:.2f} |", flush=True)


if __name__ == "__main__":
    main()
