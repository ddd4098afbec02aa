r"""The closed loop as a model that :func:`tenseg.dynamics.simulate` integrates unchanged.

:class:`ClosedLoop` wraps a :class:`~tenseg.dynamics.RodModel` and a
:class:`~tenseg.control.law.LyapunovController`: its right-hand side is (6.10)
with the law's inputs at every evaluation,

.. math:: \dot{\mathbf x} = \mathbf k(\mathbf x) - \mathbf l(\mathbf x)\,\mathbf u(\mathbf x)

(the state-space form of the proof of Theorem 6.1, book line 4241), so that
the fixed-step :class:`~tenseg.dynamics.RK4` and the adaptive
:class:`~tenseg.dynamics.Adaptive` integrators run it as any model
(:class:`~tenseg.dynamics.integrate.SimulationModel`).  What the integrators
record of it: the nodes and rod coordinates of the rod model, the string
forces :math:`u_i\|\mathbf s_i\|` (N), "slack" for a string whose input is 0,
and the energies without a string term (the strings are actuators, with no
fixed rest length: no stored energy is counted; kinetic and gravity as the
rod model has them).
"""

from __future__ import annotations

import numpy as np

from ..dynamics import Energy, RodModel
from .law import ControlStep, LyapunovController

__all__ = ["ClosedLoop"]


class ClosedLoop:
    """A rod model under a controller, with the methods :func:`~tenseg.dynamics.simulate` calls.

    Parameters
    ----------
    model : RodModel
        The plant (its strings' own rest lengths are not used: the inputs
        are the force densities).
    controller : LyapunovController
        Built on the same model.
    """

    def __init__(self, model: RodModel, controller: LyapunovController) -> None:
        self.model = model
        self.controller = controller
        self.dynamics = controller.dynamics
        law = (f"closed loop: Lyapunov law of Theorem 6.1, delta = {controller.delta:g} 1/s, "
               f"least {controller.norm}-norm inputs of Lemma 6.2, u >= u_min (largest "
               f"{float(controller.u_min.max()):g} N/m), on infeasible: "
               f"{controller.on_infeasible}")
        self.notes = (*model.notes, law)
        self._last_u: np.ndarray | None = None

    @property
    def n_state(self) -> int:
        return int(self.model.n_state)

    def initial_state(self) -> np.ndarray:
        return self.model.initial_state()

    def inputs(self, t: float, x: np.ndarray, *, record: bool = False) -> ControlStep:
        """The law at (t, x), by default without logging (for recording and plots)."""
        return self.controller.step(t, x, record=record)

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        step, terms = self.controller.evaluate(t, x)
        self._last_u = step.u
        return self.controller.fused.rhs(x, terms, step.u)

    def evaluation(self) -> _LoopRun:
        """The right-hand side a run steps: RK4 takes the slack flags of a step's start from
        its first stage instead of evaluating the law once more at every step."""
        return _LoopRun(self)

    def last_slack(self) -> np.ndarray | None:
        """Strings without input at the most recent :meth:`rhs` call (for RK4's bookkeeping)."""
        return None if self._last_u is None else np.asarray(self._last_u <= 0.0)

    def string_tensions(self, x: np.ndarray) -> np.ndarray:
        u = self.inputs(np.nan, x).u
        return u * np.linalg.norm(self.dynamics.kinematics(x).St, axis=1)

    def slack(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.inputs(np.nan, x).u <= 0.0)

    def energy(self, x: np.ndarray) -> Energy:
        e = self.model.energy(x)
        return Energy(e.kinetic, 0.0, e.gravity, e.kinetic + e.gravity)

    def nodes(self, x: np.ndarray) -> np.ndarray:
        return self.model.nodes(x)

    def rod_coordinates(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.model.rod_coordinates(x)

    def unit_error(self, x: np.ndarray) -> float:
        return float(self.model.unit_error(x))

    def project(self, x: np.ndarray) -> np.ndarray:
        return self.model.project(x)


class _LoopRun:
    """The evaluation of one run of a closed loop (:func:`tenseg.dynamics.simulate` asks a
    model for one): its ``rhs`` and the slack flags of the inputs of the last call."""

    __slots__ = ("last_slack", "model", "rhs")

    def __init__(self, loop: ClosedLoop) -> None:
        self.model = loop
        self.rhs = loop.rhs
        self.last_slack = loop.last_slack
