r"""A certified count of self-stress states from local null vectors (plates and the like).

The sparse LU count of :mod:`tenseg.statics.selfstress` is not certified on every
structure: on the plates of Sec. 3.8 (prisms whose nodes lie on a neighbour's
strings) its null vectors fail their residual probe beyond about ten rings, and its
padding of a tall matrix is dense.  This count needs neither:

1. Factor :math:`\mathbf G = \bar{\mathbf A}^T\bar{\mathbf A} + \delta\mathbf I`
   (:math:`\delta = 10^{-12}\sigma_{\max}^2`, symmetric minimum-degree order,
   diagonal pivots: a Cholesky factorisation).  The pivot of member j is
   :math:`\delta` plus the squared distance of its column from the columns
   eliminated before it; the members J with pivots below :math:`10^3\delta`
   (far below the others: the gap must be at least
   :data:`~tenseg.statics.selfstress.LU_MIN_GAP`) are the candidate dependent ones,
   I the others.
2. *Rank at least* :math:`|I|`: the pivots of the columns I in the factorisation of
   :math:`\bar{\mathbf A}_I^T\bar{\mathbf A}_I` (same order, J left out) are at least
   theirs above, so :math:`\bar{\mathbf A}_I^T\bar{\mathbf A}_I \succ 0` with the
   smallest of them, and the columns I are independent.
3. *At least* :math:`|J|` *states*: for each j in J a null vector of the columns of
   the members within two node hops of member j (both ends in the ball), with a
   nonzero entry at j, from the SVD of that small block; its residual must be at
   most the rank tolerance.  The block of these vectors at the rows J must be
   nonsingular (a sparse LU with a pivot gap), so the vectors are independent.

Then :math:`s = |J|` exactly, and the vectors are a sparse basis of local states
(a few dozen entries each on a plate: at most the members of the two-hop ball).
Where a step fails (a state that is not local to two hops, a gap too small) the
count is not certified and ``None`` goes back to the other methods.  Its cost is
one sparse Cholesky factorisation plus :math:`|J|` dense SVDs of a few dozen
columns each: linear in the members for a bounded number of members at a node.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..resources import check_memory, normal_matrix_bytes

__all__ = ["local_count"]

_SHIFT = 1e-12  # delta / sigma_max^2, as the block method
_ZERO_PIVOT = 1e3  # pivots below this times delta are the candidate dependent members
_MIN_ENTRY = 1e-8  # a local vector's entry at its member, relative to its norm
_INDEPENDENT = 1e-10  # smallest / largest LU pivot of the vectors at the rows J


def local_count(Abar: sp.csr_matrix, members: np.ndarray, n_nodes: int, tol: float,
                smax: float, min_gap: float) -> dict[str, Any] | None:
    """The certified count (module notes), or ``None`` when it cannot decide.

    Parameters
    ----------
    Abar : (n_free, m) normalised equilibrium matrix.
    members : (m, 2) end nodes of the members.
    n_nodes : number of nodes.
    tol : rank tolerance on ``Abar``.
    smax : its largest singular value.
    min_gap : the pivot gap the count needs.
    """
    rows, cols = Abar.shape
    if cols == 0 or rows == 0 or smax == 0.0:
        return None
    check_memory(normal_matrix_bytes(Abar), f"the sparse factorisation for the count of this "
                 f"structure's self-stress states ({rows:,} x {cols:,})",
                 "analyse a structure with fewer members at each node")
    delta = _SHIFT * smax**2
    G = (Abar.T @ Abar + delta * sp.identity(cols, format="csc")).tocsc()
    try:
        lu = spla.splu(G, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except (RuntimeError, SystemError, MemoryError):  # pragma: no cover - SPD matrix
        return None
    pivots = np.abs(lu.U.diagonal())[np.asarray(lu.perm_c)]  # pivot of each member
    small = pivots < _ZERO_PIVOT * delta
    if small.all() or not (pivots[~small].min() - delta > 0):
        return None
    lo_pivot = float(pivots[small].max()) if small.any() else 0.0
    hi_pivot = float(pivots[~small].min())
    if small.any() and not hi_pivot / lo_pivot >= min_gap:
        return None
    J = np.flatnonzero(small)
    basis, worst = _local_vectors(Abar.tocsc(), members, n_nodes, J, tol)
    if basis is None or not _independent(basis, J):
        return None
    return dict(ok=True, sv=np.sqrt(np.sort(np.maximum(pivots - delta, 0.0))), tol=tol,
                smax=smax, rank=cols - J.size, lo=worst if J.size else math.nan,
                hi=math.sqrt(hi_pivot - delta), gap=math.inf if not J.size or worst == 0.0
                else math.sqrt(hi_pivot - delta) / worst, basis=basis)


def _balls(members: np.ndarray, n_nodes: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Node-member incidence and the nodes within two hops of each node."""
    m = members.shape[0]
    inc = sp.csr_matrix((np.ones(2 * m), (members.ravel(), np.repeat(np.arange(m), 2))),
                        shape=(n_nodes, m))
    near = (inc @ inc.T).tocsr()
    near.data[:] = 1.0
    return inc, (near @ near).tocsr()


