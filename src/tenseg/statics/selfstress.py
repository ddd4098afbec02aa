r"""States of self-stress and mechanisms: the four subspaces of the equilibrium matrix.

With the equilibrium matrix :math:`\mathbf A` of rank r
(:func:`~tenseg.statics.equilibrium.equilibrium_matrix`, free coordinates only),

* a *state of self-stress* is a force-density vector :math:`\mathbf x \ne \mathbf 0`
  with :math:`\mathbf A\mathbf x = \mathbf 0` (equilibrium without loads,
  :math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C = \mathbf 0`, Sec. 2.4);
  there are :math:`s = m - r` independent ones;
* a *mechanism* (infinitesimal) is a displacement :math:`\mathbf u` of the free
  coordinates with :math:`\mathbf A^T\mathbf u = \mathbf 0`: no member changes
  length to first order.  There are :math:`k = n_f - r`; they include the rigid
  motions the supports allow (Sec. 2.5.2).

Both counts share r, hence the Maxwell–Calladine relation
:math:`s - k = m - n_f`.

Rank tolerance
--------------
Every rank decision is taken on the column-normalised matrix
:math:`\bar{\mathbf A} = \mathbf A\mathbf D^{-1}`,
:math:`\mathbf D = \operatorname{diag}(\|\mathbf m_k\|)`,
whose columns are unit member directions, so the answer does not depend on
the units or size of the structure.  A singular value of :math:`\bar{\mathbf A}`
counts as zero when it is at most

.. math:: \tau = \max(n_f, m)\,\varepsilon\,\sigma_{\max}(\bar{\mathbf A})

(the LAPACK/NumPy ``matrix_rank`` default), or :math:`\tau = r_{tol}\,\sigma_{\max}`
when ``rtol`` is given.  The result reports the largest "zero" and the
smallest "nonzero" singular value, so the size of the gap can be checked.

Methods
-------
``"dense"``
    ``scipy.linalg.svd`` of the dense :math:`\bar{\mathbf A}`; all singular
    values are available.
``"sparse"``
    Block inverse iteration with Rayleigh–Ritz, for large structures:
    factor :math:`\mathbf G = \bar{\mathbf A}^T\bar{\mathbf A} + \delta\mathbf I`
    once (``scipy.sparse.linalg.splu``, symmetric mode, diagonal pivots;
    :math:`\delta = 10^{-12}\sigma_{\max}^2` dominates the rounding of the
    normal equations and leaves the nonzero spectrum untouched).  The number
    of pivots of order :math:`\delta` estimates the null-space dimension
    (a column dependent on the earlier ones has a zero Cholesky pivot), which
    sizes a block of random vectors with ``oversample`` extra columns.  Two
    steps :math:`\mathbf X \leftarrow \mathbf G^{-1}\mathbf X` (QR after each)
    turn the block towards the null space by a factor
    :math:`\delta/\sigma^2_{\text{next}}` per step; then the SVD of
    :math:`\bar{\mathbf A}\mathbf Q` (Rayleigh–Ritz) gives accurate Ritz values,
    those below :math:`\tau` being null vectors.  The block is trusted only
    when at least ``min_extra`` Ritz values lie above :math:`\tau`; otherwise
    it is doubled.  The same is done with
    :math:`\bar{\mathbf A}\bar{\mathbf A}^T + \delta\mathbf I` for the
    mechanisms, and the two ranks must agree.
``"auto"``
    ``"sparse"`` when :math:`m\,n_f > 2\cdot 10^6` (beyond about 1400 x 1400,
    where a dense SVD starts to take seconds), else ``"dense"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import SolverError, StructureError
from ..results import Result, finite_or_null, strict_data
from ..structure import Structure, as_structure
from .equilibrium import equilibrium_matrix
from .rigid import rigid_body_motions

__all__ = ["AUTO_SPARSE_SIZE", "SelfStressResult", "rank_tolerance", "self_stress"]

#: ``method="auto"`` uses the sparse method when ``m * n_free`` exceeds this.
AUTO_SPARSE_SIZE = 2_000_000

_SHIFT = 1e-12  # delta / sigma_max^2 of the sparse method
_OVERSAMPLE = 16
_MIN_EXTRA = 4
_SEED = 20090101  # fixed: the sparse method is deterministic


def rank_tolerance(shape: tuple[int, int], sigma_max: float, rtol: float | None = None) -> float:
    r"""The rank tolerance :math:`\tau` used on the normalised equilibrium matrix.

    .. math:: \tau = \max(n_f, m)\,\varepsilon\,\sigma_{\max} \quad\text{or}\quad
              \tau = r_{tol}\,\sigma_{\max}.
    """
    if not (math.isfinite(sigma_max) and sigma_max >= 0):
        raise StructureError(f"sigma_max must be finite and >= 0; got {sigma_max!r}")
    rt = _as_rtol(rtol)
    if rt is None:
        return max(shape) * float(np.finfo(float).eps) * sigma_max
    return rt * sigma_max


@dataclass(frozen=True, eq=False)
class SelfStressResult(Result):
    """Self-stress states and mechanisms of a structure (see the module notes).

    Attributes
    ----------
    rank : int
        Rank r of the equilibrium matrix.
    n_self_stress : int
        s = m - r.
    self_stress : numpy.ndarray, shape (m, s)
        Basis of the self-stress states, in force densities (bars first,
        tension positive); each column has unit 2-norm and is signed so that
        strings tend to be in tension (sum of string entries minus sum of bar
        entries >= 0).  The columns are orthonormal as member *forces*
        (``D @ self_stress`` up to column scaling).  ``None`` when computed with
        ``bases=False``.
    n_mechanisms : int
        k = n_free - r, rigid motions included.
    mechanisms : numpy.ndarray, shape (n_free, k)
        Orthonormal basis of the mechanisms, on the free coordinates (``None``
        with ``bases=False``).
    n_rigid_modes : int
        Rigid motions the supports allow.
    n_internal_mechanisms : int
        k minus the rigid motions.
    tolerance : float
        Rank tolerance on the normalised matrix.
    smallest_nonzero_singular_value, largest_zero_singular_value : float
        The two sides of the gap (``nan`` when a side is empty).  For the
        sparse method these are Ritz values: the smallest nonzero one is an
        upper bound of the true one.
    sigma_max : float
        Largest singular value of the normalised matrix.
    singular_values : numpy.ndarray
        Ascending.  All of them for the dense method; for the sparse method
        the Ritz values of the self-stress block.
    method : str
        ``"dense"`` or ``"sparse"``.
    n_members, n_free_dofs : int
    shift : float
        delta of the sparse method (0 for dense).

    ``.plot(ax=None)`` draws the singular values against the tolerance
    (:func:`tenseg.plot.plot_self_stress`).
    """

    rank: int
    n_self_stress: int
    self_stress: np.ndarray | None
    n_mechanisms: int
    mechanisms: np.ndarray | None
    n_rigid_modes: int
    n_internal_mechanisms: int
    tolerance: float
    smallest_nonzero_singular_value: float
    largest_zero_singular_value: float
    sigma_max: float
    singular_values: np.ndarray
    method: str
    n_members: int
    n_free_dofs: int
    shift: float = 0.0
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def gap(self) -> float:
        """Ratio smallest nonzero / largest zero singular value (``inf`` when nothing is zero)."""
        lo, hi = self.largest_zero_singular_value, self.smallest_nonzero_singular_value
        if math.isnan(hi):
            return math.nan
        if math.isnan(lo) or lo == 0.0:
            return math.inf
        return hi / lo

    @property
    def maxwell_calladine(self) -> str:
        """The Maxwell–Calladine count s - k = m - n_free, written out."""
        s, k = self.n_self_stress, self.n_mechanisms
        m, nf = self.n_members, self.n_free_dofs
        ok = "holds" if s - k == m - nf else "FAILS"
        return (f"s - k = m - n_free {ok}: {s} - {k} = {s - k} and {m} - {nf} = {m - nf} "
                f"(s = {s} self-stress states, k = {k} mechanisms of which "
                f"{self.n_rigid_modes} rigid, rank {self.rank})")

    def to_dict(self, *, bases: bool = True) -> dict[str, Any]:
        """Strict JSON data; ``bases=False`` leaves out the two basis matrices.

        A side of the gap that is empty is ``None``, its reason in ``null_reasons``.
        """
        return strict_data(self._export(bases=bases))

    def _export(self, *, bases: bool = True) -> dict[str, Any]:
        out: dict[str, Any] = {
            "method": self.method,
            "rank": self.rank,
            "n_members": self.n_members,
            "n_free_dofs": self.n_free_dofs,
            "n_self_stress": self.n_self_stress,
            "n_mechanisms": self.n_mechanisms,
            "n_rigid_modes": self.n_rigid_modes,
            "n_internal_mechanisms": self.n_internal_mechanisms,
            "tolerance": self.tolerance,
            "sigma_max": self.sigma_max,
            "smallest_nonzero_singular_value": finite_or_null(
                self.smallest_nonzero_singular_value,
                "no nonzero singular value: the equilibrium matrix has rank 0"),
            "largest_zero_singular_value": finite_or_null(
                self.largest_zero_singular_value,
                "no zero singular value: the equilibrium matrix has full rank"),
            "shift": self.shift,
            "maxwell_calladine": self.maxwell_calladine,
            "singular_values": self.singular_values,
            "notes": list(self.notes),
        }
        if bases and self.self_stress is not None and self.mechanisms is not None:
            out["self_stress"] = self.self_stress
            out["mechanisms"] = self.mechanisms
        return out


def _sigma_max(Abar: sp.csr_matrix) -> float:
    """Largest singular value by a fixed-seed power iteration on the smaller Gram matrix."""
    cols = Abar.shape[1]
    if Abar.nnz == 0:
        return 0.0
    rng = np.random.default_rng(_SEED)
    AT = Abar.T.tocsr()
    x = rng.standard_normal(cols)
    x /= np.linalg.norm(x)
    est = 0.0
    for _ in range(300):
        y = AT @ (Abar @ x)
        new = float(np.linalg.norm(y))
        if new == 0.0:
            return 0.0
        x = y / new
        if abs(new - est) <= 1e-10 * new:
            break
        est = new
    return math.sqrt(new)


def _sign_fix(X: np.ndarray, is_bar: np.ndarray) -> np.ndarray:
    w = np.where(is_bar, -1.0, 1.0)
    sgn = np.sign(w @ X)
    sgn[sgn == 0] = 1.0
    return X * sgn


def _as_rtol(rtol: Any) -> float | None:
    if rtol is None:
        return None
    try:
        value = float(rtol)
    except (TypeError, ValueError):
        raise StructureError(f"rtol must be a number in (0, 1); got {rtol!r}") from None
    if not 0.0 < value < 1.0:
        raise StructureError(f"rtol must lie in (0, 1); got {rtol!r}")
    return value


def _dense(Abar: sp.csr_matrix, rtol: float | None) -> dict[str, Any]:
    rows, cols = Abar.shape
    if rows == 0 or cols == 0:
        sv = np.zeros(0)
        return dict(sv=sv, tol=0.0, smax=0.0, rank=0, null=np.eye(cols), left=np.eye(rows),
                    lo=math.nan, hi=math.nan)
    U, sv, Vt = sla.svd(Abar.toarray(), full_matrices=True, lapack_driver="gesdd")
    smax = float(sv[0])
    tol = rank_tolerance((rows, cols), smax, rtol)
    rank = int(np.count_nonzero(sv > tol))
    zero = np.concatenate([sv[rank:], np.zeros(min(rows, cols) - sv.size)])
    if zero.size:
        lo = float(zero.max())
    else:  # a null space of a non-square matrix without a computed singular value
        lo = 0.0 if rank < max(rows, cols) else math.nan
    hi = float(sv[rank - 1]) if rank else math.nan
    return dict(sv=sv[::-1].copy(), tol=tol, smax=smax, rank=rank, null=Vt[rank:].T,
                left=U[:, rank:], lo=lo, hi=hi)


def _null_block(op: sp.csr_matrix, tol: float, smax: float,
                rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, float, int]:
    """Null space of ``op`` (p x q sparse) by block inverse iteration on op^T op + delta I.

    Returns the orthonormal null basis (q x nullity), the ascending Ritz
    values, delta and the final block size.
    """
    q = op.shape[1]
    G = (op.T @ op).tocsc()
    delta = _SHIFT * smax**2
    G = (G + delta * sp.identity(q, format="csc")).tocsc()
    # SPD matrix: symmetric ordering and diagonal pivots make the LU a Cholesky
    # factorisation whose tiny pivots count the dependent columns.
    try:
        lu = spla.splu(G, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except (RuntimeError, SystemError, MemoryError) as exc:  # pragma: no cover
        # SuperLU failure on an SPD matrix, or out of memory (a SystemError from gstrf)
        raise SolverError(f"sparse factorisation of the {q} x {q} normal matrix failed "
                          f"({type(exc).__name__}: {exc})") from None
    pivots = np.abs(lu.U.diagonal())
    estimate = int(np.count_nonzero(pivots < 1e3 * delta))
    block = min(q, estimate + max(_OVERSAMPLE, estimate // 20))
    while True:
        X = rng.standard_normal((q, block))
        for _ in range(2):
            X = np.linalg.qr(lu.solve(X))[0]
        _, ritz, Vt = sla.svd(op @ X, full_matrices=False, lapack_driver="gesdd")
        if ritz.size < block:  # op has fewer rows than the block: the rest is null
            ritz = np.concatenate([ritz, np.zeros(block - ritz.size)])
            Vt = np.vstack([Vt, sla.null_space(Vt).T]) if Vt.size else np.eye(block)
        nullity = int(np.count_nonzero(ritz <= tol))
        if block == q or block - nullity >= _MIN_EXTRA:
            break
        block = min(q, 2 * block)
    order = np.argsort(ritz)
    basis = X @ Vt[order[:nullity]].T
    return basis, ritz[order], delta, block


def _sparse(Abar: sp.csr_matrix, rtol: float | None) -> dict[str, Any]:
    rows, cols = Abar.shape
    smax = _sigma_max(Abar)
    tol = rank_tolerance((rows, cols), smax, rtol)
    if smax == 0.0:
        # A = 0 (every member perpendicular to every free coordinate): delta would be 0
        # and G singular; everything is null, as the dense method says.
        return dict(sv=np.zeros(cols), tol=tol, smax=0.0, rank=0, null=np.eye(cols),
                    left=np.eye(rows), lo=0.0, hi=math.nan, delta=0.0)
    rng = np.random.default_rng(_SEED)
    null, ritz, delta, _ = _null_block(Abar, tol, smax, rng)
    left, ritz_left, _, _ = _null_block(Abar.T.tocsr(), tol, smax, rng)
    rank_a, rank_b = cols - null.shape[1], rows - left.shape[1]
    if rank_a != rank_b:
        raise SolverError(
            f"sparse rank estimate is inconsistent: {rank_a} from the self-stress states, "
            f"{rank_b} from the mechanisms (a near-zero singular value close to the "
            f"tolerance {tol:.3g}?); use method='dense' or pass rtol"
        )
    zero = np.concatenate([ritz[ritz <= tol], ritz_left[ritz_left <= tol]])
    nonzero = np.concatenate([ritz[ritz > tol], ritz_left[ritz_left > tol]])
    return dict(sv=ritz, tol=tol, smax=smax, rank=rank_a, null=null, left=left,
                lo=float(zero.max()) if zero.size else math.nan,
                hi=float(nonzero.min()) if nonzero.size else math.nan, delta=delta)


def self_stress(structure: Structure, *, method: str = "auto",
                rtol: float | None = None, bases: bool = True) -> SelfStressResult:
    r"""Self-stress states and mechanisms of a structure (Sec. 2.4; Maxwell–Calladine).

    .. math:: \mathbf A\mathbf x = \mathbf 0 \ (s = m - r \text{ states}), \qquad
              \mathbf A^T\mathbf u = \mathbf 0 \ (k = n_f - r \text{ mechanisms}), \qquad
              s - k = m - n_f .

    Parameters
    ----------
    structure : Structure
    method : {"auto", "dense", "sparse"}
        See the module notes; ``"auto"`` picks ``"sparse"`` when
        ``m * n_free > AUTO_SPARSE_SIZE``.
    rtol : float, optional
        Relative rank tolerance in (0, 1); default ``max(n_free, m) * eps``.
    bases : bool
        Compute the bases of the self-stress states and mechanisms (default).
        ``False`` computes only the rank, the counts and the gap; the two basis
        attributes are then ``None``.

    Returns
    -------
    SelfStressResult

    Raises
    ------
    StructureError
        For a bad method or rtol.
    SolverError
        When the sparse method cannot make the two rank estimates agree.

    Examples
    --------
    >>> from tenseg.topologies import planar_cross
    >>> r = self_stress(planar_cross())
    >>> r.n_self_stress, r.n_mechanisms, r.n_rigid_modes
    (1, 3, 3)
    """
    as_structure(structure)
    if method not in ("auto", "dense", "sparse"):
        raise StructureError(f"method must be 'auto', 'dense' or 'sparse'; got {method!r}")
    rt = _as_rtol(rtol)
    Abar = equilibrium_matrix(structure, normalized=True)
    rows, cols = Abar.shape
    if method == "auto":
        method = "sparse" if rows * cols > AUTO_SPARSE_SIZE else "dense"
    if method == "sparse" and min(rows, cols) > 0:
        out = _sparse(Abar, rt)
    else:  # also the degenerate sparse cases (no members or no free coordinates)
        method = "dense"
        out = _dense(Abar, rt)
    # null(A) = D^{-1} null(A D^{-1}): back to force densities, unit columns.
    X = out["null"] / structure.lengths[:, None]
    X = X / np.linalg.norm(X, axis=0) if X.size else X
    X = _sign_fix(X, structure.is_bar) if X.size else np.zeros((cols, 0))
    rank = out["rank"]
    n_rigid = int(rigid_body_motions(structure).shape[1])
    k = rows - rank
    notes = []
    if np.isfinite(out["lo"]) and np.isfinite(out["hi"]) and out["hi"] < 100 * out["tol"]:
        notes.append(f"small gap: smallest nonzero singular value {out['hi']:.3g} is within "
                     f"a factor 100 of the tolerance {out['tol']:.3g}; the counts are fragile")
    return SelfStressResult(
        rank=rank, n_self_stress=cols - rank, self_stress=X if bases else None,
        n_mechanisms=k, mechanisms=out["left"].reshape(rows, k) if bases else None,
        n_rigid_modes=n_rigid,
        n_internal_mechanisms=k - n_rigid, tolerance=float(out["tol"]),
        smallest_nonzero_singular_value=float(out["hi"]),
        largest_zero_singular_value=float(out["lo"]), sigma_max=float(out["smax"]),
        singular_values=np.asarray(out["sv"]), method=method, n_members=cols,
        n_free_dofs=rows, shift=float(out.get("delta", 0.0)), notes=tuple(notes),
    )
