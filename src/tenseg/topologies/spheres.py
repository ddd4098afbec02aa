r"""Tensegrity spheres: the truncated regular polyhedral tensegrities of 12 and 30 struts.

The *truncated regular polyhedral* tensegrities (Y. Zhang, S. D. Guest, M. Ohsaki,
"Symmetric prismatic tensegrity structures" / truncated regular polyhedra, Int. J.
Solids Struct. 46 (2009); the "tensegrity spheres" of Fuller and Pugh): take a
regular polyhedron P (the octahedron for 12 struts, the icosahedron for 30) with
unit circumradius, and at every vertex :math:`\mathbf v_a` put one node per edge
:math:`(a, b)`,

.. math:: \mathbf n_{ab} = \mathbf R(\mathbf v_a, \theta)\,
          [\mathbf v_a + \tau(\mathbf v_b - \mathbf v_a)],

the vertex of the truncated polyhedron turned by the twist :math:`\theta` about the
axis through :math:`\mathbf v_a`.  With the neighbours of a in counter-clockwise
order seen from outside (next(a, b) the one after b),

* *horizontal* strings join :math:`\mathbf n_{ab}` and :math:`\mathbf n_{a,\mathrm{next}(a,b)}`
  (the polygon around each vertex: 4 per vertex of the octahedron, 5 of the
  icosahedron);
* *vertical* strings join :math:`\mathbf n_{ab}` and :math:`\mathbf n_{ba}` (one per edge);
* bars join :math:`\mathbf n_{a,\mathrm{next}(a,b)}` and :math:`\mathbf n_{b,\mathrm{next}(b,a)}`
  (one per edge; every node is the end of exactly one bar: class 1).

So 12 struts (octahedron, 12 edges): 24 nodes on a truncated octahedron, 36
strings; 30 struts (icosahedron): 60 nodes on a truncated icosahedron, 90
strings, the struts' midpoints near the vertices of an icosidodecahedron.  The
rotation group of P moves any node to any other (it acts simply transitively on
the directed edges), so with one force density :math:`\gamma` on every string and
:math:`-\lambda` on every bar the equilibrium of all nodes is that of one:

.. math:: \gamma\,\textstyle\sum_{\mathrm{strings}}(\mathbf n_j - \mathbf n_i)
          - \lambda(\mathbf n_{\mathrm{bar\ end}} - \mathbf n_i) = \mathbf 0,

two conditions on (:math:`\tau, \theta`) (the two vectors parallel) that fix them,
and the ratio :math:`\lambda/\gamma`.  Solved numerically from
:math:`(\tau, \theta) = (0.35, 0.3)` (the root with :math:`\tau < 1/2`, bars of
positive length):

* 12 struts: :math:`\tau = 0.3323787`, :math:`\theta = 15.1177^\circ`,
  :math:`\lambda/\gamma = 0.4596876`;
* 30 struts: :math:`\tau = 0.3597356`, :math:`\theta = 18^\circ = \pi/10` and
  :math:`\lambda/\gamma = 1/\varphi^2 = 0.3819660` (:math:`\varphi` the golden ratio),
  to the digits of the solve.
"""

from __future__ import annotations

import numpy as np

from ..errors import StructureError
from ..structure import Structure
from ..validation import check_positive
from .registry import Param, register

__all__ = ["sphere_parameters", "tensegrity_sphere"]

_PHI = (1 + 5 ** 0.5) / 2


def _polyhedron(struts: int) -> tuple[np.ndarray, list[list[int]]]:
    """Unit vertices and the counter-clockwise neighbours of each (seen from outside)."""
    if struts == 12:
        V = np.vstack([np.eye(3), -np.eye(3)])
    else:
        V = np.array([(0, a, b) for a in (-1, 1) for b in (-_PHI, _PHI)]
                     + [(a, b, 0) for a in (-1, 1) for b in (-_PHI, _PHI)]
                     + [(b, 0, a) for a in (-1, 1) for b in (-_PHI, _PHI)], dtype=float)
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    dist = np.linalg.norm(V[:, None] - V[None], axis=2)
    edge = dist[dist > 1e-9].min()
    adj = np.isclose(dist, edge)
    nbs = []
    for a, va in enumerate(V):
        nb = np.flatnonzero(adj[a])
        u = V[nb[0]] - va
        u -= va * (u @ va)
        w = np.cross(va, u)
        ang = [np.arctan2((V[b] - va) @ w, (V[b] - va) @ u) for b in nb]
        nbs.append([int(b) for b in nb[np.argsort(ang)]])
    return V, nbs


