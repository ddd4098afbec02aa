r"""Member volumes of a fully stressed structure (Sec. 2.6.1, after Michell).

A member k sized so that it just reaches its yield stress :math:`\bar\sigma_k`
has cross-section :math:`A_k = |\sigma_k|\,\|\mathbf m_k\|/\bar\sigma_k` and volume

.. math:: V_k = \|\mathbf m_k\|A_k = \frac{|\sigma_k|\,\|\mathbf m_k\|^2}{\bar\sigma_k},
          \qquad V = V_b + V_s
          = \frac{1}{\bar\lambda}\operatorname{tr}(\mathbf B\boldsymbol\Lambda\mathbf B^T)
          + \frac{1}{\bar\gamma}\operatorname{tr}(\mathbf S\boldsymbol\Gamma\mathbf S^T)

(the trace form holds when the bars are in compression and the strings in
tension).  Right-multiplying the equilibrium
:math:`[-\mathbf B\boldsymbol\Lambda\ \ \mathbf S\boldsymbol\Gamma]\mathbf C = \mathbf W`
by :math:`\mathbf N^T` gives

.. math:: \operatorname{tr}(\mathbf S\boldsymbol\Gamma\mathbf S^T)
          - \operatorname{tr}(\mathbf B\boldsymbol\Lambda\mathbf B^T)
          = \operatorname{tr}(\mathbf W\mathbf N^T),

and Michell's quantity (2.10)

.. math:: J = 2\bar\lambda\bar\gamma V
          + (\bar\gamma - \bar\lambda)\operatorname{tr}(\mathbf W\mathbf N^T)
          = (\bar\lambda + \bar\gamma)\left[\operatorname{tr}(\mathbf S\boldsymbol\Gamma\mathbf S^T)
          + \operatorname{tr}(\mathbf B\boldsymbol\Lambda\mathbf B^T)\right].

Misprints in (2.10): its first line writes :math:`\bar\sigma` for
:math:`\bar\gamma`, and the middle line's
:math:`2\bar\lambda\bar\gamma[\operatorname{tr}(\mathbf S\boldsymbol\Gamma\mathbf S^T)
+ \operatorname{tr}(\mathbf B\boldsymbol\Lambda\mathbf B^T)]` should be
:math:`2[\bar\lambda\operatorname{tr}(\mathbf S\boldsymbol\Gamma\mathbf S^T)
+ \bar\gamma\operatorname{tr}(\mathbf B\boldsymbol\Lambda\mathbf B^T)] = 2\bar\lambda\bar\gamma V`;
the final equality holds for any yield stresses at equilibrium.

With supports the reactions are external forces too: ``W`` here is the
loads plus the reactions (:func:`~tenseg.statics.equilibrium.support_reactions`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import StructureError
from ..members import member_force_densities
from ..resolved import ResolvedStructure
from ..results import Result, finite_or_null
from ..structure import Structure, as_structure
from ..validation import check_member_values
from .equilibrium import loads_of, reactions_of

__all__ = ["VolumeResult", "member_volumes", "structure_volume"]


def _yield(value: Any, count: int, what: str) -> np.ndarray:
    arr = check_member_values(value, count, what)
    bad = np.flatnonzero(arr <= 0)
    if bad.size:
        raise StructureError(f"{what}[{int(bad[0])}] is {arr[bad[0]]}; yield stresses must be "
                             "positive and finite (Pa)")
    return arr


@dataclass(frozen=True, eq=False)
class VolumeResult(Result):
    """Volumes and Michell's J (2.10) of a fully stressed structure (SI units).

    Attributes
    ----------
    bar_volume, string_volume, volume : float
        V_b, V_s and V = V_b + V_s, m^3.
    trace_SGS, trace_BLB : float
        tr(S Gamma S^T) and tr(B Lambda B^T), N m.
    trace_WN : float
        tr(W N^T) with W the loads plus support reactions, N m.
    J : float
        2 lambda_bar gamma_bar V + (gamma_bar - lambda_bar) tr(W N^T) (2.10), with
        scalar yield stresses; ``nan`` when they vary by member.
    J_trace_form : float
        (lambda_bar + gamma_bar)[tr(S Gamma S^T) + tr(B Lambda B^T)]; equals J at
        equilibrium; ``nan`` like J.
    member_volumes : numpy.ndarray, shape (m,)
        V_k of every member, m^3, bars first.
    is_bar : numpy.ndarray of bool, shape (m,)
        Which members are bars.

    ``.plot(ax=None)`` draws the member volumes (:func:`tenseg.plot.plot_volume`).
    """

    bar_volume: float
    string_volume: float
    volume: float
    trace_SGS: float
    trace_BLB: float
    trace_WN: float
    J: float
    J_trace_form: float
    member_volumes: np.ndarray = field(repr=False)
    is_bar: np.ndarray = field(repr=False)

    def _export(self) -> dict[str, Any]:
        why = ("Michell's J (2.10) needs one yield stress for the bars and one for the "
               "strings; they vary by member")
        return {
            "bar_volume": self.bar_volume,
            "string_volume": self.string_volume,
            "volume": self.volume,
            "trace_SGS": self.trace_SGS,
            "trace_BLB": self.trace_BLB,
            "trace_WN": self.trace_WN,
            "J": finite_or_null(self.J, why),
            "J_trace_form": finite_or_null(self.J_trace_form, why),
            "member_volumes": self.member_volumes,
        }


def member_volumes(structure: Structure, force_density: Any = None, *,
                   yield_bars: Any, yield_strings: Any) -> np.ndarray:
    r"""Volume of every member sized to yield (Sec. 2.6.1).

    .. math:: V_k = |\sigma_k|\,\|\mathbf m_k\|^2/\bar\sigma_k

    Parameters
    ----------
    structure : Structure
    force_density : array_like, shape (m,), optional
        Default the structure's own.
    yield_bars, yield_strings : float or array_like
        Yield stresses :math:`\bar\lambda` (bars) and :math:`\bar\gamma`
        (strings), Pa; scalars or one per bar / string.

    Returns
    -------
    numpy.ndarray, shape (m,)
        m^3, bars first.

    Raises
    ------
    StructureError
        For a string in compression (strings cannot push), bad yield stresses
        or force densities.
    """
    s = as_structure(structure)
    return _volumes(s.resolved(), member_force_densities(s, force_density), yield_bars,
                    yield_strings)


def _volumes(r: ResolvedStructure, sigma: np.ndarray, yield_bars: Any, yield_strings: Any
             ) -> np.ndarray:
    """:func:`member_volumes` of resolved data and checked force densities."""
    push = np.flatnonzero(~r.is_bar & (sigma < 0))
    if push.size:
        k = int(push[0])
        raise StructureError(f"force density of {r.member_label(k)} is "
                             f"{sigma[k]:.6g}: strings cannot push")
    yb = _yield(yield_bars, r.n_bars, "yield_bars")
    ys = _yield(yield_strings, r.n_strings, "yield_strings")
    return np.abs(sigma) * r.lengths**2 / np.concatenate([yb, ys])


def structure_volume(structure: Structure, force_density: Any = None, *, yield_bars: Any,
                     yield_strings: Any, loads: Any = None) -> VolumeResult:
    r"""Total volume and Michell's J of a fully stressed structure (Sec. 2.6.1, (2.10)).

    Parameters
    ----------
    structure : Structure
    force_density : array_like, shape (m,), optional
    yield_bars, yield_strings : float or array_like
        Yield stresses, Pa.
    loads : array_like, shape (d, n), optional
        Default ``structure.loads``, else zero.

    Returns
    -------
    VolumeResult
    """
    s = as_structure(structure)
    r = s.resolved()
    sigma = member_force_densities(s, force_density)
    Vk = _volumes(r, sigma, yield_bars, yield_strings)
    mb = r.n_bars
    L2 = r.lengths**2
    tr_blb = float(np.sum(-sigma[:mb] * L2[:mb]))  # tr(B Lambda B^T) = sum lambda_k ||b_k||^2
    tr_sgs = float(np.sum(sigma[mb:] * L2[mb:]))
    W = loads_of(r, loads)
    W = W + reactions_of(r, sigma, W)
    tr_wn = float(np.sum(W * r.nodes))
    Vb, Vs = float(Vk[:mb].sum()), float(Vk[mb:].sum())
    lb, gb = np.atleast_1d(np.asarray(yield_bars, float)), np.atleast_1d(
        np.asarray(yield_strings, float))
    if lb.size == 1 and gb.size == 1:
        lam_bar, gam_bar = float(lb[0]), float(gb[0])
        J = 2 * lam_bar * gam_bar * (Vb + Vs) + (gam_bar - lam_bar) * tr_wn
        J_tr = (lam_bar + gam_bar) * (tr_sgs + tr_blb)
    else:
        J = J_tr = float("nan")
    return VolumeResult(bar_volume=Vb, string_volume=Vs, volume=Vb + Vs, trace_SGS=tr_sgs,
                        trace_BLB=tr_blb, trace_WN=tr_wn, J=J, J_trace_form=J_tr,
                        member_volumes=Vk, is_bar=r.is_bar)
