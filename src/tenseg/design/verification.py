r"""Cross-validation of the closed forms against the general machinery (Chapter 3).

Every closed-form mass of Chapter 3 is a claim about a structure: build it with
the generator, solve each design load case with the general equilibrium solver
(:func:`~tenseg.statics.solve_member_forces`), size every member for its largest
force over the cases (:func:`~tenseg.design.sizing.size_members`), sum the
masses, and the total must equal the formula.  Each family's record
(:class:`~tenseg.design.family.Family`) names its check; :func:`verify_design`
runs one by name (the CLI's ``tenseg design FAMILY --verify``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .._progress import stage
from ..errors import StructureError
from ..results import Result

__all__ = ["DesignCheck", "check_options", "verify_design"]


@dataclass(frozen=True, eq=False)
class DesignCheck(Result):
    """A closed-form mass compared with the mass of the built, solved and sized structure.

    Attributes
    ----------
    family : str
    parameters : dict
        The design parameters checked.
    closed_form : float
        The formula's mass (or mass ratio).
    numerical : float
        The same quantity from the general machinery.
    relative_difference : float
        ``|numerical - closed_form| / |closed_form|``.
    rtol : float
        Agreement asked for.
    agrees : bool
        ``relative_difference <= rtol``.
    note : str
        Why a difference is expected (a closed form that drops a term), or "".
    residuals : tuple of float
        Relative equilibrium residual of each load case solved.
    members : int
        Members of the built structure.
    cases : int
        Load cases solved.
    quantity : str
        What is compared: ``"mass (kg)"`` or ``"mass ratio"`` (mass over the
        mass of the reference design).
    """

    family: str
    parameters: dict[str, Any]
    closed_form: float
    numerical: float
    relative_difference: float
    rtol: float
    agrees: bool
    note: str
    residuals: tuple[float, ...]
    members: int
    cases: int
    quantity: str = "mass (kg)"

    @classmethod
    def compare(cls, family: str, parameters: dict[str, Any], *, closed_form: float,
                numerical: float, residuals: Any = (), members: int = 0, cases: int = 0,
                rtol: float = 1e-9, note: str = "", quantity: str = "mass (kg)"
                ) -> DesignCheck:
        """Build the check from the two numbers."""
        stage("compare")
        cf, nu = float(closed_form), float(numerical)
        if not (math.isfinite(cf) and math.isfinite(nu)) or cf == 0:
            raise StructureError(f"{family}: cannot compare closed form {cf!r} with numerical "
                                 f"{nu!r}; both must be finite and the closed form nonzero")
        rel = abs(nu - cf) / abs(cf)
        return cls(family=family, parameters=dict(parameters), closed_form=cf, numerical=nu,
                   relative_difference=rel, rtol=float(rtol), agrees=rel <= rtol, note=note,
                   residuals=tuple(float(r) for r in residuals), members=int(members),
                   cases=int(cases), quantity=quantity)

    def summary(self) -> str:
        """One line: the two masses, their difference and the verdict."""
        verdict = "agrees" if self.agrees else "differs"
        line = (f"{self.family} {self.quantity}: closed form {self.closed_form:.10g}, built "
                f"and sized {self.numerical:.10g}, relative difference "
                f"{self.relative_difference:.2e} ({verdict}, rtol {self.rtol:g}; "
                f"{self.cases} cases, {self.members} members)")
        return line + (f" -- {self.note}" if self.note else "")


def verify_design(name: str, *, progress: Callable[[str], None] | None = None,
                  **parameters: Any) -> DesignCheck:
    """Run the cross-validation of family ``name`` with the given design parameters.

    The check of the family's record (:data:`~tenseg.design.families.FAMILIES`).
    ``progress``, when given, is called with the name of each stage as it
    starts: ``"build"``, ``"solve"`` (each load case), ``"size"`` and
    ``"compare"`` (the command line shows them as a progress bar).

    Raises
    ------
    StructureError
        For an unknown family (listing the known ones) or bad parameters.
    """
    from .families import FAMILIES  # the registry imports the families, which import this

    record = FAMILIES.get(name)
    if record is None or record.check is None:
        known = sorted(k for k, f in FAMILIES.items() if f.check is not None)
        raise StructureError(f"no design check {name!r}; known: {', '.join(known)}")
    return record.verify(progress=progress, **parameters)


def check_options(name: str) -> list[str]:
    """The keyword options the check of family ``name`` takes ([] when it has no check)."""
    from .families import FAMILIES  # the registry imports the families, which import this

    record = FAMILIES.get(name)
    return [] if record is None else list(record.check_options)
