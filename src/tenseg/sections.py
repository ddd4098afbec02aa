r"""Cross-sections of members: solid and hollow circular sections.

A circular section of outer radius :math:`r` and inner radius
:math:`r_i` (0 for a solid rod) has

.. math:: A = \pi (r^2 - r_i^2), \qquad I = \frac{\pi}{4}(r^4 - r_i^4),

(the book's bars, Secs. 3.1 and 3.2, (3.8)-(3.9)).  With a material of
Young's modulus :math:`E` and density :math:`\rho` a member of rest length
:math:`l^0` and length :math:`l` has the axial stiffness
:math:`\kappa = E A / l^0` and the mass :math:`\rho A l`
(:mod:`tenseg.members`).

:class:`CrossSection` is one section; :class:`Sections` holds one per member
as arrays (vectorised over members), the form a :class:`~tenseg.Structure`
stores.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import StructureError
from .validation import check_member_values

__all__ = ["CrossSection", "Sections"]


@dataclass(frozen=True)
class CrossSection:
    """A solid or hollow circular cross-section.

    Parameters
    ----------
    radius : float
        Outer radius r, m (> 0).
    inner_radius : float
        Inner radius r_i, m, ``0 <= r_i < r`` (0: solid).

    Examples
    --------
    >>> round(CrossSection(0.01).area, 8)
    0.00031416
    >>> CrossSection.from_area(2e-4).radius > 0
    True
    """

    radius: float
    inner_radius: float = 0.0

    def __post_init__(self) -> None:
        r, ri = self.radius, self.inner_radius
        for name, v in (("radius", r), ("inner_radius", ri)):
            if isinstance(v, bool) or not isinstance(v, int | float | np.floating | np.integer) \
                    or not math.isfinite(v):
                raise StructureError(f"cross-section {name} must be a finite number; got {v!r}")
        if not r > 0:
            raise StructureError(f"cross-section radius must be positive; got {r!r}")
        if not 0 <= ri < r:
            raise StructureError(
                f"cross-section inner radius must satisfy 0 <= r_i < r = {r}; got {ri!r}")
        object.__setattr__(self, "radius", float(r))
        object.__setattr__(self, "inner_radius", float(ri))

    @classmethod
    def from_area(cls, area: float, *, inner_radius: float = 0.0) -> CrossSection:
        """The section of a given area (m^2): solid, or hollow with the given inner radius."""
        if isinstance(area, bool) or not isinstance(area, int | float | np.floating) \
                or not math.isfinite(area) or area <= 0:
            raise StructureError(f"cross-section area must be a positive number; got {area!r}")
        return cls(math.sqrt(area / math.pi + inner_radius**2), inner_radius)

    @property
    def area(self) -> float:
        """A = pi (r^2 - r_i^2), m^2."""
        return math.pi * (self.radius**2 - self.inner_radius**2)

    @property
    def second_moment(self) -> float:
        """I = pi/4 (r^4 - r_i^4), m^4."""
        return 0.25 * math.pi * (self.radius**4 - self.inner_radius**4)

    @property
    def hollow(self) -> bool:
        """True for a tube."""
        return self.inner_radius > 0


@dataclass(frozen=True, eq=False)
class Sections:
    """One circular cross-section per member (bars first), as arrays.

    Parameters
    ----------
    radius : array_like, shape (m,)
        Outer radii, m (> 0).
    inner_radius : array_like, shape (m,)
        Inner radii, m (0 for solid members).
    """

    radius: np.ndarray
    inner_radius: np.ndarray

    def __post_init__(self) -> None:
        r = np.array(self.radius, dtype=float, ndmin=1)
        ri = np.broadcast_to(np.array(self.inner_radius, dtype=float), r.shape).copy()
        if r.ndim != 1:
            raise StructureError(f"section radii must be one per member; got shape {r.shape}")
        for name, a in (("radius", r), ("inner radius", ri)):
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise StructureError(f"section {name} of member {int(bad[0])} is not finite",
                                     path=("sections", int(bad[0])))
        bad = np.flatnonzero(~(r > 0))
        if bad.size:
            k = int(bad[0])
            raise StructureError(f"section radius of member {k} is {r[k]}; it must be positive",
                                 path=("sections", k))
        bad = np.flatnonzero(~((ri >= 0) & (ri < r)))
        if bad.size:
            k = int(bad[0])
            raise StructureError(
                f"section inner radius of member {k} is {ri[k]}; it must satisfy "
                f"0 <= r_i < r = {r[k]}", path=("sections", k))
        r.flags.writeable = False
        ri.flags.writeable = False
        object.__setattr__(self, "radius", r)
        object.__setattr__(self, "inner_radius", ri)

    @classmethod
    def of(cls, value: Any, m: int, label: Any = None) -> Sections:
        """Sections for ``m`` members from a Sections, a CrossSection (all alike),
        a sequence of CrossSection, or an array of radii (solid)."""
        if isinstance(value, Sections):
            if value.radius.shape != (m,):
                raise StructureError(
                    f"sections has {value.radius.size} entries; expected {m}, one per member")
            return value
        if isinstance(value, CrossSection):
            return cls(np.full(m, value.radius), np.full(m, value.inner_radius))
        if isinstance(value, list | tuple) and value and all(
                isinstance(v, CrossSection) for v in value):
            if len(value) != m:
                raise StructureError(f"sections has {len(value)} entries; expected {m}")
            return cls(np.array([v.radius for v in value]),
                       np.array([v.inner_radius for v in value]))
        r = check_member_values(value, m, "section radius", label)
        return cls(r, np.zeros(m))

    @classmethod
    def from_area(cls, area: Any, m: int) -> Sections:
        """Solid sections of the given areas (m^2), one per member or one for all."""
        a = check_member_values(area, m, "section area")
        bad = np.flatnonzero(a <= 0)
        if bad.size:
            raise StructureError(f"section area of member {int(bad[0])} must be positive")
        return cls(np.sqrt(a / np.pi), np.zeros(m))

    def __len__(self) -> int:
        return int(self.radius.size)

    def __getitem__(self, k: int) -> CrossSection:
        return CrossSection(float(self.radius[k]), float(self.inner_radius[k]))

    @property
    def area(self) -> np.ndarray:
        """A = pi (r^2 - r_i^2) per member, m^2."""
        return np.pi * (self.radius**2 - self.inner_radius**2)

    @property
    def second_moment(self) -> np.ndarray:
        """I = pi/4 (r^4 - r_i^4) per member, m^4."""
        return 0.25 * np.pi * (self.radius**4 - self.inner_radius**4)

    def take(self, order: Any) -> Sections:
        """Sections reordered or selected by member index."""
        idx = np.asarray(order, dtype=np.intp)
        return Sections(self.radius[idx], self.inner_radius[idx])

    def __repr__(self) -> str:
        hollow = int(np.count_nonzero(self.inner_radius))
        return f"Sections({len(self)} members, {hollow} hollow)"
