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
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..errors import SolverError, StructureError
from ..validation import check_int, check_real
from .result import SimulationResult

__all__ = ["RK4", "Adaptive", "Integrator", "SimulationModel", "simulate"]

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


class SimulationModel(Protocol):
    """What :func:`simulate` needs of a model (:class:`~tenseg.dynamics.model.RodModel` has it)."""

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


Integrator = RK4 | Adaptive


def _check_wall(value: Any) -> float:
    """A wall-clock guard in (0, inf], else a StructureError naming max_wall_s."""
    if isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool):
        v = float(value)
        if v > 0 and not math.isnan(v):
            return v
    shown = f"{float(value):g}" if isinstance(value, np.integer | np.floating) else repr(value)
    raise StructureError(f"max_wall_s = {shown} is outside (0, inf]: the wall-clock guard of "
                         "a run, s")


def _wall_projection(integrator: Integrator, t: float, t0: float, t1: float, step: int,
                     started: float) -> SolverError | None:
    """A SolverError when the wall time the run so far projects for the span is past the guard."""
    if math.isinf(integrator.max_wall_s) or not t > t0:
        return None
    need = (time.perf_counter() - started) * (t1 - t0) / (t - t0)
    if need <= integrator.max_wall_s:
        return None
    return SolverError(
        f"simulation stopped at t = {t:.6g} s of {t1:g} s (step {step}): at its pace so far the "
        f"run would take about {need:.3g} s, more than the wall-clock guard max_wall_s = "
        f"{integrator.max_wall_s:g} s (tenseg simulate --max-wall); raise it, shorten the span "
        "or use a larger step")


def _wall_stop(integrator: Integrator, t: float, t1: float, step: int) -> SolverError:
    return SolverError(
        f"simulation stopped at t = {t:.6g} s of {t1:g} s (step {step}): it ran past the "
        f"wall-clock guard max_wall_s = {integrator.max_wall_s:g} s (tenseg simulate "
        "--max-wall); raise it, shorten the span or use a larger step")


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


def _fastest_rate(model: SimulationModel, t: float, x: np.ndarray) -> float | None:
    r"""About the largest :math:`|\lambda|` of the Jacobian of ``rhs`` at ``x`` (power iteration).

    Used only to explain a blow-up: RK4 is stable for :math:`h|\lambda| \lesssim
    2.8`.  Finite differences of ``rhs``; powers of :math:`\mathbf J^2` because
    an undamped oscillation gives the pair :math:`\pm i\omega`.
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


#: How to ask for the adaptive integrator, from Python and from the command line.
_ADAPTIVE_HINT = "Adaptive() (tenseg simulate --adaptive)"


def _blow_up(model: SimulationModel, integrator: Integrator, t: float, step: int,
             x_start: tuple[float, np.ndarray], what: str) -> SolverError:
    """The SolverError of a run that went wrong at (t, step), with its likely cause.

    For RK4 the cause is judged at the start state ``x_start`` = (t0, x0), which
    is still meaningful when the failing state has already overflowed.
    """
    if isinstance(integrator, RK4):
        dt = integrator.dt
        with np.errstate(all="ignore"):
            rate = _fastest_rate(model, *x_start)
        if rate is not None and dt >= 2.8 / rate:
            cause = (f"dt = {dt:g} is too large: the fastest motion of the initial state has a "
                     f"rate of about {rate:.3g} 1/s and RK4 needs dt < 2.8/rate = "
                     f"{2.8 / rate:.3g} s; use a smaller dt (several steps per period of the "
                     f"stiffest string) or {_ADAPTIVE_HINT}")
        elif rate is not None:
            # within RK4's linear stability bound: the motion itself (a large perturbation,
            # fast spinning rods) outruns the step's accuracy
            cause = (f"dt = {dt:g} is within RK4's stability bound at the initial state "
                     f"({2.8 / rate:.3g} s), but too coarse for this motion; use a smaller dt, "
                     f"a smaller perturbation, or {_ADAPTIVE_HINT}")
        else:
            cause = (f"dt = {dt:g} is probably too large for the stiffest string and lightest "
                     f"rod; try dt = {dt / 10:g} or {_ADAPTIVE_HINT}")
    else:
        cause = (f"{integrator} could not keep the error within its tolerances; the motion may "
                 "be unbounded (a string that cannot hold the rods, a load without support)")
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


class _Recorder:
    """Saved states and the per-step bookkeeping (slack switches, drift, progress)."""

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

    def slack_update(self, cur: np.ndarray) -> None:
        """Count the taut -> slack switches from the previous state's flags to ``cur``."""
        cur = np.asarray(cur, dtype=bool)
        self.slack_events += int(np.count_nonzero(cur > self.prev_slack))  # False -> True
        self.prev_slack = cur

    def step(self, k: int, t: float, x: np.ndarray, last: bool, slack: bool = True) -> None:
        if slack:
            self.slack_update(self.model.slack(x))
        if last or k % self.save_every == 0:
            self.times.append(t)
            self.states.append(x.copy())
        if self.progress is not None:
            frac = min((t - self.t0) / self.span, 1.0)
            if frac >= self.next_mark and not last:
                self.progress(frac)
                self.next_mark = (math.floor(frac * _PROGRESS_CALLS) + 1) / _PROGRESS_CALLS
            if last:
                self.progress(1.0)


