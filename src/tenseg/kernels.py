r"""Array kernels: the member-level computations behind statics, dynamics and control.

Every function here takes plain arrays — the node matrix
:math:`\mathbf N` ``(d, n)``, the members as index pairs ``(m, 2)`` (member k
from node ``members[k, 0] = i`` to node ``members[k, 1] = j``, vector
:math:`\mathbf m_k = \mathbf n_j - \mathbf n_i`), per-member values ``(m,)`` —
and returns arrays, vectorised over members, with no validation: the public
entry points validate once (building a :class:`~tenseg.Structure`) and then
call these, and a dynamics right-hand side or a compiled backend can call
them at every step without a ``Structure``.

Sign conventions (Sec. 2.2, ERRATA 3): force densities are positive in
tension; the internal nodal forces are
:math:`\mathbf F = -\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C`, so a
member in tension pulls its two nodes together; equilibrium under external
loads :math:`\mathbf W` is :math:`\mathbf F + \mathbf W = \mathbf 0`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import scipy.sparse as sp  # imported by the functions that build sparse matrices

__all__ = [
    "StiffnessPattern",
    "assemble_blocks",
    "equilibrium_columns",
    "force_density_law",
    "internal_forces",
    "length_gradient",
    "length_hessian_blocks",
    "member_lengths",
    "member_vectors",
    "rest_length_law",
    "scatter_member_vectors",
    "stiffness_blocks",
    "stiffness_pattern",
]


def member_vectors(N: np.ndarray, members: np.ndarray) -> np.ndarray:
    r"""Member vectors :math:`\mathbf M = \mathbf N\mathbf C^T` (2.3), shape (d, m)."""
    i, j = members[:, 0], members[:, 1]
    out = np.empty((N.shape[0], len(members)))
    # row by row: a 1-D gather is 3x faster than N[:, j] - N[:, i] on (d, n) arrays
    for c in range(N.shape[0]):
        row = N[c]
        np.subtract(row.take(j), row.take(i), out=out[c])
    return out


def member_lengths(M: np.ndarray) -> np.ndarray:
    r"""Lengths :math:`\|\mathbf m_k\|` of member vectors (d, m), shape (m,)."""
    return np.sqrt(np.einsum("ij,ij->j", M, M))


def scatter_member_vectors(V: np.ndarray, members: np.ndarray, n: int) -> np.ndarray:
    r"""Nodal sums :math:`\mathbf V\mathbf C`: member k adds :math:`+\mathbf v_k` at its
    end node j and :math:`-\mathbf v_k` at its start node i; shape (d, n).

    With :math:`\mathbf V = \mathbf M\boldsymbol\Sigma` this is
    :math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C`.
    """
    d = V.shape[0]
    out = np.empty((d, n))
    for c in range(d):  # 2 or 3 coordinates, never members
        out[c] = np.bincount(members[:, 1], weights=V[c], minlength=n) - \
            np.bincount(members[:, 0], weights=V[c], minlength=n)
    return out


def internal_forces(N: np.ndarray, members: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    r"""Internal nodal forces :math:`\mathbf F = -\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C`.

    Parameters
    ----------
    N : (d, n) node matrix
    members : (m, 2) index pairs
    sigma : (m,) force densities, tension positive

    Returns
    -------
    numpy.ndarray, shape (d, n)
    """
    return -scatter_member_vectors(member_vectors(N, members) * sigma, members, N.shape[1])


def equilibrium_columns(vectors: np.ndarray, members: np.ndarray, n: int) -> sp.csr_matrix:
    r"""The full equilibrium matrix, sparse ``(d n, m)``, node-major rows.

    Column k holds :math:`+\mathbf v_k` at the end node and :math:`-\mathbf v_k`
    at the start node of member k; with the member vectors
    :math:`\mathbf v_k = \mathbf m_k` it is :math:`\mathbf A` of
    :math:`\mathbf A\boldsymbol\sigma =
    \operatorname{vec}(\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C)`
    (Sec. 2.6.1); with unit vectors it is the normalised matrix, which is
    also the transposed Jacobian of the member lengths (:func:`length_gradient`).
    """
    import scipy.sparse as sp

    d, m = vectors.shape
    if m == 0:
        return sp.csr_matrix((d * n, 0))
    coord = np.arange(d)
    rows = np.concatenate([(d * members[:, 0])[:, None] + coord,
                           (d * members[:, 1])[:, None] + coord]).ravel()
    cols = np.tile(np.repeat(np.arange(m), d), 2)
    vals = np.concatenate([-vectors.T, vectors.T]).ravel()
    return sp.coo_matrix((vals, (rows, cols)), shape=(d * n, m)).tocsr()


def length_gradient(N: np.ndarray, members: np.ndarray) -> sp.csr_matrix:
    r"""Jacobian of the member lengths, :math:`\partial l_k/\partial\operatorname{vec}\mathbf N`.

    Sparse ``(m, d n)``: row k is :math:`+\mathbf u_k^T` at the end node and
    :math:`-\mathbf u_k^T` at the start node,
    :math:`\mathbf u_k = \mathbf m_k/\|\mathbf m_k\|`.
    """
    M = member_vectors(N, members)
    return equilibrium_columns(M / member_lengths(M), members, N.shape[1]).T.tocsr()


def length_hessian_blocks(M: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    r"""Second derivatives of the lengths, :math:`(\mathbf I - \mathbf u_k\mathbf u_k^T)/l_k`.

    The Hessian of :math:`\|\mathbf m_k\|` with respect to the end node (and,
    with a minus sign, the coupling block); shape (m, d, d).
    """
    u = M / lengths
    d = M.shape[0]
    H = -(u.T[:, :, None] * u.T[:, None, :])
    H[:, np.arange(d), np.arange(d)] += 1.0
    return H / lengths[:, None, None]


def stiffness_blocks(u: np.ndarray, iso: np.ndarray, axial: np.ndarray) -> np.ndarray:
    r"""Member stiffness blocks :math:`\mathbf L_k = s_k\mathbf I + a_k\mathbf u_k\mathbf u_k^T`.

    With :math:`s_k = \sigma_k` and :math:`a_k = \kappa_k - \sigma_k` these
    are the blocks of Sec. 2.5,
    :math:`\mathbf L_k = \sigma_k(\mathbf I - \mathbf u_k\mathbf u_k^T)
    + \kappa_k\mathbf u_k\mathbf u_k^T`.

    Parameters
    ----------
    u : (d, m) unit member vectors
    iso, axial : (m,)

    Returns
    -------
    numpy.ndarray, shape (m, d, d)
    """
    L = axial[:, None, None] * (u.T[:, :, None] * u.T[:, None, :])
    idx = np.arange(u.shape[0])
    L[:, idx, idx] += iso[:, None]
    return L


def force_density_law(kappa: np.ndarray, rest_length: np.ndarray, length: np.ndarray,
                      is_bar: np.ndarray) -> np.ndarray:
    r"""Force densities of linear members (2.6), strings slack when short.

    .. math:: \sigma_k = \kappa_k\,(1 - l^0_k/\|\mathbf m_k\|),
              \qquad \sigma_k = 0 \text{ for a string with } \|\mathbf m_k\| < l^0_k .
    """
    sigma = kappa * (1.0 - rest_length / length)
    return np.where(~is_bar & (sigma < 0), 0.0, sigma)


def rest_length_law(kappa: np.ndarray, sigma: np.ndarray, length: np.ndarray) -> np.ndarray:
    r"""Rest lengths that give the force densities, :math:`l^0 = l(1 - \sigma/\kappa)` (2.7)."""
    return length * (1.0 - sigma / kappa)


@dataclass(frozen=True, eq=False)
class StiffnessPattern:
    """CSR pattern of the stiffness matrix and the scatter map from member blocks to its data.

    Built once per topology by :func:`stiffness_pattern`; every assembly after
    that is one :func:`numpy.bincount` (:func:`assemble_blocks`).
    """

    indptr: np.ndarray
    indices: np.ndarray
    scatter: np.ndarray  # CSR data index of every kept block entry
    keep: np.ndarray | None  # mask over the 4 m d^2 block entries (None: all kept)
    size: int
    nnz: int


def stiffness_pattern(members: np.ndarray, n: int, d: int,
                      free_dofs: np.ndarray | None = None) -> StiffnessPattern:
    r"""The sparsity pattern of the stiffness matrix (Sec. 2.5),
    :math:`\mathbf K = \sum_k \mathbf d_k\mathbf d_k^T\otimes\mathbf L_k`.

    Member k from node i to node j adds :math:`+\mathbf L_k` to the blocks
    (i, i), (j, j) and :math:`-\mathbf L_k` to (i, j), (j, i); coordinates are
    node-major (``d*i + c``).  With ``free_dofs`` only those rows and columns
    are kept, in that order.
    """
    i, j = members[:, 0], members[:, 1]
    # Block order per member: (i, i), (j, j), (i, j), (j, i); signs +, +, -, -.
    row_nodes = np.stack([i, j, i, j], axis=1)  # (m, 4)
    col_nodes = np.stack([i, j, j, i], axis=1)
    a = np.arange(d)
    rows = (d * row_nodes)[:, :, None, None] + a[None, None, :, None]
    cols = (d * col_nodes)[:, :, None, None] + a[None, None, None, :]
    rows = np.broadcast_to(rows, (len(members), 4, d, d)).ravel()
    cols = np.broadcast_to(cols, (len(members), 4, d, d)).ravel()
    size = d * n
    keep = None
    if free_dofs is not None:
        new = np.full(size, -1, dtype=np.intp)
        new[free_dofs] = np.arange(len(free_dofs))
        rows, cols = new[rows], new[cols]
        keep = (rows >= 0) & (cols >= 0)
        rows, cols = rows[keep], cols[keep]
        size = len(free_dofs)
    # Sort the entries by (row, col); equal keys share one CSR slot.
    key = rows.astype(np.int64) * size + cols
    uniq, scatter = np.unique(key, return_inverse=True)
    u_rows = uniq // size
    indices = (uniq % size).astype(np.int32)
    indptr = np.zeros(size + 1, dtype=np.int32)
    np.cumsum(np.bincount(u_rows, minlength=size), out=indptr[1:])
    return StiffnessPattern(indptr, indices, scatter.astype(np.intp).ravel(), keep, size,
                            len(uniq))


def assemble_blocks(pattern: StiffnessPattern, L: np.ndarray) -> sp.csr_matrix:
    """Assemble member blocks ``L`` (m, d, d) on a :func:`stiffness_pattern`."""
    import scipy.sparse as sp

    # Member blocks in the order (i, i), (j, j), (i, j), (j, i) with signs +, +, -, -.
    vals = np.concatenate([L[:, None], L[:, None], -L[:, None], -L[:, None]], axis=1).ravel()
    if pattern.keep is not None:
        vals = vals[pattern.keep]
    data = np.bincount(pattern.scatter, weights=vals, minlength=pattern.nnz)
    # The pattern arrays are shared between assemblies; the matrix gets its own copies so
    # that a caller's in-place edit cannot corrupt the cache.
    return sp.csr_matrix((data, pattern.indices.copy(), pattern.indptr.copy()),
                         shape=(pattern.size, pattern.size))
