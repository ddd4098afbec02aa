"""Dynamics of class-1 tensegrity systems (Chapter 5).

Rods in non-minimal coordinates q = (r, b), ||b|| = 1 (Sec. 5.2): the matrix
form (Q'' + Q Xi) M = F_Q of Theorem 5.1 for free rods, the constrained form
M(q) q'' + g = H f_q of (5.49)-(5.51) for rods pinned or sliding on planes and
lines (read from the structure's supports), strings with slack (5.18)-(5.20),
loads, gravity and string damping; fixed-step RK4 and adaptive integrators.

- :mod:`~tenseg.dynamics.rod`: rod mass distributions and the single-rod
  equations (Examples 5.1-5.2, (5.10)-(5.11), (5.26)-(5.32), (5.50), Lemma 5.1);
- :mod:`~tenseg.dynamics.model`: :func:`rod_model` builds a :class:`RodModel`
  from a :class:`~tenseg.Structure` in named stages:
  :mod:`~tenseg.dynamics.classify` (rod ends, point masses, fixed nodes),
  :mod:`~tenseg.dynamics.constraints` ((5.45)-(5.48)), :mod:`~tenseg.dynamics.maps`
  ((5.17), (5.42), the strings (5.18)) and :mod:`~tenseg.dynamics.forces` (member
  data, prestress, gravity, (5.21)); :mod:`~tenseg.dynamics.equations` evaluates
  the right-hand side (5.37), (5.49)-(5.51);
- :mod:`~tenseg.dynamics.integrate`: :func:`simulate` with :class:`RK4` or
  :class:`Adaptive` (SciPy's solve_ivp), or any integrator of the ``step``/``run``
  protocol of :mod:`~tenseg.dynamics.integrators`;
- :mod:`~tenseg.dynamics.fast`: :class:`CompiledRK4`, RK4 whose loop and fused
  right-hand side are compiled with numba (:mod:`~tenseg.dynamics.compiled`, on the
  arrays of :mod:`~tenseg.dynamics.packed`; the ``fast`` extra, else the numpy path), and
  :class:`CompiledRHS`, the compiled right-hand side with the rest lengths an argument;
- :mod:`~tenseg.dynamics.batch`: :func:`simulate_batch`, many copies (initial states,
  prestress levels, rest lengths, stiffness, damping, gravity, or models of one
  topology) in one call, a :class:`BatchResult` with a summary per copy;
- :mod:`~tenseg.dynamics.result`: :class:`SimulationResult` (histories,
  energies, slack events, ``.plot()``, ``.save()`` to ``.npz``) and
  :func:`load_simulation`;
- :mod:`~tenseg.dynamics.run`: :func:`simulation_run`, the run the ``tenseg
  simulate`` command prints (model, integration, energies) as a
  :class:`SimulationRun`; the command itself is :mod:`tenseg.cli.simulate`.

>>> from tenseg.topologies import class1_prism
>>> m = rod_model(class1_prism())
>>> r = simulate(m, 0.001, m.perturbed_state(1e-4), integrator=RK4(1e-4))
>>> r.steps, bool(r.unit_error.max() < 1e-9)
(10, True)
"""

from .batch import BatchResult as BatchResult
from .batch import simulate_batch as simulate_batch
from .fast import CompiledRHS as CompiledRHS
from .fast import CompiledRK4 as CompiledRK4
from .integrate import RK4 as RK4
from .integrate import Adaptive as Adaptive
from .integrate import simulate as simulate
from .model import DEFAULT_BAR_RADIUS as DEFAULT_BAR_RADIUS
from .model import DEFAULT_STRING_RADIUS as DEFAULT_STRING_RADIUS
from .model import STANDARD_GRAVITY as STANDARD_GRAVITY
from .model import Energy as Energy
from .model import RodConstraint as RodConstraint
from .model import RodModel as RodModel
from .model import rod_model as rod_model
from .result import ENERGY_COLUMNS as ENERGY_COLUMNS
from .result import SimulationResult as SimulationResult
from .result import load_simulation as load_simulation
from .rod import RodInertia as RodInertia
from .rod import RodMass as RodMass
from .rod import kinetic_matrix as kinetic_matrix
from .rod import lumped_rod as lumped_rod
from .rod import projection as projection
from .rod import skew as skew
from .rod import uniform_rod as uniform_rod
from .run import SimulationRun as SimulationRun
from .run import simulation_run as simulation_run

__all__ = [
    "DEFAULT_BAR_RADIUS",
    "DEFAULT_STRING_RADIUS",
    "ENERGY_COLUMNS",
    "RK4",
    "STANDARD_GRAVITY",
    "Adaptive",
    "BatchResult",
    "CompiledRHS",
    "CompiledRK4",
    "Energy",
    "RodConstraint",
    "RodInertia",
    "RodMass",
    "RodModel",
    "SimulationResult",
    "SimulationRun",
    "kinetic_matrix",
    "load_simulation",
    "lumped_rod",
    "projection",
    "rod_model",
    "simulate",
    "simulate_batch",
    "simulation_run",
    "skew",
    "uniform_rod",
]
