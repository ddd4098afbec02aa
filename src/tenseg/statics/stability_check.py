r"""Eliminating rigid-body modes and the stability test (Secs. 2.5.2 and 2.5.3).

Every displacement splits as :math:`\mathbf h = \mathbf B_R\mathbf z_R + \mathbf B_E\mathbf z_E`,
where the columns of :math:`\mathbf B_R` span the rigid motions
(:func:`~tenseg.statics.rigid.rigid_body_motions`, which also respects the
supports) and :math:`\mathbf B_E` is an orthonormal basis of their orthogonal
complement, :math:`\mathbf B_E^T\mathbf B_E = \mathbf I`,
:math:`\mathbf B_E^T\mathbf B_R = \mathbf 0`.  The elastic stiffness is

.. math:: \mathbf K_E = \mathbf B_E^T\mathbf K\,\mathbf B_E ,

and the equilibrium is *stable* when :math:`\mathbf K_E \succ 0`.

The verdict: decided by what the computation resolves
-----------------------------------------------------
A fixed threshold (formerly :math:`10^3\varepsilon\|\mathbf K\|_\infty`) is the
rounding level of the *assembled* matrix, not of an eigenvalue: the lowest
elastic eigenvalue of a slender tower falls as :math:`N^{-4}` with the number
of stages N (:math:`N^4\underline\xi \approx 1.8\cdot10^3` N/m for the towers of
:func:`~tenseg.topologies.prism_tower` with :math:`\kappa = 10\max|\sigma|`) and
crosses any fixed multiple of :math:`\varepsilon\|\mathbf K\|` while still
being a well-determined physical number.  The verdict instead encloses the
lowest eigenvalue and compares the enclosure with the rounding level of the
mode it belongs to.

*Reference operator.*  :math:`\mathbf K = \sum_k \mathbf d_k\mathbf d_k^T\otimes\mathbf L_k`
is applied member by member, never through the assembled sparse matrix:

.. math:: e_k(\mathbf y) = \sigma_k\|\boldsymbol\delta_k\|^2
          + (\kappa_k - \sigma_k)(\mathbf u_k^T\boldsymbol\delta_k)^2, \qquad
          \mathbf y^T\mathbf K\mathbf y = \sum_k e_k(\mathbf y),

with :math:`\boldsymbol\delta_k = \mathbf y_j - \mathbf y_i` the relative
displacement of member k (and :math:`\mathbf K\mathbf y` scattered from the member
forces :math:`\sigma_k\boldsymbol\delta_k
+ (\kappa_k - \sigma_k)\mathbf u_k\mathbf u_k^T\boldsymbol\delta_k`).
Summing the diagonal blocks of the assembled matrix rounds at
:math:`\varepsilon\|\mathbf K\|`, far above the energy of a soft mode; member by
member, the rounding follows the mode.  The assembled matrix only finds the
subspace (dense ``eigh`` of :math:`\mathbf K_E`, or shift-invert Lanczos, below).

*Rayleigh–Ritz.*  On the orthonormal basis :math:`\mathbf Q` (p columns,
orthogonal to :math:`\mathbf B_R`) the Ritz vectors :math:`\mathbf y_i` and values
:math:`\theta_i = \sum_k e_k(\mathbf y_i)` (pairwise summation) come with the
residuals :math:`\mathbf r_i = \mathbf P\mathbf K\mathbf y_i - \theta_i\mathbf y_i`,
:math:`\mathbf P = \mathbf I - \mathbf B_R\mathbf B_R^T`: the residuals of
:math:`\mathbf K_E` itself, so the rigid motions, projected out, never enter
the bound.  Their norms are raised by the rounding of their own computation
(:math:`(d + 3 + v)\,\varepsilon\sqrt d\,\|\mathbf g\|` with
:math:`g_i = \sum_{k \ni i}(|\sigma_k| + |\kappa_k - \sigma_k|)\|\boldsymbol\delta_k\|`
and v the largest number of members at a node).

*Enclosure* :math:`\theta_1 - b_1 \le \underline\xi \le \theta_1`.  The upper
end is Courant–Fischer.  For the lower end, let the lowest j Ritz vectors have
the block residual :math:`\mathbf R_j` and let :math:`\mu_{j+1} \le \xi_{j+1}`.
If :math:`g = \mu_{j+1} - \|\mathbf R_j\| > \theta_j` then (the Kato–Temple
inequality for a cluster: the Schur complement of the compression to
:math:`\mathbf Y_j` and Weyl's theorem)

.. math:: \xi_i \ge \theta_i - \frac{\|\mathbf R_j\|_2^2}{g - \theta_i},
          \qquad i \le j,

and :math:`b_1` is the least of these over j and of
:math:`\|\mathbf R_p\|_2` (Kahan's theorem for all p Ritz pairs), so a
degenerate pair (the two bending directions of a tower) is bounded as one
cluster.  :math:`\mu_{j+1} = \theta_{j+1} - \|\mathbf R_p\|_2` rests on the
Ritz values being the p lowest eigenvalues: certain for the dense path (the
spectrum of :math:`\mathbf K_E` is complete), and for the sparse path the
standard property of shift-invert Lanczos (the eigenvalues nearest the
shift converge first) with the shift certified below the whole spectrum, so
:math:`\underline\xi \ge \text{shift}` in any case.  The error of the
eigenvalue is thereby quadratic in the residual: a tower of 11,111 stages
has :math:`\theta_1 = 1.18\cdot10^{-13}` N/m :math:`= 5\varepsilon\|\mathbf K\|_\infty`,
residuals of :math:`1.6\cdot10^{-14}` (the floor of the shift-invert solve of the
assembled matrix), and :math:`b_1 = 2.9\cdot10^{-17}`: margin :math:`4\cdot10^3`.

Sylvester counts were considered and are not used for the bound: the
inertia of :math:`\mathbf K - \mu\mathbf I` read from a sparse LU with diagonal
pivots (SuperLU, the signs of U's diagonal) is that of a symmetric matrix
only while the factors stay symmetric (:math:`\mathbf U = \mathbf D\mathbf L^T`).
Below the spectrum (:math:`\mu < 0`, a definite matrix) they do, and the
shift's inertia is certified so; inside it (:math:`\mu` between tiny
eigenvalues) the pivots grow (:math:`|d_k|` from :math:`10^{-6}` to 90 on a
2,000-stage tower), :math:`\mathbf U - \mathbf D\mathbf L^T` reaches
:math:`10^{-2}`-10, and a nearly singular leading minor can flip the signs of
two pivots at once; such a count certifies nothing at the rounding level.

*Rounding level* of eigenvalue i (what counts as zero):

.. math:: \rho_i = \lambda_r\sqrt{c_d}\;\varepsilon\,\Bigl(\sum_k \omega_k^2\Bigr)^{1/2}
          + e\,\max_k|\sigma_k|\sum_k\|\boldsymbol\delta_k\|^2,
          \qquad \omega_k = (|\sigma_k| + |\kappa_k - \sigma_k|)\,\|\boldsymbol\delta_k\|^2,
          \qquad c_d = 3d + 10 + \lceil\log_2 m\rceil .

The first term is the rounding of the member energies the mode engages: each
block :math:`\mathbf L_k` (from :math:`\mathbf u_k = \mathbf m_k/\|\mathbf m_k\|`) is
known to :math:`(d + 8)\varepsilon` of :math:`|\sigma_k| + |\kappa_k - \sigma_k|`
entrywise, its energy is evaluated to :math:`(2d + 2)\varepsilon` more, and the
sum over members adds :math:`\lceil\log_2 m\rceil\varepsilon`; the errors of the m
members are independent, so they add in root-sum-square with confidence
:math:`1 - 2e^{-\lambda_r^2/2}` (Higham & Mary, SIAM J. Sci. Comput. 41, 2019),
:data:`ROUNDING_CONFIDENCE` :math:`\lambda_r = 10`.  (The worst case,
:math:`c_d\varepsilon\sum_k\omega_k`, is larger by up to the square root of the
number of members the mode engages; it would call the steel towers of the
tests (LP prestress against :math:`\kappa = EA/\ell`) mechanisms from about 3,500
stages on, where the probabilistic level keeps them stable.)  The second term
is the data's own equilibrium error: the force densities balance the loads to
the relative residual e (``equilibrium_residual``); an equilibrium within
:math:`e\max|\sigma|` of them moves the energy of the mode by as much.  It
matters for a mechanism that turns a prestressed part rigidly (a tower with
a stage cut): every member term of its energy is of order
:math:`\sigma\|\boldsymbol\delta\|^2` and they cancel only at an exact equilibrium.
(Off equilibrium, :math:`e > 10^{-8}`, the term is left out: the verdict is then
that of :math:`\mathbf K_E` of the force densities as given, with a note.)
``rtol`` widens the band to :math:`\max(\rho_i, \mathrm{rtol}\,\|\mathbf K\|_\infty)`.

*Verdict* from :math:`\theta = \theta_1`, the lower end :math:`\ell = \theta_1 - b_1`
and :math:`\rho = \rho_1`:

- ``"stable"``: :math:`\ell > \rho`.  Certifies :math:`\mathbf K_E \succ 0` for the
  member blocks as computed and for the nearest equilibrium, beyond their
  rounding (under the Lanczos property above on the sparse path).
- ``"unstable"``: :math:`\theta < -\rho` (a Rayleigh quotient: certain).
- ``"infinitesimal mechanism"``: :math:`\theta \le \rho` and :math:`\ell \ge -\rho`.
  Certifies that the smallest elastic eigenvalue is zero to the rounding of
  the member energies its mode engages: the mode, orthogonal to the rigid
  motions, changes no member length and meets no prestress to first order at
  the precision of the data, and no eigenvalue lies below it beyond that
  level.  When every block is positive semidefinite (:math:`\sigma_k \ge 0`,
  :math:`\kappa_k \ge 0`: no prestress, or strings only) K is, and
  :math:`\ell \ge 0` without a gap (a bare tower with hundreds of mechanisms).
  The linear test cannot tell an infinitesimal mechanism from a finite one
  (Example 2.12).
- ``"unresolved"``: anything else: the eigenvalue lies within its error bound
  of the rounding level (:math:`\theta > \rho \ge \ell`, or
  :math:`\ell < -\rho \le \theta`), so the computation cannot decide.  ``stable``
  is False.  It happens when the residuals are not small against the gaps:
  members of very different stiffness (one member :math:`10^{14}` times stiffer
  than the rest), a prestressed cluster of more zero modes than were computed.

The *margin* is :math:`\theta/(b + \rho)` for :math:`\theta \ge 0` and
:math:`\theta/\rho` below: above 1 exactly when stable, below -1 exactly when
unstable.  The result also carries :math:`b_i`, :math:`\rho_i` and the residual
norms of every computed eigenvalue.  The verdict does not depend on the units
or the size of the structure (every quantity scales with K).

Large structures never form :math:`\mathbf B_E`: the lowest
:math:`k + 5` eigenpairs of :math:`\mathbf K` on the complement of the rigid
motions come from shift-invert ARPACK with the rigid motions projected out of
every iteration (see :func:`tenseg.statics.modal.lowest_eigenpairs`; the
inertia of the shifted matrix is checked, so no negative mode hides), their
span is projected onto the complement of :math:`\mathbf B_R` again and the
member-by-member Rayleigh–Ritz step above gives the eigenpairs of
:math:`\mathbf K_E`.  At an equilibrium :math:`\mathbf K\mathbf B_R = \mathbf 0`
(Sec. 2.8.4), so the complement is an invariant subspace; a configuration
out of equilibrium whose Ritz residuals exceed :math:`10^{-8}\|\mathbf K\|_\infty`
falls back to the dense method (or raises).  Every dense, LAPACK and ARPACK
step runs under one BLAS thread (:mod:`tenseg._threads`): the blocks are at
most a few dozen columns wide, and threads only slow them down.

Stability is a property of an equilibrium (Sec. 2.5.3).  Every result carries
the relative equilibrium residual of the force densities (loads included), and
a note when it exceeds :data:`EQUILIBRIUM_RTOL`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from .._threads import blas_threads, sparse_blas_threads
from ..errors import ConvergenceError, StructureError
from ..resolved import ResolvedStructure
from ..results import Result, finite_or_null
from ..structure import Structure, as_structure
from ..validation import check_rtol
from .equilibrium import balance, loads_of
from .modal import DENSE_MAX_DOFS, SHIFT_RTOL, norm_inf, shifted_lowest_eigenpairs
from .rigid import rigid_motions
from .stiffness import stiffness_data, stiffness_matrix_of

__all__ = [
    "EQUILIBRIUM_RTOL",
    "ROUNDING_CONFIDENCE",
    "VERDICTS",
    "StabilityResult",
    "elastic_basis",
    "elastic_stiffness",
    "stability",
]

#: The four verdicts of :func:`stability` (module notes).
VERDICTS = ("stable", "infinitesimal mechanism", "unresolved", "unstable")

#: Confidence factor lambda_r of the probabilistic rounding level (module notes): the member
#: errors exceed rho with probability below 2 exp(-lambda_r^2 / 2) = 4e-22.
ROUNDING_CONFIDENCE = 10.0

#: Relative equilibrium residual above which :func:`stability` notes that the structure is
#: not in equilibrium (LP prestresses and the generators reach 1e-13 or better).
EQUILIBRIUM_RTOL = 1e-8

_EPS = float(np.finfo(float).eps)
# B_E is dense, (n_free, n_free - r): beyond this size it costs hundreds of MB.
_DENSE_BASIS_MAX_DOFS = 6000
# Largest problem the sparse path hands to the dense one when its Ritz pairs fail (~1 s).
_DENSE_FALLBACK_MAX_DOFS = 3000
# Relative residual ||P K x - xi x|| / ||K|| above which Ritz pairs are not trusted.
_RITZ_RESIDUAL_TOL = 1e-8
# Ritz pairs computed beyond the k reported: they bound the gap above the lowest cluster.
_GUARD = 5


def elastic_basis(structure: Structure) -> np.ndarray:
    r"""Orthonormal basis :math:`\mathbf B_E` of the elastic displacements (Sec. 2.5.2).

    The columns span the orthogonal complement of the rigid motions the
    supports allow, on the free coordinates (ordered as ``structure.free_dofs``):
    :math:`\mathbf B_E^T\mathbf B_E = \mathbf I`, :math:`\mathbf B_E^T\mathbf B_R = \mathbf 0`.
    Any such basis is as good as another; Example 2.10 prints one choice.

    Dense: meant for small structures (at most 6000 free coordinates).

    Returns
    -------
    numpy.ndarray, shape (n_free, n_free - r)
    """
    return _elastic_basis(as_structure(structure).resolved())


def _elastic_basis(r: ResolvedStructure) -> np.ndarray:
    n = r.n_free
    if n > _DENSE_BASIS_MAX_DOFS:
        raise StructureError(
            f"the elastic basis is a dense {n} x {n} matrix; for a structure this large use "
            "stability(...) (which never forms it) or modes(..., k=...)"
        )
    BR = rigid_motions(r)
    if BR.shape[1] == 0:
        return np.eye(n)
    return sla.null_space(BR.T, rcond=1e-10)


def elastic_stiffness(structure: Structure, *, force_density: Any = None,
                      stiffness: Any = None) -> np.ndarray:
    r"""Elastic stiffness :math:`\mathbf K_E = \mathbf B_E^T\mathbf K\,\mathbf B_E` (Sec. 2.5.2).

    Dense, with :math:`\mathbf B_E` from :func:`elastic_basis`; its
    eigenvalues are the elastic modes, independent of the choice of basis.
    Parameters as for :func:`~tenseg.statics.stiffness.stiffness_matrix`.

    Returns
    -------
    numpy.ndarray, shape (n_free - r, n_free - r)
    """
    s = as_structure(structure)
    BE = _elastic_basis(s.resolved())
    K = stiffness_matrix_of(*stiffness_data(s, force_density, stiffness))
    KE = BE.T @ (K @ BE)
    return 0.5 * (KE + KE.T)


@dataclass(frozen=True, eq=False)
class StabilityResult(Result):
    r"""Outcome of :func:`stability` (the rule is in the module notes).

    Attributes
    ----------
    verdict : str
        ``"stable"``, ``"infinitesimal mechanism"``, ``"unresolved"`` or ``"unstable"``.
    lowest_elastic_eigenvalues : numpy.ndarray, shape (k,)
        The ``k`` lowest eigenvalues :math:`\theta_i` of :math:`\mathbf K_E`, ascending
        (N/m): Rayleigh quotients of the Ritz vectors, member by member.
    vectors : numpy.ndarray, shape (n_free, k)
        Their modal vectors on the free coordinates (orthogonal to the rigid motions).
    error_bounds : numpy.ndarray, shape (k,)
        :math:`b_i`: the eigenvalue lies in :math:`[\theta_i - b_i, \theta_i]` (N/m).
    rounding_levels : numpy.ndarray, shape (k,)
        :math:`\rho_i`: the rounding level of the member energies mode i engages
        (N/m), raised to ``rtol * scale`` when ``rtol`` is given; an eigenvalue
        within it counts as zero.
    residual_norms : numpy.ndarray, shape (k,)
        :math:`\|\mathbf P\mathbf K\mathbf y_i - \theta_i\mathbf y_i\|` plus the rounding of
        its computation (N/m).
    margin : float
        :math:`\theta_1/(b_1 + \rho_1)` for :math:`\theta_1 \ge 0`, else
        :math:`\theta_1/\rho_1`: above 1 stable, below -1 unstable, between an
        infinitesimal mechanism or unresolved.
    tolerance : float
        :math:`b_1 + \rho_1`: what :math:`\theta_1` must exceed to be stable (N/m).
    gap_bound : float
        The lower bound :math:`\mu_{j+1}` of the first eigenvalue above the
        cluster that bounds :math:`\theta_1` (``nan``, and left out of
        :meth:`to_dict`, when no gap bounds it).
    cluster_size : int
        j of that cluster (0 when :math:`b_1` comes from the residuals alone).
    bound_source : str
        Why the Ritz values are the lowest eigenvalues: ``"dense"`` (the whole
        spectrum of :math:`\mathbf K_E` was computed) or ``"lanczos"`` (shift-invert
        Lanczos above a shift whose inertia shows no eigenvalue below it).
    shift : float
        That shift (N/m; ``nan``, and left out of :meth:`to_dict`, for the dense
        path): every eigenvalue is at least this.
    n_rigid_modes : int
        Rigid motions left by the supports (3 or 6 for a free structure).
    rtol : float or None
        The optional widening of the zero band, relative to ``scale``.
    scale : float
        :math:`\|\mathbf K\|_\infty`.
    n_zero_modes : int
        Computed elastic eigenvalues that are zero in the sense of the verdict
        (infinitesimal mechanisms; a lower bound when all ``k`` are zero).
    method : str
        ``"dense"`` or ``"sparse"``.
    rigid_residual : float
        :math:`\|\mathbf K\mathbf B_R\|_F / \|\mathbf K\|_\infty`; zero up to
        rounding at an unloaded equilibrium (Sec. 2.8.4).  The rigid modes are
        projected out and enter no bound; ``theta_1 / (rigid_residual * scale)``
        says how far the elastic spectrum lies above them.
    equilibrium_residual : float
        :math:`\max|\mathbf A\boldsymbol\sigma - \mathbf w|` on the free coordinates
        divided by the largest member force :math:`|\sigma_k|\|\mathbf m_k\|` or load
        (0 when both vanish).  Above :data:`EQUILIBRIUM_RTOL` the configuration is not
        an equilibrium and the verdict describes :math:`\mathbf K_E` of a point where
        the book's stability test does not apply; ``notes`` says so.
    notes : tuple of str
        Warnings about the verdict (not in equilibrium).
    structure : Structure
        The structure tested (for :meth:`mode_shape` and the plot).

    ``.plot(i=0, ax=None, scale=None)`` draws the structure displaced along
    elastic mode ``i`` (:func:`tenseg.plot.plot_stability`).
    """

    verdict: str
    lowest_elastic_eigenvalues: np.ndarray
    vectors: np.ndarray
    n_rigid_modes: int
    tolerance: float
    rtol: float | None
    scale: float
    n_zero_modes: int
    method: str
    rigid_residual: float
    structure: Structure = field(repr=False)
    equilibrium_residual: float = 0.0
    notes: tuple[str, ...] = ()
    margin: float = math.nan
    error_bounds: np.ndarray = field(default_factory=lambda: np.zeros(0))
    rounding_levels: np.ndarray = field(default_factory=lambda: np.zeros(0))
    residual_norms: np.ndarray = field(default_factory=lambda: np.zeros(0))
    gap_bound: float = math.nan
    cluster_size: int = 0
    bound_source: str = "dense"
    shift: float = math.nan

    @property
    def stable(self) -> bool:
        r"""True when :math:`\mathbf K_E \succ 0` beyond the error bound and the rounding level."""
        return self.verdict == "stable"

    @property
    def smallest_elastic_eigenvalue(self) -> float:
        r""":math:`\underline\xi = \min_i\xi_i(\mathbf K_E)` (Sec. 2.5.3): :math:`\theta_1`."""
        return float(self.lowest_elastic_eigenvalues[0])

    @property
    def error_bound(self) -> float:
        """:math:`b_1`: the smallest elastic eigenvalue is at least ``smallest - error_bound``."""
        return float(self.error_bounds[0])

    @property
    def rounding_level(self) -> float:
        r""":math:`\rho_1`: the rounding level of the smallest elastic eigenvalue's mode."""
        return float(self.rounding_levels[0])

    @property
    def explanation(self) -> str:
        """The verdict in one sentence, with the numbers behind it."""
        theta, b, rho = self.smallest_elastic_eigenvalue, self.error_bound, self.rounding_level

        def g(x: float) -> str:
            return f"{x:.4g}"

        bound = (f"it is at least {g(theta - b)} N/m (error bound {g(b)} N/m)"
                 if math.isfinite(b) else "no lower bound")
        zero = (f"the rounding level of the member energies its mode engages, {g(rho)} N/m"
                if self.rtol is None or rho > self.rtol * self.scale
                else f"the zero band rtol x ||K|| = {g(rho)} N/m")
        if self.verdict == "stable":
            return (f"stable: the lowest elastic eigenvalue is {g(theta)} N/m and {bound}, "
                    f"above {zero}: margin {self.margin:.3g} (the eigenvalue over error bound "
                    "plus rounding level)")
        if self.verdict == "unstable":
            return (f"unstable: the lowest elastic eigenvalue is {g(theta)} N/m, below minus "
                    f"{zero}: margin {self.margin:.3g}")
        if self.verdict == "infinitesimal mechanism":
            count = (f"{self.n_zero_modes} such modes" if self.n_zero_modes > 1
                     else "one such mode")
            return (f"infinitesimal mechanism: the lowest elastic eigenvalue {g(theta)} N/m lies "
                    f"within {zero} ({bound}): the mode stores no energy to the precision of "
                    f"the member data; {count} among the {len(self.lowest_elastic_eigenvalues)} "
                    "computed")
        side = ("between an infinitesimal mechanism and an unstable structure" if theta <= rho
                else "between a stable structure and an infinitesimal mechanism")
        return (f"unresolved: the lowest elastic eigenvalue {g(theta)} N/m lies within its error "
                f"bound ({g(b)} N/m) of {zero}, so the computation cannot decide {side}; more "
                "modes (k) may give a gap that bounds it, and member stiffnesses many orders of "
                "magnitude apart limit what any computation of K resolves")

    def mode_shape(self, i: int = 0) -> np.ndarray:
        """Displacement (d, n) of the i-th lowest elastic mode (zero at fixed coordinates)."""
        k = len(self.lowest_elastic_eigenvalues)
        if not isinstance(i, int | np.integer) or not -k <= int(i) < k:
            raise StructureError(f"mode index {i!r} out of range; {k} elastic modes were computed")
        s = self.structure
        return s.expand(self.vectors[:, int(i)])

    @property
    def mode(self) -> np.ndarray:
        """Displacement (d, n) of the smallest elastic mode."""
        return self.mode_shape(0)

    def _export(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "verdict": self.verdict,
            "stable": self.stable,
            "explanation": self.explanation,
            "smallest_elastic_eigenvalue": self.smallest_elastic_eigenvalue,
            "error_bound": finite_or_null(self.error_bound, "no lower bound of the eigenvalue"),
            "rounding_level": self.rounding_level,
            "margin": finite_or_null(self.margin, "no error bound"),
            "tolerance": finite_or_null(self.tolerance, "no error bound"),
            "lowest_elastic_eigenvalues": self.lowest_elastic_eigenvalues,
            "error_bounds": finite_or_null(self.error_bounds, "no lower bound"),
            "rounding_levels": self.rounding_levels,
            "residual_norms": self.residual_norms,
            "cluster_size": self.cluster_size,
            "bound_source": self.bound_source,
            "n_rigid_modes": self.n_rigid_modes,
            "n_zero_modes": self.n_zero_modes,
            "rtol": self.rtol,
            "scale": self.scale,
            "method": self.method,
            "rigid_residual": self.rigid_residual,
            "equilibrium_residual": self.equilibrium_residual,
            "notes": list(self.notes),
            "mode": self.mode,
        }
        # defined only for some computations: left out, not null, where they are not
        if math.isfinite(self.gap_bound):
            out["gap_bound"] = self.gap_bound
        if math.isfinite(self.shift):
            out["shift"] = self.shift
        return out


