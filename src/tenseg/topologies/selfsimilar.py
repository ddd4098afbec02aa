r"""Box and C4T16 units, unit-self-similar columns and the deployable column (Ch. 3).

* :func:`box` and :func:`uss_box`: the Box unit (Fig. 3.2, line 1467) and
  n Box units filling an :math:`\ell_0\times w` column (Fig. 3.24, Sec. 3.4.1,
  line 2080), with the optimal complexity (3.48).
* :func:`uss_dbar`, :func:`uss_tbar`: n D-Bar or T-Bar units end to end with
  the stabilising boundary strings (Figs. 3.25, 3.26, Sec. 3.4.2, line 2110).
* :func:`deployable_column`: constant-width T-Bar iterations whose last
  iteration uses D-Bar units (Fig. 3.21, Example 3.13, line 2014).
* :func:`c4t16`: the class-1 unit with 4 bars and 16 strings (Fig. 3.1,
  line 1453), reconstructed from the text (the figure itself is not in the
  book text).

All carry the force densities of their design case (``"loaded"``: the
compressive load f(l0) on the end nodes; ``"unloaded"``: the prestress with
the same geometry and the same bar forces) and the loads in ``loads``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import StructureError
from ..formulas.selfsimilar import box_optimal_units as box_optimal_units
from ..formulas.selfsimilar import box_unit_forces, c4t16_forces, uss_unit_angle
from ..structure import Structure
from ..validation import MAX_BARS, check_case, check_int, check_order, check_positive
from ._compressive import Assembly, end_loads
from .dbars import dbar_level
from .registry import Param, register
from .tbars import build_tbar, constant_width_angles, tbar_level

__all__ = ["box", "box_optimal_units", "c4t16", "deployable_column", "uss_box", "uss_dbar",
           "uss_tbar"]


def _chain_axis(asm: Assembly, n: int, length: float) -> np.ndarray:
    """Axis nodes x_j = -l0/2 + j l0/n; returned in axis order, stored ends first."""
    x = -length / 2 + length * np.arange(n + 1) / n
    order = np.concatenate([[0, n], np.arange(1, n)]) if n > 1 else np.array([0, 1])
    X = np.zeros((asm.dim, n + 1))
    X[0] = x[order]
    idx = asm.add_nodes(X)
    axis = np.empty(n + 1, dtype=np.intp)
    axis[order] = idx
    return axis


def _box_size(n: float, **_: object) -> tuple[float, float]:
    """(nodes, members): 2 n + 2 nodes, 2 n bars, 3 n + 1 strings."""
    n = float(n)
    return 2 * n + 2, 2 * n + 3 * n + 1


@register("uss-box",
          Param("n", int, None, "number of Box units (default: eq. 3.48)"),
          Param("length", float, 1.0, "column length l0 (m)"),
          Param("width", float, 0.25, "column width w (m)"),
          Param("f", float, 1.0, "compressive load f(l0) at each of the 4 corner nodes (N)"),
          Param("case", str, "loaded", "design case", choices=("loaded", "unloaded")),
          size=_box_size, bytes_per_member=250,
          summary="unit-self-similar column of n Box units, Fig. 3.24, (3.48)")
def uss_box(n: int | None = None, *, length: float = 1.0, width: float = 0.25,
            f: float = 1.0, case: str = "loaded") -> Structure:
    r"""Column of n Box units (Fig. 3.24, Sec. 3.4.1, line 2080).

    Nodes: bottom row :math:`(-\ell_0/2 + jL, -w/2)`, top row
    :math:`(-\ell_0/2 + jL, w/2)`, j = 0..n, :math:`L = \ell_0/n`.  Unit k
    has the two crossing bars (bottom k -> top k+1, top k -> bottom k+1)
    of length :math:`\ell_n = \sqrt{w^2 + L^2}` at angle
    :math:`\tan\alpha_n = n w/\ell_0`; strings are the top and bottom sides
    and the n + 1 verticals (coincident verticals of neighbouring units are
    one string, as the book allows).  Equilibrium at a node (line 2096):

    .. math:: f(\ell_n)\cos\alpha_n = f(\ell_0),\qquad f(\ell_n)\sin\alpha_n = t(s),

    so end verticals carry :math:`t(s) = f(\ell_0)\tan\alpha_n`, inner
    verticals :math:`2t(s)`, and the sides nothing in the loaded case.

    Parameters
    ----------
    n : int, optional
        Units, n >= 1; default the optimum (3.48), :func:`box_optimal_units`.
    length, width : float
        l0 and w (m).
    f : float
        Load f(l0) on each corner node (the column carries 2 f in total).
    case : {"loaded", "unloaded"}
        ``"unloaded"``: no loads; the top and bottom side strings carry
        :math:`f(\ell_0)` instead (each unit's self-stress), bars and
        verticals as loaded.

    Returns
    -------
    Structure
        Nodes 0, 1 (bottom, top) at the left end and 2, 3 at the right end;
        then the inner nodes, bottom then top.  Bars first (unit by unit),
        then strings: bottom sides, top sides, verticals left to right.
    """
    length = check_positive("length", length)
    width = check_positive("width", width)
    n = box_optimal_units(length, width) if n is None else check_int("n", n, 1, "Box units")
    f = check_positive("f", f)
    prestress = check_case(case)
    asm = Assembly(2)
    x = -length / 2 + length * np.arange(n + 1) / n
    # loaded corners first (0, 1 left bottom/top; 2, 3 right), then inner bottom, inner top
    corners = asm.add_nodes([[x[0], x[0], x[n], x[n]], [-width / 2, width / 2] * 2])
    inner_b = asm.add_nodes(np.vstack([x[1:n], np.full(n - 1, -width / 2)]))
    inner_t = asm.add_nodes(np.vstack([x[1:n], np.full(n - 1, width / 2)]))
    bottom = np.concatenate([[corners[0]], inner_b, [corners[2]]])
    top = np.concatenate([[corners[1]], inner_t, [corners[3]]])
    f_bar, t_end = box_unit_forces(uss_unit_angle(n, length, width), f)
    k = np.arange(n)
    asm.add_bars(bottom[k], top[k + 1], f_bar)
    asm.add_bars(top[k], bottom[k + 1], f_bar)
    side = f if prestress else 0.0
    asm.add_strings(bottom[k], bottom[k + 1], side)
    asm.add_strings(top[k], top[k + 1], side)
    t_vert = np.full(n + 1, 2 * t_end)  # an inner vertical serves two units
    t_vert[[0, -1]] = t_end
    asm.add_strings(bottom, top, t_vert)
    W = end_loads(asm.nodes, [bottom[0], top[0]], [bottom[-1], top[-1]], 0.0 if prestress else f)
    return asm.structure(loads=W)


@register("box",
          Param("length", float, 1.0, "box length l0 along the load (m)"),
          Param("width", float, 0.5, "box width w (m)"),
          Param("f", float, 1.0, "compressive load f(l0) at each corner node (N)"),
          Param("case", str, "loaded", "design case", choices=("loaded", "unloaded")),
          summary="Box unit: 2 crossing bars, 4 strings, loads at the corners, Fig. 3.2")
def box(*, length: float = 1.0, width: float = 0.5, f: float = 1.0,
        case: str = "loaded") -> Structure:
    r"""The Box unit (Fig. 3.2, line 1455): :func:`uss_box` with one unit.

    A rectangle :math:`\ell_0\times w` with the two diagonals as bars and the
    sides as strings, loaded by f(l0) at its four corners:
    :math:`f(\ell_1) = f(\ell_0)/\cos\alpha`, verticals
    :math:`f(\ell_0)\tan\alpha`, :math:`\tan\alpha = w/\ell_0`.
    """
    return uss_box(1, length=length, width=width, f=f, case=case)


def _uss_params(unit: str) -> tuple[Param, ...]:
    """The command-line parameters shared by the USS D-Bar and T-Bar columns."""
    return (
        Param("n", int, 4, f"number of {unit} units"),
        Param("length", float, 1.0, "column length l0 (m)"),
        Param("width", float, 0.25, "column width w (m)"),
        Param("f", float, 1.0, "compressive design load f(l0) at each end node (N)"),
        Param("case", str, "loaded", "design case", choices=("loaded", "unloaded")),
    )


def _uss_setup(n: Any, length: Any, width: Any, f: Any, case: str, units: str
               ) -> tuple[int, float, bool, float, Assembly, np.ndarray]:
    """Checked arguments, unit angle tan(alpha) = n w / l0, and the column axis."""
    n = check_int("n", n, 1, units)
    length = check_positive("length", length)
    width = check_positive("width", width)
    f = check_positive("f", f)
    prestress = check_case(case)
    alpha = uss_unit_angle(n, length, width)
    asm = Assembly(2)
    axis = _chain_axis(asm, n, length)
    return n, f, prestress, alpha, asm, axis


def _dbar_size(n: float, **_: object) -> tuple[float, float]:
    """(nodes, members): 4 n + 1 nodes, 4 n bars, 6 n - 2 strings."""
    n = float(n)
    return 4 * n + 1, 4 * n + 6 * n - 2


@register("uss-dbar",
          *_uss_params("D-Bar"),
          size=_dbar_size, bytes_per_member=250,
          summary="unit-self-similar column of n D-Bar units with boundary strings, Fig. 3.25")
def uss_dbar(n: int = 4, *, length: float = 1.0, width: float = 0.25, f: float = 1.0,
             case: str = "loaded") -> Structure:
    r"""Column of n planar D-Bar units end to end (Fig. 3.25, line 2112).

    Each unit spans :math:`L = \ell_0/n` with side nodes on the boundary,
    :math:`\tan\alpha = n w/\ell_0`, and carries the D-Bar forces
    (:func:`~tenseg.topologies.dbar`, n = 1):
    :math:`f(\ell_1) = f(\ell_0)/(2\cos\alpha)`, :math:`t(s_v) = f(\ell_0)\tan\alpha`.
    The stabilising strings (dotted in Fig. 3.25) join the side nodes of
    neighbouring units; without them the units would hinge at the shared
    end points.  They carry no force in either design case.

    Returns
    -------
    Structure
        Nodes 0 and 1 are the loaded column ends.  ``"unloaded"``: the axial
        strings of every unit carry :math:`f(\ell_0)` instead of the loads.
    """
    n, f, prestress, alpha, asm, axis = _uss_setup(n, length, width, f, case, "D-Bar units")
    before = asm.n_nodes
    P, Q, F = dbar_level(asm, axis[:-1], axis[1:], np.full(n, f), alpha, 2, prestress)
    asm.add_bars(P, Q, F)
    # dbar_level adds per unit the side nodes (n x 2, unit-major) and then the centres
    side = np.arange(before, before + 2 * n).reshape(n, 2)
    asm.add_strings(side[:-1].ravel(), side[1:].ravel(), 0.0)
    return asm.structure(loads=end_loads(asm.nodes, 0, 1, 0.0 if prestress else f))


def _tbar_size(n: float, **_: object) -> tuple[float, float]:
    """(nodes, members): 4 n + 1 nodes, 4 n bars, 6 n - 2 strings."""
    n = float(n)
    return 4 * n + 1, 4 * n + 6 * n - 2


@register("uss-tbar",
          *_uss_params("T-Bar"),
          size=_tbar_size, bytes_per_member=250,
          summary="unit-self-similar column of n T-Bar units with boundary strings, Fig. 3.26")
def uss_tbar(n: int = 4, *, length: float = 1.0, width: float = 0.25, f: float = 1.0,
             case: str = "loaded") -> Structure:
    r"""Column of n planar T-Bar units end to end (Fig. 3.26, line 2130).

    Each unit spans :math:`L = \ell_0/n` with tips on the boundary,
    :math:`\tan\alpha = n w/\ell_0`; the stabilising strings join the tips of
    neighbouring units (the same strings as in the USS D-Bar, line 2132).
    Loaded: axial bars :math:`f(\ell_0)`, everything else zero.  Unloaded:
    every unit prestressed, :math:`\bar t(s) = f(\ell_0)/(2\cos\alpha)`,
    :math:`\bar f(\ell_v) = f(\ell_0)\tan\alpha`; stabilising strings zero.

    Returns
    -------
    Structure
        Nodes 0 and 1 are the loaded column ends.
    """
    n, f, prestress, alpha, asm, axis = _uss_setup(n, length, width, f, case, "T-Bar units")
    P, Q, tips = tbar_level(asm, axis[:-1], axis[1:], alpha, 2, f, prestress, False)
    asm.add_bars(P, Q, f)
    asm.add_strings(tips[:-1].ravel(), tips[1:].ravel(), 0.0)
    return asm.structure(loads=end_loads(asm.nodes, 0, 1, 0.0 if prestress else f))


def _deployable_size(n: float, **_: object) -> tuple[float, float] | None:
    """(nodes, members): 3 2^n - 1 nodes, one bar fewer, 2^(n + 2) - 4 strings."""
    n = float(n)
    if not n <= 64:  # beyond MAX_BARS: check_order refuses it, naming the largest order
        return None
    two = 2.0 ** n
    return (3 * two - 1, 3 * two - 2 + 4 * two - 4) if 3 * two - 2 <= MAX_BARS else None


@register("deployable-column",
          Param("n", int, 5, "levels: n - 1 T-Bar iterations, then one D-Bar iteration"),
          Param("length", float, 1.0, "column length l0 (m)"),
          Param("width", float, 0.1, "column width w (m), w <= l0"),
          Param("f", float, 1.0, "compressive design load f(l0) at each end node (N)"),
          Param("case", str, "loaded", "design case", choices=("loaded", "unloaded")),
          size=_deployable_size, bytes_per_member=250,
          summary="deployable constant-width T-Bar column, last iteration D-Bar, Fig. 3.21")
def deployable_column(n: int = 5, *, length: float = 1.0, width: float = 0.1,
                      f: float = 1.0, case: str = "loaded") -> Structure:
    r"""Deployable column: T-Bar iterations, the last one with D-Bar units (Fig. 3.21).

    Example 3.13 (line 2014): levels 1..n-1 follow the constant-width T-Bar
    rule (3.22) (:func:`~tenseg.topologies.tbar_constant_width`); level
    n replaces each axial bar of length :math:`\ell_{n-1}` by a D-Bar unit
    with the angle :math:`\alpha_n` of the same rule, so its side nodes lie
    where the T-Bar tips of level n would be.  The default
    :math:`\ell_0/w = 10`, n = 5 is Fig. 3.21 (k = 4).  A D-Bar unit
    collapses by releasing its string :math:`s_{vn}`, hence "deployable".

    Forces (loaded): T-Bar axial bars :math:`f(\ell_0)`; D-Bar bars
    :math:`f(\ell_0)/(2\cos\alpha_n)`, :math:`t(s_{vn}) = f(\ell_0)\tan\alpha_n`;
    all other members zero.  Unloaded: the level-1 prestress (of the T-Bar,
    or of the D-Bar when n = 1).

    Returns
    -------
    Structure
        Nodes 0 and 1 are the loaded ends.
    """
    n = check_int("n", n, 1, "levels of the deployable column")
    check_order(n, lambda k: 3 * 2**k - 2, "the deployable column")
    alphas, _ = constant_width_angles(n, length, width)
    f = check_positive("f", f)
    prestress = check_case(case)
    asm = Assembly(2)
    ends = asm.add_nodes(np.array([[-length / 2, length / 2], [0.0, 0.0]]))
    P, Q = build_tbar(asm, ends[:1], ends[1:], alphas[:-1], 2, f, prestress, final_bars=False)
    P, Q, F = dbar_level(asm, P, Q, np.full(len(P), f), float(alphas[-1]), 2,
                         prestress and len(alphas) == 1)
    asm.add_bars(P, Q, F)
    return asm.structure(loads=end_loads(asm.nodes, 0, 1, 0.0 if prestress else f))


@register("c4t16",
          Param("length", float, 1.0, "distance l0 between the loaded end pairs (m)"),
          Param("width", float, 0.5, "transverse size w: tips at +-w/2 (m)"),
          Param("overlap", float, None, "overlap o of the two boxes (m), 0 < o < l0; default l0/3"),
          Param("h", float, None, "spacing of the two nodes of an end pair (m); default w"),
          Param("f", float, 1.0, "compressive load f(l0) at each of the 4 end nodes (N)"),
          Param("case", str, "loaded", "design case", choices=("loaded", "unloaded")),
          summary="C4T16: class-1 unit of two overlapping Box units, 4 bars 16 strings, Fig. 3.1")
def c4t16(*, length: float = 1.0, width: float = 0.5, overlap: float | None = None,
          h: float | None = None, f: float = 1.0, case: str = "loaded") -> Structure:
    r"""The C4T16 unit: class 1, four bars, sixteen strings (Fig. 3.1, line 1453).

    The book shows C4T16 only in its figure; this is a reconstruction from
    the text: "the addition of a second Box unit, overlapping with the first,
    creates the C4T16 unit" (line 1555), the Box results when two parallel
    bars become the same bar, and the D-Bar when the end pairs and the tip
    pairs shrink to points (line 1459).  Nodes (0-based)::

        0 A_u (-l0/2,  h/2)   2 B_u (l0/2,  h/2)   4 U_a ( o/2,  w/2)   6 U_b (-o/2,  w/2)
        1 A_d (-l0/2, -h/2)   3 B_d (l0/2, -h/2)   5 D_a ( o/2, -w/2)   7 D_b (-o/2, -w/2)

    Box 1 = (A_u, A_d, U_a, D_a) with crossing bars A_u-D_a and A_d-U_a;
    box 2 = (B_u, B_d, U_b, D_b) with bars B_u-D_b and B_d-U_b.  The boxes
    overlap by o along the axis.  Strings: the 4 sides of each box, the tip
    pairs U_a-U_b and D_a-D_b, the crosses U_a-D_b and U_b-D_a, and the 4
    end-to-end strings A-B.  Every node has 1 bar and 4 strings.  At
    o = l0 and h = w the two boxes coincide (the Box unit); at h = o = 0 the
    end pairs and tip pairs merge into the D-Bar diamond.

    A compressive load needs the overlap: a tip of box 1 is pushed outwards
    by its bar and only a string to a node beyond it (U_b) can pull it back.
    With :math:`a = (\ell_0 + o)/2` and :math:`c = w/2 + h/2`, the loaded case
    with the box sides along the axis, the crosses and the end-to-end
    strings slack has (equilibrium of A_u and U_a, then symmetry)

    .. math:: \lambda = f/a,\quad t_{end\,pair} = t_{box\,inner\,side} = \lambda c,\quad
              t_{tip\,pair} = f,\quad f_{bar} = \lambda\sqrt{a^2 + c^2}.

    This is one of the equilibria (the unit has several self-stress states);
    it is the one that does not load the strings that vanish in the D-Bar
    limit.  ``"unloaded"``: the two horizontal end-to-end strings carry f
    instead of the external loads.

    Parameters
    ----------
    length, width : float
        l0 and w (m).
    overlap : float, optional
        o in (0, l0) (m); default l0/3.
    h : float, optional
        End-pair spacing (m), > 0; default w (rectangular boxes).
    f : float
        Load on each of the four end nodes (N).
    case : {"loaded", "unloaded"}
    """
    length = check_positive("length", length)
    width = check_positive("width", width)
    o = length / 3 if overlap is None else check_positive("overlap", overlap)
    if o >= length:
        raise StructureError(f"overlap {o:g} must be smaller than length {length:g} "
                             "(at o = l0 the two boxes coincide: use box())")
    h = width if h is None else check_positive("h", h)
    f = check_positive("f", f)
    prestress = check_case(case)
    L, H = length / 2, width / 2
    X = np.array([[-L, -L, L, L, o / 2, o / 2, -o / 2, -o / 2],
                  [h / 2, -h / 2, h / 2, -h / 2, H, -H, H, -H]])
    Au, Ad, Bu, Bd, Ua, Da, Ub, Db = range(8)
    forces = c4t16_forces(length, width, o, h, f)
    asm = Assembly(2)
    asm.add_nodes(X)
    asm.add_bars([Au, Ad, Bu, Bd], [Da, Ua, Db, Ub], forces.bar)
    t_end = f if prestress else 0.0
    t_pair, t_tip, t_side = forces.end_pair, forces.tip_pair, forces.inner_side
    table = [  # (i, j, tension)
        (Au, Ad, t_pair), (Bu, Bd, t_pair),        # end pairs
        (Ua, Ub, t_tip), (Da, Db, t_tip),          # tip pairs: the overlap holds the tips
        (Ua, Da, t_side), (Ub, Db, t_side),        # inner box sides
        (Au, Ua, 0.0), (Ad, Da, 0.0), (Bu, Ub, 0.0), (Bd, Db, 0.0),  # box sides along the axis
        (Ua, Db, 0.0), (Ub, Da, 0.0),              # crosses
        (Au, Bu, t_end), (Ad, Bd, t_end),          # end-to-end, parallel to the axis
        (Au, Bd, 0.0), (Ad, Bu, 0.0),              # end-to-end, diagonal
    ]
    i, j, t = (np.array(col) for col in zip(*table, strict=True))
    asm.add_strings(i.astype(np.intp), j.astype(np.intp), t)
    W = end_loads(asm.nodes, [Au, Ad], [Bu, Bd], 0.0 if prestress else f)
    return asm.structure(loads=W)