def _run_rk4(model: SimulationModel, integrator: RK4, x: np.ndarray, t0: float, t1: float,
             rec: _Recorder, project: bool, limit: float) -> tuple[int, int]:
    dt = integrator.dt
    span = t1 - t0
    n = round(span / dt)
    exact = n >= 1 and abs(n * dt - span) <= 1e-9 * span
    if not exact:
        n = math.ceil(span / dt)
    # Work arrays made once: the stage input and the weighted sum of the stages.  Each
    # stage k is consumed before the next rhs call, so a model that returns a reused
    # buffer is integrated correctly.
    stage = np.empty_like(x)
    acc = np.empty_like(x)
    start = (t0, x.copy())
    # a model whose evaluation for a run remembers the slack flags of its last evaluation
    # saves one string evaluation per step: the first stage of step k sees the state after
    # step k - 1
    make = getattr(model, "evaluation", None)
    run = make() if make is not None else None
    rhs = model.rhs if run is None else run.rhs
    last_slack = None if run is None else run.last_slack
    started = time.perf_counter()
    deadline = started + integrator.max_wall_s
    for k in range(1, n + 1):
        t = t0 + (k - 1) * dt
        h = dt if (k < n or exact) else t1 - t
        half = 0.5 * h
        k1 = rhs(t, x)
        if last_slack is not None and k > 1:
            flags = last_slack()
            if flags is not None:
                rec.slack_update(flags)
        np.copyto(acc, k1)
        np.multiply(k1, half, out=stage)
        stage += x
        k2 = rhs(t + half, stage)
        acc += k2
        acc += k2
        np.multiply(k2, half, out=stage)
        stage += x
        k3 = rhs(t + half, stage)
        acc += k3
        acc += k3
        np.multiply(k3, h, out=stage)
        stage += x
        k4 = rhs(t + h, stage)
        acc += k4
        acc *= h / 6.0
        x += acc
        t_new = t1 if k == n else t0 + k * dt
        if not math.isfinite(float(x.sum())):
            raise _blow_up(model, integrator, t, k, start, "the state is no longer finite")
        if k % _CHECK_EVERY == 0 and time.perf_counter() > deadline:
            raise _wall_stop(integrator, t_new, t1, k)
        if k % _PROJECT_EVERY == 0 and k < n:
            late = _wall_projection(integrator, t_new, t0, t1, k, started)
            if late is not None:
                raise late
        if k % _CHECK_EVERY == 0 or k % rec.save_every == 0 or k == n:
            drift = _check_drift(model, integrator, x, start, t_new, k, limit)
            rec.max_drift = max(rec.max_drift, drift) if project else 0.0
        if project:
            np.copyto(x, model.project(x))
        # with last_slack the switches are counted at the next step's first stage,
        # and for the final state here
        rec.step(k, t_new, x, k == n, slack=last_slack is None or k == n)
    return n, 4 * n


def _underflow(integrator: Adaptive, h: float, t: float, t0: float, t1: float,
               step: int) -> SolverError:
    """The SolverError of an adaptive step too small for t or for the span."""
    span = t1 - t0
    if abs(t) >= span:
        why = ("below the resolution of t: the model is too stiff for this span (check the "
               "stiffest string and the lightest rod)")
    else:
        why = (f"at that size the span of {span:g} s needs more than {span / max(h, 1e-300):.3g} "
               f"steps, more than max_steps = {integrator.max_steps:,} (--max-steps): the model "
               "is too stiff for this span (check the stiffest string and the lightest rod) or "
               "the span is too long")
    return SolverError(
        f"simulation stopped at step {step}: the adaptive step of {integrator.method} fell to "
        f"{h:.3g} s at t = {t:.3g} s; {why}")


