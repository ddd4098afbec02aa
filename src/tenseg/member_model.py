r"""The member model the commands assume for member data a structure does not give.

A structure made by a generator, or read from a file, often gives only its
geometry and a *pattern* of force densities (a self-stress scaled so that its
largest :math:`|\sigma|` is 1 N/m), with no stiffness, rest length, material or
cross-section.  Statics needs stiffnesses, dynamics needs masses and rest
lengths, an export needs both.  Every command (``analyze``, ``simulate``,
``export``, ``view``) fills the gaps with one :class:`MemberModel`, the same
for all of them, and prints what it assumed.

The default, :data:`DEFAULT_MEMBERS`:

- **material**: steel as in the book (:data:`tenseg.STEEL`: :math:`\rho` =
  7862 kg/m^3, E = 2.06e11 Pa, yield strength 6.9e8 Pa; book line 1614);
- **sections**: solid bars of radius 10 mm, strings of radius 1 mm;
- **prestress level**: the force densities scaled so that the most stressed
  string carries :data:`DEFAULT_PRESTRESS_LEVEL` (30 %) of its yield strength.
  A steel string then starts at a strain of about 1e-3, so that it stays taut
  under the default perturbation of ``tenseg simulate`` and under ordinary
  motions, and is far from yielding.

Rules, member by member (what the structure gives always wins):

1. A member without a material gets the model's; without a section (when the
   structure has none), the model's radius for its kind.  The stiffness then
   follows from the elastic law, :math:`\kappa = EA/l^0` (:mod:`tenseg.elastic`),
   and the mass is :math:`\rho A l`.
2. ``stiffness`` (N/m), when given, is the stiffness of every member that has
   none of its own, in place of :math:`EA/l^0` (rigid bars of the dynamics
   ignore it).
3. The prestress level: when no string of the structure has a stiffness,
   rest length, material or section of its own, no ``stiffness`` is given and
   the structure is unloaded, nothing ties the level of its force densities to
   its members, so they are scaled by one factor :math:`c > 0` so that
   :math:`\max_{\text{strings}} \sigma_k l_k / A_k = f\,\bar\sigma`
   (f the level, :math:`\bar\sigma` the yield strength).  A common factor
   keeps a self-stress a self-stress (:math:`A\,c\gamma = 0`).  Force
   densities tied to member data, or carrying loads, are used as they are;
   ``prestress_level=None`` (``--prestress-level given``) keeps them as given
   in any case.
4. A structure with neither force densities nor rest lengths takes the
   prestress of :func:`tenseg.prestress` (the LP of Sec. 2.6) as its pattern
   when asked to (``lp_when_missing``); the commands that need a prestress do.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import StructureError
from .materials import STEEL, Material, check_constant, check_material, material_named
from .sections import Sections
from .structure import Structure, as_structure

__all__ = ["DEFAULT_BAR_RADIUS", "DEFAULT_MEMBERS", "DEFAULT_PRESTRESS_LEVEL",
           "DEFAULT_STRING_RADIUS", "MIN_PRESTRESS_LEVEL", "AssumedMembers", "MemberModel"]

#: Radius (m) of the solid bars the member model assumes.
DEFAULT_BAR_RADIUS = 0.01
#: Radius (m) of the strings the member model assumes.
DEFAULT_STRING_RADIUS = 0.001
#: Stress of the most stressed string as a fraction of its yield strength.
DEFAULT_PRESTRESS_LEVEL = 0.3


#: Smallest prestress level: below it the force densities leave the range tenseg computes in.
MIN_PRESTRESS_LEVEL = 1e-12


def _positive(name: str, value: object, hint: str) -> float:
    # the bound and messages of every positive constant (tenseg.materials.check_constant):
    # refused here, before any product can overflow
    return check_constant(name, value, hint)


@dataclass(frozen=True)
class AssumedMembers:
    """What :meth:`MemberModel.apply` returns: the completed structure and what was assumed.

    Attributes
    ----------
    structure : Structure
        The structure with materials, sections, stiffnesses and force densities
        filled in where it had none.
    notes : tuple of str
        One sentence per assumption, for the summaries of the commands.
    scale : float
        The factor the force densities were multiplied by (1: not scaled).
    force_density : numpy.ndarray or None
        The force densities the model settled on (the given or chosen ones,
        scaled), None when there are none.
    """

    structure: Structure
    notes: tuple[str, ...]
    scale: float = 1.0
    force_density: np.ndarray | None = None


@dataclass(frozen=True)
class MemberModel:
    r"""Materials, radii, stiffness and prestress level for members without data of their own.

    Parameters
    ----------
    material : Material
        For every member without a material (default steel, book line 1614).
    bar_radius, string_radius : float
        Radii (m) of the solid sections of bars and strings, for a structure
        without sections.
    prestress_level : float or None
        Stress of the most stressed string as a fraction of its yield strength,
        in (0, 1]; ``None`` keeps the force densities as given (see the module
        notes, rule 3).
    stiffness : float or None
        Axial stiffness :math:`\kappa` (N/m) of every member without one, in
        place of :math:`E A / l^0`.

    Examples
    --------
    >>> from tenseg.topologies import regular_prism
    >>> done = DEFAULT_MEMBERS.apply(regular_prism())
    >>> s = done.structure
    >>> stress = s.force_density * s.lengths / s.sections.area
    >>> round(float(stress[s.n_bars:].max() / STEEL.yield_strength), 12)
    0.3
    """

    material: Material = STEEL
    bar_radius: float = DEFAULT_BAR_RADIUS
    string_radius: float = DEFAULT_STRING_RADIUS
    prestress_level: float | None = DEFAULT_PRESTRESS_LEVEL
    stiffness: float | None = None

    def __post_init__(self) -> None:
        check_material("material", self.material)  # its constants are in range (Material)
        object.__setattr__(self, "bar_radius",
                           _positive("bar radius", self.bar_radius, "m"))
        object.__setattr__(self, "string_radius",
                           _positive("string radius", self.string_radius, "m"))
        if self.prestress_level is not None:
            f = _positive("prestress level", self.prestress_level,
                          "the most stressed string's stress over its yield strength")
            if f > 1:
                raise StructureError(
                    f"prestress level must be at most 1 (the yield strength); got {f:g}")
            if f < MIN_PRESTRESS_LEVEL:
                raise StructureError(f"prestress level must be at least "
                                     f"{MIN_PRESTRESS_LEVEL:g} of the yield strength; got {f:g}")
            object.__setattr__(self, "prestress_level", f)
        if self.stiffness is not None:
            object.__setattr__(self, "stiffness",
                               _positive("stiffness", self.stiffness, "kappa of (2.6), N/m"))

    @classmethod
    def from_options(cls, *, material: str | Material | None = None,
                     bar_radius: float | None = None, string_radius: float | None = None,
                     prestress_level: float | str | None = None,
                     stiffness: float | None = None) -> MemberModel:
        """The default model with the options that are given (the command-line options).

        ``material`` may be a name (``"steel"``, ``"name:rho,E,yield"``);
        ``prestress_level="given"`` keeps the force densities as given.
        """
        mat = (DEFAULT_MEMBERS.material if material is None else
               material if isinstance(material, Material) else material_named(material))
        level: float | None = DEFAULT_MEMBERS.prestress_level
        if isinstance(prestress_level, str):
            if prestress_level.strip().lower() != "given":
                raise StructureError(
                    f"prestress level must be a fraction of the yield strength in (0, 1] or "
                    f"'given'; got {prestress_level!r}")
            level = None
        elif prestress_level is not None:
            level = prestress_level
        return cls(material=mat,
                   bar_radius=DEFAULT_BAR_RADIUS if bar_radius is None else bar_radius,
                   string_radius=DEFAULT_STRING_RADIUS if string_radius is None
                   else string_radius,
                   prestress_level=level, stiffness=stiffness)

    def describe(self) -> str:
        """One line: ``steel (rho 7862 kg/m^3, E 2.06e+11 Pa, yield 6.9e+08 Pa), ...``."""
        m = self.material
        level = ("force densities as given" if self.prestress_level is None else
                 f"prestress {100 * self.prestress_level:g} % of yield in the most stressed "
                 "string")
        kappa = "" if self.stiffness is None else f", stiffness {self.stiffness:g} N/m"
        return (f"{m.name} (rho {m.density:g} kg/m^3, E {m.youngs_modulus:g} Pa, yield "
                f"{m.yield_strength:g} Pa), bars of radius {1e3 * self.bar_radius:g} mm, "
                f"strings of radius {1e3 * self.string_radius:g} mm{kappa}, {level}")

    def apply(self, structure: Structure, *, lp_when_missing: bool = True,
              force_density: np.ndarray | None = None) -> AssumedMembers:
        r"""The structure completed by this model (module notes, rules 1-4).

        Parameters
        ----------
        structure : Structure
        lp_when_missing : bool
            Take the prestress LP's force densities (:func:`tenseg.prestress`)
            when the structure has neither force densities nor rest lengths.
        force_density : array_like (m,), optional
            Force densities to use in place of the structure's (a caller that
            has chosen them already, e.g. ``tenseg analyze --prestress lp``).

        Returns
        -------
        AssumedMembers

        Raises
        ------
        StructureError
            When the completed data contradict the elastic law (2.6), e.g. a
            ``stiffness`` not above a string's force density (negative rest
            length, (2.7)).
        """
        s = as_structure(structure)
        notes: list[str] = []
        # rule 3 needs to know whether the strings' own data fix the level
        given = _own_data(s)
        tied = any(bool(g[s.n_bars:].any()) for g in given.values())
        sigma = None if force_density is None else np.asarray(force_density, dtype=float)
        if sigma is None and s.force_density is None and s.rest_length is None and s.n_strings \
                and lp_when_missing:
            sigma = _lp_pattern(s, notes)
        changes: dict[str, object] = {}
        materials = self._materials(s, ~given["materials"], changes, notes)
        sections = self._sections(s, changes, notes)
        self._stiffness_option(s, ~given["stiffness"], changes, notes)
        pattern = sigma if sigma is not None else (
            None if s.force_density is None else np.asarray(s.force_density, dtype=float))
        scale = 1.0
        if pattern is not None and self.prestress_level is not None:
            scale, sigma = self._prestress_level(s, pattern, sigma, tied, materials, sections,
                                                 notes)
        if sigma is not None and s.rest_length is None:
            changes["force_density"] = sigma
        done = s.replace(**changes) if changes else s
        return AssumedMembers(done, tuple(notes), scale, sigma if sigma is not None else pattern)

    def _materials(self, s: Structure, filled: np.ndarray, changes: dict[str, object],
                   notes: list[str]) -> tuple[Material | None, ...]:
        """Rule 1: the model's material for the members without one (``filled``)."""
        m = s.n_members
        materials: tuple[Material | None, ...] = (
            s.materials if s.materials is not None else (None,) * m)
        if filled.any():
            materials = tuple(self.material if x is None else x for x in materials)
            changes["materials"] = materials
            notes.append(f"{_count(int(filled.sum()), 'member')} without a material: "
                         f"{self.material.name} (rho {self.material.density:g} kg/m^3, "
                         f"E {self.material.youngs_modulus:g} Pa, yield "
                         f"{self.material.yield_strength:g} Pa)")
        return materials

    def _sections(self, s: Structure, changes: dict[str, object], notes: list[str]
                  ) -> Sections:
        """Rule 1: solid sections of the model's radii when the structure has none."""
        if s.sections is not None:
            return s.sections
        m, k = s.n_members, s.n_bars
        radius = np.where(np.arange(m) < k, self.bar_radius, self.string_radius)
        sections = Sections(radius, np.zeros(m))
        changes["sections"] = sections
        notes.append(f"no sections given: solid bars of radius {1e3 * self.bar_radius:g} "
                     f"mm, strings of radius {1e3 * self.string_radius:g} mm")
        return sections

    def _stiffness_option(self, s: Structure, missing: np.ndarray, changes: dict[str, object],
                          notes: list[str]) -> None:
        """Rule 2: the ``stiffness`` option for the members without a stiffness (``missing``)."""
        if self.stiffness is None:
            return
        if missing.any():
            kappa = (np.full(s.n_members, np.nan) if s.stiffness is None
                     else np.asarray(s.stiffness, dtype=float).copy())
            kappa[missing] = self.stiffness
            changes["stiffness"] = kappa
            notes.append(f"stiffness {self.stiffness:g} N/m for "
                         f"{_count(int(missing.sum()), 'member')} without one")

    def _prestress_level(self, s: Structure, pattern: np.ndarray, sigma: np.ndarray | None,
                         tied: bool, materials: tuple[Material | None, ...],
                         sections: Sections, notes: list[str]
                         ) -> tuple[float, np.ndarray | None]:
        """Rule 3: the force densities scaled to the prestress level, where nothing fixes it.

        Returns the scale and the force densities (``sigma`` when not scaled).
        """
        assert self.prestress_level is not None  # the caller applies the level only then
        loaded = s.loads is not None and bool(np.any(np.asarray(s.loads)))
        if tied:
            return 1.0, sigma  # the strings' own data fix the level: nothing is assumed
        if self.stiffness is not None:
            notes.append("force densities as given: the stiffness option fixes their level "
                         "(the prestress level applies to E A / l0 of the material)")
            return 1.0, sigma
        if loaded:
            notes.append("force densities as given: the structure is loaded, and a scaled "
                         "state would no longer carry its loads")
            return 1.0, sigma
        k, on_strings = s.n_bars, slice(s.n_bars, s.n_members)
        a = sections.area
        # every member has a material now (rule 1)
        fy = np.array([x.yield_strength if x is not None else np.nan
                       for x in materials], dtype=float)
        stress = pattern * s.lengths / a
        ratio = stress[on_strings] / fy[on_strings]
        peak = float(np.max(ratio, initial=0.0))
        if not peak > 0:
            return 1.0, sigma
        j = k + int(np.argmax(ratio))
        scale = self.prestress_level / peak
        notes.append(f"force densities scaled by {scale:.6g} (prestress level): "
                     f"the most stressed string, {s.member_label(j)}, at "
                     f"{100 * self.prestress_level:g} % of its yield strength "
                     f"({self.prestress_level * float(fy[j]):.4g} Pa)")
        return scale, pattern * scale


