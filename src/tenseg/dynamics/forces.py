r"""The *forces* stage of the rod model: member data, prestress, gravity, constant forces.

Strings are massless linear springs (assumption b of Chapter 5) of stiffness
:math:`\kappa_i` and rest length :math:`l^0_i`, slack when short:
:math:`\gamma_i = \max\{0, \kappa_i(\|\mathbf s_i\| - l^0_i)/\|\mathbf s_i\|\}`
(5.20); bars are rigid rods of uniform mass :math:`m_j` (Example 5.1).
:func:`member_data` takes the member data as the elastic law resolves them
(:attr:`tenseg.Structure.member_properties`: given values, :math:`EA/l^0`,
:math:`\rho A\ell`, (2.6)-(2.7)) and fills what is missing from the
defaults; :func:`constant_forces` gives the part of the generalized forces
(5.21) that does not depend on the state: the loads
:math:`\boldsymbol\Psi^T\mathbf W^T` and gravity on the rods
(:math:`m_j\mathbf g`, :math:`f_j\mathbf g`) and the point masses
(:math:`m_p\mathbf g`).  See :mod:`tenseg.dynamics.model` for the whole model.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..elastic import MemberProperties
from ..errors import StructureError
from ..materials import STEEL
from ..structure import Structure
from ..validation import check_real

__all__ = ["DEFAULT_BAR_RADIUS", "DEFAULT_STRING_RADIUS", "STANDARD_GRAVITY", "MemberData",
           "constant_forces", "force_notes", "gravity_vector", "member_data",
           "with_statics_prestress"]

#: Radius (m) of the solid steel bars that ``defaults="steel"`` gives bars without a mass.
DEFAULT_BAR_RADIUS = 0.01
#: Radius (m) of the solid steel strings that ``defaults="steel"`` gives strings without
#: a stiffness.
DEFAULT_STRING_RADIUS = 0.001
#: Standard gravity (m/s^2) used by ``gravity=True``.
STANDARD_GRAVITY = 9.80665


class MemberData(NamedTuple):
    """The member data the rod model uses.

    Attributes
    ----------
    bar_mass : numpy.ndarray, shape (bars,)
        Mass of every bar (kg).
    kappa, l0 : numpy.ndarray, shape (strings,)
        String stiffness (N/m) and rest length (m).
    point_share : numpy.ndarray, shape (strings,)
        What each string gives a point mass at its nodes (its whole mass; the
        point mass takes half): the given mass, else the default, ``nan`` when
        there is none.
    stiffness, rest_length, mass : numpy.ndarray, shape (members,)
        The member data of the structure the model records (bars rigid: their
        stiffness and rest length as given, else unstressed; string masses
        as given, else 0).
    """

    bar_mass: np.ndarray
    kappa: np.ndarray
    l0: np.ndarray
    point_share: np.ndarray
    stiffness: np.ndarray
    rest_length: np.ndarray
    mass: np.ndarray


class _Steel(NamedTuple):
    """Young's modulus, density and area of every member, steel where not given."""

    E: np.ndarray
    rho: np.ndarray
    area: np.ndarray


def _unknown(name: str, label: str, how: str) -> StructureError:
    return StructureError(f"{name} of {label} is unknown; {how}, or build the model "
                          "with defaults='steel' or 'unit'")


