r"""Equilibrium of class-1 structures in bar coordinates (Secs. 2.4.3 and 2.8.2).

In a class-1 structure every node belongs to exactly one bar, so
:math:`n = 2 m_b`.  Ordering the nodes as (start nodes of the bars, end
nodes of the bars) makes

.. math:: \mathbf C_B = \begin{bmatrix}-\mathbf I & \mathbf I\end{bmatrix}, \qquad
          \mathbf C_S = \begin{bmatrix}\mathbf C_{S1} & \mathbf C_{S2}\end{bmatrix},

and, with
:math:`\mathbf T = \begin{bmatrix}\mathbf I & \mathbf I\\ \mathbf 0 & \mathbf I\end{bmatrix}`,
the equilibrium :math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C = \mathbf W`
splits into the two blocks (the start and end nodes)

.. math:: \mathbf B\boldsymbol\Lambda + \mathbf S\boldsymbol\Gamma\mathbf C_{S1} = \mathbf W_1,
          \qquad
          \mathbf S\boldsymbol\Gamma\mathbf C_{S2} - \mathbf B\boldsymbol\Lambda = \mathbf W_2,

so that without loads :math:`\mathbf B\boldsymbol\Lambda = -\mathbf S\boldsymbol\Gamma\mathbf C_{S1}
= \mathbf S\boldsymbol\Gamma\mathbf C_{S2}`.  This is the corrected relation of
ERRATA 6: Sec. 2.4.3 and Example 2.5 print
:math:`\mathbf B\boldsymbol\Lambda = \mathbf S\boldsymbol\Gamma\mathbf C_{S1}
= -\mathbf S\boldsymbol\Gamma\mathbf C_{S2}`,
which would put the bars in tension; Sec. 2.8.2 derives the signs used here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..errors import StructureError
from ..members import member_force_densities
from ..results import Result
from ..structure import Structure, as_structure
from .equilibrium import loads_of

__all__ = ["Class1Partition", "Class1Residuals", "class1_partition", "class1_residuals"]


@dataclass(frozen=True, eq=False)
class Class1Partition(Result):
    """Node order of the class-1 form and the string connectivity blocks.

    Attributes
    ----------
    permutation : numpy.ndarray of int, shape (n,)
        ``permutation[:m_b]`` are the start nodes of the bars and
        ``permutation[m_b:]`` their end nodes, so ``C[:, permutation]`` has
        ``C_B = [-I I]``.
    C_s1, C_s2 : scipy.sparse.csr_matrix, shape (m_s, m_b)
        ``C_S[:, permutation] = [C_s1 C_s2]``.

    ``to_dict()`` gives the sparse blocks as ``{"shape", "row", "col", "data"}``;
    ``.plot(ax=None)`` shows their pattern (:func:`tenseg.plot.plot_class1_partition`).
    """

    permutation: np.ndarray
    C_s1: sp.csr_matrix
    C_s2: sp.csr_matrix


@dataclass(frozen=True, eq=False)
class Class1Residuals(Result):
    r"""Residuals of the two class-1 equilibrium blocks, each (d, m_b).

    ``start`` is
    :math:`\mathbf B\boldsymbol\Lambda + \mathbf S\boldsymbol\Gamma\mathbf C_{S1} - \mathbf W_1`
    and ``end`` is
    :math:`\mathbf B\boldsymbol\Lambda - \mathbf S\boldsymbol\Gamma\mathbf C_{S2} + \mathbf W_2`;
    both vanish at equilibrium (ERRATA 6).

    ``.plot(ax=None)`` draws the residual norm of every bar at both ends
    (:func:`tenseg.plot.plot_class1_residuals`).
    """

    start: np.ndarray
    end: np.ndarray
    partition: Class1Partition

    @property
    def max_abs(self) -> float:
        """Largest absolute entry of both residuals."""
        return float(max(np.abs(self.start).max(initial=0.0), np.abs(self.end).max(initial=0.0)))

    def _export(self) -> dict[str, Any]:
        return {"start": self.start, "end": self.end, "max_abs": self.max_abs,
                "partition": self.partition}


def class1_partition(structure: Structure) -> Class1Partition:
    r"""The node permutation giving :math:`\mathbf C_B = [-\mathbf I\ \ \mathbf I]` and the blocks
    :math:`\mathbf C_{S1}, \mathbf C_{S2}` (Sec. 2.4.3).

    Raises
    ------
    StructureError
        If the structure is not class 1: the message names a node that is in
        no bar or in more than one.
    """
    return _partition(as_structure(structure))


def _partition(structure: Structure) -> Class1Partition:
    if structure.n_bars == 0:
        raise StructureError("a class-1 structure needs bars; this structure has none")
    count = structure.bars_per_node
    bad = np.flatnonzero(count != 1)
    if bad.size:
        i = int(bad[0])
        raise StructureError(
            f"not a class-1 structure: node {i}{structure._node_label(i)} belongs to "
            f"{int(count[i])} bars (every node must be in exactly one bar)"
        )
    perm = np.concatenate([structure.bars[:, 0], structure.bars[:, 1]])
    Cs = structure.C_s[:, perm].tocsr()
    mb = structure.n_bars
    perm.flags.writeable = False
    return Class1Partition(permutation=perm, C_s1=Cs[:, :mb].tocsr(), C_s2=Cs[:, mb:].tocsr())


def class1_residuals(structure: Structure, force_density: Any = None, *,
                     loads: Any = None) -> Class1Residuals:
    r"""Residuals of the class-1 equilibrium conditions (Sec. 2.8.2, ERRATA 6).

    .. math:: \mathbf B\boldsymbol\Lambda + \mathbf S\boldsymbol\Gamma\mathbf C_{S1} - \mathbf W_1,
              \qquad
              \mathbf B\boldsymbol\Lambda - \mathbf S\boldsymbol\Gamma\mathbf C_{S2} + \mathbf W_2,

    :math:`\mathbf W_1, \mathbf W_2` being the loads on the start and end
    nodes of the bars.  They equal the start-node columns of
    :math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C - \mathbf W` and minus its end-node
    columns: the class-1 form is general equilibrium in another node order.
    Supports are ignored (the full residual is returned).

    Parameters
    ----------
    structure : Structure
        A class-1 structure.
    force_density : array_like, shape (m,), optional
        Default the structure's own.
    loads : array_like, shape (d, n), optional
        Default ``structure.loads``, else zero.
    """
    s = as_structure(structure)
    part = _partition(s)
    r = s.resolved()
    sigma = member_force_densities(s, force_density)
    W = loads_of(r, loads)
    mb = r.n_bars
    lam = -sigma[:mb]
    gam = sigma[mb:]
    BL = r.M[:, :mb] * lam  # B = N C_B^T
    SG = r.M[:, mb:] * gam  # S = N C_S^T
    # (S Gamma C_S1) = (C_S1^T (S Gamma)^T)^T keeps the product sparse-times-dense
    SGC1 = (part.C_s1.T @ SG.T).T
    SGC2 = (part.C_s2.T @ SG.T).T
    W1 = W[:, part.permutation[:mb]]
    W2 = W[:, part.permutation[mb:]]
    return Class1Residuals(start=BL + SGC1 - W1, end=BL - SGC2 + W2, partition=part)
