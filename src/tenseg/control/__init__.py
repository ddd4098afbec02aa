r"""Closed-loop control of class-1 tensegrity structures (Chapter 6).

The strings' force densities :math:`\mathbf u \ge \mathbf 0` are the inputs
(6.6)-(6.7), which makes the dynamics of Chapter 5 affine in them (6.10); a
quadratic Lyapunov function V (6.12)-(6.14) about a target equilibrium and
the condition :math:`\mathbf f^T\mathbf u = \beta + \delta V` (6.22) give
:math:`V(t) = V(0)e^{-\delta t}` (Theorem 6.1), with the inputs of least 1-, 2-
or infinity-norm in closed form (Lemma 6.2).

- :mod:`~tenseg.control.affine`: :class:`AffineDynamics`, B(q) (6.9) and (6.10);
- :mod:`~tenseg.control.rest_length`: :func:`rest_lengths`, l0 = ||s|| (1 - u/kappa);
- :mod:`~tenseg.control.lyapunov`: :class:`LyapunovWeights`, :class:`LyapunovDesign`
  (V, (6.14) checked, beta, f, gamma, a of (6.19)-(6.21));
- :mod:`~tenseg.control.allocation`: :func:`minimal_inputs` (Lemma 6.2, the floor u_min);
- :mod:`~tenseg.control.target`: the checks before a run (rod constraints, the
  target an equilibrium: :func:`equilibrium_inputs`);
- :mod:`~tenseg.control.law`: :class:`LyapunovController` and what it does when
  infeasible;
- :mod:`~tenseg.control.closed_loop`: :class:`ClosedLoop`, a model that
  :func:`tenseg.dynamics.simulate` integrates with RK4 or adaptively;
- :mod:`~tenseg.control.run`: :func:`control`, the entry point, and
  :func:`batch_controllers`, laws with per-copy gains for
  :func:`tenseg.dynamics.simulate_batch`;
- :mod:`~tenseg.control.result`: :class:`ControlResult` (V(t), u(t), gamma(t), ...,
  ``.plot()``, ``.save()``) and :func:`load_control`;
- :mod:`~tenseg.control.sequence`: :func:`follow`, a sequence of targets in turn
  (shape trajectories, beyond the book);
- :mod:`~tenseg.control.mujoco_plant`: :func:`run_mujoco`, the same law on the
  structure's MuJoCo model (beyond the book);
- :mod:`~tenseg.control.book`: Examples 6.1 and 6.2;
- the ``tenseg control`` command is :mod:`tenseg.cli.control`.

>>> from tenseg.control import example_6_1
>>> run = example_6_1().run(t=1.0)
>>> bool(run.all_feasible), bool(abs(run.V[-1] / run.V_expected[-1] - 1) < 1e-6)
(True, True)
"""

from .affine import AffineDynamics as AffineDynamics
from .allocation import NORMS as NORMS
from .allocation import Allocation as Allocation
from .allocation import minimal_inputs as minimal_inputs
from .book import B_D_6_1 as B_D_6_1
from .book import ControlProblem as ControlProblem
from .book import example as example
from .book import example_6_1 as example_6_1
from .book import example_6_2 as example_6_2
from .closed_loop import ClosedLoop as ClosedLoop
from .errors import ControlError as ControlError
from .errors import InfeasibleControlError as InfeasibleControlError
from .law import ON_INFEASIBLE as ON_INFEASIBLE
from .law import ControlStep as ControlStep
from .law import LyapunovController as LyapunovController
from .lyapunov import LyapunovDesign as LyapunovDesign
from .lyapunov import LyapunovTerms as LyapunovTerms
from .lyapunov import LyapunovWeights as LyapunovWeights
from .mujoco_plant import run_mujoco as run_mujoco
from .rest_length import RestLengths as RestLengths
from .rest_length import rest_lengths as rest_lengths
from .result import CONTROL_PLOTS as CONTROL_PLOTS
from .result import ControlResult as ControlResult
from .result import load_control as load_control
from .run import batch_controllers as batch_controllers
from .run import control as control
from .sequence import ControlSequence as ControlSequence
from .sequence import follow as follow
from .target import equilibrium_inputs as equilibrium_inputs

__all__ = [
    "B_D_6_1",
    "CONTROL_PLOTS",
    "NORMS",
    "ON_INFEASIBLE",
    "AffineDynamics",
    "Allocation",
    "ClosedLoop",
    "ControlError",
    "ControlProblem",
    "ControlResult",
    "ControlSequence",
    "ControlStep",
    "InfeasibleControlError",
    "LyapunovController",
    "LyapunovDesign",
    "LyapunovTerms",
    "LyapunovWeights",
    "RestLengths",
    "batch_controllers",
    "control",
    "equilibrium_inputs",
    "example",
    "example_6_1",
    "example_6_2",
    "follow",
    "load_control",
    "minimal_inputs",
    "rest_lengths",
    "run_mujoco",
]
