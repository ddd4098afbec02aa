r"""T-Bar self-similar compressive structures, Sec. 3.2 (book lines 1561-1875).

A *T-Bar unit* (Fig. 3.3, line 1469) replaces a bar of length
:math:`\ell_{i-1}` by two collinear bars of length :math:`\ell_i = \ell_{i-1}/2`
meeting at a ball joint (the centre), N *radial* bars
:math:`\ell_{vi} = \ell_i\tan\alpha_i` perpendicular to the axis at the
centre, and 2N strings :math:`s_i = \ell_i/\cos\alpha_i` from each end to each
radial tip.  The planar unit has N = 2 (tips on both sides); the
three-dimensional unit of Fig. 3.15 (line 1837) has N >= 3 radial bars at
angles :math:`2\pi k/N` about the axis.  The self-similar rule (Sec. 3.2.2,
Fig. 3.7) replaces every axial bar of the last level by a unit again; after n
levels there are :math:`2^n` axial bars and :math:`N 2^{i-1}` radial bars of
level i.

Design load (Sec. 3.2.1-3.2.2, eq. 3.4, line 1489): the compressive force
:math:`f(\ell_0)` at the two end nodes.  The book sizes each member by the
larger force of two cases with the same geometry:

* ``"loaded"``: :math:`t(s_i) = 0`, :math:`f(\ell_{vi}) = 0`,
  :math:`f(\ell_i) = f(\ell_0)`; the load runs straight down the axial bars.
* ``"unloaded"`` (prestress, Fig. 3.5): no external load; the strings of
  level 1 carry :math:`\bar t(s_1)` so that the axial bars keep
  :math:`\bar f(\ell_1) = f(\ell_0)`.  In the plane (line 1582)

  .. math:: \bar t(s_1) = \frac{f(\ell_0)}{2\cos\alpha_1},\qquad
            \bar f(\ell_{v1}) = f(\ell_0)\tan\alpha_1 ;

  for N radial bars the built unit needs (force balance at an end node and
  at a tip)

  .. math:: \bar t(s_1) = \frac{f(\ell_0)}{N\cos\alpha_1},\qquad
            \bar f(\ell_{v1}) = \frac{2}{N} f(\ell_0)\tan\alpha_1 ,

  which the book's (3.27) does not use: it keeps the planar forces and only
  multiplies the member counts by N/2 (ERRATA 12), see :func:`tbar_unit_forces`.
  The inner levels stay as in the loaded case (their axial "bar" carries
  :math:`f(\ell_0)` in both cases); the book sizes level i by the unloaded
  case of the level-i unit alone, which is the order-1 structure of length
  :math:`\ell_{i-1}` and angle :math:`\alpha_i`.

Self-stress and mechanisms: the planar T-Bar of order n has one state of
self-stress per unit, :math:`2^n - 1`, and no mechanism.  In three
dimensions each radial bar with its two strings can spin about the axis
without changing any length, a finite mechanism the design loads (along the
axis) do not excite: :math:`N(2^n - 1) - 1` internal mechanisms (one spin of
all tips together is the rigid rotation).  ``tip_strings=True`` adds a ring
of strings joining the tips of every unit (zero force in both design cases);
then only whole units spin relative to each other, :math:`2^n - 2`
mechanisms.  In the loaded case strings and radial bars carry nothing: the
stiffness against them comes from the prestress case.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import StructureError
from ..formulas.tbar import TBarUnitForces as TBarUnitForces
from ..formulas.tbar import constant_width_angles as constant_width_angles
from ..formulas.tbar import tbar_unit_forces as tbar_unit_forces
from ..formulas.tbar import tbar_unit_lengths
from ..materials import check_constant
from ..structure import Structure
from ..validation import MAX_BARS, check_case, check_int, check_level_angles, check_order
from ._compressive import Assembly, end_loads, perpendicular_frames
from .registry import Param, register

__all__ = ["DEFAULT_ALPHA", "TBarUnitForces", "constant_width_angles", "tbar",
           "tbar_constant_width", "tbar_unit_forces"]


#: Default angle of every level, 15 degrees.
DEFAULT_ALPHA = math.radians(15.0)


def tbar_level(asm: Assembly, P: np.ndarray, Q: np.ndarray, alpha: float, N: int,
                f: float, prestress: bool, tip_strings: bool
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Replace every bar P[k] -> Q[k] (not yet added) by a T-Bar unit.

    Returns the two halves (P', Q') of every bar and the tips, shape (units, N).
    """
    X = asm.nodes
    a, b = X[:, P], X[:, Q]
    half = 0.5 * (b - a)
    lengths = tbar_unit_lengths(2 * np.linalg.norm(half, axis=0), alpha)
    u = half / lengths.axial
    centre = asm.add_nodes(a + half)
    e1, e2 = perpendicular_frames(u)
    theta = 2 * np.pi * np.arange(N) / N
    # tips of unit k, radial bar j: centre + l tan(alpha) (cos theta_j e1 + sin theta_j e2);
    # in the plane e2 = -e1 and N = 2, giving the two tips at +-e1.
    if asm.dim == 2:
        dirs = np.stack([e1, -e1], axis=1)                           # (d, N, units)
    else:
        dirs = (np.cos(theta)[None, :, None] * e1[:, None, :]
                + np.sin(theta)[None, :, None] * e2[:, None, :])
    tips_xyz = (a + half)[:, None, :] + lengths.radial * dirs
    tips = asm.add_nodes(tips_xyz.transpose(0, 2, 1).reshape(asm.dim, -1)).reshape(-1, N)
    forces = tbar_unit_forces(alpha, f, N=N, case="unloaded" if prestress else "loaded")
    c_rep = np.repeat(centre, N)
    asm.add_bars(c_rep, tips.ravel(), forces.radial)
    asm.add_strings(np.repeat(P, N), tips.ravel(), forces.string)
    asm.add_strings(np.repeat(Q, N), tips.ravel(), forces.string)
    if tip_strings:
        asm.add_strings(tips.ravel(), np.roll(tips, -1, axis=1).ravel(), 0.0)
    return np.concatenate([P, centre]), np.concatenate([centre, Q]), tips


