"""Benchmark of the design machinery of Chapter 3 on planar T-Bars of order n.

- ``solve_member_forces`` for the loaded design case (strings and radial bars
  slack): the dense SVD path against the sparse normal-equation LU path on the
  same structure (the dense path is used up to ``DENSE_LIMIT`` entries);
- ``size_members`` over the n + 1 design cases against a per-member Python
  loop that applies the same formulas (how a script without array code
  would do it), on the same forces;
- the whole cross-validation ``verify_design("tbar", n=...)``: build, solve
  n + 1 cases, size, sum.

Usage: ``.venv/bin/python benchmarks/bench_design.py`` (set
``OPENBLAS_NUM_THREADS=1`` to time with one BLAS thread).
"""

from __future__ import annotations

import math

import numpy as np
from _timing import timed

import tenseg.statics.forces as forces
from tenseg import STEEL
from tenseg.design import size_members, verify_design
from tenseg.topologies import tbar


def loop_sizing(s, F):
    """The same sizing as size_members, one member at a time."""
    total = 0.0
    for k in range(s.n_members):
        ell = float(s.lengths[k])
        f = max(abs(float(F[c, k])) for c in range(F.shape[0]))
        if k < s.n_bars:
            r = (4 * f * ell**2 / (STEEL.youngs_modulus * math.pi**3)) ** 0.25
        else:
            r = math.sqrt(f / STEEL.yield_strength / math.pi)
        total += STEEL.density * math.pi * r * r * ell
    return total


def main() -> None:
    rows = ["| T-Bar order n | members | solve dense (s) | solve sparse (s) | dense/sparse | "
            "size_members (s) | loop (s) | loop/size_members | verify (s) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for n in (6, 8, 10):
        s = tbar(n, math.radians(15.0))
        zero = np.zeros(s.n_members, dtype=bool)
        zero[: s.n_bars - 2**n] = True
        zero[s.n_bars:] = True
        saved = forces.DENSE_LIMIT
        forces.DENSE_LIMIT = 10**12
        t_dense, r1 = timed(lambda s=s, z=zero: forces.solve_member_forces(s, zero=z), 3)
        forces.DENSE_LIMIT = 0
        t_sparse, r2 = timed(lambda s=s, z=zero: forces.solve_member_forces(s, zero=z), 3)
        forces.DENSE_LIMIT = saved
        assert np.allclose(r1.force, r2.force, rtol=1e-10, atol=1e-12)
        rng = np.random.default_rng(0)
        F = np.where(s.is_bar, -1.0, 1.0) * rng.uniform(0.1, 1.0, (n + 1, s.n_members))
        t_size, res = timed(lambda s=s, F=F: size_members(s, cases=[f for f in F]), 5)
        t_loop, tot = timed(lambda s=s, F=F: loop_sizing(s, F), 3)
        assert math.isclose(tot, res.total_mass, rel_tol=1e-12)
        t_ver, chk = timed(lambda n=n: verify_design("tbar", n=n, alpha_deg=15.0), 1)
        assert chk.agrees
        rows.append(f"| {n} | {s.n_members} | {t_dense:.4f} | {t_sparse:.4f} | "
                    f"{t_dense / t_sparse:.1f} | {t_size:.5f} | {t_loop:.4f} | "
                    f"{t_loop / t_size:.0f} | {t_ver:.3f} |")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
