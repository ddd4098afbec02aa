"""Time the peer package tnsgrt on a structure saved by bench_tower.py.

Run under the peer's own virtualenv (it needs numpy<2):
``.venv-tnsgrt/bin/python benchmarks/peer_tnsgrt.py tower.npz [--no-modes]``.  Prints one
JSON object with the timings (seconds) and what each step returned; ``--no-modes`` skips
the eigensolver (which does not converge on towers of 500 stages and more).
"""

import json
import sys
import time
import warnings

import numpy as np
from tnsgrt.structure import Structure


def main(path: str, modes: bool = True) -> None:
    data = np.load(path)
    nodes, bars, strings = data["nodes"], data["bars"], data["strings"]
    members = np.vstack([strings, bars]).T  # tnsgrt: strings first, members as columns
    out = {}
    t = time.perf_counter()
    s = Structure(nodes, members, number_of_strings=len(strings))
    out["build_s"] = time.perf_counter() - t

    t = time.perf_counter()
    try:
        s.equilibrium()
        out["prestress_s"] = time.perf_counter() - t
        lam = s.member_properties["lambda_"].to_numpy()
        out["prestress_min_string_lambda"] = float(lam[: len(strings)].min())
    except Exception as exc:  # the peer raises a bare Exception when infeasible
        out["prestress_s"] = time.perf_counter() - t
        out["prestress_error"] = repr(exc)

    s.member_properties["stiffness"] = 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t = time.perf_counter()
        S, _F, _normal = s.stiffness()
        out["stiffness_s"] = time.perf_counter() - t
    if not modes:
        print(json.dumps(out))
        return
    t = time.perf_counter()
    try:
        d, _ = S.eigs(k=26)
        out["modes_s"] = time.perf_counter() - t
        out["modes_lowest"] = [float(x) for x in np.sort(d)[:8]]
    except Exception as exc:  # ARPACK non-convergence
        out["modes_s"] = time.perf_counter() - t
        out["modes_error"] = type(exc).__name__ + ": " + str(exc)[:200]
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1], modes="--no-modes" not in sys.argv[2:])
