r"""The elastic law of a member: one rule tying force density, stiffness and rest length.

A linear member k (Sec. 2.3) of axial stiffness :math:`\kappa_k`, rest length
:math:`l^0_k` and length :math:`l_k = \|\mathbf m_k\|` carries the force density

.. math:: \sigma_k = \kappa_k\,(1 - l^0_k / l_k)  \qquad (2.6)

(a string shorter than its rest length is slack, :math:`\sigma_k = 0`), and a
member of Young's modulus :math:`E`, cross-section area :math:`A` and density
:math:`\rho` has

.. math:: \kappa_k = E A / l^0_k, \qquad \text{mass}_k = \rho A l_k .

Precedence (what :func:`resolve_members` does, member by member):

1. Values given in the structure are used as given.
2. A stiffness that is not given comes from :math:`E A / l^0` when the member
   has a material and a section: with the rest length given, or, when only the
   force density is given, from :math:`\kappa = E A / l + \sigma` (the value for
   which :math:`E A/l^0` and (2.6) agree); with neither, :math:`E A / l` (the
   member unstressed at its current length).
3. (2.6) then ties :math:`\sigma`, :math:`\kappa`, :math:`l^0`: two known give
   the third (:math:`l^0 = l(1 - \sigma/\kappa)` (2.7),
   :math:`\kappa = \sigma l / (l - l^0)`).
4. A mass that is not given is :math:`\rho A l`.

When all three of :math:`\sigma, \kappa, l^0` are given (or the rest length
and the force density of a member with a material and section), they must
satisfy (2.6) to rounding (:data:`LAW_RTOL`); otherwise the structure is
rejected with an error naming the member.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .errors import StructureError
from .kernels import force_density_law
from .materials import Material

__all__ = ["LAW_RTOL", "MemberProperties", "material_arrays", "resolve_members"]

#: Relative tolerance of the check that given sigma, kappa and l0 satisfy (2.6):
#: ``|sigma - kappa (1 - l0/l)| <= LAW_RTOL (|kappa| + |sigma|)``.  Values written by
#: tenseg round-trip exactly; 1e-9 leaves room for values computed elsewhere.
LAW_RTOL = 1e-9

_FIX = ("give two of force density, stiffness and rest length (the third follows from "
        "(2.6)), or values that agree")


@dataclass(frozen=True, eq=False)
class MemberProperties:
    """The member data of a structure after the elastic law (see the module notes).

    Every array has one entry per member (bars first) and ``nan`` where the
    value is unknown.

    Attributes
    ----------
    force_density, stiffness, rest_length, mass : numpy.ndarray, shape (m,)
        sigma (N/m, tension positive), kappa (N/m), l0 (m), kg.
    area, youngs_modulus, density, yield_strength : numpy.ndarray, shape (m,)
        From the sections and materials.
    sources : dict
        How each quantity was obtained, e.g. ``{"stiffness": "E A / l0"}``.
    """

    force_density: np.ndarray
    stiffness: np.ndarray
    rest_length: np.ndarray
    mass: np.ndarray
    area: np.ndarray
    youngs_modulus: np.ndarray
    density: np.ndarray
    yield_strength: np.ndarray
    sources: dict[str, str] = field(default_factory=dict)
    label: Callable[[int], str] | None = field(default=None, repr=False)

    def known(self, name: str) -> bool:
        """True when ``name`` is known for every member."""
        return bool(np.all(np.isfinite(getattr(self, name))))

    def require(self, name: str, how: str = "") -> np.ndarray:
        """The array ``name`` when every member has it; else a StructureError naming one."""
        arr = getattr(self, name)
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            k = int(bad[0])
            who = self.label(k) if self.label is not None else f"member {k}"
            what = name.replace("_", " ")
            raise StructureError(
                f"{what} of {who} is unknown ({bad.size} of {arr.size} members have none)"
                + (f"; {how}" if how else ""))
        return arr

    def to_dict(self) -> dict[str, object]:
        """Plain-Python summary; unknown values are ``None``."""
        def lst(a: np.ndarray) -> list[float | None]:
            return [float(v) if np.isfinite(v) else None for v in a]

        return {name: lst(getattr(self, name)) for name in (
            "force_density", "stiffness", "rest_length", "mass", "area")} | {
            "sources": dict(self.sources)}


def material_arrays(materials: Sequence[Material | None] | None, m: int
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(E, rho, yield strength) per member, ``nan`` where a member has no material.

    ``materials`` has one entry per member (bars first), or is ``None``.
    """
    if materials is None:
        nan = np.full(m, np.nan)
        return nan, nan, nan
    table: dict[int, int] = {}
    props: list[tuple[float, float, float]] = [(np.nan, np.nan, np.nan)]
    idx = np.empty(m, dtype=np.intp)
    # one pass over the tuple to index it; the arrays are then gathered at once
    for k, mat in enumerate(materials):
        if mat is None:
            idx[k] = 0
            continue
        key = id(mat)
        if key not in table:
            table[key] = len(props)
            props.append((mat.youngs_modulus, mat.density, mat.yield_strength))
        idx[k] = table[key]
    P = np.array(props)[idx]
    return P[:, 0].copy(), P[:, 1].copy(), P[:, 2].copy()


