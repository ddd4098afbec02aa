"""Figures of a simulation (:class:`~tenseg.dynamics.result.SimulationResult`), matplotlib lazily.

``SimulationResult.plot(kind=...)`` draws one of

* ``"energy"``: kinetic, string, gravity and total energy over time;
* ``"nodes"``: the paths of the nodes projected on two axes, start and end marked;
* ``"tensions"``: the tension of every string over time (0 while slack);
* ``"unit_error"``: the drift max_j | ||b_j|| - 1 | over time (log scale).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import StructureError
from .structure import BAR_COLOR, STRING_COLOR

if TYPE_CHECKING:
    from ..dynamics.result import SimulationResult

__all__ = ["SIMULATION_PLOTS", "plot_simulation"]

#: The ``kind`` values of :func:`plot_simulation`.
SIMULATION_PLOTS = ("energy", "nodes", "tensions", "unit_error")

_AXIS = "xyz"
# Curves get their own legend entry up to this many; more share one entry.
_LEGEND_MAX = 12


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    from .._optional import require

    # lazily: tenseg itself never needs matplotlib
    plt = require("matplotlib.pyplot", "plot", "tenseg.plot")

    _, ax = plt.subplots(figsize=(6.4, 4.2))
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


def _nodes(result: SimulationResult, ax: Any, nodes: Any, axes: tuple[int, int]) -> None:
    N = result.nodes
    d = N.shape[1]
    if len(axes) != 2 or any(not 0 <= a < d for a in axes) or axes[0] == axes[1]:
        raise StructureError(f"axes = {axes!r} must be two different coordinates from 0 to "
                             f"{d - 1} (0 = x, 1 = y, 2 = z)")
    a, b = axes
    idx = _select(nodes, N.shape[2], "nodes")
    for j, i in enumerate(idx):
        ax.plot(N[:, a, i], N[:, b, i], lw=0.9, color=BAR_COLOR, alpha=0.7,
                label="node paths" if j == 0 else None)
    ax.plot(N[0, a, idx], N[0, b, idx], "o", mfc="none", color="k",
            label=f"t = {result.times[0]:g} s")
    ax.plot(N[-1, a, idx], N[-1, b, idx], "s", color="k", ms=4,
            label=f"t = {result.times[-1]:g} s")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"{_AXIS[a]} (m)")
    ax.set_ylabel(f"{_AXIS[b]} (m)")
    ax.set_title(f"paths of {idx.size} nodes ({_AXIS[a]}{_AXIS[b]}-projection)")
    ax.legend()


def _tensions(result: SimulationResult, ax: Any, strings: Any) -> None:
    t, S = result.times, result.tensions
    if S.shape[1] == 0:
        ax.text(0.5, 0.5, "no strings", ha="center", va="center", transform=ax.transAxes)
        return
    import matplotlib.pyplot as plt

    idx = _select(strings, S.shape[1], "strings")
    # one distinct colour per string (the default cycle repeats after 10)
    colors = plt.get_cmap("tab20" if idx.size <= 20 else "viridis")(
        np.arange(idx.size) / (20 if idx.size <= 20 else max(idx.size - 1, 1)))
    for j, i in enumerate(idx):
        label = f"string {i}" if idx.size <= _LEGEND_MAX else ("strings" if j == 0 else None)
        ax.plot(t, S[:, i], lw=1.0, label=label, color=colors[j])
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("string tension ||t_i|| (N), 0 when slack")
    ax.set_title(f"string tensions: {result.slack_events} taut-to-slack switches")
    # beside the axes: the curves fill the plot
    ax.legend(fontsize="small", ncol=2 if idx.size > 6 else 1, loc="upper left",
              bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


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
                    axes: tuple[int, int] = (0, 1)) -> Any:
    """Draw a simulation; returns the axes.

    Parameters
    ----------
    kind : {"energy", "nodes", "tensions", "unit_error"}
        What to draw (see the module notes).
    ax : matplotlib axes, optional
    nodes, strings : sequence of int, optional
        The nodes (``"nodes"``) or strings (``"tensions"``) to draw; all by default.
    axes : (int, int)
        The two coordinates of the ``"nodes"`` projection (0 = x, 1 = y, 2 = z).

    Raises
    ------
    StructureError
        For an unknown ``kind`` or bad indices.
    """
    if kind not in SIMULATION_PLOTS:
        raise StructureError(f"kind = {kind!r} is not one of "
                             f"{', '.join(repr(k) for k in SIMULATION_PLOTS)}")
    ax = _axes(ax)
    if kind == "energy":
        _energy(result, ax)
    elif kind == "nodes":
        _nodes(result, ax, nodes, tuple(axes))  # type: ignore[arg-type]
    elif kind == "tensions":
        _tensions(result, ax, strings)
    else:
        _unit_error(result, ax)
    return ax
