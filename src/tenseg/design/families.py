"""The design families of Chapter 3 by name: what ``tenseg design FAMILY`` runs.

Each family module provides ``<family>_design(...) -> DesignResult`` whose
keyword names are the command-line options (``alpha_deg`` is
``--alpha-deg``); :func:`design` finds it by name and checks the options.
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable
from typing import Any

from .._progress import reporting, stage
from ..errors import StructureError
from .result import DesignResult

__all__ = ["FAMILIES", "WORK_BYTES_PER_MEMBER", "design", "design_function", "family_options",
           "work_cost"]

#: family -> (module, function, summary)
FAMILIES: dict[str, tuple[str, str, str]] = {
    "tbar": ("tbar", "tbar_design", "T-Bar columns, planar or 3-D (Sec. 3.2)"),
    "dbar": ("dbar", "dbar_design", "D-Bar columns, planar or 3-D (Sec. 3.3)"),
    "box": ("selfsimilar", "box_design", "unit-self-similar Box columns (Sec. 3.4.1, (3.48))"),
    "prism": ("prism", "prism_design", "regular minimal prism under compression (Sec. 3.6.2)"),
    "prism-column": ("column", "prism_column_design",
                     "unit-self-similar prism columns (Sec. 3.7)"),
    "plate": ("plate", "plate_design", "three-bar tensegrity plates (Sec. 3.8)"),
    "clothesline": ("clothesline", "clothesline_design",
                    "the clothesline of Fig. 1.7 (Chapter 1)"),
    "michell": ("michell", "michell_design",
                "Michell topologies under a bending load (Chapter 4)"),
}


#: family -> the peak memory of building, solving and sizing its structure, bytes per
#: member, measured with ``tests/test_resources.py`` (the sparse factorisation of the
#: equilibrium dominates: the plate's hexagonal grid fills it most; a D-Bar's nodes join
#: 2N bars, so its fill grows with N).  The generators' checks use it (tenseg.resources)
#: before anything is allocated.
WORK_BYTES_PER_MEMBER: dict[str, float | Callable[[Any], float]] = {
    "tbar": 1200.0,
    # with many bars at a node (large N) the dense blocks of the factorisation dominate:
    # the solve's own estimate (tenseg.resources.normal_matrix_bytes) sees them
    "dbar": 1500.0,
    "box": 1000.0,
    "prism": 2000.0,
    "prism-column": 1200.0,
    "plate": 5500.0,
    "clothesline": 3000.0,
    "michell": 2200.0,
}


def work_cost(family: str) -> Any:
    """A context in which the structures built are estimated at the work of ``family``."""
    from ..resources import spending

    return spending(WORK_BYTES_PER_MEMBER.get(family, 5000.0), "to build, solve and size")


def design_function(family: str) -> Callable[..., DesignResult]:
    """The ``<family>_design`` function of a family name (see :data:`FAMILIES`)."""
    try:
        module, name, _ = FAMILIES[family]
    except KeyError:
        raise StructureError(f"no design family {family!r}; known: "
                             f"{', '.join(FAMILIES)}") from None
    func: Callable[..., DesignResult] = getattr(
        importlib.import_module(f"{__package__}.{module}"), name)
    return func


def family_options(family: str) -> list[str]:
    """The keyword options of a family's design function, in signature order."""
    sig = inspect.signature(design_function(family))
    return [p.name for p in sig.parameters.values()
            if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)]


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
    func = design_function(family)
    allowed = family_options(family)
    unknown = [k for k in options if k not in allowed]
    if unknown:
        raise StructureError(
            f"design {family} has no option {', '.join('--' + _cli(k) for k in unknown)}; its "
            f"options: {', '.join('--' + _cli(k) for k in allowed)}")
    with reporting(progress), work_cost(family):
        stage("build")
        return func(**options)


def _cli(name: str) -> str:
    return name.replace("_", "-")
