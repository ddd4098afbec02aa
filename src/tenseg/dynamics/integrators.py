r"""The integrators of :func:`~tenseg.dynamics.integrate.simulate`: one step, and the loop of a run.

An integrator is anything with the methods of the :class:`Integrator`
protocol:

* ``step(f, t, x, h)``: the state at :math:`t + h` of
  :math:`\dot{\mathbf x} = \mathbf f(t, \mathbf x)` from :math:`\mathbf x` at
  :math:`t`, for any right-hand side ``f`` (one RK4 step, or the adaptive
  solver's own steps over :math:`h`);
* ``run(model, x, t0, t1, recorder, project=..., limit=...)``: the loop over
  the span, which steps the model's right-hand side, hands every state to the
  :class:`Recorder` and keeps the guards: the step bound, the wall clock
  (``max_wall_s``), the blow-up (a state that stops being finite) and the drift
  of :math:`\|\mathbf b_j\|` (5.6), checked against ``limit`` and, with
  ``project``, projected away;
* ``blow_up_cause(model, start)``: the likely cause of a failed run, for its message.

:class:`RK4` and :class:`Adaptive` implement it; :func:`simulate` calls
``integrator.run`` and nothing else.  The right-hand side a run steps is the
model's: ``model.evaluation().rhs`` when the model has an ``evaluation()``
for the run (:meth:`tenseg.dynamics.model.RodModel.evaluation`, which keeps
the slack flags of its last evaluation), else ``model.rhs``.  So a model with
a control input (rest lengths or forces that depend on :math:`(t, \mathbf x)`)
is one more :class:`SimulationModel` with its own ``rhs``, and a controller
that acts once per sampling interval :math:`h` advances with ``step``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ..errors import SolverError, StructureError
from ..validation import check_int, check_real

__all__ = ["ADAPTIVE_MAX_STEPS", "ADAPTIVE_METHODS", "RK4", "Adaptive", "Integrator", "Recorder",
           "Rhs", "SimulationModel"]

#: The scipy.integrate methods :class:`Adaptive` accepts.
ADAPTIVE_METHODS = ("DOP853", "RK45", "RK23", "Radau", "BDF", "LSODA")
# Explicit Runge-Kutta methods keep only (t, y, f) between steps, so a projected
# y with its f recomputed is a consistent restart; the others keep histories.
_PROJECTABLE = ("DOP853", "RK45", "RK23")
# Progress is reported about this many times over a run (plus once at the end).
_PROGRESS_CALLS = 100
# RK4 checks the drift of ||b|| every this many steps (and at every saved step): it grows
# smoothly, so a late check costs nothing, and a check every step would cost ~5 % of a
# step on large structures.  Non-finite states and slack switches are checked every step.
_CHECK_EVERY = 8

#: Most steps :class:`Adaptive` takes by default (``Adaptive(max_steps=...)`` changes it):
#: about half an hour of DOP853 on the prism (12 right-hand-side calls a step).
ADAPTIVE_MAX_STEPS = 1_000_000
# An adaptive step below this many machine epsilons of max(|t|, the span) has underflowed
# against t (scipy stops only at about 10 eps |t|, which near t = 0 is never).
_UNDERFLOW_EPS = 1e3
# The underflow test waits this many steps: the first step is a guess that grows
# by at most 10 a step.
_UNDERFLOW_AFTER = 20
# Every this many steps the steps (adaptive) and the wall time (both integrators) the whole
# span needs are projected from the run so far; a projection beyond max_steps or max_wall_s
# stops the run at once, rather than when the bound is reached.
_PROJECT_EVERY = 1000

#: A right-hand side f(t, x) of the first-order system x' = f(t, x).
Rhs = Callable[[float, np.ndarray], np.ndarray]


class SimulationModel(Protocol):
    """What :func:`~tenseg.dynamics.integrate.simulate` needs of a model.

    :class:`~tenseg.dynamics.model.RodModel` has it.  A model may also have
    ``evaluation()``, giving for one run an object with ``model`` (the model
    itself), ``rhs(t, x)`` (the same numbers as the model's) and
    ``last_slack()`` (the slack flags of the state of its last evaluation);
    integrators then step that ``rhs`` and take the flags from it.
    """

    @property
    def n_state(self) -> int: ...

    def initial_state(self) -> np.ndarray: ...
    def rhs(self, t: float, x: np.ndarray) -> np.ndarray: ...
    def nodes(self, x: np.ndarray) -> np.ndarray: ...
    def string_tensions(self, x: np.ndarray) -> np.ndarray: ...
    def slack(self, x: np.ndarray) -> np.ndarray: ...
    def energy(self, x: np.ndarray) -> Any: ...
    def unit_error(self, x: np.ndarray) -> float: ...
    def project(self, x: np.ndarray) -> np.ndarray: ...
    def rod_coordinates(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


@runtime_checkable
class Integrator(Protocol):
    """What :func:`~tenseg.dynamics.integrate.simulate` needs of an integrator (module notes)."""

    def step(self, f: Rhs, t: float, x: np.ndarray, h: float) -> np.ndarray:
        """The state at t + h from x at t (x unchanged)."""
        ...

    def run(self, model: SimulationModel, x: np.ndarray, t0: float, t1: float,
            recorder: Recorder, *, project: bool, limit: float) -> tuple[int, int]:
        """Integrate from (t0, x) to t1, recording; (steps, right-hand-side calls)."""
        ...

    def blow_up_cause(self, model: SimulationModel, start: tuple[float, np.ndarray]) -> str:
        """The likely cause of a run from ``start`` = (t0, x0) that went wrong."""
        ...


class Recorder:
    """Saved states and the per-step bookkeeping of a run (slack switches, drift, progress).

    An integrator's ``run`` calls :meth:`step` after every step (and may count the
    slack switches itself with :meth:`slack_update`) and raises ``max_drift``
    to the largest drift it projected away; a compiled loop that runs many steps at
    once saves its states with :meth:`record` and reports with :meth:`report`.
    ``notes`` gains what the run should tell (the result keeps them after the
    model's notes).
    """

    def __init__(self, model: SimulationModel, x0: np.ndarray, t0: float, t1: float,
                 save_every: int, progress: Callable[[float], Any] | None) -> None:
        self.model = model
        self.save_every = save_every
        self.times: list[float] = [t0]
        self.states: list[np.ndarray] = [x0.copy()]
        self.prev_slack = np.asarray(model.slack(x0), dtype=bool)
        self.slack_events = 0
        self.max_drift = 0.0
        self.t0, self.span = t0, t1 - t0
        self.progress = progress
        self.next_mark = 1.0 / _PROGRESS_CALLS
        self.notes: list[str] = []

    def slack_update(self, cur: np.ndarray) -> None:
        """Count the taut -> slack switches from the previous state's flags to ``cur``."""
        cur = np.asarray(cur, dtype=bool)
        self.slack_events += int(np.count_nonzero(cur > self.prev_slack))  # False -> True
        self.prev_slack = cur

    def step(self, k: int, t: float, x: np.ndarray, last: bool, slack: bool = True) -> None:
        """Step k reached (t, x): count its slack switches (unless ``slack`` is False: the
        integrator counts them), save it if due, report progress."""
        if slack:
            self.slack_update(self.model.slack(x))
        if last or k % self.save_every == 0:
            self.record(t, x)
        self.report(t, last)

    def record(self, t: float, x: np.ndarray) -> None:
        """Save the state x at t (a copy)."""
        self.times.append(t)
        self.states.append(x.copy())

    def report(self, t: float, last: bool) -> None:
        """Report progress at t (about 100 times over the span, and 1.0 at the end)."""
        if self.progress is not None:
            frac = min((t - self.t0) / self.span, 1.0)
            if frac >= self.next_mark and not last:
                self.progress(frac)
                self.next_mark = (math.floor(frac * _PROGRESS_CALLS) + 1) / _PROGRESS_CALLS
            if last:
                self.progress(1.0)


# ------------------------------------------------------------------ guards of a run
def _check_wall(value: Any) -> float:
    """A wall-clock guard in (0, inf], else a StructureError naming max_wall_s."""
    if isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool):
        v = float(value)
        if v > 0 and not math.isnan(v):
            return v
    shown = f"{float(value):g}" if isinstance(value, np.integer | np.floating) else repr(value)
    raise StructureError(f"max_wall_s = {shown} is outside (0, inf]: the wall-clock guard of "
                         "a run, s")


