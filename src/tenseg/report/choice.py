r"""Which force densities and stiffnesses an analysis uses (the rules of :mod:`tenseg.report`).

:func:`choose_force_density` picks the structure's own force densities or the
prestress LP's; :func:`apply_members` completes the structure by a member model
(:mod:`tenseg.member_model`); :func:`choose_stiffness` picks the stiffnesses
:math:`\kappa_k` (given, from the materials, the ``stiffness`` option or the
default :data:`DEFAULT_STIFFNESS_RATIO` times the largest :math:`|\sigma|`), and
:func:`model_stiffness` names the member model's stiffness option as their
source.  Each returns the numbers with the facts :mod:`tenseg.report.text`
words as their source.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import StructureError
from ..structure import Structure

if TYPE_CHECKING:
    from ..member_model import MemberModel
    from ..statics.feasibility import PrestressResult

__all__ = ["DEFAULT_STIFFNESS_RATIO", "ForceDensityChoice", "MemberData", "StiffnessChoice",
           "apply_members", "check_stiffness_option", "choose_force_density", "choose_stiffness",
           "has_own_force_density", "lp_wanted", "model_stiffness"]

#: Without any stiffness, every member gets kappa = this times the largest ``|sigma|`` (1 N/m
#: without prestress): every rest length stays positive (kappa > sigma, 2.7), and the
#: verdict is that of any stiffness this much above the prestress.
DEFAULT_STIFFNESS_RATIO = 10.0

_PRESTRESS_CHOICES = ("given", "lp")


def check_stiffness_option(stiffness: float | None) -> float | None:
    """The ``stiffness`` argument as a float, refused unless a positive number of N/m."""
    if stiffness is None:
        return None
    value = float(stiffness)
    if not (math.isfinite(value) and value > 0):
        raise StructureError(f"stiffness must be a positive number of N/m; got {value!r}")
    return value


@dataclass(frozen=True)
class ForceDensityChoice:
    """The force densities analysed (``None``: none, analysed unstressed) and their origin.

    ``used`` is ``"given"``, ``"lp"`` or ``"none"``; ``origin`` says more:
    ``"structure"`` (its force densities), ``"elastic law"`` (from its rest
    lengths and stiffnesses, (2.6), as ``law`` tells), ``"lp"`` or ``"none"``.
    ``ignored_given``: the structure has force densities of its own, and the
    LP's were asked for instead.
    """

    sigma: np.ndarray | None
    used: str
    origin: str
    law: str = ""
    ignored_given: bool = False


def has_own_force_density(structure: Structure) -> bool:
    """Whether the structure gives force densities (or rest lengths with stiffnesses, (2.6))."""
    return structure.force_density is not None or \
        structure.member_properties.known("force_density")


def lp_wanted(structure: Structure, choice: str | None) -> bool:
    """Whether the analysis needs the prestress LP: asked for, or no force densities given.

    Raises
    ------
    StructureError
        An unknown ``choice``.
    """
    if choice is not None and choice not in _PRESTRESS_CHOICES:
        raise StructureError(f"prestress must be 'given' or 'lp'; got {choice!r}")
    return choice == "lp" or (choice is None and not has_own_force_density(structure))


def choose_force_density(structure: Structure, choice: str | None,
                         ps: PrestressResult | None) -> ForceDensityChoice:
    """The structure's own force densities (``"given"``) or the prestress LP's (``"lp"``).

    ``choice=None`` takes the structure's own where it has any; ``ps`` is the
    prestress LP's result, needed (and computed, :func:`lp_wanted`) only for ``"lp"``.

    Raises
    ------
    StructureError
        An unknown ``choice``, or ``"given"`` for a structure without force densities.
    """
    props = structure.member_properties
    has_given = has_own_force_density(structure)
    if choice is None:
        choice = "given" if has_given else "lp"
    if choice not in _PRESTRESS_CHOICES:
        raise StructureError(f"prestress must be 'given' or 'lp'; got {choice!r}")
    if choice == "given":
        if not has_given:
            raise StructureError(
                "the structure has no force densities of its own (nor rest lengths with "
                "stiffnesses): use the prestress LP (prestress='lp'; on the command line "
                "--prestress lp) or give force densities")
        if structure.force_density is not None:
            return ForceDensityChoice(np.asarray(structure.force_density, dtype=float).copy(),
                                      "given", "structure")
        return ForceDensityChoice(props.force_density.copy(), "given", "elastic law",
                                  law=props.sources["force_density"])
    if ps is None:
        raise StructureError("the prestress LP's force densities were asked for without its "
                             "result")
    if ps.feasible:
        return ForceDensityChoice(np.asarray(ps.force_density, dtype=float).copy(), "lp", "lp",
                                  ignored_given=has_given)
    return ForceDensityChoice(None, "none", "none", ignored_given=has_given)


@dataclass(frozen=True)
class MemberData:
    """The structure completed by a member model, and what the model did.

    ``force_density`` are the chosen ones at the model's prestress level
    (``scale`` times them), ``assumed`` the model's notes, ``own_stiffness``
    which members had a stiffness of their own before it.
    """

    structure: Structure
    force_density: np.ndarray | None
    scale: float = 1.0
    assumed: tuple[str, ...] = ()
    own_stiffness: np.ndarray | None = None


def apply_members(structure: Structure, members: MemberModel | None,
                  sigma: np.ndarray | None) -> MemberData:
    """Complete ``structure`` by the member model, to the force densities chosen.

    Without a model the structure is analysed with its own data only.
    """
    if members is None:
        return MemberData(structure, sigma)
    own = (np.zeros(structure.n_members, dtype=bool) if structure.stiffness is None
           else np.isfinite(np.asarray(structure.stiffness, dtype=float)))
    done = members.apply(structure, lp_when_missing=False, force_density=sigma)
    scale = 1.0
    if sigma is not None and done.force_density is not None:
        sigma = np.asarray(done.force_density, dtype=float).copy()
        scale = done.scale
    return MemberData(done.structure, sigma, scale, done.notes, own)


@dataclass(frozen=True)
class StiffnessChoice:
    """The stiffnesses :math:`\\kappa_k` analysed (N/m) and where they come from.

    ``used`` is ``"given"``, ``"materials"``, ``"option"``, ``"<base> and
    option"`` or ``"default"``.  ``base`` is where the members with a
    stiffness have it (``"given"``, ``"materials"``, or ``""``), ``materials``
    the materials' account of it; ``option`` (the stiffness option) or
    ``default`` (the default, scaled from the largest :math:`|\\sigma|`
    ``peak``) fills in ``filled`` members, ``every`` one of them or not.
    ``unused_option`` is a stiffness option no member needed.
    """

    kappa: np.ndarray
    used: str
    base: str = ""
    materials: str = ""
    option: Any = None
    filled: int = 0
    every: bool = False
    default: float | None = None
    peak: float = 0.0
    unused_option: float | None = None


def choose_stiffness(structure: Structure, value: float | None,
                     sigma: np.ndarray | None) -> StiffnessChoice:
    """The structure's stiffnesses, those missing filled by ``value`` or the default."""
    props = structure.member_properties
    if structure.stiffness is not None:
        kappa = np.asarray(structure.stiffness, dtype=float).copy()
        base, materials = "given", ""
    else:
        kappa = np.array(props.stiffness, dtype=float)
        known = bool(np.isfinite(kappa).any())
        base = "materials" if known else ""
        materials = props.sources["stiffness"] if known else ""
    missing = ~np.isfinite(kappa)
    filled, every = int(missing.sum()), bool(missing.all())
    if not missing.any():
        return StiffnessChoice(kappa, base, base, materials, unused_option=value)
    if value is not None:
        kappa[missing] = value
        return StiffnessChoice(kappa, "option" if every else f"{base} and option", base,
                               materials, option=value, filled=filled, every=every)
    peak = 0.0 if sigma is None else float(np.abs(sigma).max(initial=0.0))
    default = DEFAULT_STIFFNESS_RATIO * peak if peak > 0 else 1.0
    kappa[missing] = default
    return StiffnessChoice(kappa, "default", base, materials, filled=filled, every=every,
                           default=default, peak=peak)


def model_stiffness(choice: StiffnessChoice, members: MemberModel | None,
                    own: np.ndarray | None) -> StiffnessChoice:
    """The member model's stiffness option named as the source where it filled members in."""
    if members is None or members.stiffness is None or own is None or own.all():
        return choice
    every = not own.any()
    # the model wrote the option into the structure, so the choice saw it as given
    return replace(choice, used="option" if every else "given and option",
                   base="" if every else "given", option=members.stiffness,
                   filled=int((~own).sum()), every=every, default=None)
