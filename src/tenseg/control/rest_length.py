r"""From force densities to the rest lengths that realise them, with what cannot be realised.

The input of string i is its force density (6.6),
:math:`u_i = \kappa_i(\|\mathbf s_i\| - l^0_i)/\|\mathbf s_i\| \ge 0`, so a string of
stiffness :math:`\kappa_i` realises it with the rest length (book line 3951)

.. math:: l^0_i = \|\mathbf s_i\|\,(1 - u_i/\kappa_i).

For a fixed material this may be zero or negative (:math:`u_i \ge \kappa_i`), which
no string can do ("the use of sufficiently stiff strings ... prevents this");
an actuator also has a range of rest lengths it can reach.
:func:`rest_lengths` converts and reports both.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..results import Null, Result
from .errors import ControlError

__all__ = ["RestLengths", "rest_lengths"]


@dataclass(frozen=True, eq=False)
class RestLengths(Result):
    r"""Rest lengths that realise given force densities, and the strings that cannot.

    Attributes
    ----------
    rest_length : numpy.ndarray, shape (M,) or (T, M)
        :math:`l^0 = \|\mathbf s\|(1 - u/\kappa)` (m), one row per state.
    nonpositive : numpy.ndarray of int
        The strings whose rest length is <= 0 in some state (:math:`u_i \ge \kappa_i`).
    out_of_range : numpy.ndarray of int
        The strings whose rest length leaves ``[low, high]`` in some state
        (empty without a range).
    low, high : float
        The actuator range (m); -inf and inf when none was given.
    shortest : float
        The smallest rest length of all (m).
    first_bad : float or None
        With times: the first time (s) a string fails either test.
    labels : tuple of str
        The strings' labels (for the message).
    """

    rest_length: np.ndarray
    nonpositive: np.ndarray
    out_of_range: np.ndarray
    low: float
    high: float
    shortest: float
    first_bad: float | None
    labels: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """Whether every rest length is positive and within the range."""
        return self.nonpositive.size == 0 and self.out_of_range.size == 0

    def _export(self) -> dict[str, Any]:
        data = super()._export()
        for key in ("low", "high"):
            if not np.isfinite(data[key]):
                data[key] = Null("no actuator range was given")
        return data

    def message(self) -> str:
        """One line: all realisable, or which strings are not and why."""
        if self.ok:
            return (f"every rest length is realisable: the shortest is {self.shortest:.4g} m"
                    + ("" if np.isinf(self.low) and np.isinf(self.high) else
                       f", all within [{self.low:g}, {self.high:g}] m"))
        parts = []
        when = "" if self.first_bad is None else f" (first at t = {self.first_bad:.4g} s)"
        if self.nonpositive.size:
            parts.append(f"{self.nonpositive.size} strings would need a rest length <= 0 "
                         f"({self._names(self.nonpositive)}: u >= kappa; stiffer strings)")
        if self.out_of_range.size:
            parts.append(f"{self.out_of_range.size} leave the actuator range [{self.low:g}, "
                         f"{self.high:g}] m ({self._names(self.out_of_range)})")
        return "; ".join(parts) + when

    def _names(self, idx: np.ndarray) -> str:
        names = [self.labels[i] if i < len(self.labels) else f"string {i}" for i in idx[:5]]
        return ", ".join(names) + (", ..." if idx.size > 5 else "")


def rest_lengths(u: Any, lengths: Any, stiffness: Any, *, l0_range: Any = None,
                 times: Any = None, labels: Any = ()) -> RestLengths:
    r"""The rest lengths :math:`\|\mathbf s_i\|(1 - u_i/\kappa_i)` of force densities u.

    Parameters
    ----------
    u : array_like (M,) or (T, M)
        Force densities (N/m), >= 0.
    lengths : array_like, same shape
        String lengths :math:`\|\mathbf s_i\|` (m) in the same states.
    stiffness : float or array_like (M,)
        :math:`\kappa_i` (N/m), > 0.
    l0_range : (float, float), optional
        The rest lengths an actuator can reach (m).
    times : array_like (T,), optional
        The times of the rows, for the first failure.
    labels : sequence of str
        The strings' names.

    Returns
    -------
    RestLengths

    Examples
    --------
    >>> r = rest_lengths([0.5, 2.0], [1.0, 1.0], 1.0)
    >>> r.rest_length.tolist(), r.nonpositive.tolist()
    ([0.5, -1.0], [1])
    """
    U = np.asarray(u, dtype=float)
    S = np.asarray(lengths, dtype=float)
    if U.shape != S.shape or U.ndim not in (1, 2):
        raise ControlError(f"u and the string lengths must have one shape, (M,) or (T, M); got "
                           f"{U.shape} and {S.shape}")
    m = U.shape[-1]
    try:
        kappa = np.broadcast_to(np.asarray(stiffness, dtype=float), (m,))
    except (TypeError, ValueError):
        raise ControlError(f"stiffness must be one number or {m} numbers (N/m)") from None
    if not np.all(kappa > 0) or not np.all(np.isfinite(kappa)):
        raise ControlError("string stiffnesses must be finite and > 0 (N/m)")
    low, high = -np.inf, np.inf
    if l0_range is not None:
        try:
            low, high = (float(v) for v in l0_range)
        except (TypeError, ValueError):
            raise ControlError(f"l0_range must be (low, high) in m; got {l0_range!r}") from None
        if not low <= high:
            raise ControlError(f"l0_range = ({low:g}, {high:g}) is empty")
    l0 = S * (1.0 - U / kappa)
    rows = np.atleast_2d(l0)
    bad_sign = rows <= 0
    bad_range = (rows < low) | (rows > high)
    first = None
    if times is not None and (bad_sign | bad_range).any():
        t = np.asarray(times, dtype=float).reshape(-1)
        first = float(t[int(np.flatnonzero((bad_sign | bad_range).any(axis=1))[0])])
    return RestLengths(
        rest_length=l0, nonpositive=np.flatnonzero(bad_sign.any(axis=0)),
        out_of_range=np.flatnonzero(bad_range.any(axis=0)) if l0_range is not None
        else np.zeros(0, dtype=int), low=low, high=high,
        shortest=float(rows.min(initial=np.inf)), first_bad=first,
        labels=tuple(str(x) for x in labels))