def _wall_projection(max_wall_s: float, t: float, t0: float, t1: float, step: int,
                     started: float) -> SolverError | None:
    """A SolverError when the wall time the run so far projects for the span is past the guard."""
    if math.isinf(max_wall_s) or not t > t0:
        return None
    need = (time.perf_counter() - started) * (t1 - t0) / (t - t0)
    if need <= max_wall_s:
        return None
    return SolverError(
        f"simulation stopped at t = {t:.6g} s of {t1:g} s (step {step}): at its pace so far the "
        f"run would take about {need:.3g} s, more than the wall-clock guard max_wall_s = "
        f"{max_wall_s:g} s (tenseg simulate --max-wall); raise it, shorten the span "
        "or use a larger step")


def _wall_stop(max_wall_s: float, t: float, t1: float, step: int) -> SolverError:
    return SolverError(
        f"simulation stopped at t = {t:.6g} s of {t1:g} s (step {step}): it ran past the "
        f"wall-clock guard max_wall_s = {max_wall_s:g} s (tenseg simulate "
        "--max-wall); raise it, shorten the span or use a larger step")


def _fastest_rate(model: SimulationModel, t: float, x: np.ndarray) -> float | None:
    r"""About the largest :math:`|\lambda|` of the Jacobian of ``rhs`` at ``x`` (power iteration).

    Used to refuse a step beyond RK4's stability region before a run
    (:func:`check_step_bound`) and to explain a blow-up: RK4 is stable for
    :math:`h|\lambda| \lesssim 2.8`.  Finite differences of ``rhs``; powers of
    :math:`\mathbf J^2` because an undamped oscillation gives the pair :math:`\pm i\omega`.
    """
    try:
        rng = np.random.default_rng(0)
        f0 = model.rhs(t, x)
        scale = max(float(np.abs(x).max(initial=0.0)), 1.0)
        v = rng.standard_normal(x.size)
        v /= np.linalg.norm(v)
        lam2 = 0.0
        for _ in range(40):
            w = v
            for _ in range(2):
                eps = 1e-7 * scale
                w = (model.rhs(t, x + eps * w) - f0) / eps
            nw = float(np.linalg.norm(w))
            if not math.isfinite(nw) or nw == 0.0:
                return None
            lam2 = nw
            v = w / nw
        rate = math.sqrt(lam2)
        return rate if math.isfinite(rate) and rate > 0 else None
    except Exception:  # an explanation must never hide the original failure
        return None


