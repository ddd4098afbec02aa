r"""Nonlinear statics: large displacements, slack strings, actuated rest lengths.

The equilibrium of the elastic structure of :mod:`~tenseg.statics.nonlinear_model`
(rest lengths, :math:`EA`, slack strings, elastic or rigid bars) under the loads
:math:`t\mathbf W` and the rest lengths :math:`l^0 + t\,\Delta l^0` is followed from
t = 0 to t = 1:

*Newton's method with a line search* on the tangent stiffness (Sec. 2.5, material
plus geometric): the step solves the Newton system of the model notes, and is
shortened (halved) until either the merit :math:`\phi = \|\mathbf g\|_2^2/F^2 +
\|\hat{\mathbf c}\|^2` (F the force scale, :math:`\hat c_k = c_k/L_k^2`) falls by the
Armijo factor :math:`1 - 2\cdot10^{-4}\alpha` (the Newton direction decreases
:math:`\phi` at rate :math:`-2\phi`; Nocedal and Wright, *Numerical Optimization*,
2006, Sec. 11.2) or the total potential :math:`\Pi` falls by
:math:`10^{-4}\alpha\,\mathbf g^T\Delta\mathbf z` (Armijo on the energy, which stays
continuously differentiable where a string goes slack, so that the steps across a
slackening are not cut to nothing; elastic bars only).  It
stops when the relative residual is below ``tol``.  From an equilibrium with
t = 0 the first step under a load is exactly the linear response
:math:`\mathbf K\mathbf h = \mathbf w` of :func:`~tenseg.statics.static_displacements`.

*Load control* (``method="newton"``): ``steps`` equal load increments, each
halved (up to :data:`MAX_HALVINGS` times) when Newton fails; a step that fails
ends the path with the last converged state kept and the reason given.  When the
last states lose stiffness (the lowest eigenvalue falls towards zero) the
failure is reported as a limit point.

*Arc length* (``method="arc-length"``, :mod:`~tenseg.statics.nonlinear_arclength`):
the load factor is an unknown and the path is followed through limit points.

Each converged state carries its residual, its slack strings, the lowest
eigenvalue of the tangent stiffness on the elastic displacements and the
stability verdict of :func:`~tenseg.statics.stability` (rigid bars: of the
stiffness reduced to the displacements that keep their lengths).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla

from .._progress import stage
from ..errors import SolverError, StructureError
from ..structure import Structure, as_structure
from ..validation import check_choice, check_int
from .nonlinear_model import ElasticModel, Evaluation, elastic_model
from .nonlinear_result import NonlinearPath, NonlinearState

__all__ = ["MAX_HALVINGS", "NewtonOutcome", "newton", "nonlinear_statics", "state_of"]

#: Halvings of a load step (load control) or an arc length before the path stops.
MAX_HALVINGS = 12

_ARMIJO = 1e-4
#: Newton stops converged once the residual is within this many times the rounding floor
#: (:meth:`ElasticModel.rounding_floor`; measured: the iteration stalls at 1.6-2.7 times it).
FLOOR_FACTOR = 10.0
#: ... but never above this relative residual: a larger "floor" means no force scale to
#: measure the residual against (every member force and the load near zero), not rounding.
MAX_FLOOR = 1e-6
_MIN_STEP = 2.0 ** -30
VERDICTS = ("every", "final", "none")


@dataclass(eq=False)
class NewtonOutcome:
    """What :func:`newton` ends with: the last evaluation and how it got there."""

    ev: Evaluation
    sigma_rigid: np.ndarray
    iterations: int
    converged: bool
    reason: str
    history: list[float] = field(default_factory=list)
    signs: list[int] = field(default_factory=list)  # determinant signs of the Newton matrices

    @property
    def crossed(self) -> bool:
        """Whether the determinant of the tangent changed sign during the iteration."""
        return len(set(self.signs)) > 1


def _merit(model: ElasticModel, ev: Evaluation, scale: float) -> float:
    phi = float(ev.g @ ev.g) / scale ** 2
    if ev.c.size:
        c = ev.c / ev.rest_length[model.rigid_index] ** 2
        phi += float(c @ c)
    return phi


def newton(model: ElasticModel, z: np.ndarray, t: float, sigma_rigid: np.ndarray, *,
           tol: float = 1e-10, max_iterations: int = 50, sign: int | None = None
           ) -> NewtonOutcome:
    """Newton's method with a backtracking line search at load factor ``t`` (module notes).

    Starts from the free displacement ``z`` and the rigid bars' force densities
    ``sigma_rigid``.  Never raises for a failed iteration: the outcome says why it
    stopped (a singular tangent, a failed line search, too many iterations).
    ``sign`` is the determinant sign of the tangent at the previous state: the
    outcome's :attr:`~NewtonOutcome.crossed` tells whether an iterate's differs.
    """
    try:
        ev = model.evaluate(z, t, sigma_rigid)
    except SolverError as exc:
        return NewtonOutcome(model.evaluate(np.zeros_like(z), 0.0, sigma_rigid), sigma_rigid,
                             0, False, str(exc))
    scale = max(float(np.abs(ev.sigma * ev.lengths).max(initial=0.0)),
                float(np.abs(t * model.w).max(initial=0.0)), 1e-300)
    history = [ev.residual]
    signs: list[int] = [] if sign is None else [sign]
    sr = sigma_rigid
    for it in range(max_iterations + 1):
        if ev.residual <= tol:
            return NewtonOutcome(ev, sr, it, True, "converged", history, signs)
        floor = FLOOR_FACTOR * model.rounding_floor(ev)
        if ev.residual <= min(floor, MAX_FLOOR):
            return NewtonOutcome(ev, sr, it, True, (
                f"converged to the rounding floor: relative residual {ev.residual:.3g} above "
                f"the tolerance {tol:.3g}, within {FLOOR_FACTOR:g} times the "
                f"{floor / FLOOR_FACTOR:.3g} that the rounding of the coordinates leaves with "
                "these stiffnesses"),
                history, signs)
        if it == max_iterations:
            break
        try:
            lu, G, kscale = model.factor(ev)
            signs.append(model.determinant_sign(lu))
            dz, ds = model.solve(lu, G, kscale, ev.g, ev.c, ev)
        except SolverError as exc:
            return NewtonOutcome(ev, sr, it, False, str(exc), history, signs)
        phi0, alpha = _merit(model, ev, scale), 1.0
        # the energy falls along a Newton step on a positive definite tangent (slope -g.dz);
        # with rigid bars the energy is not the merit (their multipliers are unknowns)
        slope = -float(ev.g @ dz) if not model.rigid_index.size else 0.0
        while True:
            try:
                trial = model.evaluate(ev.z + alpha * dz, t, sr + alpha * ds)
                if _merit(model, trial, scale) <= (1.0 - 2 * _ARMIJO * alpha) * phi0 or (
                        slope < 0 and trial.energy <= ev.energy + _ARMIJO * alpha * slope):
                    break
            except SolverError:
                pass
            alpha *= 0.5
            if alpha < _MIN_STEP:
                return NewtonOutcome(ev, sr, it, False,
                                     f"the line search found no decrease of the residual at "
                                     f"load factor {t:.6g} (relative residual "
                                     f"{ev.residual:.3g})", history, signs)
        ev, sr = trial, sr + alpha * ds
        history.append(ev.residual)
    return NewtonOutcome(ev, sr, max_iterations, False,
                         f"Newton did not converge in {max_iterations} iterations at load factor "
                         f"{t:.6g} (relative residual {ev.residual:.3g}, tolerance {tol:.3g})",
                         history, signs)


def _reduced_lowest(model: ElasticModel, ev: Evaluation) -> tuple[float, str]:
    """The lowest eigenvalue of K on the displacements keeping the rigid bars' lengths."""
    if model.n_free > 3000:
        return math.nan, "not computed"
    K = model.tangent(ev).toarray()
    G = model.constraint_columns(ev).toarray()
    Z = sla.null_space(G.T, rcond=1e-10) if G.shape[1] else np.eye(model.n_free)
    if Z.shape[1] == 0:
        return math.nan, "not computed"
    lam = sla.eigvalsh(Z.T @ K @ Z)
    theta = float(lam[0])
    band = 1e-9 * max(float(np.abs(K).sum(axis=1).max()), 1e-300)
    verdict = "stable" if theta > band else "unstable" if theta < -band else \
        "infinitesimal mechanism"
    return theta, verdict