def _own_data(s: Structure) -> dict[str, np.ndarray]:
    """Which members give their stiffness, rest length, material and section themselves."""
    m = s.n_members

    def own(name: str) -> np.ndarray:
        v = getattr(s, name)
        if v is None:
            return np.zeros(m, dtype=bool)
        if name == "materials":
            return np.array([x is not None for x in v], dtype=bool)
        if name == "sections":
            return np.ones(m, dtype=bool)
        return np.isfinite(np.asarray(v, dtype=float))

    return {name: own(name) for name in ("stiffness", "rest_length", "materials", "sections")}


def _lp_pattern(s: Structure, notes: list[str]) -> np.ndarray | None:
    """Rule 4: the prestress LP's force densities (:func:`tenseg.prestress`), when feasible."""
    from .statics.feasibility import prestress as lp

    result = lp(s)
    if result.feasible:
        notes.append("no force densities or rest lengths given: the prestress of the "
                     "LP (tenseg.prestress, Sec. 2.6) is the pattern")
        return np.asarray(result.force_density, dtype=float)
    notes.append(f"no force densities or rest lengths given, and the prestress LP "
                 f"finds none ({result.status}): the strings are unstressed")
    return None


def _count(n: int, what: str) -> str:
    return f"{n} {what}" + ("" if n == 1 else "s")


#: The member model of every command: steel, bars of 10 mm, strings of 1 mm, prestress
#: 30 % of yield in the most stressed string (see the module notes).
DEFAULT_MEMBERS = MemberModel()