# The stability region of RK4, |1 + z + z^2/2 + z^3/6 + z^4/24| <= 1, in the left half-plane
# reaches |z| = 2.616 (at 127 degrees) to 2.960 (at 98 degrees); 2.785 on the real axis
# (a damped decay) and 2.828 on the imaginary one (an undamped oscillation).
RK4_SURE_STABLE = 2.6156
RK4_SURE_UNSTABLE = 2.9602


def check_step_bound(model: SimulationModel, dt: float, t: float, x: np.ndarray,
                     what: str = "simulation") -> None:
    r"""Refuse a fixed RK4 step beyond its stability region at the start state.

    The fastest rate :math:`|\lambda|` of the start state's Jacobian (power
    iteration, :func:`_fastest_rate`): for :math:`h|\lambda| > 2.96` every direction
    of :math:`\lambda` lies outside RK4's region, so that motion grows at every step
    and the run is wrong even where slackening strings keep it bounded (a string
    damping too large for the step does this).  Below that the run goes on (from
    2.62 to 2.96 it depends on the angle of :math:`\lambda`; a later blow-up is
    explained by :meth:`RK4.blow_up_cause`).

    Raises
    ------
    SolverError
        With the rate, the largest safe step and the way out.
    """
    with np.errstate(all="ignore"):
        rate = _fastest_rate(model, t, x)
    if rate is None or not dt * rate > RK4_SURE_UNSTABLE:
        return
    raise SolverError(
        f"{what} refused before its first step: dt = {dt:g} is too large: the fastest motion "
        f"of the initial state has a rate of about {rate:.3g} 1/s (the stiffest string, "
        f"or the string damping), beyond RK4's stability region for dt > "
        f"{RK4_SURE_UNSTABLE / rate:.3g} s; use dt <= {RK4_SURE_STABLE / rate:.3g} s, less "
        f"damping, or {_ADAPTIVE_HINT}")


def _blow_up(model: SimulationModel, integrator: Integrator, t: float, step: int,
             x_start: tuple[float, np.ndarray], what: str) -> SolverError:
    """The SolverError of a run that went wrong at (t, step), with its likely cause.

    The cause is the integrator's, judged at the start state ``x_start`` = (t0, x0),
    which is still meaningful when the failing state has already overflowed.
    """
    cause = integrator.blow_up_cause(model, x_start)
    return SolverError(f"simulation stopped at t = {t:.6g} s (step {step}): {what}; {cause}")


