r"""D-Bar self-similar compressive structures, Sec. 3.3 (book lines 1876-2075).

A planar *D-Bar unit* (Fig. 3.4, line 1473; the dual of the T-Bar unit)
replaces a bar P -> Q of length :math:`\ell_{i-1}` by a diamond: four bars of
length :math:`\ell_i = \ell_{i-1}/(2\cos\alpha_i)` from the ends to two side
nodes, and four strings meeting at a string-to-string joint at the centre:
two :math:`s_i = \ell_i\cos\alpha_i` along the axis and two
:math:`s_{vi} = \ell_i\sin\alpha_i` to the side nodes (3.31).  The
self-similar rule (Sec. 3.3.2, Figs. 3.17, 3.18) replaces every bar again;
after n levels there are :math:`4^n` bars and :math:`2^{2i-1}` strings of
each kind at level i.

The three-dimensional unit (Fig. 3.22, Sec. 3.3.4, line 2038) has N >= 3
side nodes on a circle of radius :math:`\ell_i\sin\alpha`, 2N bars, a ring
of N strings :math:`s_{vi}` joining neighbouring side nodes, and one axial
string from end to end (the book's two collinear strings :math:`s_i`; in
space no joint is needed at the centre, so the two are one string of length
:math:`2 s_i`).

Forces (3.32) and Sec. 3.3.4, for a unit whose bar carried :math:`f(\ell_{i-1})`:

.. math:: f(\ell_i) = \frac{f(\ell_{i-1}) + t(s_i)}{N\cos\alpha_i},\qquad
          t(s_{vi}) = \frac{f(\ell_i)\sin\alpha_i}{\sin(\pi/N)}

(N = 2: :math:`t(s_{vi}) = 2 f(\ell_i)\sin\alpha_i` for the two half strings;
N >= 3: the ring, with :math:`\sin(\pi/N)` in place of the printed
:math:`\cos(\pi/(2N))`, ERRATA 14).  Design cases with the same geometry:

* ``"loaded"``: :math:`f(\ell_0)` at the end nodes, :math:`t(s_i) = 0` at
  every level, hence :math:`f(\ell_n) = f(\ell_0)/\prod_i (N\cos\alpha_i)` (3.38).
* ``"unloaded"``: no external load; the level-1 axial strings carry
  :math:`\bar t(s_1) = f(\ell_0)` (line 1910) and everything else is as in
  the loaded case.  The book sizes :math:`s_i` of deeper levels by
  :math:`\bar t(s_i) = f(\ell_{i-1})`, the unloaded case of the level-i unit
  alone (an order-1 structure of length :math:`\ell_{i-1}`).

Self-stress and mechanisms: the planar D-Bar of order n has one state of
self-stress per unit, :math:`(4^n - 1)/3`, and no mechanism.  The spatial
unit is a triangulated bipyramid (rigid) with one self-stress; from order 2
on, every unit of level >= 2 can spin about the line joining its two end
nodes without changing any length: :math:`\sum_{i=2}^n (2N)^{i-1}` finite
mechanisms, which neither design case excites (the loads act along the axes).
In the loaded case the axial strings are slack.
"""

from __future__ import annotations

import numpy as np

from ..formulas.dbar import dbar_unit_forces, dbar_unit_lengths
from ..materials import check_constant
from ..structure import Structure
from ..validation import MAX_BARS, check_case, check_int, check_level_angles, check_order
from ._compressive import Assembly, end_loads, perpendicular_frames
from .registry import Param, register
from .tbars import DEFAULT_ALPHA, axis_ends

__all__ = ["dbar"]


