r"""The *map* stage of the rod model: nodes from the configuration, strings from the nodes.

The configuration map (5.17), (5.33): :math:`\mathbf N = \mathbf Q\boldsymbol\Psi^T +
\mathbf Y` with :math:`\mathbf Q = [\mathbf R\ \mathbf B\ \mathbf P]`, where row i of
:math:`\boldsymbol\Psi \in \mathbb R^{n\times(2k + p)}` (ERRATA 24) holds 1 in the
column of the rod of node i and :math:`\eta_i` in the column of its
:math:`\mathbf b` (:math:`\eta = -\sigma\ell` at the start node,
:math:`(1 - \sigma)\ell` at the end, from (5.9)), or 1 in the column of its
point mass, and the columns of :math:`\mathbf Y` are the fixed nodes on no rod.
The strings are :math:`\mathbf S = \mathbf N\mathbf C_S^T` (5.18), so
:math:`\mathbf S^T = (\mathbf C_S\boldsymbol\Psi)\mathbf Q^T + \mathbf C_S\mathbf Y^T`:
:func:`string_map` writes it as one sparse matrix on q, built once.  See
:mod:`tenseg.dynamics.model` for the whole model.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from ..structure import Structure
from .classify import NodeRoles
from .constraints import CoordinateMap

__all__ = ["StringMap", "node_map", "point_scale", "string_map"]


class StringMap(NamedTuple):
    r"""The strings as an affine function of q: :math:`\operatorname{vec}\mathbf S =
    \mathbf K\mathbf q + \mathbf s_0` (S (d, m_s) row-major).

    Attributes
    ----------
    K : scipy.sparse.csr_matrix
        :math:`\mathbf C_S\boldsymbol\Psi` on every axis, times H (constrained).
    KT : scipy.sparse.csr_matrix
        The transpose of the map from :math:`\operatorname{vec}\mathbf Q^T` (not from q):
        it takes :math:`\boldsymbol\Gamma\mathbf S` to :math:`\mathbf F_{\mathbf Q}^T` (5.21).
    s0 : numpy.ndarray, shape (d m_s,), or None
        The constant part (fixed nodes, :math:`\mathbf q_0`); None when zero.
    """

    K: sp.csr_matrix
    KT: sp.csr_matrix
    s0: np.ndarray | None


def node_map(s: Structure, roles: NodeRoles, sigma: np.ndarray,
             lengths: np.ndarray) -> tuple[sp.csr_matrix, np.ndarray]:
    r"""(:math:`\boldsymbol\Psi` (n, 2k + p), :math:`\mathbf Y` (d, n)) of (5.17)."""
    d, n = s.dim, s.n_nodes
    bars, pts = roles.bars, roles.points
    k, p = bars.shape[0], pts.size
    eta_s = -sigma * lengths
    eta_e = (1.0 - sigma) * lengths
    rows = np.concatenate([bars[:, 0], bars[:, 1], bars[:, 0], bars[:, 1], pts])
    cols = np.concatenate([np.arange(k), np.arange(k), k + np.arange(k), k + np.arange(k),
                           2 * k + np.arange(p)])
    vals = np.concatenate([np.ones(2 * k), eta_s, eta_e, np.ones(p)])
    Psi = sp.csr_matrix((vals, (rows, cols)), shape=(n, 2 * k + p))
    Y = np.zeros((d, n))
    Y[:, roles.fixed_nodes] = s.nodes[:, roles.fixed_nodes]
    return Psi, Y


def string_map(Cs: sp.csr_matrix, Psi: sp.csr_matrix, Y: np.ndarray,
               coords: CoordinateMap) -> StringMap:
    r"""The string vectors of q, :math:`\mathbf S^T = (\mathbf C_S\boldsymbol\Psi)\mathbf Q^T +
    \mathbf C_S\mathbf Y^T` (5.17)-(5.18) with :math:`\operatorname{vec}\mathbf Q^T =
    \mathbf H\mathbf q + \mathbf q_0`."""
    d = Y.shape[0]
    nc = Psi.shape[1]
    A1 = (Cs @ Psi).tocoo()
    m_s = Cs.shape[0]
    # K_full: vec(Q^T) (row-major (2k + p, d)) -> S (d, m_s) row-major, C_S Psi on every axis
    ax = np.arange(d)[:, None]
    K_full = sp.csr_matrix(
        (np.tile(A1.data, d), ((ax * m_s + A1.row).ravel(), (A1.col * d + ax).ravel())),
        shape=(d * m_s, nc * d))
    K_full.eliminate_zeros()
    s0 = np.asarray(Cs @ Y.T).T.ravel() + K_full @ coords.q0
    K = K_full if coords.H is None else (K_full @ coords.H).tocsr()
    return StringMap(K, K_full.T.tocsr(), s0 if s0.any() else None)


def point_scale(s: Structure, points: np.ndarray) -> np.ndarray:
    """The size of each point mass's neighbourhood: the mean length of its strings (m)."""
    n, nb = s.n_nodes, s.n_bars
    strings = s.strings
    at_node = np.bincount(strings.ravel(), weights=np.repeat(s.lengths[nb:], 2), minlength=n)
    count = np.bincount(strings.ravel(), minlength=n)
    return at_node[points] / np.maximum(count[points], 1)
