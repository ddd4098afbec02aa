r"""The compiled integrator and right-hand side: RK4 in numba, the numpy path as the reference.

:class:`CompiledRK4` is :class:`~tenseg.dynamics.integrators.RK4` whose ``run`` is
the compiled loop of :mod:`tenseg.dynamics.compiled` (one fused right-hand side,
(5.17)-(5.21), (5.37)-(5.40), (5.49)-(5.51), four per step, the states recorded
every ``save_every`` steps); it plugs into :func:`~tenseg.dynamics.simulate` by the
``step``/``run`` protocol like any integrator::

    simulate(model, 1.0, x0, integrator=CompiledRK4(1e-4))

It gives the trajectory of ``RK4(dt)`` (the same stages in the same order; the
sums of the forces in another order, so the states agree to rounding,
``tests/dynamics/test_compiled.py``) with the same guards: a state that stops
being finite and a drift of :math:`\|\mathbf b_j\|` past ``max_unit_error`` stop
the run with the same :class:`~tenseg.errors.SolverError`, the wall clock is
checked between chunks of steps (about 20 ms each), the slack switches are counted
at every step.  Where numba is not installed (``pip install "tenseg[fast]"``), or the
model is not a rod model of its own right-hand side (a controller that wraps one),
the numpy loop of RK4 runs, and for a missing numba the result's notes say so once.

:class:`CompiledRHS` is the compiled right-hand side of one model as a callable
``rhs(t, x, rest_lengths=None)``, with the rest lengths an argument of each call
and :meth:`CompiledRHS.advance`, RK4 steps with the rest lengths held: what a
controller that sets the rest lengths each sampling interval steps.
"""

from __future__ import annotations

import math
import time
import weakref
from typing import Any

import numpy as np

from ..errors import StructureError
from ..validation import check_int, check_real
from .integrators import (
    _CHECK_EVERY,
    RK4,
    Recorder,
    SimulationModel,
    _blow_up,
    _wall_projection,
    _wall_stop,
    check_step_bound,
)
from .packed import Packed, pack

__all__ = ["AUTO_NUMPY_S", "CORES", "FALLBACK_NOTE", "NUMPY_MEMBER_S", "NUMPY_STEP_S",
           "CompiledRHS", "CompiledRK4", "choose_core", "compiled_available",
           "numpy_run_seconds"]

#: The cores a run may ask for: ``"auto"`` (the rule of :func:`choose_core`), ``"compiled"``
#: (:class:`CompiledRK4`) and ``"numpy"`` (:class:`~tenseg.dynamics.integrators.RK4`).
CORES = ("auto", "compiled", "numpy")

#: The numpy RK4 step of a rod model costs about NUMPY_STEP_S + NUMPY_MEMBER_S per member
#: (s), measured on this machine with one BLAS thread: 210-230 us a step on the prism and
#: the ball (12, 30 members), 300 us on the 10-stage Snelson tower (228), 870-930 us on the
#: 100-stage one (2,388); the compiled step is 17-260 us on the same.
NUMPY_STEP_S = 2e-4
NUMPY_MEMBER_S = 3e-7

#: ``"auto"`` takes the compiled core for runs the numpy path would spend longer on than this
#: (s): loading the cached kernels costs 0.6-0.7 s once per process (measured), so below
#: about a second of numpy work the compiled run is no faster.
AUTO_NUMPY_S = 1.0

#: The note of a run that wanted the compiled core but ran the numpy reference.
FALLBACK_NOTE = ('numba is not installed, so the numpy right-hand side ran instead of the '
                 'compiled one (same trajectory, slower): pip install "tenseg[fast]"')

# A chunk of the compiled loop lasts about this long (s): the wall clock and the progress
# are checked between chunks.
_CHUNK_S = 0.02

_PACKS: weakref.WeakKeyDictionary[Any, Packed] = weakref.WeakKeyDictionary()


