r"""The same law on a second plant: the structure's MuJoCo model in a loop (beyond the book).

The structure is exported by :func:`tenseg.export.to_mjcf` with
``actuated=True`` (``tenseg export --format mjcf --actuated``): every string
is a general actuator of force :math:`\kappa(c - \ell)`, pulling only, whose
control c is a rest length.  At every MuJoCo step the loop reads the node
positions and velocities from MuJoCo's state (the sites ``n<i>``), builds the
rod state :math:`(\mathbf q, \dot{\mathbf q})` with
:meth:`~tenseg.dynamics.RodModel.initial_state`, evaluates the law of
Theorem 6.1 and Lemma 6.2 (:class:`~tenseg.control.law.LyapunovController`)
and holds the inputs over the next step: actuator i gets the gain
:math:`\kappa_i = u_i` and the control (rest length) 0, so that its force is
:math:`-u_i\ell_i(t)`, the string force :math:`\mathbf t_i = -u_i\mathbf s_i` of (6.7)
with the force density held (a string of rest length
:math:`\ell_i(1 - u_i/\kappa_i)` for a fixed :math:`\kappa_i`, (6.6), pulls the same at
the start of the step but not during it).  MuJoCo then steps (RK4).  Its rods
are rigid bodies with joints for the supports: a second implementation of the
plant, against which V(t) of tenseg's own run can be compared.  MuJoCo is an
optional dependency (``pip install mujoco``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from ..dynamics import RodModel
from .affine import AffineDynamics
from .closed_loop import ClosedLoop
from .errors import ControlError
from .law import LyapunovController, floor_inputs
from .lyapunov import LyapunovDesign, LyapunovWeights
from .result import ControlResult
from .run import record_run
from .target import equilibrium_inputs, resolve_state

__all__ = ["run_mujoco"]


class _Run(NamedTuple):
    """The fields of a run that :func:`~tenseg.control.run.record_run` reads."""

    times: np.ndarray
    states: np.ndarray
    nodes: np.ndarray
    rod_points: np.ndarray
    rod_vectors: np.ndarray
    unit_error: np.ndarray
    integrator: str
    steps: int
    rhs_calls: int
    wall_s: float


def _mujoco() -> Any:
    from .._optional import require

    return require("mujoco", "mujoco", "tenseg.control.run_mujoco")


def run_mujoco(model: RodModel, target: Any, *, x0: Any = None, t: float = 10.0,
               dt: float = 1e-4, delta: float = 1.0, norm: Any = 2,
               weights: LyapunovWeights | None = None, u_min: Any = 0.0, band: float = 0.0,
               on_infeasible: str = "raise", save_every: int = 100,
               progress: Callable[[float], Any] | None = None) -> ControlResult:
    r"""Run the law of Theorem 6.1 against the MuJoCo model of the structure (module notes).

    Parameters
    ----------
    model : RodModel
        The structure (its rod masses; the strings are the actuators).
    target, x0
        As for :func:`~tenseg.control.control`; x0 must be at rest.
    t, dt : float
        The end time and MuJoCo's RK4 step (s).
    delta, norm, weights, u_min, band, on_infeasible
        The law's settings, as for :func:`~tenseg.control.control`.
    save_every : int
        Keep every ``save_every``-th step.
    progress : callable, optional
        ``progress(fraction)``.

    Returns
    -------
    ControlResult
        The run as :func:`~tenseg.control.control` records one (V, inputs,
        margin, ... at every ``save_every``-th step), its integrator naming MuJoCo.

    Raises
    ------
    ControlError
        As :func:`~tenseg.control.control`, and for an initial state that moves.
    MissingDependencyError
        Without MuJoCo.
    """
    mj = _mujoco()
    from ..export import to_mjcf

    dyn = AffineDynamics(model)
    nq = dyn.n_coordinates
    x_d = resolve_state(model, target, "the target")
    start = resolve_state(model, model.initial_state() if x0 is None else x0,
                          "the initial state")
    if np.any(start[nq:]):
        raise ControlError("the MuJoCo run starts at rest: give an initial state without "
                           "velocities")
    floor = floor_inputs(u_min, dyn.n_strings)
    design = LyapunovDesign(dyn, x_d[:nq], weights)
    u_d = equilibrium_inputs(dyn, x_d, floor)
    law = LyapunovController(design, delta=delta, norm=norm, u_min=floor, band=band,
                             on_infeasible=on_infeasible, u_passive=u_d)
    s = model.structure.replace(nodes=model.nodes(start))
    # the stiffness only sizes MuJoCo's step check: the gains are set at every step
    xml = to_mjcf(s, stiffness=1.0, rod_mass=model.masses, actuated=True, integrator="RK4",
                  timestep=dt)
    plant = mj.MjModel.from_xml_string(xml)
    data = mj.MjData(plant)
    reader = _StateReader(mj, plant, data, model)
    m = dyn.n_strings
    steps = math.ceil(t / dt - 1e-9)
    times, states = [], []
    began = time.perf_counter()
    for k in range(steps + 1):
        x = reader.state()
        step = law.step(k * dt, x)
        if k % save_every == 0 or k == steps:
            times.append(k * dt)
            states.append(x)
        if k == steps:
            break
        # force u (0 - l): the force density u held over the step
        plant.actuator_gainprm[:m, 0] = step.u
        plant.actuator_biasprm[:m, 1] = -step.u
        data.ctrl[:m] = 0.0
        mj.mj_step(plant, data)
        if progress is not None and k % max(1, steps // 100) == 0:
            progress(k / steps)
    wall = time.perf_counter() - began
    X = np.array(states)
    coords = [model.rod_coordinates(x) for x in X]
    run = _Run(np.array(times), X, np.array([model.nodes(x) for x in X]),
               np.array([c[0] for c in coords]), np.array([c[1] for c in coords]),
               np.array([model.unit_error(x) for x in X]),
               f"MuJoCo {mj.__version__} RK4(dt={dt:g}), inputs held over each step",
               steps, 4 * steps, wall)
    loop = ClosedLoop(model, law)
    loop.notes = (*loop.notes, "plant: the MuJoCo model of tenseg.export.to_mjcf(actuated=True)"
                  ", the force densities held over each MuJoCo step")
    return record_run(loop, run, x_d, u_d)


class _StateReader:
    """The rod state of MuJoCo's data: node sites' positions and velocities, (q, qdot)."""

    def __init__(self, mj: Any, plant: Any, data: Any, model: RodModel) -> None:
        self.mj, self.plant, self.data, self.model = mj, plant, data, model
        n = model.structure.n_nodes
        self.ids = [mj.mj_name2id(plant, mj.mjtObj.mjOBJ_SITE, f"n{i}") for i in range(n)]
        self.vel = np.zeros(6)
        self.d = model.dim

    def state(self) -> np.ndarray:
        mj, plant, data, d = self.mj, self.plant, self.data, self.d
        mj.mj_kinematics(plant, data)
        mj.mj_comPos(plant, data)
        nodes = np.array([data.site_xpos[i][:d] for i in self.ids]).T
        rates = np.empty_like(nodes)
        for col, i in enumerate(self.ids):
            mj.mj_objectVelocity(plant, data, mj.mjtObj.mjOBJ_SITE, i, self.vel, 0)
            rates[:, col] = self.vel[3:3 + d]  # [angular, linear] in the world frame
        return self.model.initial_state(nodes, rates)
