r"""Time integration of rod models (Chapter 5): fixed-step RK4 and adaptive scipy solvers.

:func:`simulate` integrates the first-order system :math:`\dot{\mathbf x} =
\mathbf f(t, \mathbf x)` of a rod model, :math:`\mathbf x = (\mathbf q,
\dot{\mathbf q})`, where :math:`\mathbf f` is the class-1 matrix form of
Theorem 5.1 (book line 3560),

.. math:: (\ddot{\mathbf Q} + \mathbf Q\,\boldsymbol\Xi)\,\mathbf M = \mathbf F_{\mathbf Q}
          \qquad (5.37)

or the constrained form :math:`\mathbf M(\mathbf q)\ddot{\mathbf q} + \mathbf g =
\mathbf H\mathbf f_{\mathbf q}` (5.49)-(5.51), book line 3780.  The model is
duck-typed: anything with the methods of :class:`tenseg.dynamics.model.RodModel`
(``rhs``, ``nodes``, ``string_tensions``, ``slack``, ``energy``, ``unit_error``,
``project``, ``rod_coordinates``, ``initial_state`` and ``n_state``) can be
simulated.

The equations are non-minimal: each rod has 6 coordinates for 5 degrees of
freedom (book line 3588), and the constraint :math:`\|\mathbf b_j\| = 1` (5.6)
is kept only through its second derivative (5.25).  The integrator's error
therefore lets :math:`\|\mathbf b_j\|` drift; :func:`simulate` monitors the
drift :math:`\max_j |\|\mathbf b_j\| - 1|` at every step, can project the
state back (``project=True``: :math:`\mathbf b_j \leftarrow \mathbf b_j /
\|\mathbf b_j\|`, :math:`\dot{\mathbf b}_j \leftarrow \mathbf P(\mathbf b_j)
\dot{\mathbf b}_j` with (5.27)) and stops with a :class:`~tenseg.errors.SolverError`
when the drift exceeds ``max_unit_error`` or the state stops being finite,
so that a result never holds NaN.

The integrators, their loops and these guards are :mod:`tenseg.dynamics.integrators`
(the :class:`~tenseg.dynamics.integrators.Integrator` protocol: ``step`` and ``run``);
this module checks the arguments, calls ``integrator.run`` and records the result.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ..errors import StructureError
from ..validation import check_int, check_real

# the integrators by the names this module has always exported (tenseg simulate, the docs
# and the examples import them from here)
from .integrators import ADAPTIVE_MAX_STEPS as ADAPTIVE_MAX_STEPS
from .integrators import ADAPTIVE_METHODS as ADAPTIVE_METHODS
from .integrators import RK4 as RK4
from .integrators import Adaptive as Adaptive
from .integrators import Integrator as Integrator
from .integrators import Recorder
from .integrators import SimulationModel as SimulationModel
from .result import SimulationResult

__all__ = ["RK4", "Adaptive", "Integrator", "SimulationModel", "simulate"]

# the default integrator of simulate (frozen)
_DEFAULT_INTEGRATOR = RK4(1e-4)


def _time_span(t_span: Any) -> tuple[float, float]:
    """(t0, t1) from a pair, or (0, T) from one number T."""
    if isinstance(t_span, int | float | np.integer | np.floating) and not isinstance(t_span, bool):
        t1 = check_real("t_span", t_span, low=0.0, low_open=True,
                        hint="the end time T of a run over (0, T), s")
        return 0.0, t1
    try:
        t0, t1 = (float(v) for v in t_span)
    except (TypeError, ValueError):
        raise StructureError(f"t_span = {t_span!r} must be (t0, t1) with t1 > t0, or one end "
                             "time T > 0") from None
    if not (math.isfinite(t0) and math.isfinite(t1)):
        raise StructureError(f"t_span = ({t0}, {t1}) must be finite")
    if t1 <= t0:
        raise StructureError(f"t_span = ({t0:g}, {t1:g}) is reversed or empty: t1 must exceed "
                             f"t0 = {t0:g} (the integrators run forward in time)")
    return t0, t1


def _initial_state(model: SimulationModel, x0: Any, max_unit_error: float) -> np.ndarray:
    n = int(model.n_state)
    raw = model.initial_state() if x0 is None else x0
    try:
        x = np.array(raw, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise StructureError(f"x0 must be a numeric state of {n} entries") from None
    if x.shape != (n,):
        raise StructureError(f"x0 has {x.size} entries; the model's state has n_state = {n} "
                             "(use model.initial_state() or model.perturbed_state(eps))")
    if not np.all(np.isfinite(x)):
        bad = int(np.flatnonzero(~np.isfinite(x))[0])
        raise StructureError(f"x0[{bad}] = {x[bad]} is not finite")
    err = float(model.unit_error(x))
    if not err <= max_unit_error:
        raise StructureError(
            f"x0 has max | ||b_j|| - 1 | = {err:.3g} > max_unit_error = {max_unit_error:g}: "
            "the rod vectors of the initial state must be unit (5.6); model.project(x0) "
            "normalises them")
    return x


def _run_options(save_every: Any, project: Any, max_unit_error: Any,
                 progress: Any) -> tuple[int, float]:
    """(save_every, the drift limit) of :func:`simulate`'s options, checked."""
    save_every = check_int("save_every", save_every, 1, "keep every save_every-th step")
    if not isinstance(project, bool | np.bool_):
        raise StructureError(f"project must be True or False; got {project!r}")
    if isinstance(max_unit_error, float) and max_unit_error == math.inf:
        limit = math.inf  # monitoring only: never stop on the drift
    else:
        limit = check_real("max_unit_error", max_unit_error, low=0.0, low_open=True,
                           hint="the largest admissible | ||b_j|| - 1 | after a step, or inf")
    if progress is not None and not callable(progress):
        raise StructureError(f"progress must be a callable(fraction) or None; got "
                             f"{type(progress).__name__}")
    return save_every, limit