def resolve_members(length: np.ndarray, is_bar: np.ndarray, *,
                    force_density: np.ndarray | None = None,
                    stiffness: np.ndarray | None = None,
                    rest_length: np.ndarray | None = None,
                    mass: np.ndarray | None = None,
                    area: np.ndarray | None = None,
                    youngs_modulus: np.ndarray | None = None,
                    density: np.ndarray | None = None,
                    yield_strength: np.ndarray | None = None,
                    label: Callable[[int], str] | None = None) -> MemberProperties:
    """Apply the precedence of the module notes to the given member data.

    Arrays are per member (bars first); material arrays may hold ``nan``
    for members without a material.  ``label(k)`` names member k in errors.
    The stages are the rules of the module notes: the stiffness (rules 1-2),
    the law (2.6) tying sigma, kappa and l0 (rule 3), the mass (rule 4).

    Raises
    ------
    StructureError
        When given values contradict (2.6), naming the first member.
    """
    m = length.size
    nan = np.full(m, np.nan)
    src: dict[str, str] = {}
    A = nan if area is None else area
    E = nan if youngs_modulus is None else youngs_modulus
    rho = nan if density is None else density
    s = nan.copy() if force_density is None else force_density.astype(float)
    r = nan.copy() if rest_length is None else rest_length.astype(float)
    k = _stiffness(stiffness, E * A, length, s, r, force_density is not None,
                   rest_length is not None, src)
    for name, given in (("force_density", force_density), ("rest_length", rest_length)):
        if given is not None:
            src[name] = "given"
    if force_density is not None and rest_length is not None:
        _check_law(k, s, r, length, is_bar, stiffness is not None, label, src)
    elif force_density is not None:
        r = _rest_length_law(k, s, length, src)
    elif rest_length is not None:
        s = _force_density_law(k, r, length, is_bar, src)
    ms = _mass(mass, rho, A, length, src)
    for name in ("force_density", "stiffness", "rest_length", "mass"):
        src.setdefault(name, "unknown")
    return MemberProperties(
        force_density=s, stiffness=k, rest_length=r, mass=ms, area=A.copy(),
        youngs_modulus=E.copy(), density=rho.copy(),
        yield_strength=nan.copy() if yield_strength is None else yield_strength.copy(),
        sources=src, label=label)


def _part(text: str, count: int, m: int) -> str:
    """A source, with the share of the members it applies to when not all."""
    return text if count == m else f"{text} for {count} of {m} members"


