r"""The solvers of the prestress linear programs: HiGHS's dual simplex, or an interior point.

The programs of :mod:`tenseg.statics.feasibility` have the form

.. math:: \min_{\mathbf x}\ \mathbf c^T\mathbf x \quad\text{s.t.}\quad
          \mathbf A_{eq}\mathbf x = \mathbf b_{eq},\ \
          \mathbf A_{ub}\mathbf x \le \mathbf b_{ub},\ \
          \mathbf l \le \mathbf x \le \mathbf u ,

with one column per member (and one for the margin or the peak) and the
sparse equilibrium matrix as :math:`\mathbf A_{eq}`.  Which solver, chosen by
measurement (``benchmarks/bench_scale.py``, ``benchmarks/README.md``):

``"simplex"``
    ``scipy.optimize.linprog(method="highs-ds")``.  Up to
    :data:`TUNED_MEMBERS` members with HiGHS's defaults, the reference path
    whose vertex every output of the small structures was recorded with.
    Beyond it without presolve and with Devex pricing: HiGHS's presolve and
    dual steepest edge cost more than they save on these programs (3-4x on a
    prism tower of 10^4-10^5 members, 1.5x on a class-1 Snelson tower).  The
    simplex still takes about one iteration per three members, each growing
    with the size, so its time grows as :math:`m^{1.7}`.
``"ipm"``
    The interior point method of Clarabel (optional: ``pip install
    "tenseg[lp]"``), whose sparse LDL factorisation of the KKT system follows
    the structure of the equilibrium matrix (a band for a tower, a
    two-dimensional pattern for a plate): 10-13 iterations of about linear
    cost, so its time grows as :math:`m^{1.1\text{-}1.2}`.  It ends in the
    relative interior of the optimal face instead of a vertex: the optimum
    value (the margin) agrees with the simplex's to about :math:`10^{-10}`, the
    force densities are another optimal point where the optimum is not unique.
    A solution that does not meet the tolerances (:data:`IPM_TOL`, checked
    again here on the equality and bound residuals) goes to the simplex.
``"auto"``
    ``"ipm"`` beyond :data:`IPM_MEMBERS` members when Clarabel is installed,
    else ``"simplex"``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from .._optional import available
from ..errors import StructureError

__all__ = ["IPM_MEMBERS", "IPM_TOL", "LP_METHODS", "TUNED_MEMBERS", "LPSolution", "solve_lp"]

#: The solvers :func:`solve_lp` knows.
LP_METHODS = ("auto", "simplex", "ipm")
#: Beyond this many members the simplex runs without presolve, with Devex pricing.
TUNED_MEMBERS = 5_000
#: Beyond this many members ``"auto"`` takes the interior point method (when installed).
IPM_MEMBERS = 5_000
#: Duality gap and feasibility tolerances of the interior point method (O(1) scaled data).
IPM_TOL = 1e-9


class LPSolution(NamedTuple):
    """What :func:`solve_lp` found: ``status`` 0 (optimal), 2 (infeasible) or another failure.

    ``x`` is ``None`` without a solution; ``solver`` names the one that gave it
    (``"highs-ds"``, ``"highs-ds tuned"`` or ``"clarabel"``), ``nit`` its iterations.
    """

    status: int
    x: np.ndarray | None
    message: str
    solver: str
    nit: int = 0


def check_lp_method(method: str) -> str:
    """The ``lp_method`` argument, refused unless one of :data:`LP_METHODS`."""
    if method not in LP_METHODS:
        raise StructureError(f"lp_method must be one of {', '.join(map(repr, LP_METHODS))}; "
                             f"got {method!r}")
    return method


def solve_lp(c: np.ndarray, A_ub: sp.csr_matrix, b_ub: np.ndarray, A_eq: sp.csr_matrix | None,
             b_eq: np.ndarray | None, bounds: np.ndarray, *, members: int,
             method: str = "auto") -> LPSolution:
    """Solve the program (module notes) with the solver ``method`` picks for ``members``."""
    use_ipm = method == "ipm" or (method == "auto" and members > IPM_MEMBERS)
    if use_ipm and available("clarabel"):
        found = _clarabel(c, A_ub, b_ub, A_eq, b_eq, bounds)
        if found is not None:
            return found
    return _highs(c, A_ub, b_ub, A_eq, b_eq, bounds, tuned=members > TUNED_MEMBERS)


def _highs(c: np.ndarray, A_ub: sp.csr_matrix, b_ub: np.ndarray, A_eq: sp.csr_matrix | None,
           b_eq: np.ndarray | None, bounds: np.ndarray, *, tuned: bool) -> LPSolution:
    from scipy.optimize import linprog  # lazily: `import tenseg` stays fast

    options = {"presolve": False, "simplex_dual_edge_weight_strategy": "devex"} if tuned else {}
    res = linprog(c, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=bounds,
                  method="highs-ds", options=options)
    x = None if res.x is None else np.asarray(res.x, dtype=float)
    return LPSolution(int(res.status), x, str(res.message),
                      "highs-ds tuned" if tuned else "highs-ds", int(getattr(res, "nit", 0)))


def _clarabel(c: np.ndarray, A_ub: sp.csr_matrix, b_ub: np.ndarray, A_eq: sp.csr_matrix | None,
              b_eq: np.ndarray | None, bounds: np.ndarray) -> LPSolution | None:
    """Clarabel's solution, or ``None`` for the simplex to decide (not solved, or inaccurate).

    Clarabel solves min q^T x s.t. G x + s = h with s in a product of cones: the
    equality rows in the zero cone, the inequality rows and the finite bounds
    (as rows of +-I) in the non-negative cone.
    """
    import clarabel

    n = c.size
    lo, hi = bounds[:, 0], bounds[:, 1]
    has_lo, has_hi = np.flatnonzero(np.isfinite(lo)), np.flatnonzero(np.isfinite(hi))
    eye = sp.identity(n, format="csr")
    blocks = [] if A_eq is None else [sp.csr_matrix(A_eq)]
    rhs = [] if A_eq is None or b_eq is None else [np.asarray(b_eq, dtype=float)]
    n_eq = 0 if A_eq is None else A_eq.shape[0]
    blocks += [sp.csr_matrix(A_ub), -eye[has_lo], eye[has_hi]]
    rhs += [np.asarray(b_ub, dtype=float), -lo[has_lo], hi[has_hi]]
    G = sp.vstack(blocks, format="csc")
    h = np.concatenate(rhs)
    cones = ([clarabel.ZeroConeT(n_eq)] if n_eq else []) + \
        [clarabel.NonnegativeConeT(G.shape[0] - n_eq)]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = IPM_TOL
    solver = clarabel.DefaultSolver(sp.csc_matrix((n, n)), np.asarray(c, dtype=float), G, h,
                                    cones, settings)
    sol = solver.solve()
    status = str(sol.status)
    if "PrimalInfeasible" in status:
        return LPSolution(2, None, f"the program is infeasible (Clarabel: {status})", "clarabel",
                          int(sol.iterations))
    if status not in ("Solved", "AlmostSolved"):
        return None
    x = np.asarray(sol.x, dtype=float)
    # the tolerances once more, on the unscaled rows: the simplex decides otherwise
    scale = max(1.0, float(np.abs(h).max(initial=0.0)))
    residual = G @ x - h
    worst_eq = float(np.abs(residual[:n_eq]).max(initial=0.0))
    worst_ub = float(residual[n_eq:].max(initial=0.0))
    if not (math.isfinite(worst_eq) and worst_eq <= 100 * IPM_TOL * scale
            and worst_ub <= 100 * IPM_TOL * scale):
        return None
    return LPSolution(0, x, f"optimal (Clarabel: {status})", "clarabel", int(sol.iterations))
