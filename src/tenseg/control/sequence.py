r"""Shape trajectories (beyond the book): a sequence of target equilibria followed in turn.

The set-point law of Theorem 6.1 drives the structure to one target; a
sequence :math:`\mathbf q_{d,1}, \mathbf q_{d,2}, \dots` with a time :math:`T_i` in
each is followed by running the law towards target i for :math:`T_i` seconds,
then switching to target i + 1 from the state reached (position and
velocity), so that the structure morphs through the shapes (the prism from
0.8 to 0.6 to 0.7 m).  Each segment is checked as a run of its own (the
target an equilibrium, the state on the rod constraints) before it starts,
and V restarts at each switch: it decays as :math:`e^{-\delta t}` within a
segment and jumps at the switch to the Lyapunov function of the new target.
:class:`ControlSequence` keeps every segment's :class:`ControlResult` and the
switching log (time, target, V before and after).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..dynamics import RodModel, rod_model
from ..results import Result
from ..structure import Structure
from .errors import ControlError
from .result import ControlResult
from .run import control

__all__ = ["ControlSequence", "follow"]


@dataclass(frozen=True, eq=False)
class ControlSequence(Result):
    r"""The runs of a sequence of targets and the switches between them.

    Attributes
    ----------
    segments : tuple of ControlResult
        One run per target, in order; segment i starts where i - 1 ended.
    switch_times : numpy.ndarray, shape (S - 1,)
        The times (s) of the switches.
    V_before, V_after : numpy.ndarray, shape (S - 1,)
        V of the old target at the switch, and of the new target at the same state.
    durations : numpy.ndarray, shape (S,)
        The time spent on each target (s).
    """

    segments: tuple[ControlResult, ...]
    switch_times: np.ndarray
    V_before: np.ndarray
    V_after: np.ndarray
    durations: np.ndarray

    @property
    def times(self) -> np.ndarray:
        """The saved times of all segments (each switch once)."""
        return np.concatenate([self.segments[0].times,
                               *(s.times[1:] for s in self.segments[1:])])

    @property
    def nodes(self) -> np.ndarray:
        """The nodes at :attr:`times`, (T, d, n)."""
        return np.concatenate([self.segments[0].nodes,
                               *(s.nodes[1:] for s in self.segments[1:])])

    @property
    def all_feasible(self) -> bool:
        """Whether the law was feasible at every evaluation of every segment."""
        return all(s.all_feasible for s in self.segments)

    def summary(self) -> dict[str, Any]:
        """Per segment: start, end, V at both, feasibility, final error; and the switches."""
        rows = []
        for i, s in enumerate(self.segments):
            rows.append({"target": i, "t_start": float(s.times[0]),
                         "t_end": float(s.times[-1]), "V_initial": float(s.V[0]),
                         "V_final": float(s.V[-1]), "decay_error": s.decay_error(),
                         "feasible": s.all_feasible, "min_margin": float(s.min_margin),
                         "final_error": float(s.error[-1]), "max_u": float(s.inputs.max()),
                         "steps": int(s.steps)})
        switches = [{"t": float(t), "to_target": i + 1, "V_before": float(a),
                     "V_after": float(b)} for i, (t, a, b) in enumerate(
                         zip(self.switch_times, self.V_before, self.V_after, strict=True))]
        from ..results import strict_data

        return strict_data({"segments": rows, "switches": switches,
                            "feasible": self.all_feasible,
                            "durations": self.durations.tolist()})

    def _export(self) -> dict[str, Any]:
        data = self.summary()
        data.pop("null_reasons")
        return data


def follow(model: RodModel | Structure, targets: Sequence[Any], durations: Any, *,
           x0: Any = None, **settings: Any) -> ControlSequence:
    r"""Follow a sequence of target equilibria, ``durations[i]`` seconds on target i.

    Parameters
    ----------
    model : RodModel or Structure
    targets : sequence
        The targets, each as :func:`~tenseg.control.control` takes one (a
        Structure of the same topology, nodes, q or a state).
    durations : float or sequence of float
        The time on each target (s, > 0); one number for all.
    x0 : optional
        The initial state (default: the model's structure at rest).
    **settings
        The law's and the integrator's settings, as for
        :func:`~tenseg.control.control` (``delta``, ``norm``, ``weights``,
        ``u_min``, ``on_infeasible``, ``band``, ``integrator``, ...).

    Returns
    -------
    ControlSequence

    Raises
    ------
    ControlError
        No targets, durations of the wrong number or not > 0, or a segment
        that cannot be posed (its target no equilibrium, ...), naming it.
    """
    if "t" in settings:
        raise ControlError("follow() takes durations, one per target, not t")
    if isinstance(model, Structure):
        model = rod_model(model)
    targets = list(targets)
    if not targets:
        raise ControlError("follow() needs at least one target")
    span = np.broadcast_to(np.asarray(durations, dtype=float), (len(targets),)).copy() \
        if np.ndim(durations) == 0 or np.size(durations) == len(targets) else None
    if span is None or not np.all(np.isfinite(span) & (span > 0)):
        raise ControlError(f"durations must be one time > 0 or one per target "
                           f"({len(targets)}); got {durations!r}")
    segments: list[ControlResult] = []
    state, t0 = x0, 0.0
    for i, (target, T) in enumerate(zip(targets, span, strict=True)):
        try:
            run = control(model, target, x0=state, t=(t0, t0 + float(T)), **settings)
        except ControlError as exc:
            raise ControlError(f"target {i} of the sequence (from t = {t0:g} s): {exc}") \
                from None
        segments.append(run)
        # the integrator's drift of ||b|| = 1 off the state, for the next segment's check
        state, t0 = model.project(run.states[-1]), float(run.times[-1])
    switch = np.array([s.times[-1] for s in segments[:-1]], dtype=float)
    before = np.array([s.V[-1] for s in segments[:-1]], dtype=float)
    after = np.array([s.V[0] for s in segments[1:]], dtype=float)
    return ControlSequence(tuple(segments), switch, before, after, span)
