r"""Feasible prestress: force densities with strings in tension and bars in compression.

A tensegrity prestress is a force-density vector :math:`\boldsymbol\sigma`
(bars first, tension positive) in equilibrium (Secs. 2.4, 2.6),

.. math:: \mathbf A\boldsymbol\sigma = \mathbf w, \qquad
          \gamma_k = \sigma_k > 0 \ \text{(strings)}, \qquad
          \lambda_k = -\sigma_k > 0 \ \text{(bars)},

with :math:`\mathbf A` the equilibrium matrix of the free coordinates
(:func:`~tenseg.statics.equilibrium.equilibrium_matrix`).  It is found by
linear programming on sparse constraints (:mod:`tenseg.statics.lp_solvers`: HiGHS's
dual simplex, or beyond 5,000 members Clarabel's interior point method when it is
installed, whose time grows about linearly with the members); a small unloaded
structure with one self-stress state gets the LP's optimum in closed form (the state
scaled to :math:`\max_k|\sigma_k| = 1`, margin :math:`\min_k|\sigma_k|`), which HiGHS
would return too.

Without loads the *margin* t is maximised,

.. math:: \max_{\boldsymbol\sigma, t}\ t \quad\text{s.t.}\quad
          \mathbf A\boldsymbol\sigma = \mathbf 0,\ \ \sigma_{\text{strings}} \ge t,\ \
          -\sigma_{\text{bars}} \ge t,\ \ -1 \le \boldsymbol\sigma \le 1,

so the answer is normalised to :math:`\max_k|\sigma_k| = 1` N/m (any positive
multiple is also a prestress).  It is strictly feasible when
:math:`t > ` ``MARGIN_TOL`` (1e-6, ten times the LP's feasibility tolerance on
the O(1) scaled problem).

With loads W the problem is solved in two phases: (1) the least peak
:math:`p^* = \min \max_k|\sigma_k|` subject to :math:`\mathbf A\boldsymbol\sigma = \mathbf w`
and the (non-strict) signs — infeasible means no admissible force densities
carry the loads; (2) the largest margin with :math:`|\boldsymbol\sigma| \le`
``peak_factor`` :math:`p^*`.  Strict feasibility then needs
:math:`t > 10^{-6}\,p^*`.

Diagnostics: when no strictly feasible self-stress exists the message says
why — ``s = 0`` self-stress states, or the members that *no* sign-respecting
self-stress can load (found by one more LP, maximising the number of stressed
members over the cone of admissible self-stresses).

Scaling: the LP works on member forces relative to the median length,
:math:`y_k = \sigma_k \ell_k`, :math:`\ell_k = \|\mathbf m_k\|/\operatorname{median}\|\mathbf m\|`,
with the column-normalised :math:`\bar{\mathbf A}` and loads divided by
their largest entry, so its coefficients are O(1) whatever the units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import InfeasibleError, StructureError
from ..resolved import ResolvedStructure
from ..results import Result, finite_or_null, strict_data
from ..structure import Structure, as_structure
from .equilibrium import balance, loads_of, reactions_of
from .lp_solvers import LPSolution, check_lp_method, solve_lp
from .selfstress import normalized_equilibrium_matrix, self_stress_of

__all__ = ["MARGIN_TOL", "PrestressResult", "prestress", "prestress_of"]

#: Relative margin below which a prestress does not count as strictly feasible.
MARGIN_TOL = 1e-6

# Structures up to this many members and free coordinates with one self-stress state get
# the margin LP's optimum in closed form (_single_state_optimum).
_CLOSED_FORM_MEMBERS = 200


@dataclass(frozen=True, eq=False)
class PrestressResult(Result):
    """The outcome of :func:`prestress`.

    Attributes
    ----------
    feasible : bool
        True when every string is in tension and every bar in compression by
        more than the tolerance (strict feasibility).
    force_density : numpy.ndarray, shape (m,)
        Force densities (N/m, bars first, tension positive); the LP optimum
        even when not strictly feasible, ``nan`` when the LP gave no solution.
    margin : float
        min(min string sigma, min bar lambda), N/m; ``-inf`` when the LP gave
        no solution.
    normalisation : str
        How the answer is scaled.
    reactions : numpy.ndarray, shape (d, n)
        Support reactions (zero at free coordinates).
    residual : float
        Largest absolute equilibrium residual at the free coordinates, N.
    status : str
        ``"feasible"``, ``"not_strictly_feasible"``, ``"infeasible"`` (no
        admissible force densities carry the loads) or ``"solver_failed"``.
    message : str
        What happened, naming the constraints that block feasibility.
    peak : float
        Least peak ``|sigma|`` p* of phase 1 (loaded case), else 1.
    loaded : bool
        Whether loads at free coordinates were present.
    is_bar : numpy.ndarray of bool, shape (m,)
        Which members are bars (for :func:`tenseg.plot.plot_prestress`).
    solver : str
        Which solver gave the force densities: ``"closed form"`` (one
        self-stress state), ``"highs-ds"``, ``"highs-ds tuned"`` or ``"clarabel"``
        (:mod:`tenseg.statics.lp_solvers`); ``""`` when none did.

    ``.plot(ax=None)`` draws the force densities
    (:func:`tenseg.plot.plot_prestress`).
    """

    feasible: bool
    force_density: np.ndarray
    margin: float
    normalisation: str
    reactions: np.ndarray
    residual: float
    status: str
    message: str
    peak: float
    loaded: bool
    is_bar: np.ndarray = field(repr=False)
    solver: str = ""

    def _export(self) -> dict[str, Any]:
        # Without an LP solution there is nothing to report: say why instead of NaN.
        why = f"{self.status}: {self.message}"
        return {
            "feasible": bool(self.feasible),
            "status": self.status,
            "message": self.message,
            "margin": finite_or_null(self.margin, why),
            "peak": finite_or_null(self.peak, why),
            "loaded": bool(self.loaded),
            "normalisation": self.normalisation,
            "residual": finite_or_null(self.residual, why),
            "force_density": finite_or_null(self.force_density, why),
            "reactions": finite_or_null(self.reactions, why),
            "solver": self.solver,
        }

    def to_dict(self) -> dict[str, Any]:
        """Strict JSON data (see :class:`tenseg.results.Result`).

        ``force_density``, ``reactions``, ``margin``, ``peak`` and ``residual``
        are ``None`` when the LP gave no solution (status ``"infeasible"`` or
        ``"solver_failed"``); ``null_reasons`` gives the status and message.
        """
        return strict_data(self._export())


def _lp(c: np.ndarray, A_ub: sp.csr_matrix, b_ub: np.ndarray, A_eq: sp.csr_matrix,
        b_eq: np.ndarray, bounds: np.ndarray, method: str = "auto") -> LPSolution:
    eq = A_eq.shape[0] > 0  # none when every coordinate is fixed: no equilibrium rows
    # the solver by size (lp_solvers: HiGHS dual simplex, or Clarabel's interior point)
    return solve_lp(c, A_ub, b_ub, A_eq if eq else None, b_eq if eq else None, bounds,
                    members=A_ub.shape[0], method=method)


def _binding(r: ResolvedStructure, x: np.ndarray, margin: float, tol: float) -> str:
    signed = np.where(r.is_bar, -x, x)
    worst = np.flatnonzero(signed <= margin + tol)
    names = ", ".join(r.member_label(int(k)) for k in worst[:6])
    more = f" and {worst.size - 6} more" if worst.size > 6 else ""
    return f"{names}{more}"


def prestress(structure: Structure, *, loads: Any = None, peak_factor: float = 2.0,
              require: bool = False, lp_method: str = "auto") -> PrestressResult:
    r"""A strictly feasible prestress, by linear programming (see the module notes).

    Parameters
    ----------
    structure : Structure
    loads : array_like, shape (d, n), optional
        External loads W (N); default ``structure.loads``.  Loads on fixed
        coordinates go straight into the reactions.
    peak_factor : float
        Phase 2 (loaded) allows force densities up to ``peak_factor`` times
        the least peak of phase 1; must be >= 1.
    require : bool
        Raise :class:`InfeasibleError` instead of returning a result that is
        not strictly feasible.
    lp_method : {"auto", "simplex", "ipm"}
        The solver of the linear programs (:mod:`tenseg.statics.lp_solvers`):
        HiGHS's dual simplex, Clarabel's interior point method (when installed,
        else the simplex), or by size (the default: the interior point beyond
        5,000 members).

    Returns
    -------
    PrestressResult

    Raises
    ------
    StructureError
        For a structure without members or bad arguments.
    InfeasibleError
        With ``require=True``, when no strictly feasible prestress exists.

    Examples
    --------
    >>> from tenseg.topologies import planar_cross
    >>> r = prestress(planar_cross())
    >>> r.feasible, r.force_density.round(6).tolist()
    (True, [-1.0, -1.0, 1.0, 1.0, 1.0, 1.0])
    """
    s = as_structure(structure)
    if s.n_members == 0:
        raise StructureError("the structure has no members: add bars and strings first")
    try:
        pf = float(peak_factor)
    except (TypeError, ValueError):
        raise StructureError(f"peak_factor must be a number >= 1; got {peak_factor!r}") from None
    if not (math.isfinite(pf) and pf >= 1.0):
        raise StructureError(f"peak_factor must be a finite number >= 1; got {peak_factor!r}")
    r = s.resolved()
    return prestress_of(r, loads_of(r, loads), pf, require, check_lp_method(lp_method))


class _Scaled(NamedTuple):
    """The LPs' data in O(1) units (module notes): unknowns ``y = x * ell / c``."""

    ell: np.ndarray  # (m,) lengths over their median
    c: float  # w_scale / L_ref (loaded) or 1
    b_eq: np.ndarray  # right-hand side: w / w_scale, or 0
    sgn: np.ndarray  # (m,) -1 for bars, +1 for strings
    A_signed: sp.csr_matrix  # Abar diag(sgn)
    loaded: bool
    method: str = "auto"  # the solver (lp_solvers.LP_METHODS)