def build_tbar(asm: Assembly, P: np.ndarray, Q: np.ndarray, alphas: np.ndarray, N: int,
               f: float, prestress: bool, tip_strings: bool = False,
               final_bars: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """T-Bar levels on the bars P -> Q; returns the last level's axial bars (P, Q).

    Level 1 carries the prestress when ``prestress``; the axial bars carry
    ``f``.  With ``final_bars`` the last axial bars are added as bars.
    """
    for i, alpha in enumerate(alphas):
        P, Q, _ = tbar_level(asm, P, Q, float(alpha), N, f, prestress and i == 0, tip_strings)
    if final_bars:
        asm.add_bars(P, Q, f)
    return P, Q


def axis_ends(dim: int, length: float) -> np.ndarray:
    X = np.zeros((dim, 2))
    X[0 if dim == 2 else 2] = [-length / 2, length / 2]
    return X


def _size(n: float, N: float = 2, tip_strings: bool = False, **_: object
          ) -> tuple[float, float] | None:
    """(nodes, members) of :func:`tbar`: 2^n axial and N (2^n - 1) radial bars, one node
    more, 2 N (2^n - 1) strings (N more per unit with tip strings)."""
    if not float(n) <= 64:  # beyond MAX_BARS: check_order refuses it, naming the largest order
        return None
    units = 2.0 ** float(n) - 1
    N = float(N)
    bars = units + 1 + N * units
    if bars > MAX_BARS:  # check_order refuses it first, naming the largest order
        return None
    return bars + 1, bars + (3 if tip_strings else 2) * N * units


@register("tbar",
          Param("n", int, 1, "order: number of T-Bar self-similar levels"),
          Param("alpha-deg", float, 15.0, "string angle alpha_i of every level (deg, 0..90)"),
          Param("N", int, 2, "radial bars per unit: 2 planar, >= 3 three-dimensional"),
          Param("length", float, 1.0, "length l0 between the loaded end nodes (m)"),
          Param("f", float, 1.0, "compressive design load f(l0) at each end node (N)"),
          Param("case", str, "loaded", "design case", choices=("loaded", "unloaded")),
          Param("tip-strings", bool, False, "3-D: ring of strings joining each unit's tips"),
          size=_size, bytes_per_member=200,
          summary="T-Bar of order n, planar (Fig. 3.7, 3.9) or with N radial bars (Fig. 3.15)")
def tbar(n: int = 1, alpha: float | list[float] = DEFAULT_ALPHA, *, N: int = 2,
         length: float = 1.0, f: float = 1.0, case: str = "loaded",
         tip_strings: bool = False) -> Structure:
    r"""T-Bar self-similar structure of order n (Figs. 3.3, 3.7, 3.9, 3.15).

    Book: unit Sec. 3.2.1 (line 1563), rule Sec. 3.2.2 (line 1642), 3-D
    Sec. 3.2.5 (line 1827).  Geometry of level i (Fig. 3.7):

    .. math:: \ell_i = \ell_0 2^{-i},\qquad \ell_{vi} = \ell_i\tan\alpha_i,\qquad
              s_i = \ell_i/\cos\alpha_i .

    Parameters
    ----------
    n : int
        Order (levels), n >= 1; n = 1 is the T-Bar unit of Fig. 3.3.
    alpha : float or sequence of n floats
        String angle :math:`\alpha_i` to the axis per level (rad), in
        :math:`(0, \pi/2)`; mass is saved only for :math:`\alpha < 45^\circ`
        (N = 2) or :math:`\tan\alpha < (2/N)^{1/5}` (N >= 3, ERRATA 12).
    N : int
        Radial bars per unit: 2 gives the planar T-Bar (in the x-y plane,
        axis x); N >= 3 the three-dimensional one (axis z).
    length : float
        l0 (m).
    f : float
        Design load f(l0) (N), applied at both end nodes (nodes 0 and 1).
    case : {"loaded", "unloaded"}
        Which design case the force densities and loads describe (module notes).
    tip_strings : bool
        Three-dimensional only: add the ring of tip strings (module notes).

    Returns
    -------
    Structure
        Nodes 0 and 1 are the loaded ends; ``loads`` holds :math:`\pm f` along
        the axis (zero in the unloaded case); force densities
        :math:`\sigma = -f/\ell` (bars), :math:`t/s` (strings).
        Members: radial bars level by level, then the :math:`2^n` axial bars;
        strings level by level.
    """
    n = check_int("n", n, 1, "order of the T-Bar")
    N = check_int("N", N, 2, "radial bars per unit")
    check_order(n, lambda k: (N + 1) * 2**k - N, f"a T-Bar with N = {N}")
    alphas = check_level_angles("alpha", alpha, n)
    length = check_constant("length", length, "the T-Bar length l0, m")
    f = check_constant("f", f, "the compressive load on each end, N")
    prestress = check_case(case)
    if tip_strings and N < 3:
        raise StructureError("tip_strings needs N >= 3 radial bars (three-dimensional T-Bar)")
    asm = Assembly(2 if N == 2 else 3)
    ends = asm.add_nodes(axis_ends(asm.dim, length))
    build_tbar(asm, ends[:1], ends[1:], alphas, N, f, prestress, tip_strings)
    W = end_loads(asm.nodes, 0, 1, 0.0 if prestress else f)
    return asm.structure(loads=W)


def _cw_size(n: float, **_: object) -> tuple[float, float] | None:
    """(nodes, members) of :func:`tbar_constant_width`: 3 2^n - 1 nodes, one bar fewer,
    2^(n + 2) - 4 strings."""
    if not float(n) <= 64:  # beyond MAX_BARS: check_order refuses it, naming the largest order
        return None
    two = 2.0 ** float(n)
    return (3 * two - 1, 3 * two - 2 + 4 * two - 4) if 3 * two - 2 <= MAX_BARS else None


@register("tbar-constant-width",
          Param("n", int, 3, "order: number of T-Bar levels"),
          Param("length", float, 1.0, "column length l0 (m)"),
          Param("width", float, 1.0 / 2.3, "column width w (m), w <= l0"),
          Param("f", float, 1.0, "compressive design load f(l0) at each end node (N)"),
          Param("case", str, "loaded", "design case", choices=("loaded", "unloaded")),
          size=_cw_size, bytes_per_member=200,
          summary="constant-width planar T-Bar column, (3.22), Figs. 3.10, 3.13")
def tbar_constant_width(n: int = 3, *, length: float = 1.0, width: float = 1.0 / 2.3,
                        f: float = 1.0, case: str = "loaded") -> Structure:
    r"""Constant-width planar T-Bar column (Sec. 3.2.3, line 1734; Figs. 3.10, 3.13).

    The planar :func:`tbar` of order n with the angles of (3.22)
    (:func:`constant_width_angles`): radial bars of levels
    :math:`i \le k` end on the boundary :math:`|y| = w/2`; deeper levels use
    :math:`\alpha_1`.  The default ``length/width = 2.3`` with n = 3 is
    Fig. 3.10 (k = 2); ``length/width = 10``, n = 5 is Fig. 3.13 (k = 4).

    Returns
    -------
    Structure
        As :func:`tbar` with N = 2: nodes 0 and 1 the loaded ends; radial bars
        level by level, then the :math:`2^n` axial bars; strings level by level.
    """
    n = check_int("n", n, 1, "order of the T-Bar")
    check_order(n, _planar_tbar_bars, "a planar T-Bar")
    alphas, _ = constant_width_angles(n, length, width)
    return tbar(n, alphas, N=2, length=length, f=f, case=case)


def _planar_tbar_bars(n: int) -> int:
    """Bars of a planar T-Bar of order n: 2^n axial and 2 (2^n - 1) radial."""
    return 3 * 2**n - 2
