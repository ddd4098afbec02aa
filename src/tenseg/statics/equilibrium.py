r"""The equilibrium matrix and equilibrium residuals (Secs. 2.4 and 2.6).

Static equilibrium of a structure with force densities
:math:`\boldsymbol\sigma` (tension positive, bars first) and external nodal
loads :math:`\mathbf W \in \mathbb R^{d\times n}` is (Sec. 2.6.1)

.. math:: \mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C
          = \begin{bmatrix}-\mathbf B\boldsymbol\Lambda & \mathbf S\boldsymbol\Gamma
            \end{bmatrix}\mathbf C
          = \mathbf W,
          \qquad \boldsymbol\Sigma = \operatorname{diag}(\boldsymbol\sigma),

the internal force being :math:`\mathbf F = -\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C`
(ERRATA 3).  Because :math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C
= \sum_k \sigma_k\,\mathbf m_k\mathbf c_k^T` is linear in the force
densities, vectorising it node-major (coordinate c of node i at index
``d*i + c``, the order of :attr:`Structure.free_dofs`) gives

.. math:: \mathbf A\,\boldsymbol\sigma = \mathbf w, \qquad
          \mathbf A_{:,k} = \operatorname{vec}(\mathbf m_k\mathbf c_k^T),

i.e. column k holds :math:`+\mathbf m_k` at the end node j and
:math:`-\mathbf m_k` at the start node i of member k::

      node i  o------------------->o  node j
       -m_k       m_k = n_j - n_i      +m_k      (column k of A)

Rows of fixed coordinates (supports) are removed from :math:`\mathbf A`:
there the support supplies whatever force is needed, the *reaction*

.. math:: \boldsymbol\rho = \mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C - \mathbf W
          \quad\text{(at fixed coordinates)},

so that internal force, load and reaction add up to zero,
:math:`\mathbf F + \mathbf W + \boldsymbol\rho = \mathbf 0`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp

from ..errors import StaticsError
from ..kernels import equilibrium_columns, scatter_member_vectors
from ..members import member_force_densities
from ..resolved import ResolvedStructure
from ..structure import Structure, as_structure
from ..validation import check_loads

__all__ = [
    "balance",
    "equilibrium_matrix",
    "equilibrium_residual",
    "free_dof_residual",
    "loads_of",
    "reactions_of",
    "resolve_loads",
    "shared_equilibrium_matrix",
    "support_reactions",
]

_AXES = "xyz"


def resolve_loads(structure: Structure, loads: Any = None) -> np.ndarray:
    """The external loads to use: the argument, else ``structure.loads``, else zero.

    Parameters
    ----------
    structure : Structure
    loads : array_like, shape (d, n), optional
        Nodal loads W in newtons, one column per node.

    Returns
    -------
    numpy.ndarray, shape (d, n)
        A fresh array.

    Raises
    ------
    StructureError
        If the shape is wrong or an entry is not finite (naming the node).
    """
    return loads_of(as_structure(structure).resolved(), loads)


def loads_of(r: ResolvedStructure, loads: Any = None) -> np.ndarray:
    """:func:`resolve_loads` on the resolved data: ``loads`` checked, else ``r.loads``, else 0."""
    d, n = r.dim, r.n_nodes
    if loads is None:
        return np.zeros((d, n)) if r.loads is None else np.array(r.loads)
    return check_loads(loads, d, n, r.node_label)


def equilibrium_matrix(structure: Structure, *, normalized: bool = False) -> sp.csr_matrix:
    r"""Equilibrium matrix :math:`\mathbf A` with :math:`\mathbf A\boldsymbol\sigma = \mathbf w`.

    .. math:: \mathbf A_{:,k} = \operatorname{vec}(\mathbf m_k\mathbf c_k^T)
              \quad\text{restricted to the free coordinates},

    the vectorised form of :math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C = \mathbf W`
    (Sec. 2.6.1).  Rows are the free coordinates of ``vec(N)`` in the order of
    :attr:`Structure.free_dofs` (node-major); a fixed coordinate has no row,
    its balance being a support reaction (:func:`support_reactions`).

    Parameters
    ----------
    structure : Structure
    normalized : bool
        Return :math:`\bar{\mathbf A} = \mathbf A\mathbf D^{-1}` with
        :math:`\mathbf D = \operatorname{diag}(\|\mathbf m_k\|)`, whose columns
        hold the unit member directions.  It acts on member forces
        :math:`\sigma_k\|\mathbf m_k\|` instead of force densities and does not
        change under a uniform scaling of the structure, so rank decisions are
        made on it (:func:`tenseg.statics.selfstress.self_stress`).

    Returns
    -------
    scipy.sparse.csr_matrix, shape (number of free coordinates, m)
        Each column has at most 2 d nonzeros.

    Examples
    --------
    >>> from tenseg.topologies import planar_cross
    >>> s = planar_cross()
    >>> A = equilibrium_matrix(s)
    >>> A.shape
    (8, 6)
    >>> bool(abs(A @ s.force_density).max() < 1e-15)
    True
    """
    A = shared_equilibrium_matrix(as_structure(structure).resolved(), normalized=normalized)
    # the cached matrix is shared by every analysis of this geometry: callers get a copy
    return A.copy()


def shared_equilibrium_matrix(structure: Structure | ResolvedStructure, *,
                              normalized: bool = False) -> sp.csr_matrix:
    """The equilibrium matrix built once per geometry and shared by the analyses.

    The same object for every copy of the structure that keeps its nodes,
    members and supports (:meth:`tenseg.resolved.ResolvedStructure.derived`):
    read it, do not modify it (:func:`equilibrium_matrix` returns a copy).
    """
    r = ResolvedStructure.of(structure)

    def build() -> sp.csr_matrix:
        vecs = r.directions if normalized else r.M
        full = equilibrium_columns(vecs, r.members, r.n_nodes)
        return r.topology.restrict_rows(full)

    key = "equilibrium_matrix_normalized" if normalized else "equilibrium_matrix"
    return r.derived(key, build)


def balance(r: ResolvedStructure, sigma: np.ndarray, W: np.ndarray) -> np.ndarray:
    r""":math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C - \mathbf W` at every coordinate.

    ``sigma`` (m,) and ``W`` (d, n) are checked arrays (:func:`loads_of`).
    """
    return scatter_member_vectors(r.M * sigma, r.members, r.n_nodes) - W


def _edge(structure: Structure, force_density: Any, loads: Any
          ) -> tuple[ResolvedStructure, np.ndarray, np.ndarray]:
    """The checks of the public functions: the resolved data, sigma and W."""
    s = as_structure(structure)
    r = s.resolved()
    return r, member_force_densities(s, force_density), loads_of(r, loads)


def equilibrium_residual(
    structure: Structure, force_density: Any = None, *, loads: Any = None
) -> np.ndarray:
    r"""Equilibrium residual :math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C - \mathbf W`
    at the free coordinates (Sec. 2.6.1).

    At a fixed coordinate the support supplies the reaction
    :math:`\boldsymbol\rho` (:func:`support_reactions`), which balances any
    remainder there, so the residual is zero at fixed coordinates: only
    :math:`\mathbf F + \mathbf W` at free coordinates is out of balance.

    Parameters
    ----------
    structure : Structure
    force_density : array_like, shape (m,), optional
        Force densities sigma (bars first, tension positive); default the
        structure's own.
    loads : array_like, shape (d, n), optional
        External loads W; default ``structure.loads``, else zero.

    Returns
    -------
    numpy.ndarray, shape (d, n)
        Zero exactly at equilibrium; zero at every fixed coordinate.  Use
        :func:`free_dof_residual` for the free coordinates as one vector.

    Raises
    ------
    StructureError
        For missing or wrong-length force densities, or bad loads.
    """
    r, sigma, W = _edge(structure, force_density, loads)
    R = balance(r, sigma, W)
    return R - r.topology.fixed_part(R)


def free_dof_residual(
    structure: Structure, force_density: Any = None, *, loads: Any = None
) -> np.ndarray:
    r"""The residual at the free coordinates, :math:`\mathbf A\boldsymbol\sigma - \mathbf w`.

    Returns
    -------
    numpy.ndarray, shape (number of free coordinates,)
        Ordered like :attr:`Structure.free_dofs`; zero exactly at equilibrium.
    """
    r, sigma, W = _edge(structure, force_density, loads)
    return r.topology.restrict(balance(r, sigma, W))


def support_reactions(
    structure: Structure, force_density: Any = None, *, loads: Any = None,
    rtol: float | None = 1e-8,
) -> np.ndarray:
    r"""Forces the supports apply to the nodes, :math:`\boldsymbol\rho` (Sec. 2.6.1).

    At a fixed coordinate the internal force :math:`\mathbf F =
    -\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C`, the external load
    :math:`\mathbf W` (which goes straight into the support) and the reaction
    add up to zero, :math:`\mathbf F + \mathbf W + \boldsymbol\rho = \mathbf 0`:

    .. math:: \boldsymbol\rho = -(\mathbf F + \mathbf W)
              = \mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C - \mathbf W
              \ \text{at fixed coordinates}, \qquad
              \boldsymbol\rho = \mathbf 0 \ \text{elsewhere}.

    These are the reactions of the state with force densities sigma, so sigma
    must carry the loads at the free coordinates: a prestress (self-stress)
    with loads added on top is not such a state.  Its reactions follow from the
    displacements the loads cause,
    :func:`tenseg.statics.static_displacements` (``.reactions``).

    Parameters
    ----------
    structure : Structure
    force_density : array_like, shape (m,), optional
        Force densities (N/m, tension positive, bars first); default the structure's.
    loads : array_like, shape (d, n), optional
        External loads W (N); default ``structure.loads``, else zero.
    rtol : float or None
        Largest free-coordinate residual accepted, relative to the largest
        member force or load; ``None`` skips the check.

    Returns
    -------
    numpy.ndarray, shape (d, n)

    Raises
    ------
    StaticsError
        When sigma does not balance the loads at the free coordinates (naming
        the node and coordinate worst balanced).

    Examples
    --------
    A bar on two pinned ends, pulled apart by 1 N at one of them (on the
    support): the pin takes the load, the other support nothing.

    >>> import numpy as np
    >>> from tenseg import Structure
    >>> s = Structure(np.array([[0.0, 1.0], [0.0, 0.0]]), bars=[[0, 1]],
    ...               supports={0: "xy", 1: "xy"})
    >>> W = np.array([[0.0, 1.0], [0.0, 0.0]])
    >>> support_reactions(s, [0.0], loads=W)[0].tolist()
    [0.0, -1.0]
    """
    r, sigma, W = _edge(structure, force_density, loads)
    return reactions_of(r, sigma, W, rtol)


def reactions_of(r: ResolvedStructure, sigma: np.ndarray, W: np.ndarray,
                 rtol: float | None = 1e-8) -> np.ndarray:
    """:func:`support_reactions` of checked force densities (m,) and loads (d, n)."""
    R = balance(r, sigma, W)
    rho = r.topology.fixed_part(R)
    if rtol is not None:
        free = R - rho
        scale = max(float(np.abs(sigma * r.lengths).max(initial=0.0)),
                    float(np.abs(W).max(initial=0.0)))
        worst = float(np.abs(free).max(initial=0.0))
        if worst > rtol * scale:
            c, i = np.unravel_index(int(np.argmax(np.abs(free))), free.shape)
            raise StaticsError(
                f"the force densities do not carry the loads: "
                f"{r.node_label(int(i))} is out of balance by "
                f"{worst:.3g} N along {_AXES[int(c)]} (more than rtol = {rtol:g} of the largest "
                "force); the reactions of a prestressed structure under loads come from its "
                "displacements: tenseg.static_displacements(structure).reactions")
    return rho
