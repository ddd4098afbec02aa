r"""The copies of a batch one after another through :func:`~tenseg.dynamics.simulate`.

:func:`~tenseg.dynamics.batch.simulate_batch` runs its copies as lanes of the
compiled core where numba is installed; this module is the other way, each copy
through :func:`~tenseg.dynamics.simulate` with the numpy :class:`~tenseg.dynamics.RK4`
in turn: the reference path where numba is missing (or ``core="numpy"``), and the
path of copies under a controller (``controller=``), whose law (Theorem 6.1) is
evaluated at every right-hand side by the controller's own pass (compiled there
where numba is installed, :class:`tenseg.control.fused.FusedLaw`), exactly as the
single closed-loop run evaluates it: copy k of a batch is the single run of copy k.

The controller is duck-typed, so that this layer does not import the control one:
an object with ``closed_loop(model)`` (the model under the law, a
:class:`~tenseg.dynamics.integrate.SimulationModel`), ``reset()`` (forget the log of
a previous run) and ``gains()`` (its per-copy settings by name, floats), as
:class:`tenseg.control.law.LyapunovController` has them.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ..errors import SolverError, StructureError
from .integrators import RK4
from .result import SimulationResult

__all__ = ["BatchRun", "closed_loops", "run_in_turn", "summary_of_states"]


class BatchRun:
    """What a batch run produced: saved states, failures, slack events, drift per copy."""

    def __init__(self, count: int, n_saved: int, n_state: int) -> None:
        self.states = np.full((count, n_saved, n_state), np.nan)
        self.failed_step = np.zeros(count, dtype=np.int64)
        self.failure = [""] * count
        self.events = np.zeros(count, dtype=np.int64)
        self.drift = np.zeros(count)


def closed_loops(models: list[Any], controller: Any) -> tuple[list[Any], list[Any],
                                                             dict[str, np.ndarray]]:
    """(the law of every copy, the models under them, the gains that vary by copy).

    ``controller``: one law for every copy, or one per copy (of the copies' model).
    """
    count = len(models)
    laws = list(controller) if isinstance(controller, Sequence) else [controller] * count
    if len(laws) != count:
        raise StructureError(f"controller gives {len(laws)} laws for {count} copies: give one "
                             "law for every copy, or one per copy")
    for i, law in enumerate(laws):
        if not all(callable(getattr(law, name, None)) for name in ("closed_loop", "reset",
                                                                   "gains")):
            raise StructureError(f"controller {i} ({type(law).__name__}) is not a control law: "
                                 "give tenseg.control laws (LyapunovController), e.g. from "
                                 "tenseg.control.batch_controllers")
    loops = [law.closed_loop(m) for law, m in zip(laws, models, strict=True)]
    gains: dict[str, np.ndarray] = {}
    rows = [dict(law.gains()) for law in laws]
    for key in rows[0]:
        values = np.array([float(r.get(key, np.nan)) for r in rows])
        if count == 1 or not np.all(values == values[0]):
            gains[key] = values
    return laws, loops, gains


def run_in_turn(models: list[Any], X0: np.ndarray, t_span: tuple[float, float], dt: float,
                opts: dict[str, Any], laws: list[Any] | None = None,
                progress: Callable[[float], Any] | None = None
                ) -> tuple[BatchRun, list[SimulationResult | None]]:
    """Every copy through simulate with the numpy RK4, in turn; (the run, each copy's
    result, None where it failed).  ``laws``: the copies' controllers, reset before
    their run (``models`` are then their closed loops); ``progress``: called with the
    fraction of the batch done."""
    from .integrate import simulate

    runs: list[SimulationResult | SolverError] = []
    # the wall-clock guard is the batch's: each copy gets what the earlier ones left
    deadline = time.perf_counter() + opts["max_wall_s"]
    for i, (model, x) in enumerate(zip(models, X0, strict=True)):
        if laws is not None:
            laws[i].reset()
        left = deadline - time.perf_counter()
        if not left > 0:
            raise SolverError(f"batch stopped before copy {i} of {len(models)}: it ran past "
                              f"the wall-clock guard max_wall_s = {opts['max_wall_s']:g} s")
        report = None if progress is None else _part(progress, i, len(models))
        try:
            runs.append(simulate(model, t_span, x, integrator=RK4(dt, left),
                                 save_every=opts["save_every"], project=opts["project"],
                                 max_unit_error=opts["limit"], progress=report))
        except SolverError as exc:
            if "wall-clock guard" in str(exc):
                raise  # the batch's guard, not this copy's failure
            runs.append(exc)
    done = [r for r in runs if isinstance(r, SimulationResult)]
    size = max(r.states.shape[0] for r in done) if done else 1
    out = BatchRun(len(models), size, X0.shape[1])
    out.states[:, 0] = X0
    for i, r in enumerate(runs):
        if isinstance(r, SimulationResult):
            out.states[i] = r.states
            out.events[i] = r.slack_events
            out.drift[i] = r.max_drift_corrected
        else:
            step = re.search(r"\(step (\d+)\)", str(r))
            out.failed_step[i] = int(step.group(1)) if step else -1
            out.failure[i] = str(r).split(": ", 1)[-1]
    return out, [r if isinstance(r, SimulationResult) else None for r in runs]


def _part(progress: Callable[[float], Any], i: int, count: int) -> Callable[[float], Any]:
    """The progress of copy i of count as a fraction of the batch."""
    return lambda fraction: progress((i + fraction) / count)


def summary_of_states(model: Any, states: np.ndarray, result: SimulationResult | None
                      ) -> tuple[float, float, float, float, float]:
    """(max unit error, energy at the start and the end, energy drift, largest node
    motion) of one copy from the model's own methods (any SimulationModel: a closed
    loop counts no string energy), from its result where it ran to the end."""
    if result is not None:
        nodes = np.asarray(result.nodes, dtype=float)
        energy = np.asarray(result.energy, dtype=float)
        unit, drift = float(np.max(result.unit_error)), float(result.energy_drift())
    else:  # a copy that failed: what it saved (its start)
        states = states[np.all(np.isfinite(states), axis=1)]
        nodes = np.stack([np.asarray(model.nodes(x), dtype=float) for x in states])
        energy = np.array([tuple(model.energy(x)) for x in states], dtype=float)
        unit, drift = max(float(model.unit_error(x)) for x in states), 0.0
    motion = float(np.max(np.linalg.norm(nodes - nodes[:1], axis=1)))
    return unit, float(energy[0, 3]), float(energy[-1, 3]), drift, motion