def _bar_masses(mass: np.ndarray, bar: np.ndarray, still: np.ndarray, steel: _Steel,
                lengths: np.ndarray, defaults: str, label: Any, notes: list[str]) -> None:
    """Fill the missing bar masses in ``mass`` (in place): rho A l of steel rods, or 1 kg.

    Raises
    ------
    StructureError
        A missing mass with ``defaults="none"``; a rod (a bar not held still)
        without a positive mass: its kinetic matrix (5.11) must be positive definite.
    """
    k, m = int(bar.sum()), mass.size
    miss = bar & ~np.isfinite(mass)
    if miss.any():
        if defaults == "none":
            raise _unknown("mass", label(int(np.flatnonzero(miss)[0])), "give masses (with_mass)")
        if defaults == "steel":
            mass[miss] = (steel.rho * steel.area * lengths)[miss]
            notes.append(f"{int(miss.sum())} of {k} bars had no mass: steel rods (rho = "
                         f"{STEEL.density:g} kg/m^3) of radius {DEFAULT_BAR_RADIUS * 1e3:g} mm "
                         "where no section was given, mass rho A l")
        else:
            mass[miss] = 1.0
            notes.append(f"{int(miss.sum())} of {k} bars had no mass: 1 kg each")
    zero = np.flatnonzero(bar & ~(mass > 0) & ~np.r_[still, np.zeros(m - k, dtype=bool)])
    if zero.size:
        j = int(zero[0])
        raise StructureError(f"mass of {label(j)} is {mass[j]:g} kg: a rod needs a mass > 0 "
                             "(its kinetic matrix (5.11) must be positive definite)")


def _string_law(props: MemberProperties, kappa: np.ndarray, l0: np.ndarray, bar: np.ndarray,
                steel: _Steel, lengths: np.ndarray, defaults: str, label: Any,
                notes: list[str]) -> None:
    """Fill the missing string stiffnesses and rest lengths in ``kappa``, ``l0`` (in place).

    A missing stiffness is E A / l0 of a steel wire, or 1 N/m; a missing rest
    length is l (1 - gamma/kappa) from the force density (2.7), else l (unstressed).

    Raises
    ------
    StructureError
        A missing stiffness with ``defaults="none"``; a rest length <= 0 (a
        force density not below the stiffness); a stiffness <= 0.
    """
    sigma = props.force_density
    k, m = int(bar.sum()), bar.size
    miss = ~bar & ~np.isfinite(kappa)
    if miss.any():
        if defaults == "none":
            raise _unknown("stiffness", label(int(np.flatnonzero(miss)[0])),
                           "give stiffnesses (with_stiffness)")
        if defaults == "steel":
            EA = steel.E * steel.area
            with np.errstate(invalid="ignore", divide="ignore"):
                guess = np.where(np.isfinite(l0), EA / l0,
                                 np.where(np.isfinite(sigma), EA / lengths + sigma,
                                          EA / lengths))
            kappa[miss] = guess[miss]
            notes.append(f"{int(miss.sum())} of {m - k} strings had no stiffness: steel "
                         f"(E = {STEEL.youngs_modulus:g} Pa) of radius "
                         f"{DEFAULT_STRING_RADIUS * 1e3:g} mm where no section was given, "
                         "kappa = E A / l0")
        else:
            kappa[miss] = 1.0
            notes.append(f"{int(miss.sum())} of {m - k} strings had no stiffness: 1 N/m each")
    miss = ~bar & ~np.isfinite(l0)
    if miss.any():
        with_sigma = miss & np.isfinite(sigma)
        l0[with_sigma] = (lengths * (1.0 - sigma / kappa))[with_sigma]
        l0[miss & ~with_sigma] = lengths[miss & ~with_sigma]
        if with_sigma.any():
            notes.append(f"{int(with_sigma.sum())} strings: rest length l0 = l (1 - gamma/kappa) "
                         "(2.7) from the structure's force densities")
        if (miss & ~with_sigma).any():
            notes.append(f"{int((miss & ~with_sigma).sum())} strings without force density or "
                         "rest length: unstressed, l0 = l")
    bad = np.flatnonzero(~bar & ~(l0 > 0))
    if bad.size:
        j = int(bad[0])
        raise StructureError(
            f"rest length of {label(j)} would be {l0[j]:.6g} m: its stiffness "
            f"{kappa[j]:.6g} N/m does not exceed its force density {sigma[j]:.6g} N/m (2.7); "
            "give a stiffer string (with_stiffness) or less prestress")
    bad = np.flatnonzero(~bar & ~(kappa > 0))
    if bad.size:
        j = int(bad[0])
        raise StructureError(f"stiffness of {label(j)} is {kappa[j]:.6g} N/m; strings need "
                             "a positive stiffness")


