r"""The force density matrix and its null space (Schek 1974; Sec. 2.4 of the book).

With the connectivity :math:`\mathbf C` (Sec. 2.1) and the force densities
:math:`\mathbf q = \boldsymbol\sigma` (tension positive, bars first), the
equilibrium of the nodes under the loads :math:`\mathbf W` (Sec. 2.6),
:math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C = \mathbf W`, is linear in
the coordinates for given force densities:

.. math:: \mathbf D\,\mathbf N^T = \mathbf W^T, \qquad
          \mathbf D = \mathbf C^T\operatorname{diag}(\mathbf q)\,\mathbf C
          \in \mathbb R^{n\times n},

one system per coordinate with the same matrix :math:`\mathbf D`, the *force
density matrix* (the stress matrix of Connelly; :math:`\mathbf D\otimes\mathbf I`
is the prestress part :math:`\mathbf K_\sigma` of the stiffness (2.5)).  Every
row sums to zero, :math:`\mathbf D\mathbf 1 = \mathbf 0`.

*Fixed nodes.*  With the nodes split into free (f) and fixed (x) ones,
:math:`\mathbf D_{ff}\mathbf N_f^T = \mathbf W_f^T - \mathbf D_{fx}\mathbf N_x^T`:
one sparse factorisation of :math:`\mathbf D_{ff}`, d solves.

*Free-standing structures* (no fixed node, no load).  A shape is a matrix
:math:`\mathbf N^T` whose columns lie in the null space of :math:`\mathbf D`.
The null space always holds :math:`\mathbf 1` (translations); a non-degenerate
d-dimensional shape needs d more independent null vectors, so the *rank
deficiency* of :math:`\mathbf D` must be at least d + 1 (Tibert and Pellegrino
2003; Zhang and Ohsaki 2006, the condition rank D = n - d - 1).  Exactly d + 1
fixes the shape up to an affine map (every affine image of an equilibrium is
one with the same force densities, Connelly's affine invariance); more leaves a
choice between shapes that are not affine images of each other.

:func:`null_space` finds the null space numerically: the eigenvalues of
:math:`\mathbf D` that are zero to :data:`NULL_RTOL` times :math:`\|\mathbf D\|`
(dense ``eigh`` up to :data:`DENSE_MAX_NODES` nodes, shift-invert Lanczos
about zero beyond).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._threads import blas_threads
from ..errors import SolverError

__all__ = ["DENSE_MAX_NODES", "NULL_RTOL", "NullSpace", "force_density_matrix", "null_space"]

#: Eigenvalues of D with |lambda| <= NULL_RTOL * ||D||_inf count as zero: well above the
#: rounding of a dense eigensolver (n eps ||D||), well below the smallest non-zero
#: eigenvalue of every catalogue shape (1e-3 ||D|| and more).
NULL_RTOL = 1e-9

#: Up to this many nodes the null space comes from the dense eigendecomposition.
DENSE_MAX_NODES = 3000


def force_density_matrix(members: np.ndarray, n: int, q: np.ndarray) -> sp.csr_matrix:
    r"""The force density matrix :math:`\mathbf D = \mathbf C^T\operatorname{diag}(\mathbf q)
    \mathbf C` (module notes), sparse (n, n), symmetric, rows summing to zero.

    ``members`` (m, 2) are the node pairs (bars first), ``q`` (m,) the force densities.
    """
    i, j = members[:, 0], members[:, 1]
    rows = np.concatenate([i, j, i, j])
    cols = np.concatenate([i, j, j, i])
    vals = np.concatenate([q, q, -q, -q])
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


class NullSpace(NamedTuple):
    """The numerical null space of a force density matrix.

    Attributes
    ----------
    basis : numpy.ndarray, shape (n, k)
        Orthonormal columns spanning it (k = ``deficiency``).
    eigenvalues : numpy.ndarray
        The eigenvalues of D nearest zero that were computed, ascending in
        magnitude (N/m): the first ``deficiency`` are the null ones.
    deficiency : int
        The rank deficiency n - rank D (eigenvalues within the tolerance of 0).
    gap : float
        The smallest non-null eigenvalue in magnitude over ``||D||_inf``
        (``inf`` when every computed eigenvalue is null).
    scale : float
        :math:`\\|\\mathbf D\\|_\\infty`.
    positive_semidefinite : bool
        Whether no eigenvalue lies below minus the tolerance (dense path; on the
        sparse path: none of those computed).
    """

    basis: np.ndarray
    eigenvalues: np.ndarray
    deficiency: int
    gap: float
    scale: float
    positive_semidefinite: bool


def null_space(D: sp.csr_matrix, want: int, *, rtol: float = NULL_RTOL) -> NullSpace:
    """The null space of ``D`` (module notes); ``want`` is the deficiency looked for (d + 1).

    Raises
    ------
    SolverError
        When the shift-invert Lanczos iteration of a large matrix fails.
    """
    n = D.shape[0]
    scale = float(abs(D).sum(axis=1).max()) if n else 0.0
    tol = rtol * max(scale, np.finfo(float).tiny)
    if n <= DENSE_MAX_NODES:
        with blas_threads(n):
            lam, vec = sla.eigh(D.toarray())
        psd = bool(lam[0] >= -tol)
    else:
        k = min(n - 1, want + 6)
        try:
            lam, vec = spla.eigsh(D.tocsc(), k=k, sigma=-1e-3 * tol, which="LM", tol=1e-13)
        except (RuntimeError, spla.ArpackNoConvergence) as exc:
            raise SolverError(f"the null space of the {n} x {n} force density matrix was not "
                              f"found (shift-invert Lanczos: {exc})") from None
        psd = bool(lam.min() >= -tol)
    order = np.argsort(np.abs(lam), kind="stable")
    lam, vec = lam[order], vec[:, order]
    null = np.abs(lam) <= tol
    k = int(np.count_nonzero(null))
    basis = sla.orth(vec[:, :k]) if k else np.zeros((n, 0))
    gap = float(np.abs(lam[k]) / scale) if k < lam.size and scale > 0 else float("inf")
    return NullSpace(basis=basis, eigenvalues=lam, deficiency=k, gap=gap, scale=scale,
                     positive_semidefinite=psd)
