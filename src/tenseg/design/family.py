"""One design family described by one record: what ``tenseg design FAMILY`` runs and checks.

A :class:`Family` names the design function of a family of Chapters 3 and 4
(``tbar_design``), its cross-validation against the general machinery
(``check_tbar``, ``tenseg design tbar --verify``), the generator of
:mod:`tenseg.topologies` it builds with and the memory that building,
solving and sizing its structure takes per member.  Each family module
defines its record (``tenseg.design.tbar.FAMILY``); :mod:`tenseg.design.families`
gathers them into :data:`~tenseg.design.families.FAMILIES`.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from contextlib import AbstractContextManager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .._progress import reporting, stage
from ..errors import StructureError

if TYPE_CHECKING:
    from ..structure import Structure
    from .result import DesignResult
    from .verification import DesignCheck

__all__ = ["WORK", "Family", "keyword_options"]

#: What a family's work is, for the memory messages (:func:`tenseg.resources.spending`).
WORK = "to build, solve and size"


def keyword_options(func: Callable[..., Any]) -> tuple[str, ...]:
    """The keyword parameters of ``func``, in signature order (a family's options)."""
    return tuple(p.name for p in inspect.signature(func).parameters.values()
                 if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD))


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


@dataclass(frozen=True)
class Family:
    """A design family of Chapters 3 and 4: its design, its check, its generator and its cost.

    Attributes
    ----------
    name : str
        The name ``tenseg design`` takes (``"tbar"``, ``"prism-column"``).
    summary : str
        One line on what the family designs, with the book's section.
    design : callable
        ``<family>_design(**options) -> DesignResult``: the closed-form design,
        whose keyword names are the command-line options (``alpha_deg`` is
        ``--alpha-deg``).
    check : callable or None
        ``check_<family>(**parameters) -> DesignCheck``: the closed form
        against the built, solved and sized structure (``--verify``); None for
        a family without one.
    generator : callable or None
        The generator of :mod:`tenseg.topologies` the design builds its
        structure with (None: the family builds none).
    work_bytes_per_member : float or callable
        Peak memory of building, solving and sizing the family's structure,
        bytes per member, measured with ``tests/test_resources.py`` (the
        sparse factorisation of the equilibrium dominates); or a function of
        the generator's arguments giving it.  The generators' memory checks
        use it (:func:`tenseg.resources.spending`) before anything is
        allocated.
    """

    name: str
    summary: str
    design: Callable[..., DesignResult]
    check: Callable[..., DesignCheck] | None
    generator: Callable[..., Structure] | None
    work_bytes_per_member: float | Callable[[Mapping[str, Any]], float]

    @property
    def options(self) -> tuple[str, ...]:
        """The keyword options of the design function, in signature order."""
        return keyword_options(self.design)

    @property
    def check_options(self) -> tuple[str, ...]:
        """The keyword options of the check (empty without a check)."""
        return () if self.check is None else keyword_options(self.check)

    def work_cost(self) -> AbstractContextManager[None]:
        """A context in which the structures built are estimated at this family's work."""
        from ..resources import spending

        return spending(self.work_bytes_per_member, WORK)

    def run(self, *, progress: Callable[[str], None] | None = None,
            **options: Any) -> DesignResult:
        """The design with keyword ``options``; an option it does not take is named.

        ``progress``, when given, is called with the name of each stage as it
        starts: ``"build"`` (the closed forms and, where it is built, the
        structure), then for a built structure ``"solve"`` (each load case)
        and ``"size"``.
        """
        allowed = self.options
        unknown = [k for k in options if k not in allowed]
        if unknown:
            raise StructureError(
                f"design {self.name} has no option {', '.join(_flag(k) for k in unknown)}; its "
                f"options: {', '.join(_flag(k) for k in allowed)}")
        with reporting(progress), self.work_cost():
            stage("build")
            return self.design(**options)

    def verify(self, *, progress: Callable[[str], None] | None = None,
               **parameters: Any) -> DesignCheck:
        """The cross-validation with the given design parameters.

        ``progress`` as in :meth:`run`, with the stages ``"build"``,
        ``"solve"``, ``"size"`` and ``"compare"``.
        """
        if self.check is None:
            raise StructureError(f"design {self.name} has no check")
        with reporting(progress), self.work_cost():
            stage("build")
            return self.check(**parameters)

    def plot(self, ax: Any = None, **options: Any) -> Any:
        """The family's figure: its design with ``options`` drawn by :mod:`tenseg.plot`.

        The mass ratio over the complexity with the optimum marked (the
        figure of a :class:`~tenseg.design.result.DesignResult`); returns the
        matplotlib axes.
        """
        from ..plot import plot_result

        return plot_result(self.run(**options), ax)
