r"""Figures of a closed-loop run (:class:`~tenseg.control.result.ControlResult`), matplotlib lazily.

``ControlResult.plot(kind=...)`` (tenseg.control) draws one of

* ``"lyapunov"``: :math:`V(t)` and :math:`V(0)e^{-\delta t}` on a log scale;
* ``"inputs"``: the force densities :math:`u_i(t)` (the book's "control inputs");
* ``"margin"``: the margin :math:`\gamma(t)` of Lemma 6.2 (log scale while positive),
  with the infeasible evaluations marked;
* ``"coordinates"``: the components of the rod vectors :math:`\mathbf b_j(t)` (x, y, z
  blue, green, red as in Figs. 6.4-6.6), the targets dotted, :math:`\|\mathbf b_j\|`
  dashed;
* ``"error"``: :math:`\|\mathbf e_{\mathbf b_j}\|` solid and :math:`\|\mathbf e_{\mathbf r_j}\|`
  dashed per rod (Fig. 6.8).

:func:`tenseg.plot.plot_result` (``result.plot()``) draws with :func:`plot_control`.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

import numpy as np

from ..control.errors import ControlError

if TYPE_CHECKING:
    from ..control.rest_length import RestLengths
    from ..control.result import ControlResult
    from ..control.sequence import ControlSequence

__all__ = ["AXIS_COLORS", "plot_control", "plot_control_result", "plot_rest_lengths"]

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


def plot_control_result(result: Any, *args: Any, **kwargs: Any) -> Any:
    """The figure of any result of this package (what :func:`tenseg.plot.plot_result` calls)."""
    from ..control.rest_length import RestLengths

    if isinstance(result, RestLengths):
        return plot_rest_lengths(result, *args, **kwargs)
    return plot_control(result, *args, **kwargs)


def plot_rest_lengths(result: RestLengths, ax: Any = None) -> Any:
    """The shortest and longest rest length of every string, the range and 0 marked."""
    ax = _axes(ax)
    rows = np.atleast_2d(result.rest_length)
    x = np.arange(rows.shape[1])
    bad = np.zeros(x.size, dtype=bool)
    bad[np.r_[result.nonpositive, result.out_of_range].astype(int)] = True
    ax.vlines(x, rows.min(axis=0), rows.max(axis=0), color="tab:blue", lw=4,
              label="rest lengths over the run")
    ax.plot(x[bad], rows.min(axis=0)[bad], "x", color="tab:red", ms=9,
            label="not realisable")
    ax.axhline(0.0, color="k", lw=0.8)
    for edge in (result.low, result.high):
        if np.isfinite(edge):
            ax.axhline(edge, color="tab:orange", ls="--", lw=1.0)
    ax.set_xlabel("string")
    ax.set_ylabel("rest length l0 = ||s|| (1 - u/kappa) (m)")
    ax.set_title(result.message()[:90])
    ax.legend(fontsize=8)
    return ax


def plot_control(result: ControlResult | ControlSequence, kind: str = "lyapunov",
                 ax: Any = None, **kwargs: Any) -> Any:
    """Draw ``kind`` (see the module notes) of a control run on ``ax``; returns the axes.

    A :class:`~tenseg.control.sequence.ControlSequence` draws V of every segment,
    the switches marked (``kind="lyapunov"`` only).
    """
    from ..control.result import CONTROL_PLOTS
    from ..control.sequence import ControlSequence

    if kind not in CONTROL_PLOTS:
        raise ControlError(f"kind = {kind!r} is not one of {', '.join(CONTROL_PLOTS)}")
    if kwargs:
        raise TypeError(f"plot() got unexpected keywords {sorted(kwargs)}")
    ax = _axes(ax)
    if isinstance(result, ControlSequence):
        if kind != "lyapunov":
            raise ControlError("a sequence draws kind='lyapunov'; draw a segment's other "
                               "figures with sequence.segments[i].plot(kind=...)")
        _sequence(result, ax)
        return ax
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


def _sequence(seq: ControlSequence, ax: Any) -> None:
    for i, r in enumerate(seq.segments):
        ax.semilogy(r.times, r.V, color=f"C{i}", lw=1.6, label=f"V, target {i}")
        ax.semilogy(r.times, r.V_expected, ":", color="k", lw=0.8)
    for t in seq.switch_times:
        ax.axvline(t, color="0.5", ls="--", lw=0.8)
    _label(ax, "V", f"{len(seq.segments)} targets in turn (dotted: V(0) e^(-delta t) of each; "
                    "dashed: switches)")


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