def _local_vectors(A: sp.csc_matrix, members: np.ndarray, n_nodes: int, J: np.ndarray,
                   tol: float) -> tuple[sp.csr_matrix | None, float]:
    """One null vector local to each member of J (module notes, step 3), or ``None``."""
    inc, ball = _balls(members, n_nodes)
    inside = np.zeros(n_nodes, dtype=bool)
    out_rows, out_cols, out_vals = [], [], []
    worst = 0.0
    for col, j in enumerate(J):
        a, b = members[j]
        # both ends' balls: one alone misses the states of a plate's prisms
        nodes = np.union1d(ball.indices[ball.indptr[a]:ball.indptr[a + 1]],
                           ball.indices[ball.indptr[b]:ball.indptr[b + 1]])
        inside[nodes] = True
        near = np.unique(inc[nodes].indices)
        window = near[inside[members[near, 0]] & inside[members[near, 1]] & (near != j)]
        inside[nodes] = False
        window = np.append(window, j)
        block = A[:, window]
        live = np.unique(block.indices)
        if live.size == 0:  # a member between fixed coordinates: a state of its own
            v = np.zeros(window.size)
            v[-1] = 1.0
        else:
            D = block[live].toarray()
            # the right singular vectors only: all of them (a full Vt) when D is wide
            _, sv, Vt = np.linalg.svd(D, full_matrices=D.shape[0] < D.shape[1])
            sv = np.concatenate([sv, np.zeros(max(0, window.size - sv.size))])
            null = Vt[sv <= tol]
            if null.shape[0] == 0 or np.abs(null[:, -1]).max() <= _MIN_ENTRY:
                return None, math.inf  # no state of member j within two hops
            v = null.T @ null[:, -1]
            v /= np.linalg.norm(v)
            residual = float(np.linalg.norm(D @ v))
            if not residual <= tol:
                return None, math.inf
            worst = max(worst, residual)
        keep = v != 0.0
        out_rows.append(window[keep])
        out_cols.append(np.full(int(keep.sum()), col))
        out_vals.append(v[keep])
    m = A.shape[1]
    if not J.size:
        return sp.csr_matrix((m, 0)), 0.0
    basis = sp.csr_matrix((np.concatenate(out_vals), (np.concatenate(out_rows),
                                                      np.concatenate(out_cols))),
                          shape=(m, J.size))
    return basis, worst


def _independent(basis: sp.csr_matrix, J: np.ndarray) -> bool:
    """Whether the local vectors are independent: their rows J form a nonsingular block."""
    if not J.size:
        return True
    block = basis[J].tocsc()
    try:
        lu = spla.splu(block, permc_spec="COLAMD", diag_pivot_thresh=1.0)
    except RuntimeError:  # exactly singular
        return False
    piv = np.abs(lu.U.diagonal())
    return bool(piv.min() > _INDEPENDENT * piv.max())
