r"""Eliminating internal nodes: static condensation of K (Sec. 2.5.4).

Order the coordinates as external (e) then internal (i) and partition, as the
book does,

.. math::

    \mathbf K = \begin{bmatrix}\mathbf K_{ee} & \mathbf K_{ei}^T\\
                               \mathbf K_{ei} & \mathbf K_{ii}\end{bmatrix},

so :math:`\mathbf K_{ei}` is the block with *internal rows and external
columns*.  No external force on the internal nodes, (2.9)
:math:`\mathbf K_{ei}\mathbf h^e + \mathbf K_{ii}\mathbf h^i = \mathbf 0`, gives
:math:`\mathbf h^i = -\mathbf K_{ii}^{-1}\mathbf K_{ei}\mathbf h^e` and the
reduced stiffness

.. math:: \mathbf K^e = \mathbf K_{ee} - \mathbf K_{ei}^T\mathbf K_{ii}^{-1}\mathbf K_{ei}.

The book (line 1184) prints
:math:`\mathbf K_{ee} - \mathbf K_{ei}\mathbf K_{ii}^{-1}\mathbf K_{ei}^T`,
which does not conform with its own partition (the sizes only match when there
are as many internal as external coordinates); Example 2.13 uses the form
above.

When :math:`\mathbf K_{ii}` is singular (footnote 1 of Sec. 2.5.4) the
solutions of (2.9) are :math:`\mathbf h = [\mathbf K_{ei}\ \mathbf K_{ii}]^\perp\mathbf z`;
the result then holds that null-space basis :math:`\mathbf Z` and
:math:`\mathbf Z^T\mathbf K\mathbf Z` (in z-coordinates), and ``K_e`` is computed
with the pseudo-inverse :math:`\mathbf K_{ii}^+`, which is exact when the
columns of :math:`\mathbf K_{ei}` lie in the range of :math:`\mathbf K_{ii}`
(``pinv_consistent``).  A :class:`UserWarning` says so.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..errors import StructureError
from ..results import Result
from ..structure import Structure, as_structure
from ..validation import check_rtol
from .modal import norm_inf
from .stiffness import stiffness_data, stiffness_matrix_of

__all__ = ["CondensationResult", "condense"]

# Dense condensation up to this many internal coordinates (K_ii is factorised densely).
_DENSE_MAX_INTERNAL = 3000


@dataclass(frozen=True, eq=False)
class CondensationResult(Result):
    r"""Reduced stiffness of Sec. 2.5.4.

    Attributes
    ----------
    K_e : numpy.ndarray, shape (n_e, n_e)
        :math:`\mathbf K^e = \mathbf K_{ee} - \mathbf K_{ei}^T\mathbf K_{ii}^{-1}\mathbf K_{ei}`
        (pseudo-inverse when ``method == "pinv"``).
    external_dofs, internal_dofs : numpy.ndarray
        Indices into the rows of the input matrix.
    method : str
        ``"cholesky"`` (:math:`\mathbf K_{ii}\succ 0`, the book's assumption),
        ``"lu"`` (nonsingular but indefinite) or ``"pinv"`` (singular).
    recovery : numpy.ndarray, shape (n_i, n_e)
        :math:`-\mathbf K_{ii}^{-1}\mathbf K_{ei}`: internal displacements
        :math:`\mathbf h^i` = ``recovery @ h_e``.
    null_space : numpy.ndarray or None
        With ``"pinv"``: an orthonormal basis Z of the solutions of (2.9),
        coordinates ordered as the input matrix.
    K_z : numpy.ndarray or None
        With ``"pinv"``: :math:`\mathbf Z^T\mathbf K\mathbf Z`.
    pinv_consistent : bool
        Whether the columns of :math:`\mathbf K_{ei}` lie in the range of
        :math:`\mathbf K_{ii}` (always True for ``"cholesky"`` and ``"lu"``).

    ``.plot(ax=None)`` shows the entries of ``K_e``
    (:func:`tenseg.plot.plot_condensation`).
    """

    K_e: np.ndarray
    external_dofs: np.ndarray
    internal_dofs: np.ndarray
    method: str
    recovery: np.ndarray
    null_space: np.ndarray | None = None
    K_z: np.ndarray | None = None
    pinv_consistent: bool = True

    def expand(self, h_e: Any) -> np.ndarray:
        """Full displacement vector (input-matrix ordering) from external displacements."""
        h_e = np.asarray(h_e, dtype=float)
        if h_e.shape != (len(self.external_dofs),):
            raise StructureError(
                f"h_e has shape {h_e.shape}; expected ({len(self.external_dofs)},)"
            )
        h = np.zeros(len(self.external_dofs) + len(self.internal_dofs))
        h[self.external_dofs] = h_e
        h[self.internal_dofs] = self.recovery @ h_e
        return h

    def _export(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "external_dofs": self.external_dofs,
            "internal_dofs": self.internal_dofs,
            "K_e": self.K_e,
            "pinv_consistent": bool(self.pinv_consistent),
        }


def _node_list(internal_nodes: Any, n_nodes: int) -> np.ndarray:
    if isinstance(internal_nodes, int | np.integer):
        internal_nodes = [internal_nodes]
    if isinstance(internal_nodes, str) or not isinstance(internal_nodes, Sequence | np.ndarray):
        raise StructureError(
            f"internal_nodes must be a list of node indices; got {type(internal_nodes).__name__}"
        )
    arr = np.asarray(internal_nodes)
    if arr.size == 0:
        raise StructureError("internal_nodes is empty: name at least one node to eliminate")
    if arr.ndim != 1 or not np.issubdtype(arr.dtype, np.integer):
        raise StructureError(f"internal_nodes must be integer node indices; got {arr.tolist()}")
    bad = arr[(arr < 0) | (arr >= n_nodes)]
    if bad.size:
        raise StructureError(
            f"internal node {int(bad[0])} does not exist; nodes are 0..{n_nodes - 1}"
        )
    if len(np.unique(arr)) != len(arr):
        raise StructureError(f"internal_nodes lists a node twice: {arr.tolist()}")
    return np.sort(arr)


def condense(K_or_structure: Structure | Any, internal_nodes: Any, *, dim: int | None = None,
             force_density: Any = None, stiffness: Any = None,
             rtol: float = 1e-10) -> CondensationResult:
    r"""Condense the internal nodes out of K (Sec. 2.5.4).

    .. math:: \mathbf K^e = \mathbf K_{ee} - \mathbf K_{ei}^T\mathbf K_{ii}^{-1}\mathbf K_{ei}

    Parameters
    ----------
    K_or_structure : Structure or (sparse) matrix
        A structure (its stiffness matrix on the free coordinates is used; a
        fixed coordinate is neither external nor internal) or a symmetric
        ``d n x d n`` stiffness matrix in ``vec(H)`` order.
    internal_nodes : sequence of int
        0-based indices of the nodes to eliminate (``[2]`` is the book's n3).
    dim : int
        Spatial dimension, required when a matrix is given.
    force_density, stiffness : array_like, optional
        Passed to :func:`stiffness_matrix` for a structure.
    rtol : float
        :math:`\mathbf K_{ii}` counts as singular when its smallest singular
        value is below ``rtol`` times its largest.

    Returns
    -------
    CondensationResult

    Warns
    -----
    UserWarning
        When :math:`\mathbf K_{ii}` is singular and the pseudo-inverse is used.
    """
    rtol = check_rtol(rtol)
    if isinstance(K_or_structure, Structure):
        K, internal, nodes = _structure_dofs(K_or_structure, internal_nodes, force_density,
                                             stiffness)
    else:
        K, internal, nodes = _matrix_dofs(K_or_structure, internal_nodes, dim)
    n = K.shape[0]
    external = _external(n, internal)
    Kd = K.tocsr() if sp.issparse(K) else K
    K_ee = _block(Kd, external, external)
    K_ei = _block(Kd, internal, external)  # internal rows, external columns (book's K_ei)
    K_ii = _block(Kd, internal, internal)
    K_ii = 0.5 * (K_ii + K_ii.T)
    X, method, null, K_z, consistent = _eliminate(K, K_ei, K_ii, internal, external,
                                                  len(nodes), rtol)
    K_e = K_ee - K_ei.T @ X
    return CondensationResult(
        K_e=0.5 * (K_e + K_e.T), external_dofs=external, internal_dofs=internal, method=method,
        recovery=-X, null_space=null, K_z=K_z, pinv_consistent=consistent,
    )


def _structure_dofs(s: Structure, internal_nodes: Any, force_density: Any, stiffness: Any
                    ) -> tuple[Any, np.ndarray, np.ndarray]:
    """K on the free coordinates, the rows of the internal nodes' coordinates, the nodes."""
    r, sigma, kappa = stiffness_data(as_structure(s), force_density, stiffness)
    K = stiffness_matrix_of(r, sigma, kappa)
    nodes = _node_list(internal_nodes, r.n_nodes)
    # Coordinates of the internal nodes, mapped to rows of the free-coordinate matrix.
    if r.has_rollers:
        raise StructureError(
            "condensation of a structure with oblique supports (rollers) is not supported: "
            "the internal nodes' coordinates must be node coordinates; condense the "
            "matrix stiffness_matrix(s) with the coordinates you choose")
    pos = np.full(r.dim * r.n_nodes, -1)
    pos[r.free_dofs] = np.arange(len(r.free_dofs))
    cand = (r.dim * nodes[:, None] + np.arange(r.dim)).ravel()
    internal = pos[cand]
    return K, internal[internal >= 0], nodes


def _matrix_dofs(K: Any, internal_nodes: Any, dim: int | None
                 ) -> tuple[Any, np.ndarray, np.ndarray]:
    """A bare stiffness matrix, checked, the internal nodes' coordinates and the nodes."""
    if dim not in (2, 3):
        raise StructureError(f"condensing a bare matrix needs dim=2 or dim=3; got {dim!r}")
    if not sp.issparse(K):
        K = np.asarray(K, dtype=float)
    if K.ndim != 2 or K.shape[0] != K.shape[1] or K.shape[0] % dim:
        raise StructureError(
            f"K has shape {K.shape}; expected a square (d n, d n) matrix with d = {dim}"
        )
    data = K.data if sp.issparse(K) else K
    if not np.all(np.isfinite(data)):
        raise StructureError("K has non-finite entries")
    # K_e uses only K_ee, K_ei (internal rows) and K_ii: for a non-symmetric K the
    # upper block K_ie would be ignored silently.
    asym = abs(K - K.T).max() if sp.issparse(K) else float(np.abs(K - K.T).max(initial=0))
    if asym > 1e-10 * max(norm_inf(K), 1e-300):
        raise StructureError(
            f"K is not symmetric (largest |K - K^T| = {asym:.3g}); a stiffness matrix is "
            "(Sec. 2.5)"
        )
    nodes = _node_list(internal_nodes, K.shape[0] // dim)
    return K, (dim * nodes[:, None] + np.arange(dim)).ravel(), nodes


def _external(n: int, internal: np.ndarray) -> np.ndarray:
    """The external coordinates: all the others; both sets must be non-empty."""
    mask = np.zeros(n, dtype=bool)
    mask[internal] = True
    external = np.flatnonzero(~mask)
    if internal.size == 0:
        raise StructureError("the internal nodes have no free coordinates left to condense")
    if external.size == 0:
        raise StructureError("every node is internal: keep at least one external node")
    if len(internal) > _DENSE_MAX_INTERNAL:
        raise StructureError(
            f"{len(internal)} internal coordinates: condensation is dense (K^e is full); "
            f"condense at most {_DENSE_MAX_INTERNAL}"
        )
    return external


def _eliminate(K: Any, K_ei: np.ndarray, K_ii: np.ndarray, internal: np.ndarray,
               external: np.ndarray, n_nodes: int, rtol: float
               ) -> tuple[np.ndarray, str, np.ndarray | None, np.ndarray | None, bool]:
    r"""X = K_ii^{-1} K_ei by Cholesky, LU or (singular K_ii) the pseudo-inverse.

    Returns X, the method, and with the pseudo-inverse the null-space basis Z of
    (2.9), :math:`\mathbf Z^T\mathbf K\mathbf Z` and whether K_ei lies in the range of
    K_ii (else None, None, True).
    """
    try:
        cho = sla.cho_factor(K_ii)
        piv = np.abs(np.diag(cho[0]))
        if piv.min() ** 2 <= rtol * piv.max() ** 2:  # numerically singular though "PD"
            raise sla.LinAlgError("K_ii is numerically singular")
        return sla.cho_solve(cho, K_ei), "cholesky", None, None, True
    except sla.LinAlgError:
        sv = sla.svdvals(K_ii)
        if sv[-1] > rtol * sv[0]:
            return sla.solve(K_ii, K_ei, assume_a="sym"), "lu", None, None, True
    pinv = sla.pinvh(K_ii, rtol=rtol)
    X = pinv @ K_ei
    consistent = bool(np.linalg.norm(K_ii @ X - K_ei)
                      <= 1e-8 * max(float(np.linalg.norm(K_ei)), 1e-300) + 1e-300)
    A = np.zeros((len(internal), K.shape[0]))
    A[:, external] = K_ei
    A[:, internal] = K_ii
    null = sla.null_space(A, rcond=rtol)
    Kfull = K.toarray() if sp.issparse(K) else K
    K_z = null.T @ Kfull @ null
    warnings.warn(
        f"K_ii of the {n_nodes} internal node(s) is singular (smallest singular value "
        f"{sv[-1]:.3g}, largest {sv[0]:.3g}); K_e uses the pseudo-inverse"
        + ("" if consistent else " and is only a least-squares approximation: the "
           "internal forces constrain h_e; use result.null_space / result.K_z")
        + " (footnote 1 of Sec. 2.5.4)",
        UserWarning, stacklevel=3,  # the caller of condense
    )
    return X, "pinv", null, K_z, consistent


def _block(K: Any, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    B = K[rows][:, cols]
    return B.toarray() if sp.issparse(B) else np.array(B, dtype=float)
