r"""The stiffness matrix of Sec. 2.5 (derived in Sec. 2.8.3).

Member k joins node i to node j (vector :math:`\mathbf m_k = \mathbf n_j - \mathbf n_i`,
connectivity row :math:`\mathbf d_k^T`).  Its stiffness block is

.. math::

    \mathbf L_k = \sigma_k\left[\mathbf I
                 - \frac{\mathbf m_k\mathbf m_k^T}{\|\mathbf m_k\|^2}\right]
                 + V_k''\,\frac{\mathbf m_k\mathbf m_k^T}{\|\mathbf m_k\|^2},

with :math:`V_k'' = \kappa_k` for linear members (Sec. 2.3), and

.. math::

    \mathbf K = \sum_k \mathbf d_k\mathbf d_k^T\otimes\mathbf L_k
              = (\mathbf C^T\otimes\mathbf I)\,\mathrm{diag}[\mathbf L_1,\dots,\mathbf L_m]\,
                (\mathbf C\otimes\mathbf I),

so member k adds :math:`+\mathbf L_k` to the diagonal blocks (i, i), (j, j) and
:math:`-\mathbf L_k` to the blocks (i, j), (j, i)::

            node i    node j
    node i [ +L_k      -L_k ]
    node j [ -L_k      +L_k ]

Displacements are ordered as ``vec(H)`` for ``H`` of shape (d, n): coordinate
c of node i is entry ``d*i + c`` (node-major), the order of
:attr:`Structure.free_dofs`.

Assembly is vectorised: the sparsity pattern depends only on the connectivity
and the supports, so a scatter map from the ``(m, d, d)`` blocks to the CSR
data is built once per structure (and cached weakly), after which every
assembly is one pass over the members plus one ``bincount``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp

from ..kernels import StiffnessPattern, assemble_blocks, stiffness_pattern
from ..kernels import stiffness_blocks as kernel_blocks
from ..members import member_force_densities, member_stiffness
from ..resolved import ResolvedStructure
from ..structure import Structure, as_structure

__all__ = ["stiffness_blocks", "stiffness_data", "stiffness_matrix", "stiffness_matrix_of",
           "stiffness_split"]


def _pattern(r: ResolvedStructure, keep_supports: bool) -> StiffnessPattern:
    # Cached on the topology: every copy of the structure that keeps its members and
    # supports (moved nodes, new force densities) shares it.
    patterns = r.topology.patterns
    cache_key = ("stiffness", keep_supports)
    if cache_key not in patterns:
        free = None
        if not keep_supports and r.supports.any():
            free = r.free_dofs  # axis supports only here (rollers: T^T K T)
        patterns[cache_key] = stiffness_pattern(r.members, r.n_nodes, r.dim, free)
    return patterns[cache_key]


def stiffness_data(structure: Structure, force_density: Any = None, stiffness: Any = None
                   ) -> tuple[ResolvedStructure, np.ndarray, np.ndarray]:
    """The checks at the edge of a stiffness analysis: the resolved data, sigma and kappa.

    ``structure`` has passed :func:`~tenseg.structure.as_structure`.
    ``force_density`` and ``stiffness`` are checked when given (one finite value
    per member, kappa >= 0), else the structure's own (given, or by the elastic
    law) are used (:func:`tenseg.members.member_force_densities`,
    :func:`~tenseg.members.member_stiffness`).
    """
    return (structure.resolved(), member_force_densities(structure, force_density),
            member_stiffness(structure, stiffness))


def stiffness_blocks(structure: Structure, *, force_density: Any = None,
                     stiffness: Any = None) -> np.ndarray:
    r"""The member stiffness blocks :math:`\mathbf L_k` of Sec. 2.5, shape (m, d, d).

    .. math:: \mathbf L_k = \sigma_k\,(\mathbf I - \mathbf u_k\mathbf u_k^T)
              + \kappa_k\,\mathbf u_k\mathbf u_k^T,
              \qquad \mathbf u_k = \mathbf m_k / \|\mathbf m_k\|

    Parameters
    ----------
    structure : Structure
    force_density : array_like, shape (m,), optional
        Force densities sigma (N/m, tension positive, bars first); default
        the structure's own.
    stiffness : array_like or float, optional
        Axial stiffness :math:`\kappa_k = V_k''` (N/m); default the
        structure's own.

    Returns
    -------
    numpy.ndarray, shape (m, d, d)
    """
    r, sigma, kappa = stiffness_data(as_structure(structure), force_density, stiffness)
    return _blocks(r, sigma, kappa - sigma)


def _blocks(r: ResolvedStructure, iso: np.ndarray, axial: np.ndarray) -> np.ndarray:
    """Blocks ``iso_k I + axial_k u_k u_k^T``."""
    return kernel_blocks(r.directions, iso, axial)


def _assemble(r: ResolvedStructure, L: np.ndarray, keep_supports: bool) -> sp.csr_matrix:
    if not keep_supports and r.has_rollers:
        # oblique supports: K_f = T^T K T with the free basis T (tenseg.supports)
        return r.topology.restrict_matrix(_assemble(r, L, True))
    return assemble_blocks(_pattern(r, keep_supports), L)


def stiffness_matrix_of(r: ResolvedStructure, sigma: np.ndarray, kappa: np.ndarray,
                        keep_supports: bool = False) -> sp.csr_matrix:
    """:func:`stiffness_matrix` of resolved data with checked sigma and kappa (m,)."""
    return _assemble(r, _blocks(r, sigma, kappa - sigma), keep_supports)


def stiffness_matrix(structure: Structure, *, force_density: Any = None, stiffness: Any = None,
                     keep_supports: bool = False) -> sp.csr_matrix:
    r"""Stiffness matrix :math:`\mathbf K` of Sec. 2.5, sparse and symmetric.

    .. math:: \mathbf K = \sum_{k=1}^m \mathbf d_k\mathbf d_k^T\otimes\mathbf L_k,
              \qquad \mathbf L_k = \sigma_k\Bigl[\mathbf I - \frac{\mathbf m_k\mathbf m_k^T}
              {\|\mathbf m_k\|^2}\Bigr] + \kappa_k\frac{\mathbf m_k\mathbf m_k^T}{\|\mathbf m_k\|^2}

    :math:`\mathbf K = -\partial_{\mathbf n}\mathbf f` with the member force
    densities held as functions of length (linear members, :math:`V'' = \kappa`).

    Parameters
    ----------
    structure : Structure
    force_density : array_like, shape (m,), optional
        Force densities sigma (N/m, tension positive, bars first); default the
        structure's own.
    stiffness : array_like or float, optional
        Axial stiffness kappa (N/m) per member or one value for all; default
        the structure's own.
    keep_supports : bool
        If False (default) the rows and columns of coordinates fixed by the
        supports are removed and the remaining ones are ordered as
        ``structure.free_dofs``; if True the full ``d n x d n`` matrix is returned.

    Returns
    -------
    scipy.sparse.csr_matrix

    Raises
    ------
    StructureError
        When force densities or stiffnesses are missing, of the wrong shape or
        not finite.

    Examples
    --------
    >>> from tenseg.topologies import planar_cross
    >>> K = stiffness_matrix(planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0))
    >>> K.shape
    (8, 8)
    """
    r, sigma, kappa = stiffness_data(as_structure(structure), force_density, stiffness)
    return stiffness_matrix_of(r, sigma, kappa, keep_supports)


def stiffness_split(structure: Structure, *, force_density: Any = None, stiffness: Any = None,
                    keep_supports: bool = False) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    r"""The prestress and material parts of K (Sec. 2.5, after Example 2.5).

    .. math::

        \mathbf K = \mathbf K_\sigma + \mathbf K_\phi, \qquad
        \mathbf K_\sigma = \mathbf C^T\boldsymbol\Sigma\mathbf C\otimes\mathbf I, \qquad
        \mathbf K_\phi = (\mathbf C^T\otimes\mathbf I)\,\boldsymbol\Phi\,
                         (\mathbf C\otimes\mathbf I),

    with :math:`\boldsymbol\Phi = \mathrm{diag}_k\{(\kappa_k - \sigma_k)\,
    \mathbf m_k\mathbf m_k^T/\|\mathbf m_k\|^2\}`.  Parameters as for
    :func:`stiffness_matrix`.

    Returns
    -------
    K_sigma, K_phi : scipy.sparse.csr_matrix
        On the same coordinates (and with the same pattern) as
        :func:`stiffness_matrix`.
    """
    r, sigma, kappa = stiffness_data(as_structure(structure), force_density, stiffness)
    zero = np.zeros_like(sigma)
    K_sigma = _assemble(r, _blocks(r, sigma, zero), keep_supports)
    K_phi = _assemble(r, _blocks(r, zero, kappa - sigma), keep_supports)
    return K_sigma, K_phi