def _check_drift(model: SimulationModel, integrator: Integrator, x: np.ndarray,
                 x_start: tuple[float, np.ndarray], t: float, step: int, limit: float) -> float:
    """The unit error of ``x``; a SolverError when it exceeds ``limit`` (or is not finite)."""
    err = float(model.unit_error(x))
    if not err <= limit:  # also catches nan
        raise _blow_up(model, integrator, t, step, x_start,
                       f"max | ||b_j|| - 1 | = {err:.3g} exceeds max_unit_error = {limit:g} "
                       "(the rod-length constraint (5.6) is lost)")
    return err


def _evaluation(model: SimulationModel) -> tuple[Rhs, Callable[[], np.ndarray | None] | None]:
    """The right-hand side a run steps, and the slack flags of its last evaluation (or None).

    The model's ``evaluation()`` serves only when it evaluates this model: a wrapper
    that forwards its attributes to another model steps its own ``rhs``.
    """
    make = getattr(model, "evaluation", None)
    run = make() if callable(make) else None
    if run is None or getattr(run, "model", None) is not model:
        return model.rhs, None
    return run.rhs, run.last_slack


# ------------------------------------------------------------------ RK4
@dataclass(frozen=True)
class RK4:
    r"""The classical fourth-order Runge-Kutta method with a fixed step ``dt`` (s).

    One step from :math:`(t, \mathbf x)` with :math:`h = dt`:

    .. math::
        \mathbf k_1 = \mathbf f(t, \mathbf x),\quad
        \mathbf k_2 = \mathbf f(t + \tfrac h2, \mathbf x + \tfrac h2\mathbf k_1),\quad
        \mathbf k_3 = \mathbf f(t + \tfrac h2, \mathbf x + \tfrac h2\mathbf k_2),\quad
        \mathbf k_4 = \mathbf f(t + h, \mathbf x + h\mathbf k_3),

    .. math:: \mathbf x \leftarrow \mathbf x + \tfrac h6(\mathbf k_1 + 2\mathbf k_2
              + 2\mathbf k_3 + \mathbf k_4).

    The global error is :math:`O(h^4)`; on the imaginary axis (undamped
    oscillation of angular frequency :math:`\omega`) it is stable for
    :math:`h\omega < 2\sqrt2`.  When ``dt`` does not divide the time span the
    last step is shortened to end exactly at ``t_span[1]``.

    Parameters
    ----------
    dt : float
        The step (s, > 0).
    max_wall_s : float
        Wall-clock guard (s, > 0, default ``inf``): the run stops with a
        :class:`~tenseg.errors.SolverError` once it has lasted this long
        (checked every 8 steps), or when its pace projects to longer (every
        1000 steps).

    Raises
    ------
    StructureError
        For ``dt`` not a finite number > 0 or ``max_wall_s`` not > 0.
    """

    dt: float
    max_wall_s: float = math.inf

    def __post_init__(self) -> None:
        object.__setattr__(self, "dt", check_real(
            "dt", self.dt, low=0.0, low_open=True, hint="the RK4 time step, s"))
        object.__setattr__(self, "max_wall_s", _check_wall(self.max_wall_s))

    def __str__(self) -> str:
        return f"RK4(dt={self.dt:g})"

    def step(self, f: Rhs, t: float, x: np.ndarray, h: float | None = None, *,
             k1: np.ndarray | None = None,
             work: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
        r"""One RK4 step of size ``h`` (default ``dt``) from ``x`` at ``t``: the new state.

        ``x`` is unchanged.  ``k1`` is :math:`\mathbf f(t, \mathbf x)` when the caller has
        it; ``work`` two arrays shaped like ``x`` for the stages, reused from step to
        step.  Each stage is consumed before the next call of ``f``, so an ``f`` that
        returns a reused buffer is integrated correctly.
        """
        h = self.dt if h is None else h
        half = 0.5 * h
        stage, acc = (np.empty_like(x), np.empty_like(x)) if work is None else work
        if k1 is None:
            k1 = f(t, x)
        np.copyto(acc, k1)
        np.multiply(k1, half, out=stage)
        stage += x
        k2 = f(t + half, stage)
        acc += k2
        acc += k2
        np.multiply(k2, half, out=stage)
        stage += x
        k3 = f(t + half, stage)
        acc += k3
        acc += k3
        np.multiply(k3, h, out=stage)
        stage += x
        k4 = f(t + h, stage)
        acc += k4
        acc *= h / 6.0
        return x + acc

    def run(self, model: SimulationModel, x: np.ndarray, t0: float, t1: float,
            recorder: Recorder, *, project: bool, limit: float) -> tuple[int, int]:
        """The fixed-step loop from (t0, x) to t1: (steps, right-hand-side calls).

        Every step is checked for a state that is not finite; every 8th step and
        every saved one for the drift (against ``limit``) and the wall clock; every
        1000th for the wall time the span projects to.
        """
        dt = self.dt
        span = t1 - t0
        n = round(span / dt)
        exact = n >= 1 and abs(n * dt - span) <= 1e-9 * span
        if not exact:
            n = math.ceil(span / dt)
        # a run's evaluation that remembers the slack flags of its last evaluation saves
        # one string evaluation per step: the first stage of step k sees the state after
        # step k - 1
        check_step_bound(model, dt, t0, x)
        rhs, last_slack = _evaluation(model)
        work = (np.empty_like(x), np.empty_like(x))
        start = (t0, x.copy())
        started = time.perf_counter()
        deadline = started + self.max_wall_s
        for k in range(1, n + 1):
            t = t0 + (k - 1) * dt
            k1 = rhs(t, x)
            if last_slack is not None and k > 1:
                flags = last_slack()
                if flags is not None:
                    recorder.slack_update(flags)
            x = self.step(rhs, t, x, dt if (k < n or exact) else t1 - t, k1=k1, work=work)
            t_new = t1 if k == n else t0 + k * dt
            if not math.isfinite(float(x.sum())):
                raise _blow_up(model, self, t, k, start, "the state is no longer finite")
            if k % _CHECK_EVERY == 0 and time.perf_counter() > deadline:
                raise _wall_stop(self.max_wall_s, t_new, t1, k)
            if k % _PROJECT_EVERY == 0 and k < n:
                late = _wall_projection(self.max_wall_s, t_new, t0, t1, k, started)
                if late is not None:
                    raise late
            if k % _CHECK_EVERY == 0 or k % recorder.save_every == 0 or k == n:
                drift = _check_drift(model, self, x, start, t_new, k, limit)
                recorder.max_drift = max(recorder.max_drift, drift) if project else 0.0
            if project:
                np.copyto(x, model.project(x))
            # with last_slack the switches are counted at the next step's first stage,
            # and for the final state here
            recorder.step(k, t_new, x, k == n, slack=last_slack is None or k == n)
        return n, 4 * n

    def blow_up_cause(self, model: SimulationModel, start: tuple[float, np.ndarray]) -> str:
        """A step too large for the fastest motion of the start state, or too coarse."""
        dt = self.dt
        with np.errstate(all="ignore"):
            rate = _fastest_rate(model, *start)
        if rate is not None and dt >= 2.8 / rate:
            return (f"dt = {dt:g} is too large: the fastest motion of the initial state has a "
                    f"rate of about {rate:.3g} 1/s and RK4 needs dt < 2.8/rate = "
                    f"{2.8 / rate:.3g} s; use a smaller dt (several steps per period of the "
                    f"stiffest string) or {_ADAPTIVE_HINT}")
        if rate is not None:
            # within RK4's linear stability bound: the motion itself (a large perturbation,
            # fast spinning rods) outruns the step's accuracy
            return (f"dt = {dt:g} is within RK4's stability bound at the initial state "
                    f"({2.8 / rate:.3g} s), but too coarse for this motion; use a smaller dt, "
                    f"a smaller perturbation, or {_ADAPTIVE_HINT}")
        return (f"dt = {dt:g} is probably too large for the stiffest string and lightest "
                f"rod; try dt = {dt / 10:g} or {_ADAPTIVE_HINT}")


#: How to ask for the adaptive integrator, from Python and from the command line.
_ADAPTIVE_HINT = "Adaptive() (tenseg simulate --adaptive)"


# ------------------------------------------------------------------ adaptive
@dataclass(frozen=True)
class Adaptive:
    r"""An adaptive scipy.integrate solver (``solve_ivp``'s methods), DOP853 by default.

    Parameters
    ----------
    method : str
        One of ``"DOP853"`` (8th order, the default: the most accurate per
        right-hand-side call at tight tolerances), ``"RK45"``, ``"RK23"``,
        ``"Radau"``, ``"BDF"``, ``"LSODA"``.
    rtol, atol : float
        Relative and absolute local error tolerances (> 0).
    max_step : float
        Largest step (s, > 0; ``inf`` lets the solver choose).
    max_steps : int
        Step bound (>= 1, default :data:`ADAPTIVE_MAX_STEPS`, 10^6).  A span
        of more than ``max_steps * max_step`` is refused before the first
        step; a run that takes ``max_steps`` steps stops, and so does one whose
        steps so far project to more than ``max_steps`` for the span (checked
        every 1000 steps).
    max_wall_s : float
        Wall-clock guard (s, > 0, default ``inf``): the run stops once it has
        lasted this long, or when its pace so far projects to longer
        (checked every 1000 steps).

    A step that underflows against t (below :math:`10^3\,\epsilon\max(|t|,
    t_1 - t_0)`, :math:`\epsilon` the machine epsilon, after the first 20
    steps) stops the run too: the model is too stiff for the span.  Each stop
    is a :class:`~tenseg.errors.SolverError` giving the cause.

    Raises
    ------
    StructureError
        For an unknown method, a non-positive tolerance or step, or a bound
        out of range.
    """

    method: str = "DOP853"
    rtol: float = 1e-9
    atol: float = 1e-12
    max_step: float = math.inf
    max_steps: int = ADAPTIVE_MAX_STEPS
    max_wall_s: float = math.inf

    def __post_init__(self) -> None:
        if not isinstance(self.method, str) or self.method not in ADAPTIVE_METHODS:
            raise StructureError(f"method = {self.method!r} is not one of "
                                 f"{', '.join(ADAPTIVE_METHODS)} (scipy.integrate solvers)")
        object.__setattr__(self, "rtol", check_real(
            "rtol", self.rtol, low=0.0, high=1.0, low_open=True, high_open=True,
            hint="relative tolerance of the adaptive solver"))
        object.__setattr__(self, "atol", check_real(
            "atol", self.atol, low=0.0, low_open=True, hint="absolute tolerance of the solver"))
        step = self.max_step
        if not (isinstance(step, int | float | np.floating | np.integer)
                and not isinstance(step, bool) and step > 0 and not math.isnan(step)):
            raise StructureError(f"max_step = {step!r} is outside (0, inf]: the largest step "
                                 "of the adaptive solver, s")
        object.__setattr__(self, "max_step", float(step))
        object.__setattr__(self, "max_steps", check_int(
            "max_steps", self.max_steps, 1, "the most steps of the adaptive solver"))
        object.__setattr__(self, "max_wall_s", _check_wall(self.max_wall_s))

    def __str__(self) -> str:
        extra = "" if math.isinf(self.max_step) else f", max_step={self.max_step:g}"
        return f"{self.method}(rtol={self.rtol:g}, atol={self.atol:g}{extra})"

    def _solver(self, f: Rhs, t0: float, x: np.ndarray, t1: float) -> Any:
        from scipy import integrate

        return getattr(integrate, self.method)(f, t0, x, t1, rtol=self.rtol, atol=self.atol,
                                               max_step=self.max_step)

    def step(self, f: Rhs, t: float, x: np.ndarray, h: float) -> np.ndarray:
        """The state at ``t + h`` from ``x`` at ``t``: the solver's own steps over ``h``.

        The solver starts afresh (its first step is its own guess).

        Raises
        ------
        SolverError
            When the solver fails or takes ``max_steps`` steps without reaching t + h.
        """
        solver = self._solver(f, t, np.array(x, dtype=float), t + h)
        taken = 0
        while solver.status == "running":
            if taken >= self.max_steps:
                raise SolverError(f"{self.method} took max_steps = {self.max_steps:,} steps "
                                  f"from t = {t:.6g} s without reaching t + h = {t + h:.6g} s")
            message = solver.step()
            taken += 1
            if solver.status == "failed":
                raise SolverError(f"{self.method} failed at t = {float(solver.t):.6g} s "
                                  f"({message})")
        return np.array(solver.y)

    def run(self, model: SimulationModel, x: np.ndarray, t0: float, t1: float,
            recorder: Recorder, *, project: bool, limit: float) -> tuple[int, int]:
        """The adaptive loop from (t0, x) to t1: (steps, right-hand-side calls).

        The solver keeps its step size from step to step; every step is checked
        for failure, a state that is not finite, the drift (against ``limit``),
        underflow and the wall clock, every 1000th for the steps and the wall time
        the span projects to.  With ``project`` the projected state restarts the
        explicit solver consistently.
        """
        if project and self.method not in _PROJECTABLE:
            raise StructureError(f"project=True works with RK4 or the explicit methods "
                                 f"{', '.join(_PROJECTABLE)}; got method = {self.method!r}")
        span = t1 - t0
        bound = self.max_steps
        if span / self.max_step > bound:
            raise StructureError(
                f"the span {span:g} s at a largest step max_step = {self.max_step:g} s (--dt) "
                f"is at least {span / self.max_step:.3g} steps, more than max_steps = "
                f"{bound:,} (--max-steps): give a larger max_step or a shorter span")
        solver = self._solver(model.rhs, t0, x, t1)
        k = 0
        start = (t0, x.copy())
        started = time.perf_counter()
        deadline = started + self.max_wall_s
        t_prev = t0
        while solver.status == "running":
            if k >= bound:
                raise SolverError(
                    f"simulation stopped at t = {t_prev:.6g} s of {t1:g} s: {self.method} "
                    f"took max_steps = {bound:,} steps (--max-steps); raise it, shorten the "
                    "span or use RK4 with a fixed step")
            message = solver.step()
            k += 1
            t = float(solver.t)
            if solver.status == "failed":
                raise _blow_up(model, self, t, k, start, f"{self.method} failed ({message})")
            if solver.status == "running":
                self._pace(t, t - t_prev, t0, t1, k, started, deadline)
            t_prev = t
            y = solver.y
            if not np.all(np.isfinite(y)):
                raise _blow_up(model, self, t, k, start, "the state is no longer finite")
            drift = _check_drift(model, self, y, start, t, k, limit)
            if project:
                recorder.max_drift = max(recorder.max_drift, drift)
                # restart consistently: the explicit RK solvers carry (t, y, f) between steps
                solver.y = model.project(y)
                solver.f = model.rhs(t, solver.y)
                solver.nfev += 1
            recorder.step(k, t, solver.y, solver.status != "running")
        return k, int(solver.nfev)

    def _pace(self, t: float, h: float, t0: float, t1: float, k: int, started: float,
              deadline: float) -> None:
        """Stop a run whose step underflowed, or whose steps or wall time so far project past
        the bounds, or that ran past the wall clock."""
        span = t1 - t0
        if k >= _UNDERFLOW_AFTER and h < _UNDERFLOW_EPS * np.finfo(float).eps * max(abs(t), span):
            raise self._underflow(h, t, t0, t1, k)
        if k % _PROJECT_EVERY == 0:
            late = _wall_projection(self.max_wall_s, t, t0, t1, k, started)
            if late is not None:
                raise late
            need = k * span / (t - t0)
            if need > self.max_steps:
                raise SolverError(
                    f"simulation stopped at t = {t:.6g} s of {t1:g} s (step {k}): at the "
                    f"steps so far (about {(t - t0) / k:.3g} s) {self.method} would "
                    f"need about {need:.3g} steps, more than max_steps = {self.max_steps:,} "
                    "(--max-steps): shorten the span or raise max_steps")
        if time.perf_counter() > deadline:
            raise _wall_stop(self.max_wall_s, t, t1, k)

    def _underflow(self, h: float, t: float, t0: float, t1: float, step: int) -> SolverError:
        """The SolverError of an adaptive step too small for t or for the span."""
        span = t1 - t0
        if abs(t) >= span:
            why = ("below the resolution of t: the model is too stiff for this span (check the "
                   "stiffest string and the lightest rod)")
        else:
            why = (f"at that size the span of {span:g} s needs more than "
                   f"{span / max(h, 1e-300):.3g} steps, more than max_steps = "
                   f"{self.max_steps:,} (--max-steps): the model is too stiff for this span "
                   "(check the stiffest string and the lightest rod) or the span is too long")
        return SolverError(
            f"simulation stopped at step {step}: the adaptive step of {self.method} fell to "
            f"{h:.3g} s at t = {t:.3g} s; {why}")

    def blow_up_cause(self, model: SimulationModel, start: tuple[float, np.ndarray]) -> str:
        """The solver could not keep its tolerances: probably an unbounded motion."""
        return (f"{self} could not keep the error within its tolerances; the motion may "
                "be unbounded (a string that cannot hold the rods, a load without support)")