def prestress_of(r: ResolvedStructure, W: np.ndarray, pf: float = 2.0,
                 require: bool = False, method: str = "auto") -> PrestressResult:
    """:func:`prestress` of resolved data with checked loads W (d, n), peak factor and solver."""
    lp = _scaled(r, W)._replace(method=method)
    m = r.n_members
    peak = 1.0
    if lp.loaded:
        res1 = _least_peak(lp)
        if res1.status != 0:
            status = "infeasible" if res1.status == 2 else "solver_failed"
            msg = ("no force densities with every string in tension and every bar in "
                   "compression balance the loads (phase 1 LP infeasible); move the loads, "
                   "add members or supports" if res1.status == 2 else
                   f"phase 1 LP failed: {res1.message}")
            return _finish(r, np.full(m, np.nan), -math.inf, W, status, msg, math.nan,
                           lp.loaded, require, "")
        peak = float(res1.x[-1])
        bound = pf * peak
        normalisation = (f"force densities carry the loads; |sigma| <= peak_factor * p* = "
                         f"{pf:g} * {peak * lp.c:.6g} N/m (p* is the least possible peak)")
    else:
        bound = 1.0
        normalisation = ("self-stress scaled so that max |sigma_k| = 1 N/m (the LP bound); "
                         "any positive multiple is also a prestress")
        x = _single_state_optimum(r)
        if x is not None:
            margin = float(np.min(np.where(r.is_bar, -x, x)))
            return _finish(r, x, margin, W, "feasible",
                           "every string in tension and every bar in compression",
                           1.0, lp.loaded, require, normalisation, solver="closed form")
    res = _largest_margin(lp, bound)
    if res.status != 0:
        return _finish(r, np.full(m, np.nan), -math.inf, W, "solver_failed",
                       f"margin LP failed: {res.message}", peak * lp.c, lp.loaded, require, "")
    v = lp.ell * res.x[-1] + res.x[:m]
    x = lp.sgn * v / lp.ell * lp.c
    return _verdict(r, lp, x, W, peak, require, normalisation, res.solver)