def _histories(model: SimulationModel, states: np.ndarray) -> dict[str, np.ndarray]:
    """Nodes, rod coordinates, tensions, slack flags, energies and drift of the saved states."""
    T = states.shape[0]
    first = [np.asarray(a, dtype=float) for a in
             (model.nodes(states[0]), *model.rod_coordinates(states[0]))]
    m_s = np.asarray(model.string_tensions(states[0])).size
    nodes = np.empty((T, *first[0].shape))
    R = np.empty((T, *first[1].shape))
    B = np.empty((T, *first[2].shape))
    tensions = np.empty((T, m_s))
    slack = np.empty((T, m_s), dtype=bool)
    energy = np.empty((T, 4))
    unit = np.empty(T)
    for i, x in enumerate(states):  # one call per saved state: the model is duck-typed
        nodes[i] = model.nodes(x)
        R[i], B[i] = model.rod_coordinates(x)
        tensions[i] = model.string_tensions(x)
        slack[i] = model.slack(x)
        e = model.energy(x)
        energy[i] = (e.kinetic, e.strings, e.gravity, e.total)
        unit[i] = model.unit_error(x)
    return {"nodes": nodes, "rod_points": R, "rod_vectors": B, "tensions": tensions,
            "slack": slack, "energy": energy, "unit_error": unit}


