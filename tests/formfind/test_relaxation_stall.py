"""Dynamic relaxation stops when it stalls at the rounding of the structure (issue 22)."""

from __future__ import annotations

import numpy as np

from tenseg.formfind.relaxation import STALL_PEAKS, dynamic_relaxation
from tenseg.topologies import regular_prism


def test_relaxation_below_its_rounding_stops_stalled_and_says_so():
    # a tolerance below the residual the prism's rounding leaves (4.5e-13 measured): the run
    # stops after STALL_PEAKS kinetic-energy peaks without gain, long before its 200,000 steps
    s = regular_prism(3).with_stiffness(bars=1e4, strings=1e3)
    s = s.with_supports([(i, "xyz") for i in range(3)])
    W = np.zeros((3, 6))
    W[0, 3:] = 0.3
    r = dynamic_relaxation(s, loads=W, tol=1e-15)
    assert not r.converged
    assert r.reason.startswith("stalled at relative residual")
    assert f"the last {STALL_PEAKS} kinetic-energy peaks" in r.reason
    assert r.iterations < 20_000
    assert 1e-15 < r.residual < 1e-10
    # the peaks' best residual did not improve by 10 % over the last window
    h = r.history
    assert h[-STALL_PEAKS:].min() > 0.9 * h[:-STALL_PEAKS].min()
