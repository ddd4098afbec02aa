r"""Eliminating rigid-body modes and the stability test (Secs. 2.5.2 and 2.5.3).

Every displacement splits as :math:`\mathbf h = \mathbf B_R\mathbf z_R + \mathbf B_E\mathbf z_E`,
where the columns of :math:`\mathbf B_R` span the rigid motions
(:func:`~tenseg.statics.rigid.rigid_body_motions`, which also respects the
supports) and :math:`\mathbf B_E` is an orthonormal basis of their orthogonal
complement, :math:`\mathbf B_E^T\mathbf B_E = \mathbf I`,
:math:`\mathbf B_E^T\mathbf B_R = \mathbf 0`.  The elastic stiffness is

.. math:: \mathbf K_E = \mathbf B_E^T\mathbf K\,\mathbf B_E ,

and the equilibrium is *stable* when :math:`\mathbf K_E \succ 0`.

Decision rule (scale-free, against the rounding level of K).  With the scale
:math:`s = \|\mathbf K\|_\infty` (largest absolute row sum, an upper bound of the
largest eigenvalue) and the tolerance

.. math:: \tau = c\,\varepsilon\,\|\mathbf K\|_\infty, \qquad c = 1000
          \quad(\tau \approx 2.2\cdot10^{-13}\,s;\ \text{``rtol``} = c\varepsilon
          \text{ unless given}),

the smallest elastic eigenvalue :math:`\underline\xi` gives

- ``"stable"`` when :math:`\underline\xi > \tau`,
- ``"infinitesimal mechanism"`` when :math:`|\underline\xi| \le \tau`
  (a zero elastic mode; the linear test cannot tell an infinitesimal
  mechanism from a finite one, Example 2.12),
- ``"unstable"`` when :math:`\underline\xi < -\tau`.

Why :math:`c = 1000`: an eigenvalue of K is only known to the rounding of K and
of the eigensolver.  Each entry of K sums at most a few dozen member
contributions (two per member at a node, times the valence), each correct to a
few :math:`\varepsilon`, so the assembled K is :math:`\mathbf K + \mathbf E` with
:math:`\|\mathbf E\|_2 \le \|\mathbf E\|_\infty \lesssim 10^2\varepsilon\|\mathbf K\|_\infty`;
a backward-stable symmetric eigensolver (LAPACK, or shift-invert Lanczos
followed by a Ritz step whose residual is checked) adds
:math:`p(n)\,\varepsilon\|\mathbf K\|_2` with :math:`p(n)` of order
:math:`\sqrt n` in practice.  Weyl's theorem bounds the error of every
eigenvalue by the sum, below :math:`10^3\varepsilon\|\mathbf K\|_\infty` for the
sizes analysed here; an eigenvalue inside :math:`\pm\tau` cannot be told from
zero, one outside has its sign.  The verdict does not depend on the units or
the size of the structure, and the result reports the *margin*
:math:`\underline\xi/\tau` (a stable verdict with margin 50 is 50 times the
rounding level).  A fixed ``rtol`` (the earlier ``1e-11``) instead calls a stable
100-stage steel tower, whose lowest elastic eigenvalue is
:math:`6\cdot10^{-12}\|\mathbf K\|_\infty` yet 26 times :math:`\tau`, a mechanism.

Large structures never form :math:`\mathbf B_E`: the lowest
:math:`k + 5` eigenpairs of :math:`\mathbf K` on the complement of the rigid
motions come from shift-invert ARPACK with the rigid motions projected out of
every iteration (see :func:`tenseg.statics.modal.lowest_eigenpairs`; the
inertia of the shifted matrix is checked, so no negative mode hides), their
span is projected onto the complement of :math:`\mathbf B_R` again and a
Rayleigh–Ritz step for
:math:`\mathbf K` on it removes the rigid modes exactly.  At an equilibrium
:math:`\mathbf K\mathbf B_R = \mathbf 0` (Sec. 2.8.4), so the complement is an
invariant subspace and the Ritz pairs are eigenpairs of :math:`\mathbf K_E`;
their residuals are checked, and a configuration out of equilibrium that
fails the check falls back to the dense method (or raises).

Stability is a property of an equilibrium (Sec. 2.5.3).  Every result carries
the relative equilibrium residual of the force densities (loads included), and
a note when it exceeds :data:`EQUILIBRIUM_RTOL`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from .._threads import blas_threads
from ..errors import ConvergenceError, StructureError
from ..members import member_force_densities
from ..results import Result
from ..structure import Structure, as_structure
from ..validation import check_rtol
from .equilibrium import free_dof_residual, resolve_loads
from .modal import DENSE_MAX_DOFS, SHIFT_RTOL, lowest_eigenpairs, norm_inf
from .rigid import rigid_motions
from .stiffness import stiffness_matrix

__all__ = [
    "DEFAULT_RTOL",
    "EQUILIBRIUM_RTOL",
    "StabilityResult",
    "elastic_basis",
    "elastic_stiffness",
    "stability",
]

#: Rounding factor c of the verdict's tolerance tau = c eps ||K||_inf (module notes).
ROUNDING_FACTOR = 1000.0

#: Default relative tolerance of the stability verdict, ``ROUNDING_FACTOR * eps`` (2.2e-13).
DEFAULT_RTOL = ROUNDING_FACTOR * float(np.finfo(float).eps)

#: Relative equilibrium residual above which :func:`stability` notes that the structure is
#: not in equilibrium (LP prestresses and the generators reach 1e-13 or better).
EQUILIBRIUM_RTOL = 1e-8

# B_E is dense, (n_free, n_free - r): beyond this size it costs hundreds of MB.
_DENSE_BASIS_MAX_DOFS = 6000
# Largest problem the sparse path hands to the dense one when its Ritz pairs fail (~1 s).
_DENSE_FALLBACK_MAX_DOFS = 3000
# Relative residual ||P K x - xi x|| / ||K|| above which Ritz pairs are not trusted.
_RITZ_RESIDUAL_TOL = 1e-8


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
    structure = as_structure(structure)
    n = structure.n_free
    if n > _DENSE_BASIS_MAX_DOFS:
        raise StructureError(
            f"the elastic basis is a dense {n} x {n} matrix; for a structure this large use "
            "stability(...) (which never forms it) or modes(..., k=...)"
        )
    BR = rigid_motions(structure)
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
    BE = elastic_basis(structure)
    K = stiffness_matrix(structure, force_density=force_density, stiffness=stiffness)
    KE = BE.T @ (K @ BE)
    return 0.5 * (KE + KE.T)


@dataclass(frozen=True, eq=False)
class StabilityResult(Result):
    r"""Outcome of :func:`stability`.

    Attributes
    ----------
    verdict : str
        ``"stable"``, ``"infinitesimal mechanism"`` or ``"unstable"``.
    lowest_elastic_eigenvalues : numpy.ndarray, shape (k,)
        The ``k`` lowest eigenvalues of :math:`\mathbf K_E`, ascending (N/m).
    vectors : numpy.ndarray, shape (n_free, k)
        Their modal vectors on the free coordinates (orthogonal to the rigid motions).
    n_rigid_modes : int
        Rigid motions left by the supports (3 or 6 for a free structure).
    tolerance : float
        :math:`\tau = \mathrm{rtol}\,\|\mathbf K\|_\infty` used for the verdict.
    rtol, scale : float
        The relative tolerance and :math:`\|\mathbf K\|_\infty`.
    n_zero_modes : int
        Computed elastic eigenvalues with :math:`|\xi| \le \tau` (mechanisms;
        a lower bound when all ``k`` are zero).
    method : str
        ``"dense"`` or ``"sparse"``.
    rigid_residual : float
        :math:`\|\mathbf K\mathbf B_R\|_F / \|\mathbf K\|_\infty`; zero up to
        rounding at an unloaded equilibrium (Sec. 2.8.4).
    equilibrium_residual : float
        :math:`\max|\mathbf A\boldsymbol\sigma - \mathbf w|` on the free coordinates
        divided by the largest member force :math:`|\sigma_k|\|\mathbf m_k\|` or load
        (0 when both vanish).  Above :data:`EQUILIBRIUM_RTOL` the configuration is not
        an equilibrium and the verdict describes :math:`\mathbf K_E` of a point where
        the book's stability test does not apply; ``notes`` says so.
    notes : tuple of str
        Warnings about the verdict (not in equilibrium).
    margin : float
        :math:`\underline\xi/\tau`: how many rounding levels the smallest elastic
        eigenvalue lies from zero (> 1 stable, < -1 unstable; ``inf`` times its sign
        when :math:`\tau = 0`).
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
    rtol: float
    scale: float
    n_zero_modes: int
    method: str
    rigid_residual: float
    structure: Structure = field(repr=False)
    equilibrium_residual: float = 0.0
    notes: tuple[str, ...] = ()
    margin: float = math.nan

    @property
    def stable(self) -> bool:
        r"""True when :math:`\mathbf K_E \succ 0` beyond the tolerance."""
        return self.verdict == "stable"

    @property
    def smallest_elastic_eigenvalue(self) -> float:
        r""":math:`\underline\xi = \min_i\xi_i(\mathbf K_E)` (Sec. 2.5.3)."""
        return float(self.lowest_elastic_eigenvalues[0])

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
        return {
            "verdict": self.verdict,
            "stable": self.stable,
            "smallest_elastic_eigenvalue": self.smallest_elastic_eigenvalue,
            "lowest_elastic_eigenvalues": self.lowest_elastic_eigenvalues,
            "n_rigid_modes": self.n_rigid_modes,
            "n_zero_modes": self.n_zero_modes,
            "tolerance": self.tolerance,
            "margin": self.margin,
            "rtol": self.rtol,
            "scale": self.scale,
            "method": self.method,
            "rigid_residual": self.rigid_residual,
            "equilibrium_residual": self.equilibrium_residual,
            "notes": list(self.notes),
            "mode": self.mode,
        }