def _run_adaptive(model: SimulationModel, integrator: Adaptive, x: np.ndarray, t0: float,
                  t1: float, rec: _Recorder, project: bool, limit: float) -> tuple[int, int]:
    from scipy import integrate

    if project and integrator.method not in _PROJECTABLE:
        raise StructureError(f"project=True works with RK4 or the explicit methods "
                             f"{', '.join(_PROJECTABLE)}; got method = {integrator.method!r}")
    span = t1 - t0
    bound = integrator.max_steps
    if span / integrator.max_step > bound:
        raise StructureError(
            f"the span {span:g} s at a largest step max_step = {integrator.max_step:g} s (--dt) "
            f"is at least {span / integrator.max_step:.3g} steps, more than max_steps = "
            f"{bound:,} (--max-steps): give a larger max_step or a shorter span")
    solver = getattr(integrate, integrator.method)(
        model.rhs, t0, x, t1, rtol=integrator.rtol, atol=integrator.atol,
        max_step=integrator.max_step)
    k = 0
    start = (t0, x.copy())
    started = time.perf_counter()
    deadline = started + integrator.max_wall_s
    t_prev = t0
    h_floor = _UNDERFLOW_EPS * np.finfo(float).eps
    while solver.status == "running":
        if k >= bound:
            raise SolverError(
                f"simulation stopped at t = {t_prev:.6g} s of {t1:g} s: {integrator.method} "
                f"took max_steps = {bound:,} steps (--max-steps); raise it, shorten the span "
                "or use RK4 with a fixed step")
        message = solver.step()
        k += 1
        t = float(solver.t)
        if solver.status == "failed":
            raise _blow_up(model, integrator, t, k, start, f"{integrator.method} failed "
                           f"({message})")
        h = t - t_prev
        if solver.status == "running":
            if k >= _UNDERFLOW_AFTER and h < h_floor * max(abs(t), span):
                raise _underflow(integrator, h, t, t0, t1, k)
            if k % _PROJECT_EVERY == 0:
                late = _wall_projection(integrator, t, t0, t1, k, started)
                if late is not None:
                    raise late
                need = k * span / (t - t0)
                if need > bound:
                    raise SolverError(
                        f"simulation stopped at t = {t:.6g} s of {t1:g} s (step {k}): at the "
                        f"steps so far (about {(t - t0) / k:.3g} s) {integrator.method} would "
                        f"need about {need:.3g} steps, more than max_steps = {bound:,} "
                        "(--max-steps): shorten the span or raise max_steps")
            if time.perf_counter() > deadline:
                raise _wall_stop(integrator, t, t1, k)
        t_prev = t
        y = solver.y
        if not np.all(np.isfinite(y)):
            raise _blow_up(model, integrator, t, k, start, "the state is no longer finite")
        drift = _check_drift(model, integrator, y, start, t, k, limit)
        if project:
            rec.max_drift = max(rec.max_drift, drift)
            # restart consistently: the explicit RK solvers carry (t, y, f) between steps
            solver.y = model.project(y)
            solver.f = model.rhs(t, solver.y)
            solver.nfev += 1
        rec.step(k, t, solver.y, solver.status != "running")
    return k, int(solver.nfev)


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
             integrator: Integrator = RK4(1e-4), save_every: int = 1, project: bool = False,
             max_unit_error: float = 1e-3,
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
        (scipy's DOP853 with ``rtol = 1e-9``, ``atol = 1e-12``).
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
    if not isinstance(integrator, RK4 | Adaptive):
        raise StructureError(f"integrator must be RK4(dt) or Adaptive(...); got "
                             f"{type(integrator).__name__}")
    t0, t1 = _time_span(t_span)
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
    x = _initial_state(model, x0, limit)
    rec = _Recorder(model, x, t0, t1, save_every, progress)
    start = time.perf_counter()
    # A blow-up overflows inside the model; it is detected from the state and reported
    # as a SolverError, so numpy's warnings on the way there are noise.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        if isinstance(integrator, RK4):
            steps, calls = _run_rk4(model, integrator, x, t0, t1, rec, bool(project), limit)
        else:
            steps, calls = _run_adaptive(model, integrator, x, t0, t1, rec, bool(project),
                                         limit)
    wall = time.perf_counter() - start
    states = np.array(rec.states)
    hist = _histories(model, states)
    notes = tuple(str(s) for s in getattr(model, "notes", ()))
    return SimulationResult(
        times=np.array(rec.times), states=states, **hist, steps=int(steps), rhs_calls=int(calls),
        wall_s=float(wall), integrator=str(integrator), slack_events=int(rec.slack_events),
        projected=bool(project), max_drift_corrected=float(rec.max_drift), notes=notes)
