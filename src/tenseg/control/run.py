r"""One closed-loop run: check the problem, integrate the closed loop, record what the law did.

:func:`control` is the entry point: it builds (6.10) for the model, checks
the initial state and the target (rod constraints; the target an
equilibrium for some :math:`\mathbf u_d \ge \mathbf u_{\min}`), the weights (6.14),
:math:`\delta > 0` and the norm, and only then integrates the
:class:`~tenseg.control.closed_loop.ClosedLoop` with
:func:`tenseg.dynamics.simulate` (RK4 or adaptive, unchanged) and returns a
:class:`~tenseg.control.result.ControlResult`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..dynamics import RK4, Adaptive, RodModel, rod_model, simulate
from ..errors import SolverError
from ..structure import Structure
from .affine import AffineDynamics
from .allocation import check_norm
from .closed_loop import ClosedLoop
from .errors import ControlError
from .law import LyapunovController, floor_inputs
from .lyapunov import LyapunovDesign, LyapunovWeights
from .result import ControlResult
from .target import equilibrium_inputs, resolve_state

__all__ = ["batch_controllers", "control", "record_run"]


def control(model: RodModel | Structure, target: Any, *, x0: Any = None,
            t: float | tuple[float, float] = 10.0,
            delta: float = 1.0, norm: Any = 2, weights: LyapunovWeights | None = None,
            u_min: Any = 0.0, on_infeasible: str = "raise", band: float = 0.0,
            integrator: RK4 | Adaptive | None = None, save_every: int = 1,
            project: bool = False, max_unit_error: float = 1e-3,
            progress: Callable[[float], Any] | None = None) -> ControlResult:
    r"""Drive a structure from ``x0`` to the equilibrium ``target`` by the law of Theorem 6.1.

    Parameters
    ----------
    model : RodModel or Structure
        The plant (a Structure becomes ``rod_model(structure)``).  Its rods'
        masses matter; its strings' rest lengths do not (the inputs are the
        force densities), their stiffness only for :meth:`ControlResult.rest_lengths`.
    target : Structure, array_like
        The target :math:`\mathbf q_d`: the same structure with moved nodes, a
        node array (d, n), a configuration q or a state.
    x0 : optional
        The initial state, in the same forms (default: the model's structure at rest).
    t : float or (float, float)
        The end time (s), or the span (t0, t1).
    delta : float
        The decay rate of :math:`\dot V = -\delta V` (1/s), > 0.
    norm : {1, 2, "inf"}
        The norm of Lemma 6.2.
    weights : LyapunovWeights, optional
        X, Y, Z of (6.13) (default: the book's, I, I, 3/2 I).
    u_min : float or array_like (M,)
        The floor of the inputs (N/m, >= 0).
    on_infeasible : {"raise", "hold", "passive"}
        What an instant without admissible input does (:mod:`tenseg.control.law`).
    band : float
        Relative width in [0, 0.5] of the band that makes the 1- and inf-norm
        inputs continuous (0, the default, is the book's law; the 1-norm law
        slides between strings, which an adaptive integrator can follow only
        with a band, e.g. 1e-3).
    integrator : RK4 or Adaptive, optional
        Default ``Adaptive()`` (DOP853, rtol 1e-9, atol 1e-12).
    save_every, project, max_unit_error, progress
        As for :func:`~tenseg.dynamics.simulate`.

    Returns
    -------
    ControlResult

    Raises
    ------
    ControlError
        A model the law cannot take (point masses, damping), a target or
        initial state off the rod constraints or of another topology, a target
        that no admissible input holds (with the least residual), weights that
        are not positive definite, delta <= 0, an unknown norm.
    InfeasibleControlError
        With ``on_infeasible="raise"``: no admissible input at some instant
        (naming t and the margin).
    SolverError
        When the integration fails.
    """
    if isinstance(model, Structure):
        model = rod_model(model)
    (law,), x_d, u_d, start = _laws(model, target, [delta], norm, weights, u_min,
                                    on_infeasible, band, x0)
    loop = ClosedLoop(model, law)
    integrator = Adaptive() if integrator is None else integrator
    try:
        sim = simulate(loop, t, start, integrator=integrator, save_every=save_every,
                       project=project, max_unit_error=max_unit_error, progress=progress)
    except SolverError as exc:
        raise _explained(exc, law, integrator) from None
    return record_run(loop, sim, x_d, u_d)


def _laws(model: RodModel, target: Any, deltas: list[Any], norm: Any,
          weights: LyapunovWeights | None, u_min: Any, on_infeasible: str, band: float,
          x0: Any = None) -> tuple[list[LyapunovController], np.ndarray, np.ndarray,
                                   np.ndarray]:
    """One law of the target per delta (one design, one LP for the target's inputs), the
    target state, its equilibrium inputs and the initial state; every check before the
    LP."""
    dyn = AffineDynamics(model)
    check_norm(norm)
    floor = floor_inputs(u_min, dyn.n_strings)
    x_d = resolve_state(model, target, "the target")
    start = resolve_state(model, model.initial_state() if x0 is None else x0,
                          "the initial state")
    design = LyapunovDesign(dyn, x_d[:dyn.n_coordinates], weights)
    # the law's own checks (delta, norm, policy) before the LP of the target
    for delta in deltas:
        LyapunovController(design, delta=delta, norm=norm, u_min=floor, band=band,
                           on_infeasible="raise")
    u_d = equilibrium_inputs(dyn, x_d, floor)
    laws = [LyapunovController(design, delta=delta, norm=norm, u_min=floor,
                               on_infeasible=on_infeasible, u_passive=u_d, band=band)
            for delta in deltas]
    return laws, x_d, u_d, start


def batch_controllers(model: RodModel | Structure, target: Any, *, delta: Any,
                      norm: Any = 2, weights: LyapunovWeights | None = None,
                      u_min: Any = 0.0, on_infeasible: str = "raise",
                      band: float = 0.0) -> list[LyapunovController]:
    r"""The laws of Theorem 6.1 for one target with per-copy decay rates, for a batch.

    ``simulate_batch(model, t, controller=batch_controllers(model, target, delta=[...]))``
    runs copy k under the law of ``delta[k]``: the run of :func:`control` with that
    delta and RK4 (``integrator=RK4(dt)``), from the batch's start of copy k.

    Parameters
    ----------
    model : RodModel or Structure
        The plant of every copy.
    target : Structure, array_like
        The target :math:`\mathbf q_d` (as for :func:`control`).
    delta : float or array_like (B,)
        The decay rate of every copy (1/s, > 0), or one per copy.
    norm, weights, u_min, on_infeasible, band
        As for :func:`control`, the same for every copy.

    Returns
    -------
    list of LyapunovController
        One per copy (one design and one target LP shared).

    Raises
    ------
    ControlError
        As :func:`control` (a delta <= 0 names its value).
    """
    if isinstance(model, Structure):
        model = rod_model(model)
    deltas = np.atleast_1d(np.asarray(delta, dtype=object))
    if deltas.ndim != 1 or deltas.size == 0:
        raise ControlError(f"delta must be one number or one per copy; got shape "
                           f"{deltas.shape}")
    return _laws(model, target, list(deltas), norm, weights, u_min, on_infeasible, band)[0]


def _explained(exc: SolverError, law: LyapunovController, integrator: Any) -> SolverError:
    """The integrator's error, with the likely cause when the inputs switch discontinuously."""
    if getattr(exc, "t", None) is not None:  # an InfeasibleControlError says it all
        return exc
    if isinstance(integrator, Adaptive) and law.norm != "2" and law.band == 0:
        return SolverError(f"{exc}; the least {law.norm}-norm inputs of Lemma 6.2 switch "
                           "discontinuously between strings (and slide between them), which "
                           "an adaptive integrator follows only with tiny steps: give band = "
                           "1e-3 (--band), use RK4, or norm 2")
    return exc


def record_run(loop: ClosedLoop, sim: Any, x_d: np.ndarray, u_d: np.ndarray) -> ControlResult:
    """The ControlResult of a finished run (``sim``: a SimulationResult or its fields):
    the law re-evaluated at every saved state."""
    law, dyn = loop.controller, loop.dynamics
    nq = dyn.n_coordinates
    T, m = sim.times.size, dyn.n_strings
    V, margin, norms, err = (np.empty(T) for _ in range(4))
    feasible = np.empty(T, dtype=bool)
    U, lengths = np.empty((T, m)), np.empty((T, m))
    rods = np.empty((T, dyn.n_rods))
    held = law.u_min.copy()
    order = {"1": 1, "2": 2, "inf": np.inf}[law.norm]
    for i, (t, x) in enumerate(zip(sim.times, sim.states, strict=True)):
        kin = dyn.kinematics(x)
        step = law.step(float(t), x, record=False)
        u = step.u
        if step.feasible:
            held = u
        elif law.on_infeasible == "hold":
            u = held
        V[i], margin[i], feasible[i], U[i] = step.V, step.margin, step.feasible, u
        norms[i] = float(np.linalg.norm(u, ord=order))
        lengths[i] = np.linalg.norm(kin.St, axis=1)
        rods[i] = dyn.rod_forces(x, u, kin)
        err[i] = float(np.linalg.norm(x[:nq] - x_d[:nq]))
    s = loop.model.structure
    log = law.log
    stiffness = np.asarray(s.member_properties.stiffness[s.n_bars:], dtype=float)
    R_d, B_d = loop.model.rod_coordinates(x_d)
    return ControlResult(
        times=sim.times, states=sim.states, nodes=sim.nodes, rod_vectors=sim.rod_vectors,
        rod_points=sim.rod_points, V=V, inputs=U, forces=U * lengths, string_lengths=lengths,
        rod_forces=rods, margin=margin, feasible=feasible, input_norm=norms, error=err,
        unit_error=sim.unit_error, target=x_d[:nq].copy(), target_inputs=u_d,
        target_rod_vectors=B_d, target_rod_points=R_d,
        u_min=law.u_min.copy(), stiffness=stiffness,
        event_times=np.array(log.times, dtype=float),
        event_margins=np.array(log.margins, dtype=float), norm=law.norm,
        delta=float(law.delta), band=float(law.band), on_infeasible=law.on_infeasible,
        integrator=str(sim.integrator), steps=int(sim.steps), rhs_calls=int(sim.rhs_calls),
        wall_s=float(sim.wall_s), evaluations=int(log.evaluations),
        infeasible_evaluations=int(log.infeasible), min_margin=float(log.min_margin),
        notes=tuple(loop.notes),
        string_labels=tuple(s.member_label(s.n_bars + i) for i in range(m)))
