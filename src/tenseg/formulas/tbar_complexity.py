r"""Closed forms of T-Bar columns over their complexity (Secs. 3.2.3-3.2.5).

The constant-width column (3.22)-(3.23) (:func:`constant_width_phi`,
:func:`constant_width_mass_ratio`, :func:`constant_width_bar_limit` of
Example 3.7), the yield limit (3.26) (:func:`tbar_yield_limit`) and the
true integer optimum of the mass ratio (3.17)/(3.29) and (3.23) over the
order n (:func:`tbar_complexity`, :func:`constant_width_complexity`; the book's
stationary point is :func:`~tenseg.formulas.tbar.tbar_optimal_complexity`).

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.tbar` exports every name.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..materials import STEEL, Material, check_material
from ..validation import check_epsilon, check_int, check_positive
from ._common import as_output, yield_cap
from .complexity import ComplexityCurve, optimal_complexity
from .tbar import (
    _angles,
    _aspect,
    _factors,
    _levels,
    constant_width_levels,
    tbar_mass_parts,
    tbar_optimal_complexity,
)

__all__ = ["constant_width_bar_limit", "constant_width_complexity", "constant_width_mass_ratio",
           "constant_width_phi", "tbar_complexity", "tbar_yield_limit"]


def constant_width_phi(n: Any, k: Any, aspect: float, eps: float) -> Any:
    r"""The function :math:`\phi(n, k)` of (3.23) (book line 1758), vectorised over n and k.

    With :math:`z = \sqrt{\ell_0/w}`, :math:`\tan\alpha_i = 2^{i-1}z^{-2}` for
    :math:`i \le k` and :math:`\alpha_i = \alpha_1` beyond:

    .. math:: \phi(n,k) = 2^{-n} + n\epsilon
              + \left(\frac{2^{3k/2} - 1}{2(2^{3/2} - 1)} + 2^{-k} - 2^{-n}\right)z^{-5}
              + \epsilon z^{-4}\left(\frac{4^k - 1}{3} + n - k\right),

    which is (3.16) summed in closed form.  :math:`\phi(n, n)` lets every
    level reach the boundary, past 45 deg (the dashed lines of Figs.
    3.11-3.12).

    Parameters
    ----------
    n, k : int or array_like of int
        Levels n >= 1 and boundary levels 1 <= k <= n.
    aspect : float
        :math:`\ell_0/w \ge 1`.
    eps : float
        :math:`\epsilon \ge 0`.
    """
    n = _levels(n)
    k = _levels(k) if np.ndim(k) else check_int("k", k, 1, "levels reaching the boundary")
    eps = check_epsilon(eps)
    z = math.sqrt(_aspect(aspect))
    nf, kf = np.asarray(n, dtype=float), np.asarray(k, dtype=float)
    bars = (np.exp2(1.5 * kf) - 1.0) / (2.0 * (2.0**1.5 - 1.0)) + np.exp2(-kf) - np.exp2(-nf)
    out = (np.exp2(-nf) + nf * eps + bars * z**-5
           + eps * z**-4 * ((4.0**kf - 1.0) / 3.0 + nf - kf))
    return as_output(out)


def constant_width_mass_ratio(n: Any, aspect: float, eps: float, *, capped: bool = True) -> Any:
    r"""Mass ratio of the constant-width T-Bar column, (3.23) (book line 1758).

    .. math:: \mu_n = \begin{cases}\phi(n, k), & n > k,\\ \phi(n, n), & n \le k,\end{cases}

    with k of (3.22) (:func:`constant_width_levels`).  ``capped=False`` gives
    :math:`\phi(n, n)` for every n: all radial bars on the boundary, angles
    past 45 deg (dashed lines of Figs. 3.11-3.12).

    Parameters
    ----------
    n : int or array_like of int
        Levels, n >= 1.
    aspect : float
        :math:`\ell_0/w \ge 1`.
    eps : float
        :math:`\epsilon \ge 0`.
    capped : bool
        Keep :math:`\alpha_i = \alpha_1` beyond level k, as the book's design.
    """
    n = _levels(n)
    k = constant_width_levels(aspect)
    levels = np.minimum(n, k) if capped else n
    return constant_width_phi(n, levels, aspect, eps)


def constant_width_bar_limit(aspect: float) -> float:
    r"""Bar mass ratio of the constant-width column for :math:`n \to \infty`, Ex. 3.7 (ERRATA 10).

    Book line 1782: with :math:`\epsilon = 0`,
    :math:`\phi(n,k) = 2^{-n}(1 - z^{-5}) + (\ldots)z^{-5}` decreases to

    .. math:: \inf_{n\ge1}\phi(n,k)
              = \left(\frac{2^{3k/2} - 1}{2(2^{3/2} - 1)} + 2^{-k}\right)z^{-5}.

    The book prints the bracket without :math:`z^{-5}` (ERRATA 10): for
    :math:`\ell_0/w = 10` that is 17.29, this is 0.05468.
    """
    k = constant_width_levels(aspect)
    z = math.sqrt(float(aspect))
    return ((2.0 ** (1.5 * k) - 1.0) / (2.0 * (2.0**1.5 - 1.0)) + 2.0**-k) * z**-5


def tbar_yield_limit(f: float, length: float = 1.0, *, material: Material = STEEL) -> float:
    r"""The order :math:`n^{**}` at which the axial bars yield before they buckle, (3.26).

    Book lines 1800-1815: yield, (3.24), needs :math:`r_n^2 = f/(\pi\sigma_b)`;
    buckling, (3.25), :math:`r_n^4 = 4 f\ell_0^2/(2^{2n}\pi^3 E)`.  They meet at

    .. math:: 2^{n^{**}} = \frac{2\ell_0\sigma_b}{\sqrt{\pi E f(\ell_0)}}
              = \frac{\rho_s/\sigma_s}{\rho_b/\sigma_b}\,\frac{1}{\epsilon}.

    For :math:`n > n^{**}` the axial bars are sized by yield and (3.17) no
    longer holds: their mass stays at :math:`2^{-n^{**}} m(\ell_0)`, so more
    levels only add strings and radial bars.  Steel, :math:`\ell_0 = 1` m,
    :math:`f = 1` N: :math:`n^{**} = 10.74`.  Example 3.9 (book line 1825)
    prints :math:`2^{n^{**}} = 232.9 f^{-1/4}` and :math:`n^{**} = 7.86 - 0.36\ln f`,
    which (3.26) cannot give: it depends on :math:`\ell_0` and scales as
    :math:`f^{-1/2}` (ERRATA 11).

    Parameters
    ----------
    f : float
        Design load :math:`f(\ell_0)` (N), > 0.
    length : float
        :math:`\ell_0` (m), > 0.
    material : Material
        The bars' material.

    Returns
    -------
    float
        :math:`n^{**}` (real; the last buckling-governed order is its floor).
    """
    f = check_positive("f", f, "the compressive design load f(l0), N")
    length = check_positive("length", length, "the column length l0, m")
    material = check_material("material", material)
    power = 2.0 * length * material.yield_strength / math.sqrt(
        math.pi * material.youngs_modulus * f)
    return math.log2(power)


def _yield_cap(yield_limit: float | None) -> tuple[int | None, str]:
    """limit_n and its reason from the real yield limit n** of (3.26)."""
    limit_n, reason, n2 = yield_cap(yield_limit, equation="(3.26)", members="the axial bars",
                                    formula="(3.17)", section="Sec. 3.2.4", symbol="n** = ",
                                    hint="the real n** of (3.26)")
    if n2 is not None and n2 < 1.0:
        # a T-Bar search starts at n = 1 (n = 0 is no T-Bar), so the cap stays there, where
        # a D-Bar (whose n = 0 is the bar itself) refuses the design (dbar._yield_cap)
        return 1, (f"n** = {n2:.4g} < 1 (3.26): the axial bars of every T-Bar yield before "
                   "they buckle; (3.17) overstates what n = 1 saves")
    return limit_n, reason


def _n_max(n_max: int | None, *guesses: float) -> int:
    if n_max is not None:
        return check_int("n_max", n_max, 2, "the largest T-Bar order searched")
    # mu_n is convex on each branch: a few orders past the stationary points suffice
    return max([12] + [math.ceil(g) + 4 for g in guesses if math.isfinite(g)])


def tbar_complexity(alpha: float, eps: float, *, N: int = 2, printed: bool = False,
                    n_max: int | None = None, yield_limit: float | None = None
                    ) -> ComplexityCurve:
    r"""Mass ratio (3.17)/(3.29) over n = 1..n_max and its true integer optimum (Sec. 3.2).

    The book's (3.21) takes the floor of the stationary point (3.20); since
    :math:`\mu_n` is convex in n the integer optimum is the floor or the
    ceiling, and this search returns the right one (Example 3.4, book line
    1730: :math:`\tan\alpha = 0.25`, :math:`\epsilon = 0.001`, :math:`n^* = 9`,
    :math:`\mu_9 = 0.0427`).  With ``yield_limit`` (:math:`n^{**}` of (3.26),
    :func:`tbar_yield_limit`) the optimum is searched on
    :math:`n \le \lfloor n^{**}\rfloor`: "the optimal complexity n is the
    smaller of the two numbers computed from (3.20) and (3.26)" (book line
    1821).

    Parameters
    ----------
    alpha : float
        Angle of every level (rad), in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon \ge 0` of (3.11).
    N : int
        Radial bars per unit.
    printed : bool
        The book's (3.27)-(3.29) for N > 2 (ERRATA 12).
    n_max : int, optional
        Largest order evaluated (default: 12 or four past the stationary point).
    yield_limit : float, optional
        :math:`n^{**}`.

    Returns
    -------
    ComplexityCurve
    """
    alpha = _angles("alpha", alpha)
    eps = check_epsilon(eps)
    a, _ = _factors(N, printed)
    guess = math.nan
    if eps > 0 and a * math.tan(alpha) ** 2.5 < 1.0:
        guess = tbar_optimal_complexity(alpha, eps, N=N, printed=printed).continuous
    limit_n, reason = _yield_cap(yield_limit)
    formula = "(3.17)" if N == 2 else ("(3.29)" if printed else "(3.29), force-consistent")

    def mu(n: np.ndarray) -> Any:
        return tbar_mass_parts(n, alpha, eps, N=N, printed=printed).total

    return optimal_complexity(mu, n_max=_n_max(n_max, guess), limit_n=limit_n,
                              limit_reason=reason, formula=formula)


def constant_width_complexity(aspect: float, eps: float, *, capped: bool = True,
                              n_max: int | None = None, yield_limit: float | None = None
                              ) -> ComplexityCurve:
    r"""Mass ratio (3.23) of the constant-width column over n and its true integer optimum.

    (3.23) is not differentiable at n = k, so a zero slope need not be the
    optimum (Example 3.6, book line 1774): for :math:`\ell_0/w = 10` and
    :math:`\epsilon = 0.02` the curve has a local minimum at n = 3 and the
    global one at :math:`n^* = 5` (Example 3.8); for :math:`\epsilon = 0.05`
    the minimum at n = 3 is global.  The result's ``local_minima`` lists
    every interior local minimum.  ``yield_limit`` caps n at
    :math:`\lfloor n^{**}\rfloor` (Sec. 3.2.4, book line 1821).

    Parameters
    ----------
    aspect : float
        :math:`\ell_0/w \ge 1`.
    eps : float
        :math:`\epsilon \ge 0`.
    capped : bool
        False: :math:`\phi(n, n)` (angles past 45 deg; dashed lines).
    n_max : int, optional
        Largest order evaluated (default: 12 or four past k and the
        stationary point of the branch n > k).
    yield_limit : float, optional
        :math:`n^{**}` of (3.26).

    Returns
    -------
    ComplexityCurve
    """
    aspect = _aspect(aspect)
    eps = check_epsilon(eps)
    k = constant_width_levels(aspect)
    z = math.sqrt(aspect)
    guess = math.nan
    if eps > 0 and z > 1:
        # branch n > k: mu = 2^-n (1 - z^-5) + n eps (1 + z^-4) + const
        guess = math.log2(math.log(2.0) * (1 - z**-5) / (eps * (1 + z**-4)))
    limit_n, reason = _yield_cap(yield_limit)

    def mu(n: np.ndarray) -> Any:
        return constant_width_mass_ratio(n, aspect, eps, capped=capped)

    return optimal_complexity(mu, n_max=_n_max(n_max, guess, k), limit_n=limit_n,
                              limit_reason=reason,
                              formula="(3.23)" if capped else "(3.23), phi(n, n)")