def simulate(model: SimulationModel, t_span: Sequence[float] | float, x0: Any = None, *,
             integrator: Integrator = _DEFAULT_INTEGRATOR, save_every: int = 1,
             project: bool = False, max_unit_error: float = 1e-3,
             progress: Callable[[float], Any] | None = None) -> SimulationResult:
    r"""Integrate a rod model over ``t_span`` and record the motion.

    Parameters
    ----------
    model : RodModel
        The equations of motion (Theorem 5.1 / (5.49)-(5.51)); any object with
        the methods of :class:`~tenseg.dynamics.model.RodModel`.
    t_span : (float, float) or float
        Start and end time (s), ``t1 > t0``; one number T means (0, T).
    x0 : array_like (n_state,), optional
        Initial state :math:`(\mathbf q, \dot{\mathbf q})`; default
        ``model.initial_state()`` (the structure at rest).  Its rod vectors must
        be unit to ``max_unit_error``.
    integrator : RK4 or Adaptive
        ``RK4(dt)`` (fixed step, the default ``dt = 1e-4`` s) or ``Adaptive()``
        (scipy's DOP853 with ``rtol = 1e-9``, ``atol = 1e-12``); any
        :class:`~tenseg.dynamics.integrators.Integrator` (its ``run`` integrates).
    save_every : int
        Keep every ``save_every``-th step (and always the first and the last
        state).  Slack switches and finiteness are checked at every step, the
        drift at every saved step and every 8th RK4 step (every step of an
        adaptive solver).
    project : bool
        After every step, put the state back on the constraint manifold
        (``model.project``: :math:`\mathbf b_j/\|\mathbf b_j\|` and
        :math:`\mathbf P(\mathbf b_j)\dot{\mathbf b}_j`, (5.27)).  Without it the
        drift of :math:`\|\mathbf b_j\|` is only monitored.
    max_unit_error : float
        Largest admissible :math:`\max_j|\|\mathbf b_j\| - 1|` at a check
        (before the projection, when projecting); more means the step is too
        large and the run stops.  ``inf`` only monitors.
    progress : callable, optional
        ``progress(fraction)`` is called about 100 times with the fraction of
        ``t_span`` done, and with 1.0 at the end.

    Returns
    -------
    SimulationResult
        The saved times and states with the nodes (5.17)/(5.42), rod
        coordinates, string tensions (5.18), slack flags, energies, drift,
        step count, wall time and the number of taut-to-slack switches.

    Raises
    ------
    StructureError
        For bad arguments: a non-positive ``dt``, a reversed ``t_span``,
        ``save_every < 1``, an ``x0`` of the wrong size or with non-unit rods.
    SolverError
        When the state stops being finite or the drift exceeds
        ``max_unit_error`` (naming t, the step and the likely cause, e.g.
        "dt = 0.1 is too large"), or the adaptive solver fails.  No result
        with NaN is ever returned.

    Examples
    --------
    The class-1 prism of Example 5.4 with the default steel members, nodes
    displaced by 0.1 % of its size, 10 ms of motion:

    >>> from tenseg.dynamics.model import rod_model
    >>> from tenseg.topologies import class1_prism
    >>> model = rod_model(class1_prism())
    >>> run = simulate(model, 0.01, model.perturbed_state(1e-3), integrator=RK4(1e-4))
    >>> run.steps, run.nodes.shape
    (100, (101, 3, 6))
    >>> bool(run.unit_error.max() < 1e-9)
    True
    """
    if not isinstance(integrator, Integrator):
        raise StructureError(f"integrator must be RK4(dt) or Adaptive(...); got "
                             f"{type(integrator).__name__}")
    t0, t1 = _time_span(t_span)
    save_every, limit = _run_options(save_every, project, max_unit_error, progress)
    x = _initial_state(model, x0, limit)
    rec = Recorder(model, x, t0, t1, save_every, progress)
    start = time.perf_counter()
    # A blow-up overflows inside the model; it is detected from the state and reported
    # as a SolverError, so numpy's warnings on the way there are noise.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        steps, calls = integrator.run(model, x, t0, t1, rec, project=bool(project), limit=limit)
    wall = time.perf_counter() - start
    states = np.array(rec.states)
    hist = _histories(model, states)
    notes = tuple(str(s) for s in getattr(model, "notes", ())) + tuple(rec.notes)
    return SimulationResult(
        times=np.array(rec.times), states=states, **hist, steps=int(steps), rhs_calls=int(calls),
        wall_s=float(wall), integrator=str(integrator), slack_events=int(rec.slack_events),
        projected=bool(project), max_drift_corrected=float(rec.max_drift), notes=notes)
