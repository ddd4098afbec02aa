r"""The control law of Theorem 6.1 with the inputs of Lemma 6.2, and what it does when infeasible.

At a state :math:`\mathbf x = (\mathbf q, \dot{\mathbf q})` the law computes V and
:math:`\beta, \mathbf f` (6.19)-(6.21), sets :math:`\alpha = \beta + \delta V`
(6.22, ERRATA 25) and takes the input of least p-norm with
:math:`\mathbf f^T\mathbf u = \alpha`, :math:`\mathbf u \ge \mathbf u_{\min}` (Lemma 6.2);
along the motion then :math:`\dot V = -\delta V`, so
:math:`V(t) = V(0)e^{-\delta t}` (the proof of Theorem 6.1, book line 4255).

When no such input exists (the margin :math:`\gamma \le 0`, (6.25)) the strings
cannot produce the decrease asked for.  The book leaves this open (line
4233: "one possibility would be to use a passive control law ... while
waiting for solvability to be regained"); here the behaviour is chosen by
``on_infeasible``:

- ``"raise"`` (default): stop with :class:`InfeasibleControlError` naming t and the margin;
- ``"hold"``: keep the last feasible input (the floor before the first);
- ``"passive"``: apply the target's equilibrium force densities :math:`\mathbf u_d`
  (the strings become zero-rest-length springs of stiffness :math:`u_{d,i}`, for
  which :math:`\mathbf q_d` is an equilibrium: a passive law realisable by strings).

Every infeasible evaluation is counted and logged (time, margin); no input
is ever NaN.  The law is evaluated at every right-hand-side call, so with
``"hold"`` the held input is the one of the most recent feasible evaluation,
stages and rejected trial steps of the integrator included.  V, beta and f
come from one pass of :class:`~tenseg.control.fused.FusedLaw` (the numbers of
:meth:`LyapunovDesign.terms <tenseg.control.lyapunov.LyapunovDesign.terms>` to
1e-12 at a fraction of the cost), which the closed loop reuses for (6.10).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..validation import check_choice, check_real
from .allocation import Allocation, allocate, check_norm
from .errors import ControlError, InfeasibleControlError
from .fused import FusedLaw, FusedTerms
from .lyapunov import LyapunovDesign

__all__ = ["ON_INFEASIBLE", "ControlStep", "InfeasibleLog", "LyapunovController", "floor_inputs"]

#: The choices of ``on_infeasible``.
ON_INFEASIBLE = ("raise", "hold", "passive")
#: At most this many infeasible evaluations are logged one by one (all are counted).
MAX_LOGGED = 10_000


class ControlStep(NamedTuple):
    r"""The law at one state.

    Attributes
    ----------
    u : numpy.ndarray, shape (M,)
        The inputs applied (force densities, N/m).
    margin : float
        :math:`\gamma` of (6.25) (:math:`+\infty` when :math:`\alpha' = 0`).
    feasible : bool
    V, alpha : float
        (6.12) and :math:`\beta + \delta V`.
    action : str
        ``"law"``, ``"hold"`` or ``"passive"``: where u came from.
    """

    u: np.ndarray
    margin: float
    feasible: bool
    V: float
    alpha: float
    action: str


@dataclass
class InfeasibleLog:
    """The evaluations of the law: how many, the smallest margin, and the infeasible ones."""

    evaluations: int = 0
    infeasible: int = 0
    min_margin: float = math.inf
    times: list[float] = field(default_factory=list)
    margins: list[float] = field(default_factory=list)

    def record(self, t: float, margin: float, feasible: bool) -> None:
        self.evaluations += 1
        if margin < self.min_margin:
            self.min_margin = margin
        if not feasible:
            self.infeasible += 1
            if len(self.times) < MAX_LOGGED:
                self.times.append(float(t))
                self.margins.append(float(margin))


class LyapunovController:
    r"""The set-point law of Theorem 6.1 and Lemma 6.2 for a structure and a target.

    Parameters
    ----------
    design : LyapunovDesign
        V and its weights about the target :math:`\mathbf q_d`.
    delta : float
        The decay rate :math:`\delta > 0` of :math:`\dot V = -\delta V` (1/s).
    norm : {1, 2, "inf"}
        The norm of Lemma 6.2 the inputs minimise.
    u_min : float or array_like (M,)
        The floor of the inputs (>= 0, N/m): a residual pretension.
    on_infeasible : {"raise", "hold", "passive"}
        See the module notes.
    u_passive : array_like (M,), optional
        The inputs of ``"passive"``: the target's equilibrium force densities
        (:func:`~tenseg.control.target.equilibrium_inputs`); required for it.

    Attributes
    ----------
    fused : FusedLaw
        The pass that gives V, beta, f at a state (compiled where numba is
        installed, else numpy: :class:`~tenseg.control.fused.FusedLaw`).
    log : InfeasibleLog
        The evaluations so far.
    """

    def __init__(self, design: LyapunovDesign, *, delta: float, norm: Any = 2,
                 u_min: Any = 0.0, on_infeasible: str = "raise",
                 u_passive: Any = None, band: float = 0.0) -> None:
        self.design = design
        self.dynamics = design.dynamics
        m = self.dynamics.n_strings
        if isinstance(delta, int | float | np.integer | np.floating) and not isinstance(
                delta, bool) and not delta > 0:
            raise ControlError(f"delta = {delta:g} must be > 0: the decay rate of V, "
                               "Vdot = -delta V (6.22)")
        self.delta = _setting(check_real, "delta", delta, low=0.0, low_open=True,
                              hint="the decay rate of V (6.22), 1/s")
        self.norm = check_norm(norm)
        self.u_min = floor_inputs(u_min, m)
        self.on_infeasible = _setting(check_choice, "on_infeasible", on_infeasible,
                                      ON_INFEASIBLE)
        self.u_passive = None if u_passive is None else np.asarray(u_passive, dtype=float)
        if self.on_infeasible == "passive" and (self.u_passive is None
                                                or self.u_passive.shape != (m,)):
            raise ControlError("on_infeasible='passive' needs u_passive: the target's "
                               f"equilibrium force densities ({m} values)")
        self.band = _setting(check_real, "band", band, low=0.0, high=0.5,
                             hint="the relative width of the band that makes the 1- and "
                             "inf-norm inputs continuous")
        self.fused = FusedLaw(design)
        self.log = InfeasibleLog()
        self._held = self.u_min.copy()

    def reset(self) -> None:
        """Forget the log and the held input (before a new run)."""
        self.log = InfeasibleLog()
        self._held = self.u_min.copy()

    @property
    def backend(self) -> str:
        """``"numba"`` or ``"numpy"``: the implementation of the law's pass (:attr:`fused`)."""
        return str(self.fused.backend)

    def gains(self) -> dict[str, float]:
        """The law's numeric settings by name (a batch's table lists those that differ):
        the decay rate delta, the largest floor u_min and the band."""
        return {"delta": float(self.delta), "u_min": float(self.u_min.max()),
                "band": float(self.band)}

    def closed_loop(self, model: Any) -> Any:
        """``model`` under this law: a :class:`~tenseg.control.closed_loop.ClosedLoop`
        (what :func:`tenseg.dynamics.simulate_batch` runs for ``controller=``)."""
        from .closed_loop import ClosedLoop

        return ClosedLoop(model, self)

    def step(self, t: float, x: np.ndarray, *, record: bool = True) -> ControlStep:
        """The inputs at (t, x); ``record=False`` evaluates without logging or holding."""
        return self.evaluate(t, x, record=record)[0]

    def evaluate(self, t: float, x: np.ndarray, *, record: bool = True
                 ) -> tuple[ControlStep, FusedTerms]:
        """:meth:`step` and the pass of :attr:`fused` it came from (for (6.10) at x)."""
        terms = self.fused.terms(x)
        alpha = terms.beta + self.delta * terms.V
        alloc = allocate(terms.f, alpha, self.norm, self.u_min, self.band)
        return self._decide(t, alloc, terms.V, alpha, record), terms

    def _decide(self, t: float, alloc: Allocation, V: float, alpha: float,
                record: bool) -> ControlStep:
        """The input applied: the law's when feasible, else what ``on_infeasible`` says."""
        if record:
            self.log.record(t, alloc.margin, alloc.feasible)
        if alloc.feasible:
            if record:
                self._held = alloc.u
            return ControlStep(alloc.u, alloc.margin, True, V, alpha, "law")
        if self.on_infeasible == "raise" and record:
            raise InfeasibleControlError(
                f"no string input meets Vdot = -delta V at t = {t:.6g} s: the margin gamma = "
                f"max_i f_i / alpha' = {alloc.margin:.3g} <= 0 (Lemma 6.2, (6.25); V = "
                f"{V:.3g}, alpha = beta + delta V = {alpha:.3g}); lower delta, choose "
                "other weights or a nearer target, or use on_infeasible='hold' or 'passive' "
                "(--on-infeasible)", t=float(t), margin=float(alloc.margin))
        if self.on_infeasible == "passive":
            assert self.u_passive is not None
            return ControlStep(self.u_passive, alloc.margin, False, V, alpha, "passive")
        return ControlStep(self._held, alloc.margin, False, V, alpha, "hold")


def _setting(check: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """A validation check whose error is a ControlError (a setting of the law)."""
    try:
        return check(*args, **kwargs)
    except StructureError as exc:
        raise ControlError(str(exc)) from None


def floor_inputs(u_min: Any, m: int) -> np.ndarray:
    """The floor as M finite numbers >= 0 (one number is every string's)."""
    try:
        a = np.array(np.broadcast_to(np.asarray(u_min, dtype=float), (m,)))
    except (TypeError, ValueError):  # not numbers, or not one per string
        a = np.full(m, np.nan)
    if np.isfinite(a).all() and (a >= 0).all():
        return a
    raise ControlError(f"u_min must be one number or {m} numbers, finite and >= 0 (N/m, the "
                       f"floor of the string force densities); got {u_min!r}")
