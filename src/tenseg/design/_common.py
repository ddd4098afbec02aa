r"""Design plumbing shared by the family modules (private).

* the design load and the reference mass: :math:`f(\ell_0)` from
  :math:`\epsilon` (3.11) and :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f(\ell_0)}`,
  the buckling mass of the bar a structure replaces (3.7);
* member groups (one row of a :class:`~tenseg.design.result.MemberGroup`
  table) from a count, a length and a force, sized as
  :func:`~tenseg.design.sizing.size_members` sizes them: bars by Euler
  buckling (3.6)-(3.7), strings by yield (3.1)-(3.2);
* the yield cap of a complexity curve: the largest order whose bars still
  buckle before they yield (T-Bar (3.26), D-Bar (3.44));
* :func:`design_curve`, the complexity curve of a design and the order it uses;
* :func:`as_output`, a float for a 0-d result and the array otherwise;
* the bounds checked before computing: :func:`check_magnitude` (a ratio
  within 1e-50..1e50, tenseg's range, so that its powers stay finite),
  :func:`check_curve_points` (the memory of a complexity curve) and
  :func:`building` (a structure whose members are too short beside the others
  to build, named by the option that made it so).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

from ..errors import StructureError
from ..formulas._common import as_output
from ..materials import Material, load_for_epsilon
from ..validation import MAX_MAGNITUDE, MIN_MAGNITUDE, check_positive, check_real
from ._checks import check_epsilon
from .complexity import ComplexityCurve
from .result import MemberGroup
from .sizing import bar_mass_buckling, bar_radius_buckling, string_mass

__all__ = ["CURVE_BYTES_PER_POINT", "CURVE_JSON_BYTES_PER_POINT", "as_output", "bar_group",
           "building", "check_curve_points", "check_magnitude", "design_curve", "design_load",
           "member_group", "reference_mass", "string_group", "yield_cap"]

#: Peak memory of a complexity curve per order evaluated (bytes): the order array and the
#: few float arrays of the mass-ratio formulas (:func:`check_curve_points`; measured 40 to
#: 60 bytes with 10^5 to 3 10^6 orders).
CURVE_BYTES_PER_POINT = 100.0
#: Peak memory of a curve's JSON per order (bytes): the rows as Python lists and the text
#: (measured 270 bytes; ``tenseg design --json`` checks it before writing).
CURVE_JSON_BYTES_PER_POINT = 300.0


def design_load(eps: Any, length: Any, bars: Material,
                strings: Material | None = None) -> tuple[float, float, float]:
    r"""(eps, l0, f): :math:`\epsilon > 0`, :math:`\ell_0 > 0` and the load that gives them, (3.11).

    .. math:: \epsilon = \frac{c_s\sqrt{f(\ell_0)}}{c_b\ell_0}
              \quad\Longrightarrow\quad f(\ell_0) = \left(\frac{\epsilon c_b\ell_0}{c_s}\right)^2

    (:func:`~tenseg.materials.load_for_epsilon`); ``strings`` defaults to the
    bars' material.  A design needs :math:`\epsilon > 0`: with no strings to
    pay for, mass only falls with the complexity.
    """
    e = check_epsilon(eps, positive=True)
    l0 = check_positive("length", length, "the length l0 of the design, m")
    return e, l0, float(load_for_epsilon(e, l0, bars=bars, strings=strings))


def reference_mass(length: float, f: float, material: Material) -> float:
    r"""Mass of the bar of length :math:`\ell_0` that buckles under :math:`f`, (3.7).

    .. math:: m(\ell_0) = c_b\,\ell_0^2\sqrt{f(\ell_0)},\qquad c_b = \frac{2\rho_b}{\sqrt{\pi E_b}},

    the mass every mass ratio :math:`\mu_n` of Chapter 3 is relative to.
    """
    return float(material.c_bar * length**2 * math.sqrt(f))


def member_group(name: str, kind: str, count: int, length: float, force: float,
                 material: Material) -> MemberGroup:
    r"""A :class:`MemberGroup` of ``count`` equal members, each sized by its force magnitude.

    Bars (``kind="bar"``) by Euler buckling, (3.6)-(3.7):
    :math:`r^4 = 4 f\ell^2/(\pi^3 E)`, :math:`m = c_b\ell^2\sqrt f`; strings by
    yield, (3.1)-(3.2): :math:`r^2 = t/(\pi\sigma)`, :math:`m = c_s s\,t`.  The
    same formulas as :func:`~tenseg.design.sizing.size_members`, so the groups
    of a design sum to the mass of its sized structure.
    """
    if kind == "bar":
        radius = float(bar_radius_buckling(force, length, material))
        mass = float(bar_mass_buckling(force, length, material))
    else:
        radius = math.sqrt(force / (math.pi * material.yield_strength))
        mass = float(string_mass(force, length, material))
    return MemberGroup(name=name, kind=kind, count=int(count), length=float(length),
                       force=float(force), radius=radius, mass=mass)


def bar_group(name: str, count: int, length: float, force: float,
              material: Material) -> MemberGroup:
    """A group of solid bars sized by Euler buckling, (3.6)-(3.7)."""
    return member_group(name, "bar", count, length, force, material)


def string_group(name: str, count: int, length: float, force: float,
                 material: Material) -> MemberGroup:
    """A group of strings sized by yield, (3.1)-(3.2)."""
    return member_group(name, "string", count, length, force, material)


def yield_cap(yield_limit: Any, *, equation: str, members: str, formula: str, section: str,
              symbol: str = "", hint: str) -> tuple[int | None, str, float | None]:
    r"""``(limit_n, limit_reason, n_y)`` of a complexity curve from a real yield limit.

    Beyond the real order :math:`n_y` at which ``members`` yield before they
    buckle (T-Bar :math:`n^{**}` (3.26), D-Bar (3.44)) the buckling mass
    ``formula`` no longer holds, so the optimum is searched on
    :math:`n \le \lfloor n_y\rfloor` ("the optimal complexity n is the smaller
    of the two numbers", book line 1821).  None or inf: no cap,
    ``(None, "", None)``.  What an :math:`n_y` below the first order means is
    the family's to decide (the returned ``n_y`` lets it).
    """
    if yield_limit is None or (isinstance(yield_limit, float) and yield_limit == math.inf):
        return None, "", None
    n_y = check_real("yield_limit", yield_limit, hint=hint)
    return math.floor(n_y), (f"n <= {symbol}{n_y:.4g} {equation}: beyond it {members} yield "
                             f"before they buckle and {formula} does not apply ({section})"), n_y


def design_curve(curve_to: Callable[[int | None], ComplexityCurve], n: int | None,
                 n_max: int | None = None) -> tuple[ComplexityCurve, int]:
    """The curve of a design and the complexity it uses: the given ``n`` or the optimum.

    ``curve_to(n_max)`` evaluates the family's mass ratio up to ``n_max``
    (None: its default range); a given ``n`` beyond that range extends the
    curve to it, so the curve always shows the design's own point.
    """
    curve = curve_to(n_max)
    if n is not None and n > int(curve.n[-1]):
        curve = curve_to(n)
    return curve, (curve.optimal_n if n is None else n)


def check_magnitude(name: str, value: Any, hint: str) -> Any:
    """A positive ratio (a number or an array) within 1e-50..1e50, else a StructureError.

    The range of :func:`tenseg.materials.check_constant`
    (:data:`~tenseg.validation.MIN_MAGNITUDE` ..
    :data:`~tenseg.validation.MAX_MAGNITUDE`): the powers the design formulas
    take of it (``aspect**2.5``) stay finite floats, so nothing overflows.
    The message names the first value outside, ``"aspect must lie within
    1e-50..1e+50 (<hint>); got 1e+308"``.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be a positive finite number ({hint}); got {value!r}"
                             ) from None
    flat = arr.ravel()
    bad = np.flatnonzero(~(np.isfinite(flat) & (flat > 0)))
    where = "" if arr.ndim == 0 else "[{}]"
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{name}{where.format(k)} must be a positive finite number "
                             f"({hint}); got {float(flat[k]):g}")
    bad = np.flatnonzero((flat < MIN_MAGNITUDE) | (flat > MAX_MAGNITUDE))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{name}{where.format(k)} must lie within {MIN_MAGNITUDE:g}.."
                             f"{MAX_MAGNITUDE:g} ({hint}); got {float(flat[k]):g}")
    return as_output(arr)


