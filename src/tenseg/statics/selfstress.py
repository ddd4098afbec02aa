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
from contextlib import nullcontext
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import reverse_cuthill_mckee

from .._threads import blas_threads, sparse_blas_threads
from ..errors import SolverError, StructureError
from ..resolved import ResolvedStructure
from ..resources import check_memory, normal_matrix_bytes
from ..results import Result, finite_or_null, strict_data
from ..structure import Structure, as_structure
from ..validation import check_rtol
from .equilibrium import shared_equilibrium_matrix
from .rigid import rigid_motions

__all__ = ["AUTO_SPARSE_SIZE", "SelfStressResult", "rank_tolerance", "self_stress",
           "self_stress_of"]

#: ``method="auto"`` uses the sparse method when ``m * n_free`` exceeds this.
AUTO_SPARSE_SIZE = 2_000_000

_SHIFT = 1e-12  # delta / sigma_max^2 of the sparse method
_OVERSAMPLE = 16
_MIN_EXTRA = 4
_SEED = 20090101  # fixed: the sparse method is deterministic
_EPS = float(np.finfo(float).eps)
_PROBES = 3  # random combinations of the LU null vectors checked
_LU_MAX_PAD = 4_000_000  # entries of the dense eps-padding (32 MB) beyond which LU is not tried

#: Pivot gap (smallest pivot called nonzero / largest called zero) the LU count needs.
LU_MIN_GAP = 1e6
#: The smallest pivot called nonzero must also exceed the tolerance this many times: the
#: pivots of a partial-pivoting LU bound the singular values only up to the growth of L, so
#: a pivot just above the tolerance may stand for a singular value below it (a found
#: 30-strut sphere's self-stress, singular value 4e-15, had its pivot at 1.1 tolerances).
_LU_MIN_CLEARANCE = 1e3


_METHODS = ("auto", "dense", "sparse", "lu")