def _scaled(r: ResolvedStructure, W: np.ndarray) -> _Scaled:
    """Scale the unknowns and the loads so that the LP's coefficients are O(1)."""
    w = r.topology.restrict(W)
    w_scale = float(np.abs(w).max()) if w.size else 0.0
    loaded = w_scale > 0.0
    L = r.lengths
    L_ref = float(np.median(L))
    ell = L / L_ref
    Abar = normalized_equilibrium_matrix(r)  # shared with self_stress: not modified
    # Scaled unknowns: y = x * ell / c with c = w_scale / L_ref (loaded) or 1, so
    # that A x = w becomes Abar y = w / w_scale (loaded) or Abar y = 0.  Signed:
    # y = sgn * v with sgn = +1 for strings, -1 for bars, and v >= 0 wanted.
    c = w_scale / L_ref if loaded else 1.0
    b_eq = w / w_scale if loaded else np.zeros(Abar.shape[0])
    sgn = np.where(r.is_bar, -1.0, 1.0)
    A_signed = (Abar @ sp.diags(sgn)).tocsr()
    return _Scaled(ell=ell, c=c, b_eq=b_eq, sgn=sgn, A_signed=A_signed, loaded=loaded)


def _least_peak(lp: _Scaled) -> Any:
    """Phase 1 (loaded): min p  s.t.  Abar sgn v = b, 0 <= v_k <= ell_k p."""
    m = lp.ell.size
    A_signed, ell = lp.A_signed, lp.ell
    A_eq = sp.hstack([A_signed, sp.csr_matrix((A_signed.shape[0], 1))], format="csr")
    A_ub = sp.hstack([sp.identity(m, format="csr"), sp.csr_matrix(-ell[:, None])],
                     format="csr")
    obj = np.zeros(m + 1)
    obj[-1] = 1.0
    bounds = np.column_stack([np.zeros(m + 1), np.full(m + 1, np.inf)])
    return _lp(obj, A_ub, np.zeros(m), A_eq, lp.b_eq, bounds, lp.method)


