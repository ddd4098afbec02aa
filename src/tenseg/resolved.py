r"""The resolved data of a structure: the arrays the analyses compute with, checked once.

A :class:`~tenseg.structure.Structure` checks what it is given when it is built.
What the analyses need from it is then a handful of arrays: the incidence
(connectivity) matrix, the member vectors and lengths, the split of the node
coordinates into free and fixed ones, and the member data completed by the
elastic law.  :class:`ResolvedStructure` holds them, built once per structure
by :meth:`Structure.resolved() <tenseg.structure.Structure.resolved>`, so that
a public analysis function checks its argument once, at its edge, and hands
these arrays to its stages, as compas_fd's numerical data object does.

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
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .elastic import MemberProperties
from .errors import StructureError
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
    dim, n_nodes : int
        Spatial dimension d (2 or 3) and number of nodes n.
    n_bars, n_strings, n_members : int
        :math:`m_b`, :math:`m_s` and :math:`m = m_b + m_s`.
    nodes : numpy.ndarray, shape (d, n)
        Node matrix :math:`\mathbf N` (2.2), one node per column, m.
    members : numpy.ndarray of int, shape (m, 2)
        Member k as the node pair (i, j), bars first; :math:`\mathbf m_k = \mathbf n_j
        - \mathbf n_i`.
    is_bar : numpy.ndarray of bool, shape (m,)
        True for the first ``n_bars`` members.
    C : scipy.sparse.csr_matrix, shape (m, n)
        Connectivity :math:`\mathbf C = [\mathbf C_B; \mathbf C_S]` (Sec. 2.1): row k
        holds -1 at the start node and +1 at the end node of member k.  Built once
        per topology and shared with every copy of the structure.
    M : numpy.ndarray, shape (d, m)
        Member vectors :math:`\mathbf M = \mathbf N\mathbf C^T` (2.3), m.
    lengths : numpy.ndarray, shape (m,)
        Member lengths :math:`\|\mathbf m_k\|`, m (all positive: checked).
    directions : numpy.ndarray, shape (d, m)
        Unit member vectors :math:`\mathbf m_k/\|\mathbf m_k\|`.
    topology : Topology
        Members, supports and names (:class:`~tenseg.topology.Topology`): the maps
        of the free coordinates (``restrict``: nodal vectors (d, n) to the free
        coordinates, :math:`\mathbf T^T\mathbf v`; ``expand``: back, 0 where fixed;
        ``fixed_part``: the component along the fixed directions; ``free_basis``:
        :math:`\mathbf T`, sparse (d n, n_f)) and the stiffness patterns live there.
    supports : numpy.ndarray of bool, shape (d, n)
        The coordinates fixed along an axis.
    has_rollers : bool
        Whether some node is held along an oblique direction (a roller): then
        some free coordinates are oblique and :attr:`free_dofs` is not defined.
    n_free : int
        Number of free coordinates :math:`n_f`.
    loads : numpy.ndarray or None, shape (d, n)
        External nodal loads :math:`\mathbf W` (Sec. 2.6), N; ``None`` when the
        structure has none.
    force_density, stiffness, rest_length, mass : numpy.ndarray, shape (m,)
        :math:`\sigma` (N/m, tension positive), :math:`\kappa` (N/m), :math:`l^0` (m)
        and the member masses (kg: given, or :math:`\rho A \ell`) by the elastic law,
        ``nan`` where unknown: the arrays of :attr:`properties`, given values as
        given.
    properties : MemberProperties
        The whole outcome of the elastic law: also the areas, Young's moduli,
        densities and yield strengths of the members, and how each quantity was
        obtained (``sources``).
    member_label, node_label : callable
        ``member_label(k)`` names member k in messages (``"bar 2"``, ``"string 5
        ('s5')"``), ``node_label(i)`` node i (``"node 3 ('top')"``).
    cache : dict
        The structure's cache of geometry-derived quantities (use :meth:`derived`).

    Examples
    --------
    >>> from tenseg.topologies import planar_cross
    >>> r = planar_cross().resolved()
    >>> r.C.shape, r.n_free, r.force_density.tolist()
    ((6, 4), 8, [-1.0, -1.0, 1.0, 1.0, 1.0, 1.0])
    """

    dim: int
    n_nodes: int
    n_bars: int
    n_strings: int
    n_members: int
    nodes: np.ndarray
    members: np.ndarray
    is_bar: np.ndarray
    C: sp.csr_matrix = field(repr=False)
    M: np.ndarray
    lengths: np.ndarray
    directions: np.ndarray
    topology: Topology = field(repr=False)
    supports: np.ndarray = field(repr=False)
    has_rollers: bool
    n_free: int
    loads: np.ndarray | None
    force_density: np.ndarray = field(repr=False)
    stiffness: np.ndarray = field(repr=False)
    rest_length: np.ndarray = field(repr=False)
    mass: np.ndarray = field(repr=False)
    properties: MemberProperties = field(repr=False)
    member_label: Callable[[int], str] = field(repr=False)
    node_label: Callable[[int], str] = field(repr=False)
    cache: dict[str, Any] = field(repr=False)

    @classmethod
    def of(cls, obj: Any) -> ResolvedStructure:
        """``obj`` if it is resolved data, else ``obj.resolved()`` (a Structure's).

        For the stages of an analysis that accept either; the public functions
        check their structure with :func:`tenseg.structure.as_structure` first.
        """
        if isinstance(obj, cls):
            return obj
        resolved = getattr(obj, "resolved", None)
        if resolved is None:
            raise StructureError(f"expected a tenseg Structure or its resolved data, got "
                                 f"{type(obj).__name__}")
        return cast(ResolvedStructure, resolved())

    @property
    def free_dofs(self) -> np.ndarray:
        r"""Indices into :math:`\operatorname{vec}(\mathbf N)` (node-major) of the free coordinates.

        Defined for axis supports only: with rollers some free coordinates are
        oblique (use ``topology.restrict``, ``topology.expand`` and
        ``topology.free_basis``), and this raises
        :class:`~tenseg.errors.StructureError`.
        """
        return self.topology.free_dofs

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