def normalized_equilibrium_matrix(structure: Structure | ResolvedStructure) -> sp.csr_matrix:
    """The normalised equilibrium matrix, built once per geometry (shared: do not modify)."""
    return shared_equilibrium_matrix(structure, normalized=True)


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
        ``"dense"``, ``"sparse"``, ``"lu"`` (the certified sparse LU count) or
        ``"local"`` (the certified count by local states,
        :mod:`tenseg.statics.localcount`, where the LU's is not certified).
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
        """The counts in the Maxwell–Calladine form s - k = m - n_free, written out.

        A description, not a check: s and k are both derived from the one rank r,
        so the relation holds by construction (tests check it with independent
        self-stress and mechanism sets).
        """
        s, k = self.n_self_stress, self.n_mechanisms
        m, nf = self.n_members, self.n_free_dofs
        return (f"s - k = m - n_free: {s} - {k} = {m} - {nf} = {m - nf} "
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
    return check_rtol(rtol)


def _dense(Abar: sp.csr_matrix, rtol: float | None) -> dict[str, Any]:
    rows, cols = Abar.shape
    if rows == 0 or cols == 0:
        sv = np.zeros(0)
        return dict(sv=sv, tol=0.0, smax=0.0, rank=0, null=np.eye(cols), left=np.eye(rows),
                    lo=math.nan, hi=math.nan)
    # the dense matrix, U (rows^2), Vt (cols^2) and gesdd's workspace (about 4 min^2)
    check_memory(8.0 * (2.0 * rows * cols + rows**2 + cols**2 + 4.0 * min(rows, cols)**2),
                 f"the dense SVD of this structure's {rows:,} x {cols:,} equilibrium matrix",
                 "use method='sparse' or 'auto'")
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


def _null_block(op: sp.csr_matrix, tol: float, smax: float, rng: np.random.Generator,
                kind: str = "null vectors") -> tuple[np.ndarray, np.ndarray, float, int]:
    """Null space of ``op`` (p x q sparse) by block inverse iteration on op^T op + delta I.

    Returns the orthonormal null basis (q x nullity), the ascending Ritz
    values, delta and the final block size.
    """
    q = op.shape[1]
    check_memory(normal_matrix_bytes(op), f"the sparse factorisation for the {kind} of this "
                 f"structure ({op.shape[0]:,} x {q:,}, dense where many members meet at a node)",
                 "analyse a structure with fewer members at each node")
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
        # the basis is dense, q x nullity: refuse one that cannot fit before forming it
        # (10^4 free bars have 5 10^4 mechanisms: 24 GB).  Alive at the peak: X, its
        # solve and QR (q x block each), op X and its SVD (p x block), and with fewer
        # rows than the block the completed right basis (block x block, three times)
        check_memory(8.0 * block * (3 * q + 2 * op.shape[0] + 3 * block),
                     f"the {estimate:,} {kind} of this structure (a dense {q:,} x {block:,} "
                     "basis)",
                     "analyse a structure with fewer free members or nodes (or a more "
                     "constrained one)")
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


def _lu_pivots(Abar: sp.csr_matrix, seed: int) -> tuple[np.ndarray, Any, sp.csc_matrix,
                                                        np.ndarray]:
    """Pivots of a partial-pivoting sparse LU of the tall orientation of ``Abar``.

    Returns the |pivots| of the real columns, the SuperLU object, the tall matrix
    B (columns in elimination order) and the map from B's columns to the
    factored positions.  Raises RuntimeError when SuperLU meets an exactly
    zero pivot.
    """
    B = Abar.tocsc() if Abar.shape[0] >= Abar.shape[1] else Abar.T.tocsc()
    p, q = B.shape
    # A band-like column order keeps the fill O(members) for the chain- and
    # lattice-like graphs of tensegrity structures; COLAMD fills 40x more here.
    order = reverse_cuthill_mckee(sp.csr_matrix(B.T @ B), symmetric_mode=True)
    B = B[:, order].tocsc()
    rng = np.random.default_rng(seed)
    # Exactly cancelling dependent columns would stop SuperLU ("exactly singular");
    # a relative perturbation of eps in each entry is below the backward error of the
    # factorisation itself and makes every zero pivot a rounding-sized one.
    noisy = B.copy()
    noisy.data = noisy.data * (1.0 + _EPS * rng.standard_normal(noisy.nnz))
    # Square it with p - q columns of size eps placed last: a left-looking LU's pivots of
    # the first q columns do not depend on them, and they never look like a nonzero pivot.
    pad = sp.csc_matrix(_EPS * (1.0 + rng.random((p, p - q))))
    M = sp.hstack([noisy, pad], format="csc")
    lu = spla.splu(M, permc_spec="NATURAL", diag_pivot_thresh=1.0)
    pos = np.asarray(lu.perm_c)[:q]
    if not np.array_equal(np.sort(pos), np.arange(q)):
        raise RuntimeError("SuperLU moved a padding column among the real ones")
    return np.abs(lu.U.diagonal())[pos], lu, B, pos


def _null_probe(lu: Any, B: sp.csc_matrix, pos: np.ndarray, zero: np.ndarray,
                rng: np.random.Generator) -> float:
    r"""Relative residual of random combinations of the null vectors the LU defines.

    For the columns J with zero pivots, :math:`\mathbf x_J = \mathbf g` and
    :math:`\mathbf U_{II}\mathbf x_I = -\mathbf U_{IJ}\mathbf g` (I the other columns)
    define null vectors :math:`\mathbf v = \mathbf X\mathbf g`; the largest
    :math:`\|\mathbf B\mathbf v\| / \|\mathbf v\|` over a few Gaussian
    :math:`\mathbf g` is returned.  A pivot sequence that called a nonzero pivot
    zero (its row used up by a rounding-sized pivot of a dependent column)
    leaves that row's O(1) entries of U in the residual and fails this test.
    """
    q = B.shape[1]
    U = lu.U.tocsc()[:q, :q]  # factored order; the real columns come first
    zf = np.zeros(q, dtype=bool)
    zf[pos[zero]] = True
    J, I = np.flatnonzero(zf), np.flatnonzero(~zf)
    g = rng.standard_normal((J.size, _PROBES))
    xf = np.zeros((q, _PROBES))
    xf[J] = g
    if I.size:
        UI = U[I]
        xf[I] = spla.spsolve_triangular(UI[:, I].tocsr(), -(UI[:, J] @ g), lower=False)
    x = xf[pos]
    res = np.linalg.norm(B @ x, axis=0) / np.linalg.norm(x, axis=0)
    return float(res.max())


def _lu(Abar: sp.csr_matrix, rtol: float | None, smax: float) -> dict[str, Any] | None:
    """Rank by sparse LU with a certificate; ``None`` when it cannot decide."""
    rows, cols = Abar.shape
    live_rows = np.diff(Abar.indptr) > 0
    A = Abar[live_rows].tocsc()
    live_cols = np.diff(A.indptr) > 0
    A = A[:, live_cols]
    tol = rank_tolerance((rows, cols), smax, rtol)
    if A.shape[0] == 0 or A.shape[1] == 0 or smax == 0.0:
        return None
    p, q = max(A.shape), min(A.shape)
    if (p - q) * p > _LU_MAX_PAD:
        return None
    try:
        piv, lu, B, pos = _lu_pivots(A, _SEED)
    except RuntimeError:  # an exactly zero pivot despite the perturbation
        return None
    zero = piv <= tol
    if zero.any():
        lo = float(piv[zero].max())
    else:  # like the dense method: a null space of the longer side has no pivot
        lo = 0.0 if np.count_nonzero(~zero) < max(rows, cols) else math.nan
    hi = float(piv[~zero].min()) if (~zero).any() else math.nan
    gap = math.inf if math.isnan(lo) or lo == 0.0 else (math.nan if math.isnan(hi) else hi / lo)
    if not gap >= LU_MIN_GAP or (math.isfinite(hi) and hi < _LU_MIN_CLEARANCE * tol):
        return dict(ok=False, gap=min(gap, hi / tol), lo=lo, hi=hi, tol=tol, smax=smax)
    probe = _null_probe(lu, B, pos, zero, np.random.default_rng(_SEED)) if zero.any() else 0.0
    if not probe <= tol:
        return dict(ok=False, gap=gap, lo=lo, hi=hi, tol=tol, smax=smax, probe=probe)
    rank = int(np.count_nonzero(~zero))
    return dict(ok=True, sv=np.sort(piv), tol=tol, smax=smax, rank=rank, lo=lo, hi=hi,
                gap=gap, probe=probe)


def _local(r: ResolvedStructure, Abar: sp.csr_matrix, rtol: float | None,
           smax: float) -> dict[str, Any] | None:
    """The count by local null vectors (:mod:`~tenseg.statics.localcount`), or None."""
    from .localcount import local_count

    tol = rank_tolerance(Abar.shape, smax, rtol)
    return local_count(Abar, r.members, r.n_nodes, tol, smax, LU_MIN_GAP)


def _sparse(Abar: sp.csr_matrix, rtol: float | None, smax: float) -> dict[str, Any]:
    rows, cols = Abar.shape
    tol = rank_tolerance((rows, cols), smax, rtol)
    if smax == 0.0:
        # A = 0 (every member perpendicular to every free coordinate): delta would be 0
        # and G singular; everything is null, as the dense method says.
        return dict(sv=np.zeros(cols), tol=tol, smax=0.0, rank=0, null=np.eye(cols),
                    left=np.eye(rows), lo=0.0, hi=math.nan, delta=0.0)
    rng = np.random.default_rng(_SEED)
    null, ritz, delta, _ = _null_block(Abar, tol, smax, rng, "self-stress states")
    left, ritz_left, _, _ = _null_block(Abar.T.tocsr(), tol, smax, rng, "mechanisms")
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
    s = as_structure(structure)
    if method not in _METHODS:
        raise StructureError(f"method must be one of {', '.join(map(repr, _METHODS))}; "
                             f"got {method!r}")
    if method == "lu" and bases:
        raise StructureError("method='lu' computes the counts only; pass bases=False, or "
                             "method='auto' for the bases")
    return self_stress_of(s.resolved(), method, _as_rtol(rtol), bool(bases))


def self_stress_of(r: ResolvedStructure, method: str = "auto", rt: float | None = None,
                   bases: bool = True) -> SelfStressResult:
    """:func:`self_stress` of resolved data, with checked options; once per geometry.

    The result is kept in the geometry cache (:meth:`ResolvedStructure.derived`),
    shared by every copy of the structure with the same nodes, members and
    supports, and by every caller asking with the same options.
    """
    key = f"self_stress:{method}:{rt!r}:{bool(bases)}"
    return r.derived(key, lambda: _self_stress(r, method, rt, bool(bases)))


def _self_stress(r: ResolvedStructure, method: str, rt: float | None,
                 bases: bool) -> SelfStressResult:
    # The LU count, the power iteration, the block iterations and the rigid motions work on
    # sparse matrices and narrow blocks: one BLAS thread (tenseg._threads).  The dense SVD
    # sets its own limit by its size.
    rows, cols = normalized_equilibrium_matrix(r).shape
    dense = method == "dense" or (method == "auto" and bases and rows * cols <= AUTO_SPARSE_SIZE)
    with nullcontext() if dense else sparse_blas_threads():
        return _self_stress_counted(r, method, rt, bases)


def _self_stress_counted(r: ResolvedStructure, method: str, rt: float | None,
                         bases: bool) -> SelfStressResult:
    Abar = normalized_equilibrium_matrix(r)
    rows, cols = Abar.shape
    notes = []
    out: dict[str, Any] | None = None
    smax: float | None = None
    if method == "lu" or (method == "auto" and not bases):
        smax = _sigma_max(Abar)  # shared with the block method if the LU is not certified
        lu = _lu(Abar, rt, smax)
        if lu is not None and lu["ok"]:
            out, method = lu, "lu"
        elif rows * cols > AUTO_SPARSE_SIZE and (local := _local(r, Abar, rt, smax)) is not None:
            # beyond the dense SVD's sizes, before the block method and its dense bases
            out, method = local, "local"
            notes.append("sparse LU count not certified; decided by the local states "
                         "(tenseg.statics.localcount)")
        else:
            if lu is None:
                why = "the LU could not be formed (exact zero pivot, or a very wide matrix)"
            elif "probe" in lu:
                why = (f"its null vectors have residual {lu['probe']:.3g} > tolerance "
                       f"{lu['tol']:.3g}")
            else:
                why = f"its pivot gap {lu['gap']:.3g} < {LU_MIN_GAP:g}"
            method = "sparse" if rows * cols > AUTO_SPARSE_SIZE else "dense"
            notes.append(f"sparse LU count not certified ({why}); decided by method "
                         f"'{method}'")
    if out is None:
        if method == "auto":
            method = "sparse" if rows * cols > AUTO_SPARSE_SIZE else "dense"
        if method == "sparse" and min(rows, cols) > 0:
            out = _sparse(Abar, rt, _sigma_max(Abar) if smax is None else smax)
        else:  # also the degenerate sparse cases (no members or no free coordinates)
            method = "dense"
            with blas_threads(max(rows, cols)):
                out = _dense(Abar, rt)
    rank = out["rank"]
    k = rows - rank
    if bases:
        # null(A) = D^{-1} null(A D^{-1}): back to force densities, unit columns.
        X = out["null"] / r.lengths[:, None]
        X = X / np.linalg.norm(X, axis=0) if X.size else X
        X = _sign_fix(X, r.is_bar) if X.size else np.zeros((cols, 0))
        mech = out["left"].reshape(rows, k)
        X.flags.writeable = False
        mech.flags.writeable = False
    else:
        X = mech = None
    n_rigid = int(rigid_motions(r).shape[1])
    if np.isfinite(out["lo"]) and np.isfinite(out["hi"]) and out["hi"] < 100 * out["tol"]:
        notes.append(f"small gap: smallest nonzero singular value {out['hi']:.3g} is within "
                     f"a factor 100 of the tolerance {out['tol']:.3g}; the counts are fragile")
    return SelfStressResult(
        rank=rank, n_self_stress=cols - rank, self_stress=X,
        n_mechanisms=k, mechanisms=mech, n_rigid_modes=n_rigid,
        n_internal_mechanisms=k - n_rigid, tolerance=float(out["tol"]),
        smallest_nonzero_singular_value=float(out["hi"]),
        largest_zero_singular_value=float(out["lo"]), sigma_max=float(out["smax"]),
        singular_values=np.asarray(out["sv"]), method=method, n_members=cols,
        n_free_dofs=rows, shift=float(out.get("delta", 0.0)), notes=tuple(notes),
    )