def _dense_elastic(K: Any, BR: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    A = K.toarray() if sp.issparse(K) else np.asarray(K)
    BE = np.eye(A.shape[0]) if BR.shape[1] == 0 else sla.null_space(BR.T, rcond=1e-10)
    with blas_threads(A.shape[0]):
        KE = BE.T @ A @ BE
        vals, Z = sla.eigh(0.5 * (KE + KE.T), subset_by_index=[0, k - 1])
    return vals, BE @ Z


def _sparse_elastic(K: sp.csr_matrix, BR: np.ndarray, k: int, scale: float
                    ) -> tuple[np.ndarray, np.ndarray, float]:
    n, r = K.shape[0], BR.shape[1]
    nev = min(k + 5, n - r - 1)
    _, V = lowest_eigenpairs(K, nev, scale=scale, deflate=BR if r else None,
                             shift_rtol=SHIFT_RTOL)
    W = V - BR @ (BR.T @ V) if r else V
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
    if r:
        U -= BR @ (BR.T @ U)
    U, _ = sla.qr(U, mode="economic")
    H = U.T @ (K @ U)
    theta, Z = sla.eigh(0.5 * (H + H.T))
    X = U @ Z[:, :k]
    theta = theta[:k]
    KX = K @ X
    if r:
        KX -= BR @ (BR.T @ KX)
    res = float(np.linalg.norm(KX - X * theta, axis=0).max()) / max(scale, 1e-300)
    return theta, X, res


def stability(structure: Structure, *, k: int = 20, force_density: Any = None,
              stiffness: Any = None, method: str = "auto", rtol: float | None = None,
              loads: Any = None) -> StabilityResult:
    r"""Stability of an equilibrium: is :math:`\mathbf K_E \succ 0`? (Sec. 2.5.3).

    Parameters
    ----------
    structure : Structure
        In equilibrium with its force densities.
    k : int
        Number of lowest elastic eigenvalues to compute (fewer when the
        structure has fewer elastic coordinates).
    force_density, stiffness : array_like, optional
        As for :func:`~tenseg.statics.stiffness.stiffness_matrix`.
    method : {"auto", "dense", "sparse"}
        ``"dense"`` forms :math:`\mathbf K_E` (small structures; ``"auto"``
        chooses it up to :data:`~tenseg.statics.modal.DENSE_MAX_DOFS`
        coordinates); ``"sparse"`` uses shift-invert ARPACK and a
        Rayleigh–Ritz step on the complement of the rigid motions.
    rtol : float, optional
        Relative tolerance of the verdict (default :data:`DEFAULT_RTOL`); the
        absolute tolerance is ``rtol * ||K||_inf``.
    loads : array_like, shape (d, n), optional
        The external loads the force densities balance (default the
        structure's own); used only to check that the state is an
        equilibrium (``equilibrium_residual`` and ``notes``).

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
    rtol = DEFAULT_RTOL if rtol is None else check_rtol(rtol, allow_zero=True)
    K = stiffness_matrix(structure, force_density=force_density, stiffness=stiffness)
    BR = rigid_motions(structure)
    n, r = K.shape[0], BR.shape[1]
    if n - r <= 0:
        raise StructureError(
            "the structure has no elastic coordinates (all are rigid motions or fixed by "
            "supports): there is nothing to test"
        )
    k = min(int(k), n - r)
    scale = norm_inf(K)
    tol = float(rtol) * scale
    rigid_residual = float(np.linalg.norm(K @ BR)) / max(scale, 1e-300) if r else 0.0
    dense = method == "dense" or (method == "auto" and n <= DENSE_MAX_DOFS) or \
        min(k + 5, n - r - 1) < k
    if dense:
        vals, X = _dense_elastic(K, BR, k)
        used = "dense"
    else:
        vals, X, res = _sparse_elastic(K, BR, k, scale)
        used = "sparse"
        if res > _RITZ_RESIDUAL_TOL:
            # Out of equilibrium the rigid motions are not an invariant subspace of K, so the
            # lowest modes of K need not contain those of K_E.
            if n > _DENSE_FALLBACK_MAX_DOFS:
                raise ConvergenceError(
                    f"the elastic modes could not be isolated (Ritz residual {res:.2g} ||K||; "
                    f"K B_R = {rigid_residual:.2g} ||K||: the structure is not in equilibrium "
                    "with these force densities); find an equilibrium first, or add supports "
                    "that remove the rigid motions"
                )
            vals, X = _dense_elastic(K, BR, k)
            used = "dense"
    xi = float(vals[0])
    margin = xi / tol if tol > 0 else (math.copysign(math.inf, xi) if xi else 0.0)
    verdict = "stable" if xi > tol else ("unstable" if xi < -tol else "infinitesimal mechanism")
    eq_res = _equilibrium_residual(structure, force_density, loads)
    notes = []
    if eq_res > EQUILIBRIUM_RTOL:
        notes.append(
            f"not in equilibrium: residual {eq_res:.3g} of the largest member force or load "
            f"(K B_R = {rigid_residual:.3g} ||K||); stability (Sec. 2.5.3) is defined at an "
            "equilibrium, so this verdict describes no equilibrium; find one first "
            "(tenseg.prestress) or pass its force densities"
        )
    return StabilityResult(
        verdict=verdict, lowest_elastic_eigenvalues=vals, vectors=X, n_rigid_modes=r,
        tolerance=tol, rtol=float(rtol), scale=scale,
        n_zero_modes=int(np.count_nonzero(np.abs(vals) <= tol)), method=used,
        rigid_residual=rigid_residual, structure=structure, equilibrium_residual=eq_res,
        notes=tuple(notes), margin=float(margin),
    )


def _equilibrium_residual(structure: Structure, force_density: Any, loads: Any) -> float:
    """Largest free-coordinate residual of A sigma = w over the force scale (0 if both are 0)."""
    sigma = member_force_densities(structure, force_density)
    r = free_dof_residual(structure, sigma, loads=loads)
    w = structure.restrict(resolve_loads(structure, loads))
    scale = max(float(np.abs(sigma * structure.lengths).max(initial=0.0)),
                float(np.abs(w).max(initial=0.0)))
    worst = float(np.abs(r).max(initial=0.0))
    return worst / scale if scale > 0.0 else 0.0