def dbar_level(asm: Assembly, P: np.ndarray, Q: np.ndarray, F: np.ndarray, alpha: float,
               N: int, prestress: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Replace the bars P[k] -> Q[k] carrying F[k] (not yet added) by D-Bar units.

    Returns the new bars (P, Q, F) for the next level.  ``prestress`` puts
    :math:`t(s_i) = F` in the axial strings and no external load on the ends.
    """
    X = asm.nodes
    a, b = X[:, P], X[:, Q]
    half = 0.5 * (b - a)
    length = 2 * np.linalg.norm(half, axis=0)
    u = half / (0.5 * length)
    e1, e2 = perpendicular_frames(u)
    centre_xyz = a + half
    radius = dbar_unit_lengths(length, alpha, N=N).radius
    # (3.32); in the unloaded case t(s_i) = F replaces the end load
    f_bar, t_axial, t_v = dbar_unit_forces(alpha, F, N=N,
                                           case="unloaded" if prestress else "loaded")
    if asm.dim == 2:
        side = np.stack([e1, -e1], axis=1)
    else:
        theta = 2 * np.pi * np.arange(N) / N
        side = (np.cos(theta)[None, :, None] * e1[:, None, :]
                + np.sin(theta)[None, :, None] * e2[:, None, :])
    side_xyz = centre_xyz[:, None, :] + radius * side                 # (d, N, units)
    S = asm.add_nodes(side_xyz.transpose(0, 2, 1).reshape(asm.dim, -1)).reshape(-1, N)
    if asm.dim == 2:
        c = asm.add_nodes(centre_xyz)
        asm.add_strings(P, c, t_axial)
        asm.add_strings(c, Q, t_axial)
        asm.add_strings(S[:, 0], c, t_v)
        asm.add_strings(S[:, 1], c, t_v)
    else:
        asm.add_strings(P, Q, t_axial)
        # the ring strings, with sin(pi/N) of ERRATA 14
        asm.add_strings(S.ravel(), np.roll(S, -1, axis=1).ravel(), np.repeat(t_v, N))
    Pn = np.concatenate([np.repeat(P, N), S.ravel()])
    Qn = np.concatenate([S.ravel(), np.repeat(Q, N)])
    Fn = np.concatenate([np.repeat(f_bar, N), np.repeat(f_bar, N)])
    return Pn, Qn, Fn


def build_dbar(asm: Assembly, P: np.ndarray, Q: np.ndarray, F: np.ndarray,
               alphas: np.ndarray, N: int, prestress: bool) -> None:
    """D-Bar levels on the bars P -> Q (forces F); the last level's bars are added."""
    for i, alpha in enumerate(alphas):
        P, Q, F = dbar_level(asm, P, Q, F, float(alpha), N, prestress and i == 0)
    asm.add_bars(P, Q, F)


def _size(n: float, N: float = 2, **_: object) -> tuple[float, float] | None:
    """(nodes, members) of :func:`dbar`: (2N)^n bars, about as many nodes and 1.5 times as
    many strings (exact for N = 2: 65 nodes, 64 bars, 84 strings at n = 3)."""
    if not float(n) <= 64 or not float(N) <= 1e6:  # beyond MAX_BARS: check_order refuses it
        return None
    bars = (2.0 * float(N)) ** float(n)
    if bars > MAX_BARS:  # check_order refuses it first, naming the largest order
        return None
    return bars + 1, 2.5 * bars


@register("dbar",
          Param("n", int, 1, "order: number of D-Bar self-similar levels"),
          Param("alpha-deg", float, 15.0, "bar angle alpha_i of every level (deg, 0..90)"),
          Param("N", int, 2, "bars per loaded node: 2 planar, >= 3 three-dimensional"),
          Param("length", float, 1.0, "length l0 between the loaded end nodes (m)"),
          Param("f", float, 1.0, "compressive design load f(l0) at each end node (N)"),
          Param("case", str, "loaded", "design case", choices=("loaded", "unloaded")),
          size=_size, bytes_per_member=200,
          summary="D-Bar of order n, planar (Figs. 3.4, 3.17) or with N bars per node (Fig. 3.22)")
def dbar(n: int = 1, alpha: float | list[float] = DEFAULT_ALPHA, *, N: int = 2,
         length: float = 1.0, f: float = 1.0, case: str = "loaded") -> Structure:
    r"""D-Bar self-similar structure of order n (Figs. 3.4, 3.17, 3.18, 3.22).

    Book: unit Sec. 3.3.1 (line 1878, eqs. 3.31-3.32), rule Sec. 3.3.2
    (line 1945, eq. 3.38), 3-D Sec. 3.3.4 (line 2038, with ERRATA 14).

    .. math:: \ell_i = \frac{\ell_{i-1}}{2\cos\alpha_i},\qquad
              s_i = \ell_i\cos\alpha_i,\qquad s_{vi} = \ell_i\sin\alpha_i,\qquad
              f(\ell_n) = \frac{f(\ell_0)}{\prod_{i=1}^n N\cos\alpha_i}.

    Parameters
    ----------
    n : int
        Order, n >= 1 (n = 1: the unit of Fig. 3.4 or 3.22).
    alpha : float or sequence of n floats
        Bar angle to the axis of each level (rad), in :math:`(0, \pi/2)`;
        mass is saved only for :math:`\alpha_1 < 29.48^\circ` (planar unit)
        or :math:`4\cos^5\alpha > 3` (N = 3, line 2070).
    N : int
        Bars at each loaded node: 2 planar (x-y plane, axis x), >= 3 spatial
        (axis z).
    length, f : float
        l0 (m) and the design load f(l0) at each end node (N).
    case : {"loaded", "unloaded"}
        See the module notes.

    Returns
    -------
    Structure
        Nodes 0 and 1 are the loaded ends.  Members: the :math:`(2N)^n` bars
        of the last level; strings level by level.
    """
    n = check_int("n", n, 1, "order of the D-Bar")
    N = check_int("N", N, 2, "bars per loaded node")
    alphas = check_level_angles("alpha", alpha, n)
    length = check_constant("length", length, "the D-Bar length l0, m")
    f = check_constant("f", f, "the compressive load on each end, N")
    prestress = check_case(case)
    check_order(n, lambda k: (2 * N) ** k, f"a D-Bar with N = {N}")
    asm = Assembly(2 if N == 2 else 3)
    ends = asm.add_nodes(axis_ends(asm.dim, length))
    build_dbar(asm, ends[:1], ends[1:], np.array([f]), alphas, N, prestress)
    return asm.structure(loads=end_loads(asm.nodes, 0, 1, 0.0 if prestress else f))