def compiled_available() -> bool:
    """Whether numba imports (the ``fast`` extra), so that the compiled core can run."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def numpy_run_seconds(steps: int, members: int) -> float:
    """The estimated wall time (s) of ``steps`` numpy RK4 steps of a structure of ``members``
    members (:data:`NUMPY_STEP_S`, :data:`NUMPY_MEMBER_S`)."""
    return float(steps) * (NUMPY_STEP_S + NUMPY_MEMBER_S * float(members))


def choose_core(core: str, steps: int | None, members: int) -> str:
    """The core a fixed-step run takes: ``"compiled"`` or ``"numpy"``.

    ``core``: one of :data:`CORES`; ``"auto"`` takes the compiled core where the numpy
    run would last longer than :data:`AUTO_NUMPY_S` (``steps`` None: an adaptive run, the
    numpy path).  A compiled core chosen where numba is missing still says
    ``"compiled"``: :class:`CompiledRK4` then runs the numpy loop and its notes say so
    once (:data:`FALLBACK_NOTE`).
    """
    from ..validation import check_choice

    core = check_choice("core", core, CORES)
    if core != "auto":
        return core
    if steps is None:
        return "numpy"
    return "compiled" if numpy_run_seconds(steps, members) > AUTO_NUMPY_S else "numpy"


def packed(model: Any) -> Packed:
    """The kernels' arrays of a rod model (:func:`~tenseg.dynamics.packed.pack`), built
    once per model."""
    eq = model.equations
    got = _PACKS.get(eq)
    if got is None:
        got = _PACKS[eq] = pack(model)
    return got


def _own_rod_model(model: Any) -> bool:
    """A RodModel whose right-hand side is its own (not a wrapper or a subclass's rhs)."""
    from .model import RodModel

    return isinstance(model, RodModel) and type(model).rhs is RodModel.rhs


def _lanes(a: Any, rows: int, name: str) -> np.ndarray:
    """A per-string array (rest lengths) as one lane, checked."""
    v = np.asarray(a, dtype=float).reshape(-1)
    if v.shape != (rows,) or not np.all(np.isfinite(v)) or not np.all(v > 0):
        raise StructureError(f"{name} must be {rows} finite numbers > 0 (one per string, m)")
    return v.reshape(-1, 1)


class CompiledRHS:
    """The compiled right-hand side of one rod model, with the rest lengths an argument.

    Parameters
    ----------
    model : RodModel

    Attributes
    ----------
    backend : {"numba", "numpy"}
        ``"numpy"`` where numba is missing: the same callable on the numpy reference.
    rest_lengths : numpy.ndarray
        The model's rest lengths :math:`l^0` (m), the default of every call.
    """

    def __init__(self, model: Any) -> None:
        if not _own_rod_model(model):
            raise StructureError("CompiledRHS takes a RodModel (tenseg.dynamics.rod_model)")
        self.model = model
        eq = model.equations
        self.n_state = eq.n_state
        self.rest_lengths = np.array(eq.l0, dtype=float).reshape(-1)
        self.backend = "numba" if compiled_available() else "numpy"
        self._P = packed(model) if self.backend == "numba" else None

    def _l0(self, rest_lengths: Any) -> np.ndarray:
        if rest_lengths is None:
            return self.rest_lengths.reshape(-1, 1)
        return _lanes(rest_lengths, self.rest_lengths.size, "rest_lengths")

    def __call__(self, t: float, x: np.ndarray, rest_lengths: Any = None) -> np.ndarray:
        return self.rhs(t, x, rest_lengths)

    def rhs(self, t: float, x: np.ndarray, rest_lengths: Any = None) -> np.ndarray:
        """:math:`\\dot{\\mathbf x}` at x with the rest lengths given (default the model's);
        ``t`` is unused (the model is autonomous)."""
        eq = self.model.equations
        x = eq.check_state(x)
        l0 = self._l0(rest_lengths)
        if self._P is None:
            import dataclasses

            return dataclasses.replace(eq, l0=l0[:, 0]).rhs(x)
        from .compiled import kernels

        out = np.empty((x.size, 1))
        kernels(eq.d).rhs(x.reshape(-1, 1).copy(), out, l0, self._P)
        return out[:, 0]

    def advance(self, x: np.ndarray, h: float, steps: int = 1,
                rest_lengths: Any = None) -> np.ndarray:
        """The state after ``steps`` RK4 steps of size h from x, the rest lengths held
        (a zero-order hold); x is unchanged.  No guards: the caller checks the state."""
        eq = self.model.equations
        x = eq.check_state(x)
        h = check_real("h", h, low=0.0, low_open=True, hint="the RK4 step, s")
        steps = check_int("steps", steps, 0, "RK4 steps")
        l0 = self._l0(rest_lengths)
        if self._P is None:
            import dataclasses

            f = dataclasses.replace(eq, l0=l0[:, 0])
            rk4 = RK4(h)
            for _ in range(steps):
                x = rk4.step(lambda t, y: f.rhs(y), 0.0, x)
            return x
        from .compiled import kernels

        X = x.reshape(-1, 1).copy()
        _run_chunk(kernels(eq.d), X, l0, self._P, h, steps, 0, steps, steps + 1,
                   math.inf, False, _Tally(eq.m_s, 1, None))
        return X[:, 0]


class _Tally:
    """The per-lane bookkeeping of the compiled loop between chunks."""

    def __init__(self, m_s: int, lanes: int, prev: np.ndarray | None) -> None:
        self.prev = (np.zeros((m_s, lanes), dtype=bool) if prev is None
                     else np.ascontiguousarray(prev.reshape(m_s, lanes)))
        self.events = np.zeros(lanes, dtype=np.int64)
        self.fail = np.zeros((3, lanes))
        self.drift = np.zeros(lanes)


def _saves(k0: int, m: int, n_total: int, save_every: int) -> np.ndarray:
    """The steps in k0 + 1 .. k0 + m that are saved."""
    steps = np.arange(k0 + 1, k0 + m + 1)
    return steps[(steps % save_every == 0) | (steps == n_total)]


def _run_chunk(kern: Any, X: np.ndarray, l0: np.ndarray, P: Packed, h: float, m: int,
               k0: int, n_total: int, save_every: int, limit: float, project: bool,
               tally: _Tally) -> tuple[np.ndarray, np.ndarray]:
    """m compiled RK4 steps of one block of lanes; (saved steps, saved states)."""
    steps = _saves(k0, m, n_total, save_every)
    saved = np.empty((max(steps.size, 1), *X.shape))
    got = kern.run(X, l0, P, float(h), int(m), int(k0), int(n_total), int(save_every),
                   _CHECK_EVERY, float(limit), bool(project), tally.prev, tally.events,
                   tally.fail, tally.drift, saved)
    return steps[:got], saved[:got]


class CompiledRK4(RK4):
    r"""RK4 with a fixed step ``dt`` whose loop is compiled (numba): see the module notes.

    Parameters
    ----------
    dt : float
        The step (s, > 0).
    max_wall_s : float
        Wall-clock guard (s, > 0, default ``inf``), checked between chunks of steps
        (about 20 ms each).

    ``step`` is RK4's (numpy, any right-hand side); ``run`` is compiled for a
    :class:`~tenseg.dynamics.model.RodModel`, and RK4's own loop for anything else or
    without numba (a note says so).
    """

    def __str__(self) -> str:
        return f"RK4(dt={self.dt:g}, compiled)"

    def run(self, model: SimulationModel, x: np.ndarray, t0: float, t1: float,
            recorder: Recorder, *, project: bool, limit: float) -> tuple[int, int]:
        """The compiled fixed-step loop from (t0, x) to t1: (steps, right-hand-side calls)."""
        if not _own_rod_model(model):
            return super().run(model, x, t0, t1, recorder, project=project, limit=limit)
        if not compiled_available():
            recorder.notes.append(FALLBACK_NOTE)
            return super().run(model, x, t0, t1, recorder, project=project, limit=limit)
        check_step_bound(model, self.dt, t0, x)
        from .compiled import kernels

        eq = model.equations  # type: ignore[attr-defined]
        kern, P = kernels(eq.d), packed(model)
        dt, span = self.dt, t1 - t0
        n = round(span / dt)
        exact = n >= 1 and abs(n * dt - span) <= 1e-9 * span
        if not exact:
            n = math.ceil(span / dt)
        X = np.ascontiguousarray(x.reshape(-1, 1), dtype=float)
        tally = _Tally(eq.m_s, 1, recorder.prev_slack)
        l0 = np.ascontiguousarray(eq.l0.reshape(-1, 1))
        start, started = (t0, x.copy()), time.perf_counter()
        deadline = started + self.max_wall_s
        k, chunk = 0, 16
        while k < n:
            last_short = not exact and k == n - 1
            m = 1 if last_short else min(chunk, (n if exact else n - 1) - k)
            h = t1 - (t0 + k * dt) if last_short else dt
            t_chunk = time.perf_counter()
            steps, states = _run_chunk(kern, X, l0, P, h, m, k, n, recorder.save_every,
                                       limit, project, tally)
            for j, state in zip(steps, states, strict=True):
                recorder.record(t1 if j == n else t0 + int(j) * dt, state[:, 0])
            if tally.fail[1, 0]:
                self._failed(model, tally, start, (t0, t1, n), limit)
            k += m
            t_new = t1 if k == n else t0 + k * dt
            if time.perf_counter() > deadline:
                raise _wall_stop(self.max_wall_s, t_new, t1, k)
            late = _wall_projection(self.max_wall_s, t_new, t0, t1, k, started) if k < n \
                else None
            if late is not None:
                raise late
            recorder.report(t_new, k == n)
            spent = time.perf_counter() - t_chunk
            chunk = max(1, min(chunk * 4, int(m * _CHUNK_S / spent) if spent > 0 else
                               chunk * 4))
        recorder.prev_slack = tally.prev[:, 0].copy()
        recorder.slack_events += int(tally.events[0])
        recorder.slack_update(model.slack(X[:, 0]))
        recorder.max_drift = float(tally.drift[0]) if project else 0.0
        return n, 4 * n

    def _failed(self, model: SimulationModel, tally: _Tally, start: tuple[float, np.ndarray],
                span: tuple[float, float, int], limit: float) -> None:
        """Raise the SolverError of RK4's own loop for the step that failed."""
        t0, t1, n = span
        step, code, value = int(tally.fail[0, 0]), int(tally.fail[1, 0]), tally.fail[2, 0]
        if code == 1:
            raise _blow_up(model, self, t0 + (step - 1) * self.dt, step, start,
                           "the state is no longer finite")
        raise _blow_up(model, self, t1 if step == n else t0 + step * self.dt, step, start,
                       f"max | ||b_j|| - 1 | = {value:.3g} exceeds max_unit_error = {limit:g} "
                       "(the rod-length constraint (5.6) is lost)")