def _rigid_bars(sigma: np.ndarray, kappa: np.ndarray, l0: np.ndarray, steel: _Steel,
                lengths: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """(stiffness, rest length) recorded for the rigid bars: as the structure says where
    known, else E A / l and unstressed at l."""
    with np.errstate(invalid="ignore", divide="ignore"):
        kb = np.where(np.isfinite(kappa[:k]) & (kappa[:k] > 0), kappa[:k],
                      (steel.E * steel.area / lengths)[:k])
        lb = np.where(np.isfinite(l0[:k]) & (l0[:k] > 0), l0[:k],
                      np.where(np.isfinite(sigma[:k]), lengths[:k] * (1.0 - sigma[:k] / kb),
                               lengths[:k]))
    return kb, np.where(lb > 0, lb, lengths[:k])


def member_data(props: MemberProperties, lengths: np.ndarray, n_bars: int, still: np.ndarray,
                defaults: str, label: Any, notes: list[str]) -> MemberData:
    """The member data of the rod model from the elastic law's, with the defaults.

    Parameters
    ----------
    props : MemberProperties
        The member data the elastic law resolves (force density, stiffness, rest
        length, mass, area, Young's modulus, density), members bars first.
    lengths : numpy.ndarray, shape (members,)
        Member lengths (m).
    n_bars : int
        The number of bars (the first ``n_bars`` members).
    still : numpy.ndarray of bool, shape (bars,)
        The bars fixed at both ends (no rods: their mass is never used).
    defaults : {"steel", "unit", "none"}
        Data for members without: steel rods and wires (:data:`DEFAULT_BAR_RADIUS`,
        :data:`DEFAULT_STRING_RADIUS`), 1 kg and 1 N/m, or an error.
    label : callable
        ``label(j)`` names member j in messages.
    notes : list of str
        Gains the defaults and assumptions applied.

    The string masses are the given ones (or rho A l), else the defaults (steel
    wires of DEFAULT_STRING_RADIUS, or 1 kg), NaN under ``defaults="none"``:
    only point masses use them (``point_share``).

    Raises
    ------
    StructureError
        Missing data under ``defaults="none"``; a rod without a positive mass;
        a string without a positive stiffness or rest length.
    """
    k, m = n_bars, lengths.size
    kappa = props.stiffness.copy()
    l0 = props.rest_length.copy()
    mass = props.mass.copy()
    radius = np.where(np.arange(m) < k, DEFAULT_BAR_RADIUS, DEFAULT_STRING_RADIUS)
    steel = _Steel(
        np.where(np.isfinite(props.youngs_modulus), props.youngs_modulus, STEEL.youngs_modulus),
        np.where(np.isfinite(props.density), props.density, STEEL.density),
        np.where(np.isfinite(props.area), props.area, np.pi * radius ** 2))
    bar = np.arange(m) < k
    _bar_masses(mass, bar, still, steel, lengths, defaults, label, notes)
    _string_law(props, kappa, l0, bar, steel, lengths, defaults, label, notes)
    strings_mass = np.where(np.isfinite(mass[k:]), mass[k:], 0.0)
    if np.any(strings_mass > 0):
        notes.append(f"string masses ({float(strings_mass.sum()):.6g} kg) ignored except at "
                     "point masses: strings are massless (assumption b of Chapter 5)")
    # what a point mass would get from each string (used only at nodes on no rod)
    point_share = mass[k:].copy()
    if defaults == "steel":
        point_share = np.where(np.isfinite(point_share), point_share,
                               (steel.rho * steel.area * lengths)[k:])
    elif defaults == "unit":
        point_share = np.where(np.isfinite(point_share), point_share, 1.0)
    kb, lb = _rigid_bars(props.force_density, kappa, l0, steel, lengths, k)
    return MemberData(mass[:k].copy(), kappa[k:].copy(), l0[k:].copy(), point_share,
                      np.concatenate([kb, kappa[k:]]), np.concatenate([lb, l0[k:]]),
                      np.concatenate([mass[:k], strings_mass]))


def with_statics_prestress(s: Structure, notes: list[str]) -> Structure:
    """The structure with the LP prestress of the statics (Sec. 2.6), or unchanged.

    Only a class-1 structure with strings and neither force densities nor rest
    lengths takes it; without an admissible prestress a note says why.
    """
    if not (s.n_strings and s.force_density is None and s.rest_length is None
            and s.class_k == 1):
        return s
    from ..statics.feasibility import prestress as lp

    result = lp(s)
    if not result.feasible:
        notes.append("no force densities or rest lengths given, and the statics finds no "
                     f"admissible prestress ({result.status}): strings unstressed, l0 = l")
        return s
    notes.append("no force densities or rest lengths given: the prestress of tenseg.prestress "
                 "(LP, largest |force density| 1 N/m, with the structure's loads and "
                 "supports) sets the rest lengths, (2.7)")
    return s.with_force_density(result.force_density)


def gravity_vector(gravity: Any, d: int) -> np.ndarray:
    """The gravitational acceleration (d,): None/False none, True standard, a magnitude
    along -z (-y in the plane), or a vector."""
    if gravity is None or gravity is False:
        return np.zeros(d)
    if gravity is True:
        gravity = STANDARD_GRAVITY
    if np.ndim(gravity) == 0:
        g = check_real("gravity", gravity, low=0.0,
                       hint="magnitude in m/s^2, pointing along -z (-y in the plane)")
        v = np.zeros(d)
        v[-1] = -g
        return v
    try:
        v = np.array(gravity, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise StructureError(f"gravity must be None, a magnitude or a vector of {d} numbers; "
                             f"got {gravity!r}") from None
    if v.shape != (d,) or not np.all(np.isfinite(v)):
        raise StructureError(f"gravity = {gravity!r} must be a finite vector of {d} numbers "
                             f"(m/s^2) in this {d}-D structure")
    return v


def constant_forces(Psi: sp.csr_matrix, W: np.ndarray, m: np.ndarray, f: np.ndarray,
                    mp: np.ndarray, gravity: np.ndarray) -> np.ndarray:
    r"""The constant generalized forces :math:`\mathbf F_{\mathbf Q}^T` (2k + p, d), flat.

    :math:`\boldsymbol\Psi^T\mathbf W^T` (5.21) plus gravity: :math:`m_j\mathbf g` on
    :math:`\mathbf r_j`, :math:`f_j\mathbf g` on :math:`\mathbf b_j` (the gradient of
    :math:`-\mathbf g^T(m_j\mathbf r_j + f_j\mathbf b_j)`), :math:`m_p\mathbf g` on a point
    mass.
    """
    k = m.size
    FQ0m = np.asarray(Psi.T @ W.T)
    FQ0m[:k] += m[:, None] * gravity
    FQ0m[k:2 * k] += f[:, None] * gravity
    FQ0m[2 * k:] += mp[:, None] * gravity
    return FQ0m.ravel()


def force_notes(W: np.ndarray, fixed_nodes: np.ndarray, damping: float, gravity: np.ndarray,
                points: int, notes: list[str]) -> None:
    """Notes on the loads at fixed nodes, the string damping and gravity (beyond the book)."""
    if (W[:, fixed_nodes] != 0).any():
        notes.append("loads on fixed nodes (on no rod) are carried by their supports")
    if damping:
        notes.append(f"linear string damping c = {damping:g} N s/m on taut strings (beyond the "
                     "book)")
    if gravity.any():
        notes.append(f"gravity {gravity.tolist()} m/s^2 on the rods"
                     + (" and point masses" if points else "") + " (beyond the book)")
