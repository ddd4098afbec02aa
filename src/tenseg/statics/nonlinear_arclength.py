r"""The arc-length method: following an equilibrium path through limit points.

The load factor t becomes an unknown of the path
:math:`\mathbf g(\mathbf z, t) = \mathbf 0`, and each step advances a distance
:math:`\Delta s` along it in the scaled norm
:math:`\|\Delta\mathbf z\|^2/U^2 + \Delta t^2` (U the size of the linear response
to the full load, so that both parts weigh alike at the start).  The predictor
follows the tangent :math:`\mathbf v = \mathbf K^{-1}\partial_t\mathbf g`,
:math:`\Delta t = \pm\Delta s/\sqrt{\|\mathbf v\|^2/U^2 + 1}`, with the sign that
keeps the direction of the previous step; the corrector is Newton's method on
the normal plane to the predictor (Riks 1979, Ramm 1981; Crisfield,
*Non-linear Finite Element Analysis of Solids and Structures*, vol. 1, 1991,
Sec. 9.3): each iteration solves :math:`\mathbf K\mathbf a = \mathbf g` and
:math:`\mathbf K\mathbf b = \partial_t\mathbf g` with one factorisation and takes
:math:`\delta t = -\Delta\mathbf z_p^T\mathbf a/U^2 \,/\, (\Delta\mathbf z_p^T\mathbf b/U^2
+ \Delta t_p)`, :math:`\delta\mathbf z = \mathbf a + \delta t\,\mathbf b`.

The arc length grows (up to twice) after quick steps and is halved after a
failed one.  A step whose corrector crosses a critical point (the sign of the
determinant of the Newton matrix changes between its start, its iterates and
its end) is halved too, down to :math:`2^{-6}` of the first length: a long step
can otherwise jump over a limit point, or over both turning points of a snap
through, and land on a rising branch with nothing to show for it.  A *limit
point* is passed when the load factor, having risen, falls, or when the
determinant changes sign and a walk with shorter steps from the state before
finds the load factor falling: the path keeps the state before it, and the
largest load factor is refined by restarting from that state with arc lengths
cut by 8 until they are :math:`10^{-8}` of the first, each state converged to
:math:`10^{-2}` of the tolerance (at least :math:`10^{-12}`, above the rounding
floor of the residual), a step that does not converge halved (the error of
the limit load is then of the order of the square of that arc length).  A sign
change without a fall is a bifurcation, not a limit point.  The path ends at
t = 1 (the last step is cut to land on it, then corrected by load control) or
after ``max_steps`` steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._progress import stage
from ..errors import SolverError
from .nonlinear import MAX_HALVINGS, NewtonOutcome, _start, newton, state_of
from .nonlinear_model import ElasticModel, Evaluation
from .nonlinear_result import NonlinearPath

__all__ = ["arc_length_path"]

_TARGET_ITERATIONS = 5
_REFINE_RATIO = 8.0
_REFINE_TO = 1e-8
_RESOLVE_HALVINGS = 6  # a step crossing a critical point is halved down to 2^-6 ds0


@dataclass(eq=False)
class _Point:
    """A converged point of the path and the step that reached it."""

    out: NewtonOutcome
    dz: np.ndarray  # the increment that reached it (for the direction of the next)
    dt: float
    sign: int = 0  # the determinant sign of the Newton matrix there (0: singular)
    crossed: bool = False  # whether the step that reached it crossed a sign change


def _sign(model: ElasticModel, ev: Evaluation) -> int:
    """The determinant sign of the Newton matrix at ``ev`` (0 where it is singular)."""
    try:
        return model.determinant_sign(model.factor(ev)[0])
    except SolverError:
        return 0


def _tangent(model: ElasticModel, ev: Evaluation) -> tuple[tuple[Any, ...], np.ndarray,
                                                            np.ndarray]:
    lu, G, scale = model.factor(ev)
    dg, dc = model.load_derivative(ev)
    vz, vs = model.solve(lu, G, scale, dg, dc, ev)
    return (lu, G, scale), vz, vs


def _step(model: ElasticModel, p: _Point, ds: float, U: float, tol: float,
          max_iterations: int) -> tuple[_Point | None, int]:
    """One predictor-corrector step of length ``ds`` from ``p``; None when it fails."""
    ev0 = p.out.ev
    try:
        fac0, vz, vs = _tangent(model, ev0)
    except SolverError:
        return None, 0
    sign0, crossed = p.sign or model.determinant_sign(fac0[0]), False
    sign = 1.0 if (p.dz @ vz) / U ** 2 + p.dt >= 0 else -1.0
    dt = sign * ds / math.sqrt(float(vz @ vz) / U ** 2 + 1.0)
    dzp, dsp, dtp = dt * vz, dt * vs, dt
    dz, dsr, dtt = dzp.copy(), dsp.copy(), dtp
    for it in range(max_iterations):
        try:
            ev = model.evaluate(ev0.z + dz, ev0.t + dtt, p.out.sigma_rigid + dsr)
        except SolverError:
            return None, it
        if ev.residual <= tol:
            out = NewtonOutcome(ev, p.out.sigma_rigid + dsr, it, True, "converged")
            sign = _sign(model, ev)
            return _Point(out, dz, dtt, sign, crossed or sign != sign0), it
        try:
            fac, bz, bs = _tangent(model, ev)
            az, as_ = model.solve(fac[0], fac[1], fac[2], ev.g, ev.c, ev)
        except SolverError:
            return None, it
        crossed = crossed or model.determinant_sign(fac[0]) != sign0
        den = float(dzp @ bz) / U ** 2 + dtp
        if den == 0.0:
            return None, it
        delta = -(float(dzp @ az) / U ** 2) / den
        dz += az + delta * bz
        dsr += as_ + delta * bs
        dtt += delta
    return None, max_iterations


def _refine_limit(model: ElasticModel, before: _Point, ds: float, U: float, tol: float,
                  max_iterations: int) -> tuple[float, bool]:
    """The largest load factor near a passed limit point (module notes), and whether the
    load factor fell at all (False: no limit point within two steps of ``ds``).

    ``before`` is a point before the maximum, which lies within the two steps of
    length at most ``ds`` after it.
    """
    best, start, h, fell = before.out.ev.t, before, 2.0 * ds, False
    while h > _REFINE_TO * ds:
        h /= _REFINE_RATIO
        prev, p, hk, fell_here = start, start, h, False
        for _ in range(int(6 * _REFINE_RATIO)):
            q, _ = _step(model, p, hk, U, tol, max_iterations)
            if q is None:  # the corrector did not converge: a shorter step
                hk *= 0.5
                if hk < h / 64:
                    break
                continue
            if q.out.ev.t <= p.out.ev.t:
                fell_here = True
                break
            prev, p = p, q
            best = max(best, p.out.ev.t)
        if not fell_here and not fell:
            return best, False  # the first level walked on without a fall
        fell = True
        start = prev  # the maximum lies within two steps of h after it
    return best, fell


def arc_length_path(model: ElasticModel, *, steps: int, tol: float, max_iterations: int,
                    verdicts: str, max_steps: int) -> NonlinearPath:
    """Follow the path of ``model`` by arc length from t = 0 to t = 1 (module notes)."""
    out = _start(model, tol, max_iterations)
    _, v, _ = _tangent(model, out.ev)
    U = float(np.linalg.norm(v)) or 1.0
    ds0 = math.sqrt(2.0) / steps
    ds = ds0
    p = _Point(out, np.zeros(model.n_free), 1.0, _sign(model, out.ev))
    prev, ds_prev = p, ds
    states = [state_of(model, out, verdicts == "every")]
    iterations, t_max, limit, reason, converged = out.iterations, 0.0, False, "", False
    for _ in range(max_steps):
        q, its = _step(model, p, ds, U, tol, max_iterations)
        iterations += its
        if q is None:
            ds *= 0.5
            if ds < ds0 * 0.5 ** MAX_HALVINGS:
                reason = (f"the arc-length step from load factor {p.out.ev.t:.6g} failed at "
                          f"every length down to {ds:.3g}")
                break
            continue
        if q.crossed and ds > ds0 * 0.5 ** _RESOLVE_HALVINGS:
            ds *= 0.5  # resolve the critical point with shorter steps
            continue
        fall = q.out.ev.t < p.out.ev.t
        if (fall or q.sign != p.sign) and p.dt > 0 and not limit:
            t_best, fell = _refine_limit(model, prev if fall else p, max(ds, ds_prev), U,
                                         max(1e-2 * tol, 1e-12), max_iterations)
            if fall or fell:
                limit, t_max = True, t_best
        if q.out.ev.t >= 1.0 and q.dt > 0:
            final = newton(model, p.out.ev.z + (1.0 - p.out.ev.t) / q.dt * q.dz, 1.0,
                           q.out.sigma_rigid, tol=tol, max_iterations=max_iterations)
            iterations += final.iterations
            if final.converged:
                states.append(state_of(model, final, verdicts != "none"))
                converged, reason = True, "reached the full load"
                break
            ds *= 0.5
            continue
        prev, p, ds_prev = p, q, ds
        states.append(state_of(model, p.out, verdicts == "every"))
        stage(f"{int(100 * max(0.0, min(1.0, p.out.ev.t)))}%")
        ds = min(2.0 * ds0, ds * min(2.0, max(0.5, math.sqrt(_TARGET_ITERATIONS / max(its, 1)))))
    else:
        reason = f"the path did not reach the full load in {max_steps} arc-length steps"
    if not converged and verdicts == "final":
        states[-1] = state_of(model, p.out, True)
    if limit:
        reason += f"; passed a limit point at load factor {t_max:.10g}"
    return NonlinearPath(states=tuple(states), converged=converged, reason=reason,
                         method="arc-length", limit_point=limit,
                         limit_load_factor=t_max if limit else math.nan,
                         iterations=iterations, structure=model.structure)
