r"""Optimal complexity as a search over the integer complexity n (Secs. 3.2-3.8).

The book finds the optimal number of self-similar iterations, units or rings
by setting the derivative of a mass ratio :math:`\mu_n` to zero and taking the
floor, e.g. (3.21), (3.43), (3.53).  That is only a stationary point of a
smooth extension of :math:`\mu_n`: it can miss the integer optimum by one, and
for the constant-width T-Bar column (3.23), whose :math:`\mu_n` is not
differentiable at n = k, a zero slope marks a *local* minimum that is not the
global one (Example 3.6, book line 1774).  :func:`optimal_complexity`
evaluates :math:`\mu_n` on every integer of a range and returns the whole curve,
the true integer optimum and every local minimum, subject to an upper limit
(the yield limit :math:`n^{**}` of Sec. 3.2.4, or the buckling limit) that the
caller states with its reason.

Part of the formula layer: the complexity curves of every family
(``tenseg.formulas.tbar_complexity``, ...) are such searches;
:mod:`tenseg.design` exports both names.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import StructureError
from ..results import Result
from ..validation import check_int

__all__ = ["ComplexityCurve", "optimal_complexity"]


@dataclass(frozen=True, eq=False)
class ComplexityCurve(Result):
    r"""A mass ratio :math:`\mu_n` over the complexity n and its integer optimum.

    Attributes
    ----------
    n : numpy.ndarray of int
        The complexities evaluated, ``n_min .. n_max``.
    mass_ratio : numpy.ndarray
        :math:`\mu_n` at each n (mass over the mass of the reference design,
        usually the single bar of the same strength).
    optimal_n : int
        The n of the smallest :math:`\mu_n` among ``n <= limit_n`` (the first
        one on ties).
    optimal_mass_ratio : float
        :math:`\mu` at ``optimal_n``.
    local_minima : numpy.ndarray of int
        Interior n (``n_min < n < n_max``) whose :math:`\mu_n` lies below both
        neighbours, the global optimum among them when it is interior; more
        than one entry means a stationary point need not be the optimum.
    limit_n : int or None
        The largest admissible n (None: no limit within the range).
    limit_reason : str
        Why n is limited ("" when it is not).
    formula : str
        The book's equation the curve evaluates, e.g. ``"(3.17)"``.
    """

    n: np.ndarray
    mass_ratio: np.ndarray
    optimal_n: int
    optimal_mass_ratio: float
    local_minima: np.ndarray
    limit_n: int | None
    limit_reason: str
    formula: str

    def at(self, n: int) -> float:
        """:math:`\\mu_n` at one n of the curve's range."""
        n = check_int("n", n, int(self.n[0]), f"a complexity of this curve ({self.n[0]}.."
                      f"{self.n[-1]})")
        if n > int(self.n[-1]):
            raise StructureError(f"n = {n} is beyond this curve's range {self.n[0]}..{self.n[-1]}; "
                                 "evaluate it with a larger n_max")
        return float(self.mass_ratio[n - int(self.n[0])])

    def table(self) -> list[tuple[int, float]]:
        """The curve as ``[(n, mu_n), ...]``."""
        return [(int(k), float(v)) for k, v in zip(self.n, self.mass_ratio, strict=True)]

    def _export(self) -> dict[str, Any]:
        data = super()._export()
        data["curve"] = [[int(k), float(v)] for k, v in zip(self.n, self.mass_ratio, strict=True)]
        return data


def optimal_complexity(mass_ratio: Callable[[np.ndarray], Any], *, n_max: int, n_min: int = 1,
                       limit_n: int | None = None, limit_reason: str = "",
                       formula: str = "") -> ComplexityCurve:
    r"""Evaluate :math:`\mu_n` for ``n = n_min .. n_max`` and find the integer optimum.

    Parameters
    ----------
    mass_ratio : callable
        Vectorised :math:`\mu_n`: takes an int64 array of n, returns the float
        array of mass ratios (same shape).  Every value must be finite and
        positive.
    n_max, n_min : int
        The range searched, ``0 <= n_min <= n_max`` (n = 0 is the reference
        design itself where a family defines it).
    limit_n : int, optional
        The largest admissible n (e.g. the yield limit :math:`n^{**}` of
        (3.26)); the optimum is searched on ``n <= limit_n``.  Must be at least
        ``n_min``.
    limit_reason : str
        Why, shown in the result.
    formula : str
        The equation evaluated, shown in the result.

    Returns
    -------
    ComplexityCurve

    Examples
    --------
    >>> c = optimal_complexity(lambda n: (n - 3.4) ** 2 + 1.0, n_max=10)
    >>> c.optimal_n, c.optimal_mass_ratio
    (3, 1.16)
    """
    n_min = check_int("n_min", n_min, 0, "the smallest complexity searched")
    n_max = check_int("n_max", n_max, n_min,
                      f"the largest complexity searched (>= n_min = {n_min})")
    n = np.arange(n_min, n_max + 1, dtype=np.int64)
    with np.errstate(all="ignore"):  # overflow and the like are reported just below
        mu = np.asarray(mass_ratio(n), dtype=float)
    if mu.shape != n.shape:
        raise StructureError(f"mass_ratio returned shape {mu.shape} for {n.size} values of n; it "
                             "must be vectorised over n")
    bad = np.flatnonzero(~(np.isfinite(mu) & (mu > 0)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"mass ratio at n = {int(n[k])} is {mu[k]!r}; a mass ratio must be "
                             "positive and finite (the parameters leave the formula's range)")
    if limit_n is not None:
        limit_n = check_int("limit_n", limit_n, n_min,
                            f"the largest admissible complexity (>= n_min = {n_min})")
    admissible = n <= (n_max if limit_n is None else min(limit_n, n_max))
    k = int(np.argmin(np.where(admissible, mu, np.inf)))
    inner = np.flatnonzero((mu[1:-1] < mu[:-2]) & (mu[1:-1] < mu[2:])) + 1
    mu.flags.writeable = False
    return ComplexityCurve(n=n, mass_ratio=mu, optimal_n=int(n[k]),
                           optimal_mass_ratio=float(mu[k]), local_minima=n[inner],
                           limit_n=limit_n,
                           limit_reason=limit_reason if limit_n is not None else "",
                           formula=formula)