def _topology(nbs: list[list[int]]) -> tuple[dict[tuple[int, int], int], np.ndarray,
                                             np.ndarray, np.ndarray]:
    """(node index of each directed edge, bars, horizontal strings, vertical strings)."""
    idx: dict[tuple[int, int], int] = {}
    for a, nb in enumerate(nbs):
        for b in nb:
            idx[(a, b)] = len(idx)

    def nxt(a: int, b: int) -> int:
        return nbs[a][(nbs[a].index(b) + 1) % len(nbs[a])]

    hor = [(idx[(a, b)], idx[(a, nxt(a, b))]) for a, nb in enumerate(nbs) for b in nb]
    ver, bars = [], []
    for a, nb in enumerate(nbs):
        for b in nb:
            if a < b:
                ver.append((idx[(a, b)], idx[(b, a)]))
                bars.append((idx[(a, nxt(a, b))], idx[(b, nxt(b, a))]))
    return idx, np.array(bars), np.array(hor), np.array(ver)


def _rotation(axis: np.ndarray, theta: float) -> np.ndarray:
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def _nodes(V: np.ndarray, idx: dict[tuple[int, int], int], tau: float, theta: float
           ) -> np.ndarray:
    N = np.zeros((3, len(idx)))
    for (a, b), k in idx.items():
        N[:, k] = _rotation(V[a], theta) @ (V[a] + tau * (V[b] - V[a]))
    return N


def _pulls(N: np.ndarray, bars: np.ndarray, strings: np.ndarray, k: int = 0
           ) -> tuple[np.ndarray, np.ndarray]:
    """At node k: the sum of its string vectors and its bar vector."""
    S = N[:, strings[strings[:, 0] == k, 1]].sum(axis=1) + \
        N[:, strings[strings[:, 1] == k, 0]].sum(axis=1) - 3 * N[:, k]
    row = bars[(bars == k).any(axis=1)][0]
    return S, N[:, row[1] if row[0] == k else row[0]] - N[:, k]


def sphere_parameters(struts: int = 30) -> tuple[float, float, float]:
    r"""(tau, theta, lambda/gamma) of the tensegrity sphere (module notes).

    Raises
    ------
    StructureError
        ``struts`` other than 12 or 30.
    """
    from scipy.optimize import fsolve  # only here: importing the generators loads no SciPy

    if struts not in (12, 30):
        raise StructureError(f"a tensegrity sphere has 12 or 30 struts; got {struts!r}")
    V, nbs = _polyhedron(struts)
    idx, bars, hor, ver = _topology(nbs)
    strings = np.vstack([hor, ver])

    def parallel(x: np.ndarray) -> list[float]:
        S, b = _pulls(_nodes(V, idx, x[0], x[1]), bars, strings)
        c = np.cross(S, b)
        return [float(c[0]), float(c[1])]

    x = fsolve(parallel, [0.35, 0.3], xtol=1e-13)
    S, b = _pulls(_nodes(V, idx, x[0], x[1]), bars, strings)
    return float(x[0]), float(x[1]), float((S @ b) / (b @ b))


@register("sphere",
          Param("struts", int, 30, "12 (truncated octahedron) or 30 (truncated icosahedron)"),
          Param("radius", float, 1.0, "radius of the polyhedron (m)"),
          summary="tensegrity sphere of 12 or 30 struts (truncated regular "
                              "polyhedral tensegrity, one force density per member type)")
def tensegrity_sphere(struts: int = 30, *, radius: float = 1.0, gamma: float = 1.0
                      ) -> Structure:
    r"""The 12- or 30-strut tensegrity sphere (module notes), in self-equilibrium.

    Parameters
    ----------
    struts : {12, 30}
    radius : float
        Circumradius of the polyhedron P (m); the nodes lie on a sphere slightly inside.
    gamma : float
        Force density of every string (N/m); bars carry :math:`-\lambda`.

    Returns
    -------
    Structure
        2 x struts nodes ``n0..``, the bars ``b0..``, the horizontal strings
        ``sh0..`` then the vertical ones ``sv0..``.
    """
    if struts not in (12, 30):
        raise StructureError(f"a tensegrity sphere has 12 or 30 struts; got {struts!r}")
    radius = check_positive("radius", radius, "radius of the sphere, m")
    gamma = check_positive("gamma", gamma, "string force density, N/m")
    tau, theta, ratio = sphere_parameters(struts)
    V, nbs = _polyhedron(struts)
    idx, bars, hor, ver = _topology(nbs)
    N = radius * _nodes(V, idx, tau, theta)
    sigma = np.concatenate([np.full(len(bars), -ratio * gamma), np.full(len(hor) + len(ver),
                                                                          gamma)])
    return Structure(N, bars=bars, strings=np.vstack([hor, ver]), force_density=sigma,
                     node_names=tuple(f"n{k}" for k in range(N.shape[1])),
                     bar_names=tuple(f"b{k}" for k in range(len(bars))),
                     string_names=tuple([f"sh{k}" for k in range(len(hor))]
                                        + [f"sv{k}" for k in range(len(ver))]))
