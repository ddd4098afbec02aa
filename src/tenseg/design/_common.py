r"""Design plumbing shared by the family modules (private).

* the design load and the reference mass: :math:`f(\ell_0)` from
  :math:`\epsilon` (3.11) and :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f(\ell_0)}`,
  the buckling mass of the bar a structure replaces (3.7);
* member groups (one row of a :class:`~tenseg.design.result.MemberGroup`
  table) from a count, a length and a force, sized as
  :func:`~tenseg.design.sizing.size_members` sizes them: bars by Euler
  buckling (3.6)-(3.7), strings by yield (3.1)-(3.2);
* :func:`design_curve`, the complexity curve of a design and the order it uses;
* :func:`building`, a structure whose members are too short beside the others
  to build, named by the option that made it so;
* :data:`CURVE_JSON_BYTES_PER_POINT`, the memory of a curve's JSON.

The bounds the closed forms check (:func:`~tenseg.formulas._common.check_magnitude`,
the memory of a complexity curve, the yield cap of its orders) are in
:mod:`tenseg.formulas._common`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from ..errors import StructureError
from ..formulas.complexity import ComplexityCurve
from ..materials import Material, load_for_epsilon
from ..validation import check_epsilon, check_positive
from .result import MemberGroup
from .sizing import bar_mass_buckling, bar_radius_buckling, string_mass

__all__ = ["CURVE_JSON_BYTES_PER_POINT", "bar_group", "building", "design_curve", "design_load",
           "member_group", "reference_mass", "string_group"]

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
