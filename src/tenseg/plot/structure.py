"""Drawing structures with matplotlib (imported lazily).

Bars are drawn as thick dark-red lines, strings as thin blue lines (grey when
slack), supports as triangles on the fixed nodes, loads as arrows.  Works for
2-D and 3-D structures; 3-D axes get equal aspect so prisms look like
prisms.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from ..structure import Structure

__all__ = ["draw", "draw_displacement", "save_figure"]

BAR_COLOR = "#8b1a1a"
STRING_COLOR = "#1f5fbf"
SLACK_COLOR = "#9a9a9a"


def _pyplot() -> Any:
    # Imported here so that tenseg itself never needs matplotlib.
    import matplotlib.pyplot as plt

    return plt


def _segments(nodes: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    return np.stack([nodes[:, pairs[:, 0]].T, nodes[:, pairs[:, 1]].T], axis=1)


def _set_limits(ax: Any, N: np.ndarray) -> None:
    """Frame the points N (d, m) with a margin; equal aspect (a cube in 3-D)."""
    d = N.shape[0]
    span = float(np.ptp(N, axis=1).max()) or 1.0
    lo, hi = N.min(axis=1), N.max(axis=1)
    centre, half = (lo + hi) / 2, 0.55 * span
    if d == 3:
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(centre[2] - half, centre[2] + half)
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")
    else:
        pad = 0.08 * span
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")


def draw(structure: Structure, ax: Any = None, *, nodes: np.ndarray | None = None,
         title: str | None = None, show_nodes: bool = True, labels: bool = False,
         show_loads: bool = True, bar_width: float = 3.0, string_width: float = 1.0,
         alpha: float = 1.0) -> Any:
    """Draw a structure and return the matplotlib axes.

    Parameters
    ----------
    structure : Structure
    ax : matplotlib axes, optional
        A 2-D axes for planar structures, a 3-D axes for spatial ones; a new
        figure is made when omitted.
    nodes : array_like (d, n), optional
        Draw at these node positions instead (e.g. a displaced shape).
    title : str, optional
    show_nodes, labels, show_loads : bool
        Mark nodes, write node indices, draw the stored loads as arrows.
    bar_width, string_width, alpha : float
        Line widths and opacity.
    """
    plt = _pyplot()
    N = structure.nodes if nodes is None else np.asarray(nodes, dtype=float)
    d = structure.dim
    if ax is None:
        fig = plt.figure(figsize=(6, 6))
        ax = fig.add_subplot(111, projection="3d" if d == 3 else None)
    slack = np.zeros(structure.n_strings, dtype=bool)
    if structure.force_density is not None:
        slack = structure.force_density[structure.n_bars:] <= 0
    bars = _segments(N, structure.bars)
    strings = _segments(N, structure.strings)
    if d == 3:
        from mpl_toolkits.mplot3d.art3d import Line3DCollection as LC
    else:
        from matplotlib.collections import LineCollection as LC
    if len(strings):
        colors = np.where(slack, SLACK_COLOR, STRING_COLOR)
        ax.add_collection(LC(strings, colors=list(colors), linewidths=string_width, alpha=alpha,
                             zorder=1))
    if len(bars):
        ax.add_collection(LC(bars, colors=BAR_COLOR, linewidths=bar_width, alpha=alpha,
                             capstyle="round", zorder=2))
    if show_nodes:
        ax.scatter(*N, s=8, color="black", zorder=3, depthshade=False) if d == 3 else \
            ax.scatter(*N, s=12, color="black", zorder=3)
    fixed = structure.topology.supported_nodes  # axis supports and rollers
    if fixed.any():
        kw = {"marker": "^", "s": 80, "facecolors": "none", "edgecolors": "green",
              "linewidths": 1.5, "zorder": 4}
        if d == 3:
            kw["depthshade"] = False
        ax.scatter(*N[:, fixed], **kw)
    span = float(np.ptp(N, axis=1).max()) or 1.0
    if show_loads and structure.loads is not None and np.any(structure.loads):
        W = structure.loads
        loaded = np.flatnonzero(np.linalg.norm(W, axis=0) > 0)
        scale = 0.25 * span / np.abs(W[:, loaded]).max()
        if d == 3:
            ax.quiver(*N[:, loaded], *(W[:, loaded] * scale), color="darkorange",
                      linewidth=1.5)
        else:
            ax.quiver(*N[:, loaded], *(W[:, loaded] * scale), color="darkorange",
                      angles="xy", scale_units="xy", scale=1, width=0.006, zorder=5)
    if labels:
        for i in range(structure.n_nodes):
            ax.text(*N[:, i], f" {i}", fontsize=8)
    _set_limits(ax, N)
    if title:
        ax.set_title(title)
    return ax


def draw_displacement(structure: Structure, displacement: np.ndarray, ax: Any = None, *,
                      scale: float | None = None, title: str | None = None) -> Any:
    """Draw the structure faintly and its displaced shape ``N + scale * H`` on top.

    ``displacement`` has shape (d, n).  The default scale makes the largest
    nodal displacement 15 % of the structure's size.
    """
    H = np.asarray(displacement, dtype=float)
    if H.shape != structure.nodes.shape:
        from ..errors import StructureError

        raise StructureError(
            f"displacement has shape {H.shape}; expected {structure.nodes.shape}"
        )
    span = float(np.ptp(structure.nodes, axis=1).max()) or 1.0
    peak = float(np.abs(H).max())
    if scale is None:
        scale = 0.15 * span / peak if peak > 0 else 1.0
    moved = structure.nodes + scale * H
    ax = draw(structure, ax, alpha=0.25, show_loads=False)
    draw(structure, ax, nodes=moved, title=title, show_loads=False)
    _set_limits(ax, np.hstack([structure.nodes, moved]))
    return ax


def save_figure(fig: Any, path: str | os.PathLike[str], *, dpi: int = 120,
                replace_special: bool = False) -> None:
    """Save a figure atomically with :func:`tenseg.io.atomic.atomic_write`.

    The image format comes from the extension (``.png`` when there is none);
    matplotlib draws straight into the writer's temporary file, which is then
    renamed over ``path``.  A new file gets the umask's mode, an existing one
    keeps its mode.

    Raises
    ------
    tenseg.errors.FileFormatError
        For an extension matplotlib cannot write, naming the supported ones,
        before anything is written.
    tenseg.errors.OutputError
        When the file cannot be written (see :func:`~tenseg.io.atomic.atomic_write`).
    """
    from ..errors import FileFormatError
    from ..io.atomic import atomic_write

    user = os.fspath(path)
    ext = os.path.splitext(user)[1].lower().lstrip(".") or "png"
    supported = fig.canvas.get_supported_filetypes()
    if ext not in supported:
        raise FileFormatError(f"{user}: matplotlib cannot write .{ext} figures; use one of "
                              f"{', '.join('.' + e for e in sorted(supported))}")
    atomic_write(user, lambda f: fig.savefig(f, format=ext, dpi=dpi, bbox_inches="tight"),
                 replace_special=replace_special)