def _stiffness(stiffness: np.ndarray | None, EA: np.ndarray, length: np.ndarray,
               s: np.ndarray, r: np.ndarray, has_sigma: bool, has_l0: bool,
               src: dict[str, str]) -> np.ndarray:
    """Rules 1-2: the given stiffness, else E A / l0 where a material and section give E A."""
    if stiffness is not None:
        src["stiffness"] = "given"
        return stiffness.astype(float)
    m = length.size
    k = np.full(m, np.nan)
    has_ea = np.isfinite(EA)
    n_ea = int(np.count_nonzero(has_ea))
    if n_ea:
        if has_l0:
            k[has_ea] = EA[has_ea] / r[has_ea]
            src["stiffness"] = _part("E A / l0", n_ea, m)
        elif has_sigma:
            k[has_ea] = EA[has_ea] / length[has_ea] + s[has_ea]
            src["stiffness"] = _part("E A / l + sigma (E A / l0 with l0 from (2.6))", n_ea, m)
        else:
            k[has_ea] = EA[has_ea] / length[has_ea]
            src["stiffness"] = _part("E A / l (unstressed at the current length)", n_ea, m)
    return k


def _check_law(k: np.ndarray, s: np.ndarray, r: np.ndarray, length: np.ndarray,
               is_bar: np.ndarray, k_given: bool, label: Callable[[int], str] | None,
               src: dict[str, str]) -> None:
    """Rule 3 with sigma and l0 given: kappa from (2.6) where unknown, and the law checked.

    ``k`` is completed in place where neither a given stiffness nor E A set it.
    """
    m = length.size
    check = np.isfinite(k)
    if not k_given:
        # kappa from sigma and l0 where no E A gave it
        free = ~check & (length != r)
        k[free] = s[free] * length[free] / (length[free] - r[free])
        if np.any(free):
            src["stiffness"] = _part("sigma l / (l - l0), from (2.6)",
                                     int(np.count_nonzero(np.isfinite(k))), m)
    law = force_density_law(k, r, length, is_bar)
    tol = LAW_RTOL * (np.abs(k) + np.abs(s))
    bad = np.flatnonzero(check & ~(np.abs(law - s) <= tol))
    if bad.size:
        j = int(bad[0])
        who = label(j) if label is not None else f"member {j}"
        how = "given" if k_given else "E A / l0"
        raise StructureError(
            f"{who}: force density {s[j]:.6g} N/m disagrees with the elastic law (2.6): "
            f"stiffness {k[j]:.6g} N/m ({how}) and rest length {r[j]:.6g} m give "
            f"{law[j]:.6g} N/m at length {length[j]:.6g} m; {_FIX}", path=("members", j))


def _rest_length_law(k: np.ndarray, s: np.ndarray, length: np.ndarray,
                     src: dict[str, str]) -> np.ndarray:
    """Rule 3 with sigma given: l0 = l (1 - sigma / kappa) (2.7) where kappa is known."""
    k_known = np.isfinite(k)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(k_known, length * (1.0 - s / k), np.nan)
    if np.any(k_known):
        src["rest_length"] = _part("(2.7): l (1 - sigma / kappa)",
                                   int(np.count_nonzero(k_known)), length.size)
    return r


def _force_density_law(k: np.ndarray, r: np.ndarray, length: np.ndarray, is_bar: np.ndarray,
                       src: dict[str, str]) -> np.ndarray:
    """Rule 3 with l0 given: sigma = kappa (1 - l0 / l) (2.6) where kappa is known."""
    k_known = np.isfinite(k)
    s = np.where(k_known, force_density_law(k, r, length, is_bar), np.nan)
    if np.any(k_known):
        src["force_density"] = _part("(2.6): kappa (1 - l0 / l)",
                                     int(np.count_nonzero(k_known)), length.size)
    return s


def _mass(mass: np.ndarray | None, rho: np.ndarray, A: np.ndarray, length: np.ndarray,
          src: dict[str, str]) -> np.ndarray:
    """Rule 4: the given masses, else rho A l where a material and section give it."""
    if mass is not None:
        src["mass"] = "given"
        return mass.astype(float)
    ms = rho * A * length
    n_m = int(np.count_nonzero(np.isfinite(ms)))
    if n_m:
        src["mass"] = _part("rho A l", n_m, ms.size)
    return ms