def state_of(model: ElasticModel, out: NewtonOutcome, verdict: bool = True) -> NonlinearState:
    """The :class:`NonlinearState` of a converged Newton outcome (with its verdict)."""
    from .stability_check import stability

    ev = out.ev
    r = model.r
    s0 = model.structure
    W = ev.t * model.W
    # the nominal stiffness EA / l0 (a structure's stiffness is positive); the tangent's,
    # 0 for a slack string, goes to the stability test
    nominal = model.EA / ev.rest_length
    if model.rigid_index.size:
        own = r.stiffness
        nominal = np.where(model.rigid, own, nominal) if np.all(np.isfinite(own)) else None
    st = s0.replace(nodes=ev.nodes, force_density=ev.sigma, rest_length=None,
                    stiffness=nominal, loads=W if np.abs(W).max(initial=0.0) else None)
    theta, word = math.nan, "not computed"
    if verdict:
        if model.rigid_index.size:
            theta, word = _reduced_lowest(model, ev)
        else:
            res = stability(st, k=1, stiffness=ev.kappa)
            theta, word = res.smallest_elastic_eigenvalue, res.verdict
    return NonlinearState(
        load_factor=float(ev.t), nodes=ev.nodes, displacements=ev.nodes - r.nodes,
        force_density=ev.sigma, member_forces=ev.sigma * ev.lengths, lengths=ev.lengths,
        rest_length=ev.rest_length, slack_members=np.flatnonzero(ev.slack),
        residual=float(ev.residual), iterations=int(out.iterations), energy=float(ev.energy),
        lowest_eigenvalue=float(theta), verdict=word, structure=st)


