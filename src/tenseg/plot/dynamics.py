"""Figures of a simulation (:class:`~tenseg.dynamics.result.SimulationResult`), matplotlib lazily.

``SimulationResult.plot(kind=...)`` draws one of

* ``"energy"``: kinetic, string, gravity and total energy over time;
* ``"nodes"``: the paths of the nodes projected on two axes, start and end
  marked, the motion magnified about the initial configuration so that small
  vibrations show (the factor is in the title: "motion x 200");
* ``"tensions"``: the tension of every string over time (0 while slack); up to
  ten strings each have a legend entry, beyond that the five of the largest
  peak tension are coloured and named and the others drawn grey as one entry;
* ``"unit_error"``: the drift max_j | ||b_j|| - 1 | over time (log scale).

A figure made here uses matplotlib's constrained layout, so that a legend
beside the axes and every label are kept by a plain ``savefig`` too; on axes
of your own, give the figure ``layout="constrained"`` or save it with
``bbox_inches="tight"`` (as :func:`tenseg.plot.save_figure` does).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .._colors import BAR_COLOR, SLACK_COLOR, STRING_COLOR
from ..dynamics.result import motion_magnification
from ..errors import StructureError
from ..validation import check_positive

if TYPE_CHECKING:
    from ..dynamics.result import SimulationResult

__all__ = ["SIMULATION_PLOTS", "motion_magnification", "plot_simulation"]

#: The ``kind`` values of :func:`plot_simulation`.
SIMULATION_PLOTS = ("energy", "nodes", "tensions", "unit_error")

_AXIS = "xyz"
# Up to this many strings each get a legend entry; beyond, only the _NAMED of the largest
# peak tension are named and the others share one grey entry.
_LEGEND_MAX = 10
_NAMED = 5

def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    from .._optional import require

    # lazily: tenseg itself never needs matplotlib
    plt = require("matplotlib.pyplot", "plot", "tenseg.plot")

    # constrained layout keeps the legend beside the axes inside the saved figure
    _, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    return ax


def _select(which: Any, count: int, what: str) -> np.ndarray:
    if which is None:
        return np.arange(count)
    idx = np.atleast_1d(np.asarray(which))
    if idx.dtype.kind not in "iu" or idx.ndim != 1 or idx.size == 0 \
            or idx.min() < 0 or idx.max() >= count:
        raise StructureError(f"{what} = {which!r} must be indices from 0 to {count - 1}")
    return idx


def _energy(result: SimulationResult, ax: Any) -> None:
    t, E = result.times, result.energy
    ax.plot(t, E[:, 0], label="kinetic T", color="#d95f02")
    ax.plot(t, E[:, 1], label="strings V_s", color=STRING_COLOR)
    if np.any(E[:, 2] != 0.0):
        ax.plot(t, E[:, 2], label="gravity V_g", color="#1b9e77")
    ax.plot(t, E[:, 3], label="total E", color="k", lw=1.6)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("energy (J)")
    ax.set_title(f"energy, {result.integrator}: max |E - E(0)| / energy in motion = "
                 f"{result.energy_drift():.2g}")
    ax.legend()


def _nodes(result: SimulationResult, ax: Any, nodes: Any, axes: tuple[int, int],
           magnify: Any) -> None:
    N = result.nodes
    d = N.shape[1]
    if len(axes) != 2 or any(not 0 <= a < d for a in axes) or axes[0] == axes[1]:
        raise StructureError(f"axes = {axes!r} must be two different coordinates from 0 to "
                             f"{d - 1} (0 = x, 1 = y, 2 = z)")
    a, b = axes
    idx = _select(nodes, N.shape[2], "nodes")
    P = N[:, [a, b], :]  # the projection, (T, 2, n)
    if magnify is None:
        factor = motion_magnification(P[:, :, idx])
    else:
        factor = check_positive("magnify", magnify,
                                "the factor on the motion about the initial configuration")
    # magnified about the initial configuration: N(0) + factor (N(t) - N(0))
    shown = P[:1] + factor * (P - P[:1])
    scale = "" if factor == 1.0 else f", motion x {factor:g}"
    for j, i in enumerate(idx):
        ax.plot(shown[:, 0, i], shown[:, 1, i], lw=0.9, color=BAR_COLOR, alpha=0.7,
                label=f"node paths{scale}" if j == 0 else None)
    ax.plot(shown[0, 0, idx], shown[0, 1, idx], "o", mfc="none", color="k",
            label=f"t = {result.times[0]:g} s")
    ax.plot(shown[-1, 0, idx], shown[-1, 1, idx], "s", color="k", ms=4,
            label=f"t = {result.times[-1]:g} s")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"{_AXIS[a]} (m)")
    ax.set_ylabel(f"{_AXIS[b]} (m)")
    ax.set_title(f"paths of {idx.size} nodes ({_AXIS[a]}{_AXIS[b]}-projection){scale}")
    ax.legend(fontsize="small")


def _tensions(result: SimulationResult, ax: Any, strings: Any) -> None:
    t, S = result.times, result.tensions
    if S.shape[1] == 0:
        ax.text(0.5, 0.5, "no strings", ha="center", va="center", transform=ax.transAxes)
        return
    import matplotlib.pyplot as plt

    idx = _select(strings, S.shape[1], "strings")
    if idx.size <= _LEGEND_MAX:
        named, others = idx, idx[:0]
    else:
        # the strings of the largest peak tension, in string order; a legend entry each
        peak = S[:, idx].max(axis=0)
        named = np.sort(idx[np.argsort(-peak, kind="stable")[:_NAMED]])
        others = np.setdiff1d(idx, named)
    for j, i in enumerate(others):
        ax.plot(t, S[:, i], lw=0.6, color=SLACK_COLOR, alpha=0.6,
                label=f"other {others.size} strings" if j == 0 else None)
    colors = plt.get_cmap("tab10")(np.arange(named.size) % 10)
    for j, i in enumerate(named):
        ax.plot(t, S[:, i], lw=1.1, label=f"string {i}", color=colors[j], zorder=3)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("string tension ||t_i|| (N), 0 when slack")
    ax.set_title(f"string tensions: {result.slack_events} taut-to-slack switches")
    # beside the axes: the curves fill the plot; at most _LEGEND_MAX entries
    handles, labels = ax.get_legend_handles_labels()
    if others.size:  # the named strings first, the grey rest last
        handles, labels = handles[1:] + handles[:1], labels[1:] + labels[:1]
    ax.legend(handles, labels, fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0),
              borderaxespad=0.0, title="largest peaks" if others.size else None,
              title_fontsize="small")


def _unit_error(result: SimulationResult, ax: Any) -> None:
    e = np.maximum(result.unit_error, np.finfo(float).tiny)  # exact zeros on a log axis
    ax.semilogy(result.times, e, color=BAR_COLOR, label="max_j | ||b_j|| - 1 |")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("rod-length drift (5.6)")
    how = "projected after each step" if result.projected else "not projected"
    ax.set_title(f"drift of ||b|| = 1 ({how})")
    ax.legend()


def plot_simulation(result: SimulationResult, kind: str = "energy", *, ax: Any = None,
                    nodes: Any = None, strings: Any = None,
                    axes: tuple[int, int] = (0, 1), magnify: float | None = None) -> Any:
    """Draw a simulation; returns the axes.

    Parameters
    ----------
    kind : {"energy", "nodes", "tensions", "unit_error"}
        What to draw (see the module notes).
    ax : matplotlib axes, optional
        Draw here; by default a new figure with constrained layout (which keeps
        the legend beside the axes of ``"tensions"`` when saved).
    nodes, strings : sequence of int, optional
        The nodes (``"nodes"``) or strings (``"tensions"``) to draw; all by default.
    axes : (int, int)
        The two coordinates of the ``"nodes"`` projection (0 = x, 1 = y, 2 = z).
    magnify : float, optional
        ``"nodes"``: draw :math:`\\mathbf N(0) + m(\\mathbf N(t) - \\mathbf N(0))`,
        the motion magnified by ``m`` about the initial configuration.  By
        default :func:`motion_magnification`: the largest motion becomes 10 %
        of the structure's size (1 when it is already as large).  A factor
        other than 1 is stated in the title and the legend ("motion x 200").

    Raises
    ------
    StructureError
        For an unknown ``kind``, bad indices or a ``magnify`` that is not positive.
    """
    if kind not in SIMULATION_PLOTS:
        raise StructureError(f"kind = {kind!r} is not one of "
                             f"{', '.join(repr(k) for k in SIMULATION_PLOTS)}")
    if magnify is not None and kind != "nodes":
        raise StructureError(f"magnify applies to kind='nodes' only, not kind={kind!r}")
    ax = _axes(ax)
    if kind == "energy":
        _energy(result, ax)
    elif kind == "nodes":
        _nodes(result, ax, nodes, tuple(axes), magnify)  # type: ignore[arg-type]
    elif kind == "tensions":
        _tensions(result, ax, strings)
    else:
        _unit_error(result, ax)
    return ax
