r"""Lemma 6.2: the string inputs of least 1-, 2- or infinity-norm that meet (6.22) in closed form.

At every instant the control condition (6.22) is one linear equation in the
inputs, :math:`\mathbf v^T\mathbf u = \alpha` with :math:`\mathbf v = \mathbf f` and
:math:`\alpha = \beta + \delta V` (ERRATA 25: the text after the lemma prints
:math:`\beta - \delta V`; (6.22) and the proof of Theorem 6.1 have the plus).
Lemma 6.2 (book line 4106): for :math:`\alpha \ne 0`,

.. math:: \mathbf u^p = \arg\min_{\mathbf u}\{\|\mathbf u\|_p : \mathbf v^T\mathbf u = \alpha,
          \ \mathbf u \ge \mathbf 0\}\quad(6.24)

has a solution if and only if the *margin*

.. math:: \gamma := \max_i\,(\alpha^{-1}v_i) > 0\quad(6.25),

and then, with :math:`\mathbf c = \alpha^{-1}\mathbf v` and :math:`\mathbf c_+` its
positive part,

- :math:`p = 1`: :math:`u_{i^*} = \gamma^{-1}` for the first :math:`i^*` with
  :math:`c_{i^*} = \gamma`, the others 0 (one string at a time);
- :math:`p = 2`: :math:`\mathbf u^2 = \mathbf c_+/\|\mathbf c_+\|_2^2` (continuous in the
  state);
- :math:`p = \infty`: :math:`u_i = 1/(\mathbf c_+^T\mathbf 1)` where :math:`c_i > 0`, else 0
  (equal force densities in every string that helps).

:math:`\alpha = 0` is solved by :math:`\mathbf u = \mathbf 0` (the margin is then
:math:`+\infty`).

**A floor** (book line 4136, "inputs above certain threshold values", for a
residual pretension): with :math:`\mathbf u \ge \mathbf u_{\min}` write
:math:`\mathbf u = \mathbf u_{\min} + \mathbf w`, :math:`\mathbf w \ge \mathbf 0`; the
condition becomes :math:`\mathbf v^T\mathbf w = \alpha' := \alpha - \mathbf v^T
\mathbf u_{\min}`, so the lemma applies to :math:`(\mathbf v, \alpha')`: the margin
is :math:`\gamma' = \max_i v_i/\alpha'` (feasible iff :math:`\gamma' > 0` or
:math:`\alpha' = 0`) and the input is the one of least
:math:`\|\mathbf u - \mathbf u_{\min}\|_p`, the least effort above the floor (for p = 1
the same as the least :math:`\|\mathbf u\|_1`).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from .errors import ControlError

__all__ = ["NORMS", "Allocation", "allocate", "check_norm", "minimal_inputs"]

#: The norms of Lemma 6.2, by name.
NORMS = ("1", "2", "inf")


class Allocation(NamedTuple):
    r"""The inputs of Lemma 6.2 at one instant.

    Attributes
    ----------
    u : numpy.ndarray, shape (M,)
        The inputs (force densities, >= ``u_min``); when infeasible, the floor
        ``u_min`` itself (never NaN) and ``feasible`` is False.
    margin : float
        :math:`\gamma = \max_i v_i/\alpha'` (6.25), :math:`+\infty` when
        :math:`\alpha' = 0`; > 0 exactly when feasible.
    feasible : bool
    """

    u: np.ndarray
    margin: float
    feasible: bool


def check_norm(norm: Any) -> str:
    """The norm as ``"1"``, ``"2"`` or ``"inf"`` (also 1, 2, ``math.inf``, ``"infinity"``)."""
    if isinstance(norm, bool):
        pass
    elif isinstance(norm, int | float | np.integer | np.floating):
        if norm == 1:
            return "1"
        if norm == 2:
            return "2"
        if norm == math.inf:
            return "inf"
    elif isinstance(norm, str):
        text = norm.strip().lower()
        if text in ("1", "2", "inf"):
            return text
        if text in ("infinity", "infty", "max"):
            return "inf"
    raise ControlError(f"norm = {norm!r} is not one of 1, 2, inf (the p-norms of Lemma 6.2 "
                       "that have closed-form minimal inputs)")


def minimal_inputs(v: Any, alpha: float, norm: Any = 2, u_min: Any = 0.0, *,
                   band: float = 0.0) -> Allocation:
    r"""The input of least :math:`\|\mathbf u - \mathbf u_{\min}\|_p` with
    :math:`\mathbf v^T\mathbf u = \alpha`, :math:`\mathbf u \ge \mathbf u_{\min}` (Lemma 6.2).

    Parameters
    ----------
    v : array_like (M,)
        The coefficients, :math:`\mathbf f` of (6.20).
    alpha : float
        The right-hand side, :math:`\beta + \delta V` of (6.22).
    norm : {1, 2, "inf"}
        The p-norm minimised.
    u_min : float or array_like (M,)
        The floor (>= 0), 0 for the book's lemma.

    Returns
    -------
    Allocation

    Examples
    --------
    >>> a = minimal_inputs([1.0, -2.0, 3.0], 6.0, norm=2)
    >>> a.u.round(4).tolist(), a.margin, a.feasible
    ([0.6, 0.0, 1.8], 0.5, True)
    >>> minimal_inputs([1.0, 2.0], -1.0).feasible
    False
    """
    v = np.asarray(v, dtype=float).reshape(-1)
    floor = np.array(np.broadcast_to(np.asarray(u_min, dtype=float), v.shape))
    return allocate(v, float(alpha), check_norm(norm), floor, float(band))


def allocate(v: np.ndarray, alpha: float, p: str, floor: np.ndarray, band: float
             ) -> Allocation:
    """:func:`minimal_inputs` for arguments already checked: v and the floor (M,) floats,
    ``p`` one of :data:`NORMS` (the law calls it at every right-hand side, so the checks
    for numbers beyond the floats run only where such numbers can arise)."""
    if not np.isfinite(v).all():  # no usable direction
        return Allocation(floor.copy(), -math.inf, False)
    rest = alpha - float(v @ floor)
    if rest == 0.0 or not math.isfinite(rest):
        return _degenerate(v, alpha, floor, rest)
    if abs(rest) >= 1.0:  # |v_i / rest| <= |v_i|: finite
        c = v / rest
    else:
        with np.errstate(over="ignore"):
            c = v / rest
        if not np.isfinite(c).all():  # a ratio beyond the floats: no usable input either
            return Allocation(floor.copy(), -math.inf, False)
    margin = float(c.max(initial=-math.inf))
    if not margin > 0:
        return Allocation(floor.copy(), margin, False)
    if margin >= _SMALL_MARGIN:  # every weight is at most 1/margin: finite
        w = _weights(c, margin, p, band)
    else:
        with np.errstate(all="ignore"):
            w = _weights(c, margin, p, band)
        if not np.isfinite(w).all():  # a margin so small that 1/margin overflows: none usable
            return Allocation(floor.copy(), 0.0, False)
    return Allocation(floor + w, margin, True)


#: Above this margin the weights of Lemma 6.2 (each at most 1/margin) cannot overflow.
_SMALL_MARGIN = 1e-150


def _degenerate(v: np.ndarray, alpha: float, floor: np.ndarray, rest: float) -> Allocation:
    """The floor when alpha' = alpha - v^T u_min is 0 (feasible, margin +inf) or not finite
    (v finite)."""
    if not math.isfinite(alpha):  # no usable direction
        return Allocation(floor.copy(), -math.inf, False)
    if rest == 0.0:
        return Allocation(floor.copy(), math.inf, True)
    # v^T u_min beyond the floats: every ratio v_i / alpha' is 0
    return Allocation(floor.copy(), float((v / rest).max(initial=-math.inf)), False)


def _weights(c: np.ndarray, margin: float, p: str, band: float) -> np.ndarray:
    """w = u - u_min of Lemma 6.2 for c = v / alpha' with the margin max c > 0 (module notes)."""
    if p == "2":
        cp = np.maximum(c, 0.0)
        return cp / float(cp @ cp)
    if band > 0:
        # weights continuous in c: 1 at the lemma's strings, down to 0 across the band
        theta = (np.clip(1.0 - (margin - c) / (band * margin), 0.0, 1.0) if p == "1"
                 else np.clip(c / (band * margin), 0.0, 1.0))
        return theta / float(theta @ c)
    w = np.zeros_like(c)
    if p == "1":
        w[int(np.argmax(c))] = 1.0 / margin
    else:
        pos = c > 0
        w[pos] = 1.0 / float(c[pos].sum())
    return w