def _start(model: ElasticModel, tol: float, max_iterations: int) -> NewtonOutcome:
    """The equilibrium at t = 0 (the prestressed start), from the given nodes."""
    z0 = np.zeros(model.n_free)
    out = newton(model, z0, 0.0, model.sigma_rigid0, tol=tol, max_iterations=max_iterations)
    if not out.converged:
        raise SolverError(f"no equilibrium at the start (load factor 0): {out.reason}; the "
                          "rest lengths and stiffnesses do not hold the given shape")
    # a mechanism at the start: the tangent cannot carry the load (or the actuation)
    lu, G, scale = model.factor(out.ev)
    dg, dc = model.load_derivative(out.ev)
    model.solve(lu, G, scale, dg, dc, out.ev)
    return out


def _load_control(model: ElasticModel, steps: int, tol: float, max_iterations: int,
                  verdicts: str, budget: int | None = None) -> NonlinearPath:
    out = _start(model, tol, max_iterations)
    states = [state_of(model, out, verdicts == "every")]
    iterations, t, dt0 = out.iterations, 0.0, 1.0 / steps
    dt, reason, converged = dt0, "reached the full load", True
    sign, crossings = model.determinant_sign(model.factor(out.ev)[0]), 0
    while t < 1.0 - 1e-15:
        t_new = min(1.0, t + dt)
        if 1.0 - t_new < 1e-12:  # the sum of the steps lands on 1 exactly
            t_new = 1.0
        trial = newton(model, out.ev.z, t_new, out.sigma_rigid, tol=tol,
                       max_iterations=max_iterations, sign=sign)
        iterations += trial.iterations
        if budget is not None and iterations > budget:
            converged, reason = False, (f"stopped at load factor {t:.6g} after {iterations:,} "
                                        f"Newton iterations, beyond the budget of {budget:,} "
                                        "(max_path_iterations)")
            break
        if trial.converged and (trial.crossed or _segment_crosses(model, out, trial, sign)):
            # the iterates passed a singular tangent: the step jumped over a limit point
            # (or a bifurcation) to another branch; load control cannot follow the path
            crossings += 1
            trial.converged = False
            trial.reason = ("the tangent stiffness became singular within the step (its "
                            "determinant changed sign): a limit point")
        if trial.converged:
            crossings = 0
            if trial.signs:
                sign = trial.signs[-1]
            out, t = trial, t_new
            states.append(state_of(model, out, verdicts == "every" or t >= 1.0))
            stage(f"{int(100 * t)}%")
            dt = min(dt0, 2 * dt)
            continue
        dt *= 0.5
        if dt < dt0 * 0.5 ** MAX_HALVINGS:
            converged, reason = False, (f"no equilibrium beyond load factor {t:.6g} (the step "
                                        f"to {t_new:.6g} failed: {trial.reason})")
            break
    limit = not converged and (crossings > 0 or _losing_stiffness(model, states, out))
    strings = ~np.asarray(model.r.is_bar)
    all_slack = "every string is slack" in reason or bool(
        not converged and strings.any() and trial.ev.slack[strings].all())
    if not converged and limit and all_slack:
        # the strings slackening one by one took the stiffness away: beyond, the bars
        # alone are a mechanism, so no path (arc length included) goes on
        reason += ("; the strings going slack took the tangent stiffness away: the largest "
                   "load factor with an equilibrium, past which the bars alone are a mechanism")
    elif not converged and limit:
        reason += ("; the tangent stiffness is losing its definiteness: a limit point (use "
                   "method='arc-length' to follow the path past it)")
    if verdicts == "final" and not converged:
        states[-1] = state_of(model, out, True)
    return NonlinearPath(states=tuple(states), converged=converged, reason=reason,
                         method="newton", limit_point=limit,
                         limit_load_factor=t if limit else math.nan, iterations=iterations,
                         structure=model.structure)


