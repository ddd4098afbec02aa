r"""Michell topology of order q, Sec. 4.1-4.3 (book lines 2597-2760) and 4.7.

Nodes (4.8), in complex (phasor) notation, for :math:`i, k \ge 0`, :math:`i + k \le q`:

.. math:: \mathbf n_{ik} = r_{i+k}\, e^{j(i-k)\phi},\qquad r_{\ell+1} = a\, r_\ell,\qquad
          p_\ell = c\, r_\ell,

with (4.2) :math:`a = \sin\beta/\sin(\beta+\phi)`, :math:`c = \sin\phi/\sin(\beta+\phi)`.
Members: the spirals :math:`\mathbf m_{ik} = \mathbf n_{ik} - \mathbf n_{i,k+1}` (4.7)
and their conjugates :math:`\bar{\mathbf m}_{ik} = \mathbf n_{ki} - \mathbf n_{k+1,i}`
(4.9), for :math:`i + k \le q - 1`; all have length :math:`p_{i+k}` (4.10).
Node :math:`\mathbf n_{00}` (radius :math:`r_0`, on the x axis) is the tip;
the q + 1 *foundation* nodes :math:`i + k = q` (radius :math:`r_q`, phases
:math:`-q\phi .. q\phi`, a support span of :math:`2q\phi`, ERRATA 19) are
fixed supports.  The truss has :math:`q(q+1)` members and :math:`q(q+1)/2`
free nodes: it is statically determinate.

Forces (Sec. 4.2): :math:`f_{ik}` is the force in :math:`\mathbf m_{ik}` and
:math:`t_{ik}` the force in :math:`\bar{\mathbf m}_{ik}`, positive in
*compression* (Example 4.1: negative values are tension).  With a single load
:math:`\mathbf w = w e^{j\theta}` at :math:`\mathbf n_{00}` they follow from
(4.14)-(4.17), band by band outwards from the tip:

.. math:: \begin{pmatrix} t_{ki}\\ f_{ik}\end{pmatrix} p_{i+k}
          = \boldsymbol\Omega \begin{pmatrix} t_{k,i-1}\\ f_{i,k-1}\end{pmatrix} p_{i+k-1}
          + \boldsymbol\Phi_{ik} w_{ik},\qquad
          \boldsymbol\Phi_{ik} = \frac{p_{i+k}}{\sin 2\beta}
          \begin{bmatrix}\sin(\theta_{ik}-\beta)\\ -\sin(\theta_{ik}+\beta)\end{bmatrix},

.. math:: \boldsymbol\Omega = \frac12\begin{bmatrix} g & -h\\ -h & g\end{bmatrix},\qquad
          g = 1 + \frac{\tan\beta}{\tan(\beta+\phi)},\qquad
          h = \frac{\sin\phi}{\cos\beta\,\sin(\beta+\phi)},

where a force missing at the boundary of the index triangle is zero.
Theorem 4.2: for :math:`\beta < |\theta| < \pi - \beta` every
:math:`t_{ik} f_{ik} < 0`; for :math:`\beta < \theta < \pi-\beta` all
:math:`t_{ik} > 0` (conjugates are bars, spirals strings).

Indexing: :func:`michell_node_index` maps (i, k) to the node index, and the
members are named ``"m_i_k"`` (spiral) and ``"mbar_i_k"`` (conjugate), nodes
``"n_i_k"``, so :meth:`Structure.bar_names` / ``string_names`` locate a member
whichever of bars or strings it became.

The closed forms (geometry, force recursion, Theorem 4.2, volume) live in
:mod:`tenseg.design.michell`; this module builds the structure from them and
re-exports :func:`michell_parameters`, :func:`michell_angles`,
:func:`michell_node_index` and :func:`michell_forces` under their old names.
Loads may sit at any nodes (``loads=``, Theorem 4.1): the members in
compression become the bars.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import StructureError
from ..formulas.michell import (
    _check_angles,
    michell_angles,
    michell_forces,
    michell_geometry,
    michell_load_forces,
    michell_node_index,
    michell_parameters,
)
from ..structure import Structure
from ..validation import check_int, check_positive, check_real
from .registry import Param, register

__all__ = ["michell_angles", "michell_forces", "michell_node_index", "michell_parameters",
           "michell_topology"]


def _size(q: float, **_: object) -> tuple[float, float]:
    """(nodes, members) of :func:`michell_topology`: (q + 1)(q + 2)/2 nodes, q (q + 1) members."""
    q = float(q)
    return (q + 1) * (q + 2) / 2, q * (q + 1)


@register("michell",
          Param("q", int, 4, "order of the Michell topology"),
          Param("phi-deg", float, 180.0 / 16, "spiral angle phi (deg)"),
          Param("beta-deg", float, 30.0, "spiral angle beta (deg)"),
          Param("r0", float, 1.0, "radius of the tip node n_00 (m)"),
          Param("theta-deg", float, 90.0, "load direction from the radial line at n_00 (deg)"),
          Param("w", float, 1.0, "load magnitude at n_00 (N)"),
          size=_size, bytes_per_member=400,
          summary="Michell topology of order q with a single load at n_00, Fig. 4.3, 4.6")
def michell_topology(q: int = 4, phi: float | None = None, beta: float | None = None,
                     r0: float = 1.0, *, a: float | None = None, c: float | None = None,
                     theta: float = math.pi / 2, w: float = 1.0,
                     loads: Any = None) -> Structure:
    r"""Michell topology of order q under a single load at n_00 or loads at any nodes (Fig. 4.3).

    Book: Definition 4.1-4.2 (lines 2609, 2674), equilibrium (4.13)-(4.17)
    (line 2700), Theorem 4.1 (line 2786), Theorem 4.2 (line 2798).  Give
    either (phi, beta) or (a, c); the default is Fig. 4.3: q = 4,
    :math:`\phi = \pi/16`, :math:`\beta = \pi/6`.  Geometry from
    :func:`tenseg.design.michell.michell_geometry`, forces from
    :func:`tenseg.design.michell.michell_load_forces`.

    Parameters
    ----------
    q : int
        Order, q >= 1.
    phi, beta : float, optional
        Angles (rad) with (4.24): :math:`\phi>0`, :math:`\beta>0`,
        :math:`\phi+2\beta<\pi`; also :math:`q\phi < \pi` so that the
        nodes of a band do not overlap.
    r0 : float
        Radius of the tip node (m).
    a, c : float, optional
        Instead of (phi, beta), the ratios of (4.1), converted by :func:`michell_angles`.
    theta : float
        Load direction measured from the radial line at n_00 (rad).
    w : float
        Load magnitude (N).
    loads : mapping or array, optional
        Instead of (theta, w): loads at any nodes, as
        :func:`~tenseg.design.michell.michell_load_forces` takes them
        (``{(i, k): wx + 1j * wy}``, a complex array ``[i, k]`` or a real
        (2, n_nodes) array).

    Returns
    -------
    Structure
        Planar; nodes ordered as :func:`michell_node_index`; supports at the
        foundation nodes (x and y fixed); ``loads`` holds the loads
        (:math:`w(\cos\theta, \sin\theta)` at n_00 by default); members in
        compression (force > 0 in the book's sign) are bars, the others
        strings, with force densities :math:`-f_{ik}/p_{i+k}` and
        :math:`-t_{ik}/p_{i+k}`.
    """
    q = check_int("q", q, 1, "order of the Michell topology")
    if (a is None) != (c is None):
        raise StructureError("give both a and c, or neither (then phi and beta)")
    if a is not None and c is not None:  # both or neither (checked above)
        if phi is not None or beta is not None:
            raise StructureError("give either (phi, beta) or (a, c), not both")
        phi, beta = michell_angles(a, c)
    phi = math.pi / 16 if phi is None else phi
    beta = math.pi / 6 if beta is None else beta
    phi, beta = _check_angles(phi, beta, q)
    r0 = check_positive("r0", r0)
    if loads is None:
        theta = check_real("theta", theta, hint="the load direction from the radial line, rad")
        w = check_positive("w", w)
        loads = {(0, 0): w * complex(math.cos(theta), math.sin(theta))}
    elif theta != math.pi / 2 or w != 1.0:
        raise StructureError("give loads, or the single load (theta, w) at n_00, not both")
    geo = michell_geometry(q, phi, beta, r0)
    fr = michell_load_forces(q, phi, beta, loads, r0=r0)
    order = fr.order
    nb = int(fr.is_bar.sum())
    pairs = geo.members[order]
    sigma = fr.member_force / geo.member_lengths[order]
    supports = np.zeros((2, geo.nodes.shape[1]), dtype=bool)
    supports[:, geo.foundation] = True
    return Structure(
        geo.nodes, bars=pairs[:nb], strings=pairs[nb:], supports=supports, loads=fr.loads,
        force_density=sigma, node_names=geo.node_names,
        bar_names=fr.bar_names, string_names=fr.string_names)
