r"""The resolved data of a structure: the arrays the analyses compute with, checked once.

A :class:`~tenseg.structure.Structure` checks what it is given when it is built.
What the analyses need from it is then a handful of arrays: the incidence
(connectivity) matrix, the member vectors and lengths, the split of the node
coordinates into free and fixed ones, and the member data completed by the
elastic law.  :class:`ResolvedStructure` holds them, built once per structure
by :meth:`Structure.resolved() <tenseg.structure.Structure.resolved>` (or
:func:`tenseg.structure.resolve`), so that a public analysis function checks
its argument once, at its edge, and hands these arrays to its stages, as
compas_fd's numerical data object does.

The quantities, in the book's notation (Chapter 2), with members ordered bars
first, then strings:

* the connectivity matrix :math:`\mathbf C = [\mathbf C_B;\ \mathbf C_S]
  \in \mathbb R^{m\times n}`, row k holding -1 at the start node i and +1 at
  the end node j of member k (Sec. 2.1, the sign of tenseg: member k runs *from*
  node i *to* node j), so that :math:`\mathbf C\mathbf 1_n = \mathbf 0`;
* the member vectors :math:`\mathbf M = \mathbf N\mathbf C^T` (2.3), their lengths
  :math:`\ell_k = \|\mathbf m_k\|` and unit directions;
* the free coordinates of :math:`\operatorname{vec}(\mathbf N)` (node-major,
  coordinate c of node i at index ``d*i + c``): those no support fixes, or the
  oblique basis :math:`\mathbf T` of the rollers (:mod:`tenseg.supports`);
* the force densities :math:`\sigma_k` (tension positive: the bars' are
  :math:`-\lambda_k`, the strings' :math:`\gamma_k`, Sec. 2.4), the stiffnesses
  :math:`\kappa_k`, the rest lengths :math:`l^0_k` and the masses, as the elastic
  law completes them (:mod:`tenseg.elastic`):
  :math:`\sigma_k = \kappa_k(1 - l^0_k/\ell_k)` (2.6),
  :math:`l^0_k = \ell_k(1 - \sigma_k/\kappa_k)` (2.7), :math:`\kappa = E A/l^0`,
  mass :math:`\rho A \ell`; ``nan`` where a value cannot be known.

The object is immutable and shares its arrays with the structure (they are
read-only or must be treated so).  It also carries the structure's cache of
geometry-derived quantities (:meth:`ResolvedStructure.derived`: the equilibrium
matrix, the rigid-body motions, the rank factorisation), shared by every copy
of the structure with the same nodes, members and supports; the resolved data
themselves belong to one structure object, so a copy with other force
densities, stiffnesses or loads resolves its own.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .elastic import MemberProperties
from .topology import Topology

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["ResolvedStructure"]


@dataclass(frozen=True, eq=False)
class ResolvedStructure:
    r"""The arrays of one structure that the analyses compute with (see the module notes).

    Get it with :meth:`Structure.resolved() <tenseg.structure.Structure.resolved>`;
    it is built once per structure object and kept on it.

    Attributes
    ----------
    nodes : numpy.ndarray, shape (d, n)
        Node matrix :math:`\mathbf N` (2.2), one node per column, m.
    members : numpy.ndarray of int, shape (m, 2)
        Member k as the node pair (i, j), bars first; :math:`\mathbf m_k = \mathbf n_j
        - \mathbf n_i`.
    is_bar : numpy.ndarray of bool, shape (m,)
        True for the first ``n_bars`` members.
    M : numpy.ndarray, shape (d, m)
        Member vectors :math:`\mathbf M = \mathbf N\mathbf C^T` (2.3), m.
    lengths : numpy.ndarray, shape (m,)
        Member lengths :math:`\|\mathbf m_k\|`, m (all positive: checked).
    directions : numpy.ndarray, shape (d, m)
        Unit member vectors :math:`\mathbf m_k/\|\mathbf m_k\|`.
    topology : Topology
        Members, supports and names (:class:`~tenseg.topology.Topology`): the maps
        of the free coordinates and the stiffness patterns live there.
    free_dofs : numpy.ndarray of int or None, shape (n_free,)
        Indices into :math:`\operatorname{vec}(\mathbf N)` (node-major) of the free
        coordinates; ``None`` when rollers make some free coordinates oblique (then
        use :meth:`restrict`, :meth:`expand` and :attr:`free_basis`).
    n_free : int
        Number of free coordinates :math:`n_f`.
    loads : numpy.ndarray or None, shape (d, n)
        External nodal loads :math:`\mathbf W` (Sec. 2.6), N; ``None`` when the
        structure has none.
    force_density, stiffness, rest_length, mass : numpy.ndarray, shape (m,)
        :math:`\sigma` (N/m, tension positive), :math:`\kappa` (N/m), :math:`l^0` (m)
        and the member masses (kg) by the elastic law, ``nan`` where unknown: the
        arrays of :attr:`properties`.
    properties : MemberProperties
        The whole outcome of the elastic law: also the areas, Young's moduli,
        densities and yield strengths of the members, and how each quantity was
        obtained (``sources``).
    cache : dict
        The structure's cache of geometry-derived quantities (use :meth:`derived`).

    Examples
    --------
    >>> from tenseg.topologies import planar_cross
    >>> r = planar_cross().resolved()
    >>> r.C.shape, r.n_free, r.force_density.tolist()
    ((6, 4), 8, [-1.0, -1.0, 1.0, 1.0, 1.0, 1.0])
    """

    nodes: np.ndarray
    members: np.ndarray
    is_bar: np.ndarray
    M: np.ndarray
    lengths: np.ndarray
    directions: np.ndarray
    topology: Topology = field(repr=False)
    free_dofs: np.ndarray | None
    n_free: int
    loads: np.ndarray | None
    properties: MemberProperties = field(repr=False)
    cache: dict[str, Any] = field(repr=False)

    # ------------------------------------------------------------ sizes
    @property
    def dim(self) -> int:
        """Spatial dimension d (2 or 3)."""
        return int(self.nodes.shape[0])

    @property
    def n_nodes(self) -> int:
        """Number of nodes n."""
        return int(self.nodes.shape[1])

    @property
    def n_bars(self) -> int:
        """Number of bars m_b."""
        return self.topology.n_bars

    @property
    def n_strings(self) -> int:
        """Number of strings m_s."""
        return self.topology.n_strings

    @property
    def n_members(self) -> int:
        """Number of members m = m_b + m_s."""
        return self.topology.n_members

    # ----------------------------------------------------- incidence
    @property
    def C(self) -> sp.csr_matrix:
        r"""Connectivity :math:`\mathbf C = [\mathbf C_B; \mathbf C_S]`, sparse (m, n).

        Row k: -1 at the start node, +1 at the end node of member k (Sec. 2.1).
        Built once per topology and shared with every copy of the structure.
        """
        return self.topology.C

    # ----------------------------------------------------- member data
    @property
    def force_density(self) -> np.ndarray:
        """Force densities sigma by the elastic law, N/m, bars first; ``nan`` where unknown."""
        return self.properties.force_density

    @property
    def stiffness(self) -> np.ndarray:
        """Axial stiffnesses kappa by the elastic law, N/m; ``nan`` where unknown."""
        return self.properties.stiffness

    @property
    def rest_length(self) -> np.ndarray:
        """Rest lengths l0 by the elastic law, m; ``nan`` where unknown."""
        return self.properties.rest_length

    @property
    def mass(self) -> np.ndarray:
        """Member masses (given, or rho A l), kg; ``nan`` where unknown."""
        return self.properties.mass

    # ------------------------------------------------- free coordinates
    @property
    def supports(self) -> np.ndarray:
        """Boolean mask (d, n) of the coordinates fixed along an axis."""
        return self.topology.supports

    @property
    def has_rollers(self) -> bool:
        """True when some node is held along an oblique direction (a roller)."""
        return self.topology.has_rollers

    @property
    def free_basis(self) -> sp.csr_matrix:
        r"""The free basis :math:`\mathbf T`, sparse ``(d n, n_f)``, orthonormal columns."""
        return self.topology.free_basis

    def restrict(self, V: Any) -> np.ndarray:
        r"""Nodal vectors (d, n) to the free coordinates, :math:`\mathbf T^T\mathbf v`."""
        return self.topology.restrict(V)

    def expand(self, z: Any) -> np.ndarray:
        r"""Free coordinates to nodal vectors (d, n), :math:`\mathbf T\mathbf z`, 0 where fixed."""
        return self.topology.expand(z)

    def fixed_part(self, V: Any) -> np.ndarray:
        """The component of nodal vectors (d, n) along the fixed directions."""
        return self.topology.fixed_part(V)

    # ------------------------------------------------------------ labels
    def member_label(self, k: int) -> str:
        """``"bar 2"``, ``"string 5 ('s5')"``: member k (bars first) in messages."""
        return self.topology.member_label(k)

    def node_label(self, i: int) -> str:
        """``"node 3"`` or ``"node 3 ('top')"``."""
        return self.topology.node_label(i)

    # -------------------------------------------------------------- cache
    def derived(self, key: str, factory: Callable[[], Any]) -> Any:
        """A quantity computed once per geometry and shared by the structure's copies.

        ``factory()`` is called the first time ``key`` is asked for; the value is
        kept in :attr:`cache`, which every copy of the structure with the same
        nodes, members and supports shares (:func:`tenseg.structure.derived`).
        Values must depend on the geometry and topology only, and must not be
        modified by their users.
        """
        try:
            return self.cache[key]
        except KeyError:
            value = self.cache[key] = factory()
            return value
