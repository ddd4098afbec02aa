r"""Figures of a closed-loop run (:class:`~tenseg.control.result.ControlResult`), matplotlib lazily.

``ControlResult.plot(kind=...)`` draws one of

* ``"lyapunov"``: :math:`V(t)` and :math:`V(0)e^{-\delta t}` on a log scale;
* ``"inputs"``: the force densities :math:`u_i(t)` (the book's "control inputs");
* ``"margin"``: the margin :math:`\gamma(t)` of Lemma 6.2 (log scale while positive),
  with the infeasible evaluations marked;
* ``"coordinates"``: the components of the rod vectors :math:`\mathbf b_j(t)` (x, y, z
  blue, green, red as in Figs. 6.4-6.6), the targets dotted, :math:`\|\mathbf b_j\|`
  dashed;
* ``"error"``: :math:`\|\mathbf e_{\mathbf b_j}\|` solid and :math:`\|\mathbf e_{\mathbf r_j}\|`
  dashed per rod (Fig. 6.8).
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import ControlError

if TYPE_CHECKING:
    from .result import ControlResult

__all__ = ["AXIS_COLORS", "plot_control"]

#: x, y, z in the book's figures: blue, green, red.
AXIS_COLORS = ("tab:blue", "tab:green", "tab:red")
_NORM_TEXT = {"1": "1", "2": "2", "inf": r"\infty"}


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    from .._optional import require

    plt = require("matplotlib.pyplot", "plot", "ControlResult.plot()")
    _, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    return ax


def plot_control(result: ControlResult, kind: str = "lyapunov", ax: Any = None,
                 **kwargs: Any) -> Any:
    """Draw ``kind`` (see the module notes) of a control run on ``ax``; returns the axes."""
    from .result import CONTROL_PLOTS

    if kind not in CONTROL_PLOTS:
        raise ControlError(f"kind = {kind!r} is not one of {', '.join(CONTROL_PLOTS)}")
    if kwargs:
        raise TypeError(f"plot() got unexpected keywords {sorted(kwargs)}")
    ax = _axes(ax)
    {"lyapunov": _lyapunov, "inputs": _inputs, "margin": _margin,
     "coordinates": _coordinates, "error": _error}[kind](result, ax)
    return ax


def _label(ax: Any, ylabel: str, title: str, **legend: Any) -> None:
    """Axis labels over time, the title, the legend and a light grid (minor on log axes)."""
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(**legend)
    ax.grid(alpha=0.3, which="both" if ax.get_yscale() == "log" else "major")


def _lyapunov(r: ControlResult, ax: Any) -> None:
    ax.semilogy(r.times, r.V, color="k", lw=1.8, label="V(t)")
    ax.semilogy(r.times, r.V_expected, "--", color="tab:orange",
                label=rf"$V(0)e^{{-\delta t}}$, $\delta$ = {r.delta:g}")
    _label(ax, "V", f"Lyapunov function (6.12): max |V / V(0)e^(-delta t) - 1| = "
                    f"{r.decay_error():.2g}")


def _inputs(r: ControlResult, ax: Any) -> None:
    m = r.inputs.shape[1]
    for i in range(m):
        label = r.string_labels[i] if i < len(r.string_labels) else ""
        name = re.search(r"'(.+)'", label)  # "string 0 ('s1')": the name
        ax.plot(r.times, r.inputs[:, i], lw=1.0, color=f"C{i % 7}",
                ls="-" if i < 7 else "--",
                label=f"$u_{{{i + 1}}}$" + (f" ({name.group(1)})" if name else ""))
    _label(ax, "force density u (N/m)",
           rf"inputs of least $\|u\|_{{{_NORM_TEXT.get(r.norm, r.norm)}}}$ (Lemma 6.2), "
           f"largest {r.inputs.max(initial=0.0):.3g} N/m",
           fontsize=7, ncol=2 if m > 6 else 1, loc="upper right")


def _margin(r: ControlResult, ax: Any) -> None:
    gamma = np.where(np.isfinite(r.margin), r.margin, np.nan)
    positive = bool(np.all(gamma[np.isfinite(gamma)] > 0))
    if positive:
        ax.semilogy(r.times, gamma, color="tab:purple", label=r"margin $\gamma$ (6.25)")
    else:
        ax.plot(r.times, gamma, color="tab:purple", label=r"margin $\gamma$ (6.25)")
        ax.axhline(0.0, color="k", lw=0.8)
    if r.event_times.size:
        ys = np.full(r.event_times.size, np.nanmin(gamma) if positive else 0.0)
        ax.plot(r.event_times, ys, "x", color="tab:red",
                label=f"infeasible evaluations ({r.infeasible_evaluations})")
    _label(ax, r"$\gamma = \max_i f_i/\alpha'$ (m/N)",
           f"feasibility margin: smallest {r.min_margin:.3g} over {r.evaluations} evaluations")


def _coordinates(r: ControlResult, ax: Any) -> None:
    k = r.rod_vectors.shape[2]
    styles = ("-", "-.", ":")
    for j in range(k):
        for c in range(r.rod_vectors.shape[1]):
            ax.plot(r.times, r.rod_vectors[:, c, j], color=AXIS_COLORS[c % 3],
                    ls=styles[j % 3] if k > 1 else "-",
                    label=f"b{j + 1} {'xyz'[c]}")
            ax.axhline(r.target_rod_vectors[c, j], color=AXIS_COLORS[c % 3], ls=":", lw=0.8)
        ax.plot(r.times, np.linalg.norm(r.rod_vectors[:, :, j], axis=1), "--", color="k",
                lw=0.8, label=f"||b{j + 1}||")
    _label(ax, "rod vector components", "rod vectors b(t) (dotted: the target)",
           fontsize=7, ncol=k, loc="lower right")


def _error(r: ControlResult, ax: Any) -> None:
    k = r.rod_vectors.shape[2]
    for j in range(k):
        eb = np.linalg.norm(r.rod_vectors[:, :, j] - r.target_rod_vectors[:, j], axis=1)
        er = np.linalg.norm(r.rod_points[:, :, j] - r.target_rod_points[:, j], axis=1)
        ax.semilogy(r.times, np.maximum(eb, 1e-16), color=AXIS_COLORS[j % 3],
                    label=f"||e_b{j + 1}||")
        if np.any(er > 0):
            ax.semilogy(r.times, np.maximum(er, 1e-16), "--", color=AXIS_COLORS[j % 3],
                        label=f"||e_r{j + 1}||")
    _label(ax, "error norm (m)", "errors from the target", fontsize=8)