class _MemberStiffness:
    r"""K applied member by member: the verdict's reference operator (module notes).

    ``apply(Y)`` returns, for each column :math:`\mathbf y` of ``Y`` (free
    coordinates), :math:`\mathbf K\mathbf y`, the energy :math:`\sum_k e_k(\mathbf y)`
    (pairwise summation), :math:`\|\boldsymbol\omega\|_2` and the rounding bound of
    :math:`\mathbf K\mathbf y`.
    """

    def __init__(self, r: ResolvedStructure, sigma: np.ndarray, kappa: np.ndarray) -> None:
        topo = r.topology
        self.d, self.n = r.dim, r.n_nodes
        self.u = np.ascontiguousarray(r.directions.T)  # (m, d)
        self.sigma = sigma
        self.axial = kappa - sigma
        self.weight = np.abs(sigma) + np.abs(self.axial)
        self.C = sp.csr_matrix(r.C, dtype=float)
        self.CT = self.C.T.tocsr()
        self.absCT = abs(self.CT)
        self.T = topo.free_basis if topo.has_rollers else None
        self.free = None if topo.has_rollers else r.free_dofs
        m = len(sigma)
        #: c_d of the rounding level (module notes)
        self.ulps = 3 * self.d + 10 + math.ceil(math.log2(max(m, 2)))
        valence = int(np.diff(self.absCT.indptr).max(initial=0))
        #: rounding of K y per component, in units of eps g_i: the member force (d + 3)
        #: and the sum of the members at a node
        self.apply_ulps = self.d + 3 + valence

    def _full(self, Y: np.ndarray) -> np.ndarray:
        if self.T is not None:
            F = np.asarray(self.T @ Y)
        else:
            F = np.zeros((self.d * self.n, Y.shape[1]))
            F[self.free] = Y
        return F.reshape(self.n, self.d * Y.shape[1])

    def _restrict(self, F: np.ndarray, p: int) -> np.ndarray:
        F = F.reshape(self.n * self.d, p)
        return np.asarray(self.T.T @ F) if self.T is not None else F[self.free]

    def apply(self, Y: np.ndarray, *, details: bool = True
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        p = Y.shape[1]
        D = (self.C @ self._full(Y)).reshape(-1, self.d, p)  # member differences delta_k
        ud = np.einsum("md,mdp->mp", self.u, D)
        F = self.sigma[:, None, None] * D + (self.axial[:, None] * ud)[:, None, :] \
            * self.u[:, :, None]
        KY = self._restrict(self.CT @ F.reshape(-1, self.d * p), p)
        if not details:
            zero = np.zeros(p)
            return KY, zero, zero, zero, zero
        dd = np.einsum("mdp,mdp->mp", D, D)
        energy = np.ascontiguousarray(
            (self.sigma[:, None] * dd + self.axial[:, None] * ud**2).T).sum(axis=1)
        omega = self.weight[:, None] * dd
        omega_norm = np.sqrt(np.ascontiguousarray((omega**2).T).sum(axis=1))
        G = self.absCT @ (self.weight[:, None] * np.sqrt(dd))
        floor = self.apply_ulps * _EPS * math.sqrt(self.d) * np.linalg.norm(G, axis=0)
        return KY, energy, omega_norm, floor, dd.sum(axis=0)


def _project(X: np.ndarray, BR: np.ndarray) -> np.ndarray:
    return X - BR @ (BR.T @ X) if BR.shape[1] else X


@dataclass
class _Ritz:
    theta: np.ndarray  # (p,) ascending
    Y: np.ndarray  # (n, p)
    res: np.ndarray  # (p,) residual norms, rounding included
    R: np.ndarray  # (n, p) residuals
    floor: np.ndarray  # (p,)
    omega: np.ndarray  # (p,) ||omega||_2
    delta2: np.ndarray  # (p,) sum_k ||delta_k||^2


def _rayleigh_ritz(op: _MemberStiffness, BR: np.ndarray, Q: np.ndarray) -> _Ritz:
    """Ritz pairs of K_E on span(Q) (Q orthonormal, orthogonal to B_R), member by member."""
    KQ = op.apply(Q, details=False)[0]
    H = Q.T @ _project(KQ, BR)
    _, Z = sla.eigh(0.5 * (H + H.T))
    Y = Q @ Z
    KY, energy, omega, floor, delta2 = op.apply(Y)
    theta = energy / np.einsum("ip,ip->p", Y, Y)
    order = np.argsort(theta, kind="stable")
    theta, Y, KY = theta[order], Y[:, order], KY[:, order]
    omega, floor, delta2 = omega[order], floor[order], delta2[order]
    PKY = _project(KY, BR)
    R = PKY - Y * theta
    # rounding of the projection and of theta y, on top of that of K y
    floor = floor + _EPS * (BR.shape[1] + 2) * (np.linalg.norm(PKY, axis=0) + np.abs(theta))
    res = np.linalg.norm(R, axis=0) + floor
    return _Ritz(theta=theta, Y=Y, res=res, R=R, floor=floor, omega=omega, delta2=delta2)


def _error_bounds(rz: _Ritz, lower: float) -> tuple[np.ndarray, float, int]:
    """Lower error bounds b_i (theta_i - b_i <= xi_i), the gap bound and cluster of b_1.

    Kahan's theorem for all p pairs and the cluster Kato–Temple bound for the
    lowest j (module notes); ``lower`` is a certain lower bound of every
    eigenvalue (the certified shift; -inf when there is none).
    """
    theta = rz.theta
    p = theta.size
    Gm = rz.R.T @ rz.R
    fl2 = np.cumsum(rz.floor**2)
    norms = np.empty(p + 1)  # ||R_j||_2 of the lowest j pairs, rounding included
    norms[0] = 0.0
    for j in range(1, p + 1):
        top = float(sla.eigvalsh(Gm[:j, :j], subset_by_index=[j - 1, j - 1])[0])
        norms[j] = math.sqrt(max(top, 0.0)) + math.sqrt(fl2[j - 1])
    r_all = norms[p]
    b = np.full(p, r_all)
    gap, cluster = math.nan, 0
    best1 = r_all
    for j in range(1, p):
        mu = theta[j] - r_all  # lower bound of xi_{j+1}
        g = mu - norms[j]
        if not g > theta[j - 1]:
            continue
        cand = norms[j] ** 2 / (g - theta[:j])
        b[:j] = np.minimum(b[:j], cand)
        if cand[0] < best1:
            best1, gap, cluster = float(cand[0]), float(mu), j
    if math.isfinite(lower):
        b = np.minimum(b, np.maximum(theta - lower, 0.0))
    return b, gap, cluster


def _classify(theta: float, lower: float, rho: float) -> str:
    """The verdict of one eigenvalue enclosed in [lower, theta] against the zero band rho."""
    if theta < -rho:
        return "unstable"
    if lower > rho:
        return "stable"
    if theta <= rho and lower >= -rho:
        return "infinitesimal mechanism"
    return "unresolved"


def _dense_elastic(K: Any, BR: np.ndarray, p: int) -> np.ndarray:
    """Orthonormal eigenvectors of the p lowest eigenvalues of the dense K_E (ambient)."""
    A = K.toarray() if sp.issparse(K) else np.asarray(K)
    BE = np.eye(A.shape[0]) if BR.shape[1] == 0 else sla.null_space(BR.T, rcond=1e-10)
    KE = BE.T @ A @ BE
    _, Z = sla.eigh(0.5 * (KE + KE.T), subset_by_index=[0, p - 1])
    Q, _ = sla.qr(_project(BE @ Z, BR), mode="economic")
    return np.asarray(Q)


def _sparse_elastic(K: sp.csr_matrix, BR: np.ndarray, k: int, scale: float
                    ) -> tuple[np.ndarray, float]:
    """Orthonormal basis (orthogonal to B_R) of the lowest modes' Ritz space, and the shift."""
    n, r = K.shape[0], BR.shape[1]
    nev = min(k + _GUARD, n - r - 1)
    _, V, shift = shifted_lowest_eigenpairs(K, nev, scale=scale, deflate=BR if r else None,
                                            shift_rtol=SHIFT_RTOL)
    W = _project(V, BR)
    # At an equilibrium the rigid motions are eigenvectors of K: those inside span(V) vanish
    # under the projection (singular values ~ 0) while elastic directions keep theirs (~ 1).
    # Unstable structures may have all nev modes below zero, so nothing vanishes then.
    U, s, _ = sla.svd(W, full_matrices=False)
    U = U[:, s > 0.5]
    if U.shape[1] < k:
        raise ConvergenceError(
            f"only {U.shape[1]} of the {k} requested elastic modes survived the removal of the "
            "rigid motions; ask for fewer modes or use method='dense'"
        )
    U, _ = sla.qr(_project(U, BR), mode="economic")
    return np.asarray(U), shift


def stability(structure: Structure, *, k: int = 20, force_density: Any = None,
              stiffness: Any = None, method: str = "auto", rtol: float | None = None,
              loads: Any = None, progress: Callable[[str], None] | None = None
              ) -> StabilityResult:
    r"""Stability of an equilibrium: is :math:`\mathbf K_E \succ 0`? (Sec. 2.5.3).

    The verdict compares an enclosure of the smallest elastic eigenvalue with
    the rounding level of its mode (module notes): ``"stable"``,
    ``"infinitesimal mechanism"``, ``"unresolved"`` or ``"unstable"``.

    Parameters
    ----------
    structure : Structure
        In equilibrium with its force densities.
    k : int
        Number of lowest elastic eigenvalues to compute (fewer when the
        structure has fewer elastic coordinates); 5 more are computed to bound
        the gap above them.
    force_density, stiffness : array_like, optional
        As for :func:`~tenseg.statics.stiffness.stiffness_matrix`.
    method : {"auto", "dense", "sparse"}
        ``"dense"`` forms :math:`\mathbf K_E` (small structures; ``"auto"``
        chooses it up to :data:`~tenseg.statics.modal.DENSE_MAX_DOFS`
        coordinates); ``"sparse"`` uses shift-invert ARPACK and a
        Rayleigh–Ritz step on the complement of the rigid motions.
    rtol : float, optional
        Widens the zero band: eigenvalues within ``rtol * ||K||_inf`` of zero
        count as zero whatever their resolution (a physical threshold of
        your own); by default only the rounding level decides.
    loads : array_like, shape (d, n), optional
        The external loads the force densities balance (default the
        structure's own); used only to check that the state is an
        equilibrium (``equilibrium_residual`` and ``notes``).
    progress : callable, optional
        Called with ``"stiffness"``, ``"modes"`` and ``"stability"`` as the assembly
        of K, the eigensolver and the enclosure start (a progress bar's stages).

    Returns
    -------
    StabilityResult

    Raises
    ------
    StructureError
        Bad arguments, or a structure without elastic coordinates.
    ConvergenceError
        The sparse eigensolver did not converge, or its Ritz pairs fail the
        residual check on a structure too large for the dense fallback.
    """
    structure = as_structure(structure)
    if not isinstance(k, int | np.integer) or isinstance(k, bool) or k < 1:
        raise StructureError(f"k = {k!r} must be a positive integer (number of elastic modes)")
    if method not in ("auto", "dense", "sparse"):
        raise StructureError(f"method must be 'auto', 'dense' or 'sparse'; got {method!r}")
    rt = None if rtol is None else check_rtol(rtol, allow_zero=True)
    r, sigma, kappa = stiffness_data(structure, force_density, stiffness)
    W = loads_of(r, loads)
    # every step runs under the BLAS limit of tenseg._threads: the rigid motions (an n x 6
    # SVD), the sparse factorisation and ARPACK (one thread), the narrow blocks of the
    # Rayleigh-Ritz step, and the dense K_E by its order
    with sparse_blas_threads():
        return _stability(structure, r, k, sigma=sigma, kappa=kappa, method=method, rt=rt,
                          W=W, stage=progress or (lambda name: None))


def _stability(structure: Structure, r: ResolvedStructure, k: int, *, sigma: np.ndarray,
               kappa: np.ndarray, method: str, rt: float | None, W: np.ndarray,
               stage: Callable[[str], None]) -> StabilityResult:
    stage("stiffness")
    K = stiffness_matrix_of(r, sigma, kappa)
    BR = rigid_motions(r)
    n, nr = K.shape[0], BR.shape[1]
    if n - nr <= 0:
        raise StructureError(
            "the structure has no elastic coordinates (all are rigid motions or fixed by "
            "supports): there is nothing to test"
        )
    k = min(int(k), n - nr)
    p = min(k + _GUARD, n - nr)
    dense = method == "dense" or (method == "auto" and n <= DENSE_MAX_DOFS) or \
        min(k + _GUARD, n - nr - 1) < k
    with blas_threads(n if dense else p):  # dense: the order of K_E; sparse: block width
        scale = norm_inf(K)
        rigid_residual = float(np.linalg.norm(K @ BR)) / max(scale, 1e-300) if nr else 0.0
        op = _MemberStiffness(r, sigma, kappa)
        shift = math.nan
        stage("modes")
        if dense:
            rz = _rayleigh_ritz(op, BR, _dense_elastic(K, BR, p))
            used = "dense"
        else:
            Q, shift = _sparse_elastic(K, BR, k, scale)
            rz = _rayleigh_ritz(op, BR, Q)
            used = "sparse"
            res = float(rz.res[:k].max()) / max(scale, 1e-300)
            if res > _RITZ_RESIDUAL_TOL:
                # Out of equilibrium the rigid motions are not an invariant subspace of K, so
                # the lowest modes of K need not contain those of K_E.
                if n > _DENSE_FALLBACK_MAX_DOFS:
                    raise ConvergenceError(
                        f"the elastic modes could not be isolated (Ritz residual {res:.2g} "
                        f"||K||; K B_R = {rigid_residual:.2g} ||K||: the structure is not in "
                        "equilibrium with these force densities); find an equilibrium first, "
                        "or add supports that remove the rigid motions"
                    )
                with blas_threads(n):
                    rz = _rayleigh_ritz(op, BR, _dense_elastic(K, BR, p))
                used, shift = "dense", math.nan
        stage("stability")
        b, gap, cluster = _error_bounds(rz, shift if used == "sparse" else -math.inf)
    theta = rz.theta
    eq_res = _equilibrium_residual(r, sigma, W)
    rho = ROUNDING_CONFIDENCE * math.sqrt(op.ulps) * _EPS * rz.omega \
        + math.ceil(math.log2(max(n, 2))) * _EPS * np.abs(theta)
    if eq_res <= EQUILIBRIUM_RTOL:
        # the nearest equilibrium: force densities within eq_res max|sigma| of these
        rho = rho + eq_res * float(np.abs(sigma).max(initial=0.0)) * rz.delta2
    if rt is not None:
        rho = np.maximum(rho, rt * scale)
    if np.all(sigma >= 0) and np.all(kappa >= 0):
        # every block L_k = sigma_k (I - u u^T) + kappa_k u u^T is positive semidefinite: K too
        b = np.minimum(b, np.maximum(theta, 0.0))
    verdicts = [_classify(float(t), float(t - e), float(z))
                for t, e, z in zip(theta, b, rho, strict=True)]
    verdict = verdicts[0]
    t1, b1, r1 = float(theta[0]), float(b[0]), float(rho[0])
    tol = b1 + r1
    if t1 >= 0:
        margin = t1 / tol if tol > 0 else (math.inf if t1 > 0 else 0.0)
    else:
        margin = t1 / r1 if r1 > 0 else -math.inf
    notes = []
    if eq_res > EQUILIBRIUM_RTOL:
        notes.append(
            f"not in equilibrium: residual {eq_res:.3g} of the largest member force or load "
            f"(K B_R = {rigid_residual:.3g} ||K||); stability (Sec. 2.5.3) is defined at an "
            "equilibrium, so this verdict describes no equilibrium; find one first "
            "(tenseg.prestress) or pass its force densities"
        )
    return StabilityResult(
        verdict=verdict, lowest_elastic_eigenvalues=theta[:k].copy(),
        vectors=rz.Y[:, :k].copy(), n_rigid_modes=nr, tolerance=tol, rtol=rt, scale=scale,
        n_zero_modes=sum(v == "infinitesimal mechanism" for v in verdicts[:k]), method=used,
        rigid_residual=rigid_residual, structure=structure, equilibrium_residual=eq_res,
        notes=tuple(notes), margin=float(margin), error_bounds=b[:k].copy(),
        rounding_levels=rho[:k].copy(), residual_norms=rz.res[:k].copy(),
        gap_bound=gap, cluster_size=cluster, bound_source="dense" if used == "dense"
        else "lanczos", shift=shift,
    )


def _equilibrium_residual(r: ResolvedStructure, sigma: np.ndarray, W: np.ndarray) -> float:
    """Largest free-coordinate residual of A sigma = w over the force scale (0 if both are 0)."""
    res = r.topology.restrict(balance(r, sigma, W))
    w = r.topology.restrict(W)
    scale = max(float(np.abs(sigma * r.lengths).max(initial=0.0)),
                float(np.abs(w).max(initial=0.0)))
    worst = float(np.abs(res).max(initial=0.0))
    return worst / scale if scale > 0.0 else 0.0