def _largest_margin(lp: _Scaled, bound: float) -> Any:
    """The margin LP: v = ell t + u, u >= 0, so every signed force density is >= t.

    max t  s.t.  Abar sgn (ell t + u) = b,  ell t + u <= ell * bound,  |t| <= bound.
    (Substituting v keeps the margin out of m inequality rows: several times faster.)
    """
    m = lp.ell.size
    A_signed, ell = lp.A_signed, lp.ell
    A_eq = sp.hstack([A_signed, sp.csr_matrix((A_signed @ ell)[:, None])], format="csr")
    A_ub = sp.hstack([sp.identity(m, format="csr"), sp.csr_matrix(ell[:, None])], format="csr")
    obj = np.zeros(m + 1)
    obj[-1] = -1.0
    bounds = np.column_stack([np.append(np.zeros(m), -bound), np.append(np.full(m, np.inf),
                                                                       bound)])
    return _lp(obj, A_ub, ell * bound, A_eq, lp.b_eq, bounds, lp.method)


def _verdict(r: ResolvedStructure, lp: _Scaled, x: np.ndarray, W: np.ndarray, peak: float,
             require: bool, normalisation: str, solver: str) -> PrestressResult:
    """Strictly feasible or not, and why not: the constraints that block the margin."""
    margin = float(np.min(np.where(r.is_bar, -x, x)))
    t_tol = MARGIN_TOL * (peak * lp.c if lp.loaded else 1.0)
    if margin > t_tol:
        status, msg = "feasible", "every string in tension and every bar in compression"
    else:
        status = "not_strictly_feasible"
        blocked = _binding(r, x, margin, max(t_tol, 1e-9 * float(np.abs(x).max(initial=0))))
        if lp.loaded:
            msg = (f"the loads can be carried only with margin {margin:.3g} <= {t_tol:.3g}: "
                   f"members at the limit: {blocked}")
        else:
            msg = _no_prestress_reason(r, lp, margin, blocked)
    return _finish(r, x, margin, W, status, msg, peak * lp.c, lp.loaded, require,
                   normalisation, solver=solver)