def _segment_crosses(model: ElasticModel, a: NewtonOutcome, b: NewtonOutcome, sign: int
                     ) -> bool:
    """Whether the tangent's determinant changes sign on the segment from state ``a`` to
    the new state ``b`` (at b's load factor; at 1/4, 1/2, 3/4 and at b): then b lies past a
    limit point, on another branch, and the step is refused (Newton's iterates can jump
    over the unstable region without meeting it)."""
    for f in (0.25, 0.5, 0.75, 1.0):
        try:
            ev = model.evaluate(a.ev.z + f * (b.ev.z - a.ev.z), b.ev.t,
                                a.sigma_rigid + f * (b.sigma_rigid - a.sigma_rigid))
            if model.determinant_sign(model.factor(ev)[0]) != sign:
                return True
        except SolverError:
            return True
    return False


def _losing_stiffness(model: ElasticModel, states: list[NonlinearState],
                      out: NewtonOutcome) -> bool:
    """Whether the lowest tangent eigenvalue fell near zero along the path (a limit point)."""
    first = states[0].lowest_eigenvalue
    if not math.isfinite(first):
        first = state_of(model, NewtonOutcome(model.evaluate(np.zeros(model.n_free), 0.0),
                                              model.sigma_rigid0, 0, True, ""),
                         True).lowest_eigenvalue
    last = state_of(model, out, True).lowest_eigenvalue
    return bool(math.isfinite(first) and math.isfinite(last) and first > 0
                and last < 0.05 * first)


def nonlinear_statics(structure: Structure, *, loads: Any = None, rest_length: Any = None,
                      steps: int = 10, method: str = "newton", rigid_bars: bool = False,
                      tol: float = 1e-10, max_iterations: int = 50, verdicts: str = "every",
                      max_steps: int = 1000, max_path_iterations: int | None = None
                      ) -> NonlinearPath:
    r"""Follow the equilibrium of the elastic structure from t = 0 to t = 1 (module notes).

    Parameters
    ----------
    structure : Structure
        With stiffnesses and rest lengths (given, from materials and sections, or
        from the force densities by (2.7)); its nodes start the path, and must be
        an equilibrium of its rest lengths (the start is solved first).
    loads : array_like, shape (d, n), optional
        The full load W (N); default the structure's own, else none.
    rest_length : array_like, shape (m,), optional
        The rest lengths at t = 1 (actuation, m); default unchanged.
    steps : int
        Load steps (load control) or the first arc length as a share of the path.
    method : {"newton", "arc-length"}
    rigid_bars : bool
        Bars keep their lengths (rigid rods, Chapter 5) instead of the elastic law.
    tol : float
        Relative residual of a converged state.
    max_iterations : int
        Newton iterations per state.
    verdicts : {"every", "final", "none"}
        Which states get the stability verdict (and the lowest eigenvalue).
    max_steps : int
        Arc-length steps before the path stops.
    max_path_iterations : int, optional
        Load control: the Newton iterations of the whole path (halved steps included)
        beyond which it stops, not converged, with the last state kept (the command
        line bounds its work so); default no bound.

    Returns
    -------
    NonlinearPath

    Raises
    ------
    StructureError
        Missing stiffnesses or rest lengths, bad loads or options.
    SolverError
        No equilibrium at the start, or a mechanism at the start (singular tangent).
    """
    s = as_structure(structure)
    check_choice("method", method, ("newton", "arc-length"))
    check_choice("verdicts", verdicts, VERDICTS)
    steps = check_int("steps", steps, 1, "load steps")
    max_iterations = check_int("max_iterations", max_iterations, 1, "Newton iterations")
    if not (isinstance(tol, int | float) and 0 < tol < 1):
        raise StructureError(f"tol must be a relative residual in (0, 1); got {tol!r}")
    model = elastic_model(s, loads=loads, rest_length=rest_length, rigid_bars=rigid_bars)
    if method == "newton":
        budget = None if max_path_iterations is None else check_int(
            "max_path_iterations", max_path_iterations, 1, "Newton iterations")
        path = _load_control(model, steps, tol, max_iterations, verdicts, budget)
    else:
        from .nonlinear_arclength import arc_length_path

        path = arc_length_path(model, steps=steps, tol=tol, max_iterations=max_iterations,
                               verdicts=verdicts, max_steps=max_steps)
    worst = max(st.residual for st in path.states)
    if worst > tol:  # some state stopped at the rounding floor (newton)
        path = dataclasses.replace(path, reason=(
            f"{path.reason}; relative residual up to {worst:.3g}, above the tolerance "
            f"{tol:.3g}: the rounding floor of these coordinates and stiffnesses"))
    return path
