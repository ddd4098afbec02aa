"""The errors of the control package: a bad design or target, and an infeasible step.

Both are :class:`~tenseg.errors.TensegError`, so the command line prints them
as one line and exits with status 2.
"""

from __future__ import annotations

from ..errors import SolverError, StructureError

__all__ = ["ControlError", "InfeasibleControlError"]


class ControlError(StructureError):
    """A control problem that cannot be posed as given: the model, the target, the weights.

    The message says which check fails and by how much (a target that is no
    equilibrium for any admissible input, weights that are not positive
    definite (6.14), a rate delta <= 0, an unknown norm ...).
    """


class InfeasibleControlError(SolverError):
    """No string input satisfies (6.22) at some instant: gamma <= 0 in Lemma 6.2 (6.25).

    Raised by the ``on_infeasible="raise"`` policy.

    Attributes
    ----------
    t : float
        The time (s) of the infeasible evaluation.
    margin : float
        :math:`\\gamma = \\max_i \\alpha^{-1}v_i` there (<= 0).
    """

    def __init__(self, message: str, *, t: float, margin: float) -> None:
        super().__init__(message)
        self.t = t
        self.margin = margin