def _single_state_optimum(r: ResolvedStructure) -> np.ndarray | None:
    r"""The margin LP's optimum in closed form, for one self-stress state (or None).

    With a single state :math:`\mathbf z` (s = 1) every self-stress is
    :math:`\alpha\mathbf z`.  With :math:`q_k = \pm z_k` (+ strings, - bars) of
    one sign, the LP (module notes) maximises :math:`\min_k \alpha q_k` subject
    to :math:`\alpha q_k \le 1`: the optimum is :math:`\alpha = 1/\max_k q_k`,
    margin :math:`\min_k q_k / \max_k q_k`, the same vertex HiGHS finds, without
    the LP (and without importing :mod:`scipy.optimize`, which dominates the
    start of ``tenseg analyze`` on a small structure).  Only small structures
    (the dense SVD of :func:`self_stress`) and strictly feasible states take this
    path; the others, and every diagnosis of infeasibility, go to the LP.
    """
    if r.n_members > _CLOSED_FORM_MEMBERS or r.n_free > _CLOSED_FORM_MEMBERS:
        return None
    ss = self_stress_of(r)
    if ss.n_self_stress != 1 or ss.self_stress is None:
        return None
    z = np.asarray(ss.self_stress[:, 0], dtype=float)
    q = np.where(r.is_bar, -z, z)
    if q.sum() < 0:
        z, q = -z, -q
    peak = float(q.max(initial=0.0))
    if not (peak > 0 and float(q.min()) > MARGIN_TOL * peak):
        return None
    return z / peak


def _unstressable(r: ResolvedStructure, A_signed: sp.csr_matrix,
                  method: str = "auto") -> np.ndarray | None:
    """Members that no sign-respecting self-stress can load.

    LP: max sum(u) s.t. Abar sgn v = 0, v >= u, 0 <= u <= 1, v >= 0.  The
    admissible self-stresses form a convex cone, so one of them stresses every
    member that any of them stresses, and scaling it puts u_k = 1 there; the
    members left at u_k = 0 can never be stressed.
    """
    m = r.n_members
    eye = sp.identity(m, format="csr")
    A_eq = sp.hstack([A_signed, sp.csr_matrix(A_signed.shape)], format="csr")
    A_ub = sp.hstack([-eye, eye], format="csr")
    obj = np.concatenate([np.zeros(m), -np.ones(m)])
    bounds = np.column_stack([np.zeros(2 * m), np.append(np.full(m, np.inf), np.ones(m))])
    res = _lp(obj, A_ub, np.zeros(m), A_eq, np.zeros(A_signed.shape[0]), bounds, method)
    if res.status != 0 or res.x is None:
        return None
    return np.flatnonzero(res.x[m:] < 0.5)


def _no_prestress_reason(r: ResolvedStructure, lp: _Scaled, margin: float,
                         blocked: str) -> str:
    s = self_stress_of(r, bases=False).n_self_stress  # the count, not the basis
    if s == 0:
        return ("no self-stress puts every string in tension: the structure has s = 0 "
                "self-stress states")
    never = _unstressable(r, lp.A_signed, lp.method)
    if never is not None and never.size:
        names = ", ".join(r.member_label(int(k)) for k in never[:8])
        more = f" and {never.size - 8} more" if never.size > 8 else ""
        what = (f"no admissible self-stress (strings pulling, bars pushing) loads "
                f"{names}{more}")
    else:
        what = f"members at the limit: {blocked}"
    return (f"no self-stress puts every string in tension and every bar in compression: "
            f"the best of the s = {s} self-stress states has margin {margin:.3g}; {what}")


def _finish(r: ResolvedStructure, x: np.ndarray, margin: float, W: np.ndarray, status: str,
            message: str, peak: float, loaded: bool, require: bool,
            normalisation: str, *, solver: str = "") -> PrestressResult:
    if require and status != "feasible":
        raise InfeasibleError(f"no strictly feasible prestress ({status}): {message}")
    if np.all(np.isfinite(x)):
        reactions = reactions_of(r, x, W, rtol=None)
        res = r.topology.restrict(balance(r, x, W))
        residual = float(np.abs(res).max()) if res.size else 0.0
    else:
        reactions = np.full_like(W, np.nan)
        residual = math.nan
    x.flags.writeable = False
    return PrestressResult(feasible=status == "feasible", force_density=x, margin=margin,
                           normalisation=normalisation, reactions=reactions,
                           residual=residual, status=status, message=message, peak=peak,
                           loaded=loaded, is_bar=r.is_bar, solver=solver)