def check_curve_points(points: int, curve: str, fix: str) -> None:
    """Refuse a complexity curve of ``points`` orders whose memory exceeds the limit.

    :func:`tenseg.resources.check_memory` at :data:`CURVE_BYTES_PER_POINT` per
    order, before the curve is evaluated; ``curve`` names it (``"the box
    column's mass-ratio curve"``) and ``fix`` the parameters that shorten it.
    """
    from ..resources import check_memory

    shown = f"{points:,}" if points < 10**9 else f"{float(points):.3g}"
    check_memory(CURVE_BYTES_PER_POINT * float(points), f"{curve} over n = 1..{shown}", fix)


@contextmanager
def building(name: str, value: float, what: str) -> Iterator[None]:
    """Build and solve a design's structure; a failure at an extreme ratio names the option.

    A structure's members are zero when shorter than 1e-12 of its size
    (:class:`~tenseg.structure.Structure`), and its equilibrium loses the
    short direction in rounding: a ratio such as ``aspect`` far from 1 (here
    outside 1e-3..1e3) does both.  Such a failure is raised again naming the
    option and its value, ``"aspect = 1e+12 is too far from 1 to design the
    3-bar prism in floating point (...); give aspect nearer 1"``; nearer 1 it
    passes unchanged.  Forces beyond 1e50 N (the sizing's bound) are blamed
    on it too.
    """
    from ..errors import SolverError, StaticsError

    try:
        yield
    except (StructureError, StaticsError, SolverError) as exc:
        if 1e-3 <= value <= 1e3:
            raise
        raise type(exc)(f"{name} = {value:g} is too far from 1 to design the {what} in "
                        "floating point (its members come out shorter than 1e-12 of its size, "
                        "or their forces beyond 1e50 N, or its equilibrium loses the short "
                        f"direction); give {name} nearer 1") from exc
