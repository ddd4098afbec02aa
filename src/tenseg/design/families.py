"""The design families of Chapters 3 and 4 by name: what ``tenseg design FAMILY`` runs.

:data:`FAMILIES` is the registry: one :class:`~tenseg.design.family.Family`
record per family, each defined by its family module
(``tenseg.design.tbar.FAMILY``) and gathered here.  :func:`design` runs a
family's design by name and checks its options; the design function's keyword
names are the command-line options (``alpha_deg`` is ``--alpha-deg``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from contextlib import AbstractContextManager
from types import MappingProxyType
from typing import Any

from ..errors import StructureError
from . import clothesline, column, dbar, michell, plate, prism, selfsimilar, tbar
from .family import WORK, Family
from .result import DesignResult

__all__ = ["DEFAULT_WORK_BYTES_PER_MEMBER", "FAMILIES", "design", "design_function",
           "family_options", "work_cost"]

#: The families by name, in the order ``tenseg design`` lists them.
FAMILIES: Mapping[str, Family] = MappingProxyType({record.name: record for record in (
    tbar.FAMILY, dbar.FAMILY, selfsimilar.FAMILY, prism.FAMILY, column.FAMILY, plate.FAMILY,
    clothesline.FAMILY, michell.FAMILY)})

#: The work per member charged for a name that is not a family (bytes).
DEFAULT_WORK_BYTES_PER_MEMBER = 5000.0


def _record(family: str) -> Family:
    """The record of ``family``; an unknown name lists the known ones."""
    try:
        return FAMILIES[family]
    except KeyError:
        raise StructureError(f"no design family {family!r}; known: "
                             f"{', '.join(FAMILIES)}") from None


def work_cost(family: str) -> AbstractContextManager[None]:
    """A context in which the structures built are estimated at the work of ``family``."""
    if family in FAMILIES:
        return FAMILIES[family].work_cost()
    from ..resources import spending

    return spending(DEFAULT_WORK_BYTES_PER_MEMBER, WORK)


def design_function(family: str) -> Callable[..., DesignResult]:
    """The ``<family>_design`` function of a family name (see :data:`FAMILIES`)."""
    return _record(family).design


def family_options(family: str) -> list[str]:
    """The keyword options of a family's design function, in signature order."""
    return list(_record(family).options)


def design(family: str, *, progress: Callable[[str], None] | None = None,
           **options: Any) -> DesignResult:
    """Run the design of ``family`` with keyword options; unknown options are named.

    ``progress``, when given, is called with the name of each stage as it
    starts: ``"build"`` (the closed forms and, where it is built, the
    structure), then for a built structure ``"solve"`` (each load case) and
    ``"size"`` (the command line shows them as a progress bar).

    Examples
    --------
    >>> r = design("tbar", eps=0.05, alpha_deg=15.0, n=2, build=False)
    >>> r.family, r.n
    ('tbar', 2)
    """
    return _record(family).run(progress=progress, **options)
