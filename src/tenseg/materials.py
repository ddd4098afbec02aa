r"""Materials of bars and strings, and the material constants of Chapter 3.

A :class:`Material` is the constitutive data the book's designs need: mass
density :math:`\rho`, Young's modulus :math:`E` and yield strength
:math:`\sigma` (all SI).  Chapter 3 condenses them into three constants
(book lines 1481-1538):

.. math:: c_s = \frac{\rho_s}{\sigma_s}\ \text{(3.2)},\qquad
          c_b = \frac{2\rho_b}{\sqrt{\pi E}}\ \text{(3.7)},\qquad
          c_y = \frac{\rho_b}{\sigma_b}\ \text{(Sec. 3.1.1)},

so that a string of length s carrying t has the mass :math:`c_s s t`, a solid
bar of length l that buckles at f has :math:`c_b l^2\sqrt f`, and one that
yields at f has :math:`c_y l f`.  The dimensionless load parameter of every
mass ratio in Chapter 3 is (3.11)

.. math:: \epsilon = \frac{c_s\sqrt{f(\ell_0)}}{c_b\ell_0}
          = \frac{\rho_s\sqrt{\pi E f(\ell_0)}}{2\sigma_s\rho_b\ell_0} .
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from .errors import StructureError
from .validation import MAX_MAGNITUDE, MIN_MAGNITUDE

__all__ = [
    "MATERIALS",
    "STEEL",
    "Material",
    "check_material",
    "check_materials",
    "epsilon",
    "load_for_epsilon",
    "mass_reduction_threshold",
    "material_named",
]


@dataclass(frozen=True)
class Material:
    """An isotropic linear-elastic material.

    Parameters
    ----------
    name : str
        A label, kept in files and reports.
    density : float
        Mass density rho, kg/m^3.
    youngs_modulus : float
        Young's modulus E, Pa.
    yield_strength : float
        Yield stress sigma_bar, Pa (taken equal in tension and compression,
        as Sec. 2.6.1 assumes).

    Examples
    --------
    >>> round(STEEL.c_string / STEEL.c_bar, 7)   # Example 3.1 (book line 1624)
    0.0005829
    """

    name: str
    density: float
    youngs_modulus: float
    yield_strength: float

    def __post_init__(self) -> None:
        # the name is printed in reports and written to files: plain printable text (str
        # .isprintable refuses control, format, surrogate and separator characters; repr
        # escapes them in the message)
        if not isinstance(self.name, str) or not self.name.strip() or len(self.name) > 100 \
                or not self.name.isprintable():
            shown = (repr(self.name[:60]) if isinstance(self.name, str)
                     else type(self.name).__name__)
            raise StructureError(f"material name {shown} must be printable text of 1 to 100 "
                                 "characters (no control, format or undecodable characters)")
        # refused here, before any constant of Chapter 3 (rho / sigma, sqrt(pi E), ...) or
        # any product of a design can overflow
        for field in _FIELDS:
            value = check_constant(f"material {self.name!r}: {field}", getattr(self, field),
                                   "SI units")
            object.__setattr__(self, field, value)

    @property
    def c_string(self) -> float:
        r""":math:`c_s = \rho/\sigma` (kg/(N m)), the string constant of (3.2)."""
        return self.density / self.yield_strength

    @property
    def c_bar(self) -> float:
        r""":math:`c_b = 2\rho/\sqrt{\pi E}`, the buckling constant of a solid bar, (3.7)."""
        return 2.0 * self.density / math.sqrt(math.pi * self.youngs_modulus)

    @property
    def c_yield(self) -> float:
        r""":math:`\rho/\sigma`, the constant of a bar sized by yield (Sec. 3.1.1, line 1485)."""
        return self.density / self.yield_strength


#: The constants of a material, by the names of its fields (and of its file keys).
_FIELDS = ("density", "youngs_modulus", "yield_strength")


def check_constant(name: str, value: object, hint: str) -> float:
    """``value`` as a float within 1e-50..1e50, else a StructureError naming ``name``.

    The bound of every positive constant a user gives (material constants, radii,
    stiffness): :data:`tenseg.validation.MIN_MAGNITUDE` ..
    :data:`~tenseg.validation.MAX_MAGNITUDE`, the range within which the
    products tenseg forms stay finite floats.  The messages have one shape:
    ``"<name> must be a positive finite number (<hint>); got nan"``,
    ``"<name> must lie within 1e-50..1e+50 (<hint>); got 1e+308"``.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise StructureError(f"{name} must be a number ({hint}); got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise StructureError(f"{name} must be a positive finite number ({hint}); got {v:g}")
    if not MIN_MAGNITUDE <= v <= MAX_MAGNITUDE:
        raise StructureError(f"{name} must lie within {MIN_MAGNITUDE:g}..{MAX_MAGNITUDE:g} "
                             f"({hint}); got {v:g}")
    return v


#: Steel as the book uses it (Chapter 3, book line 1614): rho = 7862 kg/m^3,
#: E = 2.06e11 Pa, yield 6.9e8 Pa.
STEEL = Material("steel", density=7862.0, youngs_modulus=2.06e11, yield_strength=6.9e8)

#: Materials known by name (``--material steel`` on the command line).
MATERIALS: dict[str, Material] = {"steel": STEEL}


def material_named(name: str) -> Material:
    """The material called ``name`` (:data:`MATERIALS`), or a clear error listing the known ones.

    ``"name:rho,E,sigma"`` (SI numbers) defines a material on the spot, e.g.
    ``"aluminium:2700,70e9,2.7e8"``.
    """
    if not isinstance(name, str) or not name.strip():
        raise StructureError(f"material must be a name such as 'steel'; got {name!r}")
    label, sep, numbers = name.partition(":")
    if sep:
        parts = numbers.split(",")
        try:
            values = [float(v) for v in parts]
        except ValueError:
            values = []
        if len(values) != 3:
            raise StructureError(
                f"material {name!r}: give 'name:density,youngs_modulus,yield_strength' in SI "
                "units, e.g. 'aluminium:2700,70e9,2.7e8'")
        return Material(label.strip() or "custom", *values)
    try:
        return MATERIALS[name.strip().lower()]
    except KeyError:
        raise StructureError(
            f"unknown material {name!r}; known: {', '.join(sorted(MATERIALS))}, or give "
            "'name:density,youngs_modulus,yield_strength' in SI units") from None


def check_material(name: str, value: object) -> Material:
    """``value`` if it is a :class:`Material`, else a StructureError naming the argument."""
    if not isinstance(value, Material):
        raise StructureError(f"{name} must be a tenseg.Material (e.g. tenseg.STEEL); got "
                             f"{type(value).__name__}")
    return value


def check_materials(material: object, strings: object = None, *,
                    name: str = "material") -> tuple[Material, Material]:
    """(bar material, string material) of a design: the strings default to the bars'.

    ``name`` is the bars' argument in messages (``strings`` is the strings').
    """
    mat = check_material(name, material)
    return mat, (mat if strings is None else check_material("strings", strings))


def _pair(bars: object, strings: object) -> tuple[Material, Material]:
    """(bar material, string material): the strings default to the bars'."""
    return check_materials(bars, strings, name="bars")


def _positive(name: str, value: object, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or not math.isfinite(value) or value <= 0:
        raise StructureError(f"{name} = {value!r}: it must be a positive finite number ({what})")
    return float(value)


def epsilon(f: float, length: float, *, bars: Material = STEEL,
            strings: Material | None = None) -> float:
    r"""The load parameter :math:`\epsilon` of (3.11) (book line 1604).

    .. math:: \epsilon = \frac{c_s\sqrt{f(\ell_0)}}{c_b\ell_0}

    Small :math:`\epsilon`: small loads, soft bars, strong strings, long bars.

    Parameters
    ----------
    f : float
        Compressive load :math:`f(\ell_0)` (N).
    length : float
        Length :math:`\ell_0` of the original bar (m).
    bars, strings : Material
        Bar material (:math:`c_b`) and string material (:math:`c_s`; default
        the bars').

    Examples
    --------
    >>> round(epsilon(2.942, 1.0), 6)        # Example 3.1 (book line 1624)
    0.001
    """
    f = _positive("f", f, "the compressive load f(l0), N")
    length = _positive("length", length, "the length l0, m")
    b, s = _pair(bars, strings)
    return s.c_string * math.sqrt(f) / (b.c_bar * length)


def load_for_epsilon(eps: float, length: float, *, bars: Material = STEEL,
                     strings: Material | None = None) -> float:
    r"""The load :math:`f(\ell_0)` (N) that gives :math:`\epsilon` (3.11) on a bar of ``length``.

    .. math:: f(\ell_0) = \left(\frac{\epsilon c_b \ell_0}{c_s}\right)^2
    """
    eps = _positive("eps", eps, "the load parameter epsilon of (3.11)")
    length = _positive("length", length, "the length l0, m")
    b, s = _pair(bars, strings)
    root = eps * b.c_bar * length / s.c_string
    if not root < 1e150:  # the load would leave the float range
        raise StructureError(f"eps = {eps:g} on l0 = {length:g} m gives a load f(l0) beyond any "
                             "design (above 1e300 N); the book's designs have eps < 1")
    return root * root


def mass_reduction_threshold(*, bars: Material = STEEL, strings: Material | None = None) -> float:
    r"""The bound on :math:`f(\ell_0)/\ell_0^2` (N/m^2) below which T-Bars can save mass, (3.12).

    :math:`\mu_1 \ge 1/2 + \epsilon` (book line 1610), so a saving needs
    :math:`\epsilon < 1/2`, i.e.

    .. math:: \frac{f(\ell_0)}{\ell_0^2} < \frac{\rho_b^2}{\pi E}
              \left(\frac{\sigma_s}{\rho_s}\right)^2 .

    For the book's steel this is 7.36e5 N/m^2; the text's "0.001 N/m^2"
    (book line 1614) is a misprint (ERRATA 8).

    Examples
    --------
    >>> round(mass_reduction_threshold() / 1e5, 2)
    7.36
    """
    b, s = _pair(bars, strings)
    return b.density ** 2 / (math.pi * b.youngs_modulus) * (s.yield_strength / s.density) ** 2
