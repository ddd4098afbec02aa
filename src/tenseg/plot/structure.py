"""Drawing structures with matplotlib (imported lazily).

Bars are thick dark-red lines, strings thin blue ones (grey when slack), or
both coloured by member force or force density on a diverging colour map
centred on zero, with a colour bar.  Supports are triangles on the supported
nodes (filled where the node is held in every direction, open where it may
still slide: a partial support or a roller); loads are orange arrows, heads at their
nodes, scaled to the structure's size.  In 3-D the box aspect follows the data ranges, so
towers stand tall and plates lie flat while filling the frame, and the axes
carry only a few ticks.
"""

from __future__ import annotations

import os
from typing import Any, NamedTuple

import numpy as np

# re-exported: the colours of the drawings are those of the view and the MJCF export
from .._colors import BAR_COLOR as BAR_COLOR
from .._colors import LOAD_COLOR as LOAD_COLOR
from .._colors import SLACK_COLOR as SLACK_COLOR
from .._colors import STRING_COLOR as STRING_COLOR
from .._colors import SUPPORT_COLOR as SUPPORT_COLOR
from ..errors import StructureError
from ..structure import Structure

__all__ = ["color_values", "default_scale", "draw", "draw_displacement", "figure_size", "frame",
           "member_cmap", "save_figure", "scale_text"]

#: Diverging map for member values: compression (negative) red, tension blue.
FORCE_CMAP = "RdBu"

_COLOR_BY = {
    "force": "member force (N, tension > 0)",
    "force_density": "force density sigma (N/m, tension > 0)",
}
_LABELS = (False, True, "nodes", "members", "all")
#: Shortest side of the 3-D box as a fraction of the longest, so a flat plate
#: still shows its supports and loads instead of collapsing to a line.
_MIN_BOX_FRACTION = 0.2
#: Longest load arrow as a fraction of the structure's size.
_LOAD_FRACTION = 0.2


def _pyplot() -> Any:
    # Imported here so that tenseg itself never needs matplotlib.
    from .._optional import require

    return require("matplotlib.pyplot", "plot", "tenseg.plot")


def _segments(nodes: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    return np.stack([nodes[:, pairs[:, 0]].T, nodes[:, pairs[:, 1]].T], axis=1)


def _span(N: np.ndarray) -> float:
    return float(np.ptp(N, axis=1).max()) if N.size else 1.0


def frame(ax: Any, points: np.ndarray) -> None:
    """Fit the axes to the points ``(d, m)`` with equal scales on every axis.

    2-D: equal aspect with a small margin.  3-D: each axis spans its own data
    range (plus a margin) and :meth:`set_box_aspect` is set from those ranges,
    so one metre is as long along x, y and z and the structure fills the box;
    a flat direction is widened to a minimum fraction of the largest range
    and a flat box is zoomed in on.  Few ticks, no grid: the structure, not
    the axes, is the picture; a top view (``elev`` above 75 deg when the
    frame is set) drops the z ticks.
    """
    from matplotlib.ticker import MaxNLocator

    P = np.asarray(points, dtype=float)
    d = P.shape[0]
    span = _span(P) or 1.0
    lo, hi = P.min(axis=1), P.max(axis=1)
    centre = (lo + hi) / 2
    half = np.maximum((hi - lo) / 2 + 0.04 * span, 0.5 * _MIN_BOX_FRACTION * span)
    if d == 3:
        ax.set_xlim(centre[0] - half[0], centre[0] + half[0])
        ax.set_ylim(centre[1] - half[1], centre[1] + half[1])
        ax.set_zlim(centre[2] - half[2], centre[2] + half[2])
        box = half / half.max()
        # A flat box (a plate) leaves the 3-D viewport mostly empty: zoom in on it.
        ax.set_box_aspect(tuple(box), zoom=1.0 + 0.35 * (1.0 - float(box[2])))
        ax.grid(False)
        top_view = abs(float(getattr(ax, "elev", 30.0))) > 75.0
        for axis, name, fraction in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz", box,
                                        strict=True):
            axis.set_pane_color((0.97, 0.97, 0.97, 1.0))
            # a short side has room for one tick label
            axis.set_major_locator(MaxNLocator(3) if fraction > 0.5 else
                                   MaxNLocator(1, min_n_ticks=1))
            axis.set_tick_params(labelsize=7, pad=0)
            axis.set_label_text(f"{name} (m)", fontsize=8)
            axis.labelpad = 2 if name == "z" else -4
        if top_view:  # z points at the viewer: its ticks would only pile up in a corner
            ax.set_zticks([])
            ax.set_zlabel("")
    else:
        pad = np.maximum(0.06 * span, half - (hi - lo) / 2)
        ax.set_xlim(lo[0] - pad[0], hi[0] + pad[0])
        ax.set_ylim(lo[1] - pad[1], hi[1] + pad[1])
        ax.set_aspect("equal")
        ax.xaxis.set_major_locator(MaxNLocator(4))
        ax.yaxis.set_major_locator(MaxNLocator(4))
        ax.tick_params(labelsize=8)
        ax.set_xlabel("x (m)", fontsize=9)
        ax.set_ylabel("y (m)", fontsize=9)


def color_values(structure: Structure, color_by: str) -> tuple[np.ndarray, str]:
    """The member values to colour by (bars first) and their colour-bar label.

    ``"force"`` is :math:`\\sigma_k \\|\\mathbf m_k\\|` (N), ``"force_density"``
    is :math:`\\sigma_k` (N/m); both positive in tension.

    Raises
    ------
    StructureError
        For another ``color_by``, or a structure without force densities.
    """
    if color_by not in _COLOR_BY:
        raise StructureError(f"color_by={color_by!r} is not known; use None, "
                             f"{', '.join(repr(k) for k in _COLOR_BY)}")
    if structure.force_density is None:
        raise StructureError(f"color_by={color_by!r} needs force densities and this structure "
                             "has none; set them with structure.with_force_density(...) (or "
                             "from tenseg.statics.prestress) or draw with color_by=None")
    values = structure.force_density if color_by == "force_density" else structure.member_forces
    assert values is not None  # force densities exist, so forces do
    return np.asarray(values, dtype=float), _COLOR_BY[color_by]


def _check_labels(labels: Any) -> tuple[bool, bool]:
    if not any(labels is v or (isinstance(v, str) and labels == v) for v in _LABELS):
        raise StructureError(f"labels={labels!r} is not known; use False, True (node indices), "
                             "'nodes', 'members' or 'all'")
    return labels in (True, "nodes", "all"), labels in ("members", "all")


def _support_markers(structure: Structure) -> tuple[np.ndarray, np.ndarray]:
    """Supported node indices and whether each is held in every direction."""
    topo = structure.topology
    nodes = np.flatnonzero(topo.supported_nodes)
    held = np.asarray(structure.supports, dtype=bool).sum(axis=0)
    for r in topo.rollers:  # few: one per roller node
        held[r.node] += np.asarray(r.fixed).shape[0]
    return nodes, held[nodes] >= structure.dim


def _draw_supports(ax: Any, structure: Structure, N: np.ndarray,
                   alpha: float) -> tuple[bool, bool]:
    """Triangles on the supported nodes; whether any is held fully, and any may slide."""
    at, full = _support_markers(structure)
    if at.size:
        from matplotlib.colors import to_rgba

        # alpha goes into the colours: scatter(alpha=...) would make "none" faces opaque
        edge = to_rgba(SUPPORT_COLOR, alpha)
        faces = np.where(full[:, None], edge, (1.0, 1.0, 1.0, 0.0))
        kw: dict[str, Any] = {"marker": "^", "s": 70, "facecolors": faces,
                              "edgecolors": [edge], "linewidths": 1.5, "zorder": 4}
        if N.shape[0] == 3:
            kw["depthshade"] = False
        ax.scatter(*N[:, at], **kw)
    return bool(full.any()), bool((~full).any())


def _draw_loads(ax: Any, N: np.ndarray, W: np.ndarray, span: float) -> np.ndarray:
    """Arrows whose heads touch the loaded nodes; returns their tails (for the frame).

    Heads at the nodes keep the arrows off the members a compressive load
    runs along (the ends of a T-Bar, the corners of a Box).
    """
    loaded = np.flatnonzero(np.linalg.norm(W, axis=0) > 0)
    scale = _LOAD_FRACTION * span / float(np.linalg.norm(W[:, loaded], axis=0).max())
    V = W[:, loaded] * scale
    tails = N[:, loaded] - V
    if N.shape[0] == 3:
        ax.quiver(*tails, *V, color=LOAD_COLOR, linewidth=1.5, arrow_length_ratio=0.25,
                  zorder=5)
    else:
        ax.quiver(*tails, *V, color=LOAD_COLOR, angles="xy", scale_units="xy", scale=1,
                  width=0.006, zorder=5)
    return np.asarray(tails)


def member_cmap(name: str = FORCE_CMAP) -> Any:
    """The diverging map ``name`` without its pale centre.

    Zero sits between the two halves, so a member of small force still shows
    its sign (light red in compression, light blue in tension) instead of
    vanishing into the white of the centre.
    """
    from matplotlib import colormaps
    from matplotlib.colors import ListedColormap

    if name not in colormaps:
        raise StructureError(f"cmap={name!r} is not a matplotlib colour map; use a diverging "
                             "one such as 'RdBu', 'coolwarm' or 'PuOr'")
    base = colormaps[name]
    half = np.linspace(0.0, 0.34, 128)
    return ListedColormap(base(np.concatenate([half, 1.0 - half[::-1]])), name=f"{name}_signed")


def draw(structure: Structure, ax: Any = None, *, nodes: np.ndarray | None = None,
         title: str | None = None, color_by: str | None = None, labels: bool | str = False,
         show_nodes: bool = True, show_supports: bool = True, show_loads: bool = True,
         colorbar: bool = True, legend: bool = True, cmap: str = FORCE_CMAP,
         bar_width: float | None = None, string_width: float | None = None,
         alpha: float = 1.0) -> Any:
    """Draw a structure and return the matplotlib axes.

    Parameters
    ----------
    structure : Structure
    ax : matplotlib axes, optional
        A 2-D axes for planar structures, a 3-D axes for spatial ones; a new
        figure shaped like the structure is made when omitted.
    nodes : array_like (d, n), optional
        Draw at these node positions instead (e.g. a displaced shape).
    title : str, optional
    color_by : {None, "force", "force_density"}
        Colour every member by its force :math:`\\sigma_k\\|\\mathbf m_k\\|` or
        force density :math:`\\sigma_k` (tension positive; Eq. (2.3) and
        Sec. 2.2) on a diverging map centred on zero.  ``None`` (default): bars
        dark red, strings blue, slack strings grey.
    labels : bool or {"nodes", "members", "all"}
        ``True`` or ``"nodes"`` writes node indices, ``"members"`` the member
        labels (``b0``, ``s3`` or the names given) at the member midpoints.
    show_nodes, show_supports, show_loads : bool
        Mark nodes; mark supported nodes (a filled triangle when held in every
        direction, an open one when it may still slide); draw the stored loads
        as arrows ending at their nodes, the largest 20 % of the structure's size.
    colorbar : bool
        Add a colour bar when colouring (default True).
    legend : bool
        Add a legend of what is drawn: bars, strings (and slack strings),
        supports, loads (default True).  With ``color_by`` its bar and string
        entries are grey, thick and thin: the colour bar explains the colours.
        It goes into the corner of the axes that covers the fewest members.
    cmap : str
        Diverging matplotlib colour map for ``color_by`` (default ``"RdBu"``:
        compression red, tension blue), used without its pale centre
        (:func:`member_cmap`).
    bar_width : float, optional
        Bar line width (points).  By default 3, and thinner for a crowded
        drawing (many bars for its size, a 3-D D-Bar), down to 1.5, so that
        the strings between the bars stay visible.
    string_width : float, optional
        String line width (points); by default 1, or two thirds of the bar
        width where that is less, so that bars stay the thicker lines.
    alpha : float
        Opacity.

    Notes
    -----
    In 3-D the members are layered strings, bars, nodes, supports, loads
    (matplotlib's depth sort orders whole collections, not members); when the
    bars are thinner than 2 points (a crowded drawing) and longer in all than
    the strings (a D-Bar), the strings are drawn over the bars, which would
    otherwise hide most of them.
    The axis labels are moved clear of the tick labels.

    Raises
    ------
    StructureError
        For an unknown ``color_by`` or ``labels``, ``color_by`` without force
        densities, ``nodes`` of the wrong shape, or a 2-D axes for a 3-D
        structure.
    """
    show_node_labels, show_member_labels = _check_labels(labels)
    N = _drawn_nodes(structure, nodes)
    values, label = (None, "") if color_by is None else color_values(structure, color_by)
    ax = _structure_axes(structure, ax)
    bar_width, string_width = _line_widths(structure, N, bar_width, string_width)
    paint = None if values is None else _Paint.of(values, cmap)
    slack = _draw_members(ax, structure, N, values, paint, bar_width, string_width, alpha)
    if show_nodes:
        _draw_nodes(ax, N, bar_width, alpha)
    held = _draw_supports(ax, structure, N, alpha) if show_supports else None
    framed = [N]
    loaded = show_loads and structure.loads is not None and bool(np.any(structure.loads))
    if loaded:
        framed.append(_draw_loads(ax, N, np.asarray(structure.loads, dtype=float),
                                  _span(N) or 1.0))
    _draw_labels(ax, structure, N, nodes=show_node_labels, members=show_member_labels)
    frame(ax, np.hstack(framed))
    renderer = _renderer(ax.figure)
    right = 1.0  # in 3-D, where the z axis and its labels end (axes fraction)
    if structure.dim == 3 and renderer is not None:
        right = _clear_axis_labels(ax, renderer)
    if paint is not None and colorbar:
        _colour_bar(ax, paint, label, structure.dim, right)
    if legend:
        handles = _legend_handles(
            bars=structure.n_bars > 0, strings=int(np.count_nonzero(~slack)),
            slack=int(slack.sum()), coloured=values is not None, bar_width=bar_width,
            string_width=string_width, held=held, loads=loaded, alpha=alpha)
        _draw_legend(ax, structure, N, framed, renderer, handles)
    if title:
        ax.set_title(title)
    return ax


def _drawn_nodes(structure: Structure, nodes: np.ndarray | None) -> np.ndarray:
    """The node positions to draw: the structure's, or ``nodes`` of the same shape."""
    N = structure.nodes if nodes is None else np.asarray(nodes, dtype=float)
    if N.shape != structure.nodes.shape:
        raise StructureError(f"nodes has shape {N.shape}; expected {structure.nodes.shape} "
                             "(one column per node)")
    return N


def _line_widths(structure: Structure, N: np.ndarray, bar_width: float | None,
                 string_width: float | None) -> tuple[float, float]:
    """Bar and string widths (points): those given, else for how crowded the drawing is."""
    if bar_width is None:
        bar_width = _bar_line_width(structure, N)
    if string_width is None:
        string_width = min(_STRING_WIDTH, bar_width / 1.5)
    return bar_width, string_width


def _structure_axes(structure: Structure, ax: Any) -> Any:
    """``ax``, or a new axes shaped like the structure; a 2-D axes refused for a 3-D one."""
    d = structure.dim
    if ax is None:
        return _new_axes(structure)
    if (getattr(ax, "name", "") == "3d") != (d == 3):
        want = "'3d'" if d == 3 else "None"
        raise StructureError(f"a {d}-D structure needs a {'3-D' if d == 3 else '2-D'} axes; "
                             f"make it with fig.add_subplot(projection={want})")
    return ax


class _Paint(NamedTuple):
    """The colour map and the norm (symmetric about zero) of members coloured by value."""

    cmap: Any
    norm: Any

    @classmethod
    def of(cls, values: np.ndarray, cmap: str) -> _Paint:
        from matplotlib.colors import Normalize

        peak = float(np.abs(values).max(initial=0.0)) or 1.0
        return cls(member_cmap(cmap), Normalize(-peak, peak))


def _draw_members(ax: Any, structure: Structure, N: np.ndarray, values: np.ndarray | None,
                  paint: _Paint | None, bar_width: float, string_width: float,
                  alpha: float) -> np.ndarray:
    """Strings, then bars, as line collections; returns which strings are slack."""
    if structure.dim == 3:
        from mpl_toolkits.mplot3d.art3d import Line3DCollection as LC

        # the zorders below decide, not the depth of whole collections
        ax.computed_zorder = False
    else:
        from matplotlib.collections import LineCollection as LC
    nb = structure.n_bars
    slack = np.zeros(structure.n_strings, dtype=bool)
    if values is None and structure.force_density is not None:
        slack = structure.force_density[nb:] <= 0
    if structure.n_strings:
        on_top = structure.dim == 3 and bar_width < _STRINGS_ON_TOP \
            and _bars_outweigh_strings(structure, N)
        kw: dict[str, Any] = {"linewidths": string_width, "alpha": alpha,
                              "zorder": 2.5 if on_top else 1}
        if values is not None and paint is not None:
            kw.update(array=values[nb:], cmap=paint.cmap, norm=paint.norm)
        else:
            kw["colors"] = list(np.where(slack, SLACK_COLOR, STRING_COLOR))
        ax.add_collection(LC(_segments(N, structure.strings), **kw))
    if nb:
        kw = {"linewidths": bar_width, "alpha": alpha, "capstyle": "round", "zorder": 2}
        if values is not None and paint is not None:
            kw.update(array=values[:nb], cmap=paint.cmap, norm=paint.norm)
        else:
            kw["colors"] = BAR_COLOR
        ax.add_collection(LC(_segments(N, structure.bars), **kw))
    return slack


def _draw_nodes(ax: Any, N: np.ndarray, bar_width: float, alpha: float) -> None:
    """Black dots, smaller in a crowded drawing (they shrink with the bars)."""
    dot = bar_width / _BAR_WIDTH
    if N.shape[0] == 3:
        ax.scatter(*N, s=6 * dot, color="black", alpha=alpha, zorder=3, depthshade=False)
    else:
        ax.scatter(*N, s=10 * dot, color="black", alpha=alpha, zorder=3)


def _draw_labels(ax: Any, structure: Structure, N: np.ndarray, *, nodes: bool,
                 members: bool) -> None:
    if nodes:
        for i in range(structure.n_nodes):  # text, one per node: only asked for small figures
            ax.text(*N[:, i], f" {i}", fontsize=8)
    if members:
        mid = (N[:, structure.members[:, 0]] + N[:, structure.members[:, 1]]) / 2
        for k in range(structure.n_members):
            ax.text(*mid[:, k], structure.member_label(k), fontsize=7, color="dimgray",
                    ha="center", va="center")


def _colour_bar(ax: Any, paint: _Paint, label: str, d: int, right: float) -> None:
    """The colour bar beside the drawing; in 3-D right of the z axis's labels."""
    from matplotlib.cm import ScalarMappable

    # An inset in axes coordinates follows the axes as equal aspect shrinks them,
    # so the colour bar is as tall as the drawing, not as the figure.
    where = [1.02, 0.0, 0.03, 1.0] if d == 2 else [right + 0.03, 0.15, 0.03, 0.7]
    cax = ax.inset_axes(where)
    bar = ax.figure.colorbar(ScalarMappable(norm=paint.norm, cmap=paint.cmap), cax=cax)
    bar.set_label(label, fontsize=8)
    bar.ax.tick_params(labelsize=7)


def _draw_legend(ax: Any, structure: Structure, N: np.ndarray, framed: list[np.ndarray],
                 renderer: Any, handles: list[Any]) -> None:
    """The legend, in the corner over the fewest members (where the canvas can measure)."""
    if not handles:
        return
    leg = ax.legend(handles=handles, fontsize=7 if structure.dim == 3 else 8, framealpha=0.85,
                    loc="upper right")
    if renderer is not None:
        _emptiest_corner(ax, leg, renderer, _member_points(structure, N, framed))


#: Bar line width (points) of a drawing with few bars for its size, the thinnest
#: automatic one, and the string width (at most two thirds of the bar width).
_BAR_WIDTH = 3.0
_MIN_BAR_WIDTH = 1.5
_STRING_WIDTH = 1.0
#: Below this bar width (points) a 3-D drawing whose bars outweigh its strings puts the
#: strings over the bars.
_STRINGS_ON_TOP = 2.0
#: Total bar length, in sizes of the drawing, up to which bars keep the full width.
_SPARSE_BARS = 8.0


def _bar_line_width(structure: Structure, N: np.ndarray) -> float:
    """Bar width (points) for how crowded the drawing is.

    Crowding is the total bar length over the drawing's size, the geometric
    mean of its two largest extents.  Up to :data:`_SPARSE_BARS` the bars are
    3 points wide; beyond, the width falls as the inverse square root of the
    crowding, down to 1.5 points: a prism keeps 3, a tower of 10 prisms gets
    2.2, a 3-D D-Bar of 216 bars 1.5, and its strings show between the bars.
    """
    if not structure.n_bars:
        return _BAR_WIDTH
    extents = np.sort(np.ptp(N, axis=1))[::-1]
    size = float(np.sqrt(extents[0] * extents[1])) or float(extents[0]) or 1.0
    B = N[:, structure.bars[:, 1]] - N[:, structure.bars[:, 0]]
    crowding = float(np.linalg.norm(B, axis=0).sum()) / size
    factor = np.sqrt(_SPARSE_BARS / crowding) if crowding > _SPARSE_BARS else 1.0
    return round(float(max(_BAR_WIDTH * factor, _MIN_BAR_WIDTH)), 2)


def _bars_outweigh_strings(structure: Structure, N: np.ndarray) -> bool:
    """Whether the bars are longer in all than the strings (a D-Bar; not a plate)."""
    L = np.linalg.norm(N[:, structure.members[:, 1]] - N[:, structure.members[:, 0]], axis=0)
    return bool(L[:structure.n_bars].sum() >= L[structure.n_bars:].sum())


def _renderer(fig: Any) -> Any:
    """The figure's renderer, to measure texts before drawing; None where the canvas has none."""
    get = getattr(fig.canvas, "get_renderer", None)
    return get() if callable(get) else None


def _clear_axis_labels(ax: Any, renderer: Any) -> float:
    """Move the labels of a 3-D axes clear of their tick labels; where the z axis ends.

    matplotlib offsets a label from its axis by ``labelpad`` in units that scale
    with the box, not with the width of the tick labels, so that a narrow box
    (a D-Bar, a tower) puts the z label on top of a long tick label such as
    ``-0.5``, and a top view the x and y labels on the middle ticks.  A label
    lying along the screen's axes (within 15 degrees) is moved out until it
    clears every tick label by 4 points; a slanted one, whose bounding box is
    no measure of its extent, is left as it is.  Returns the right end of the
    z axis with its labels in axes fraction (where the colour bar can go), 1
    without them.
    """
    ax.apply_aspect()
    ax.M = ax.get_proj()
    ax.invM = np.linalg.inv(ax.M)
    margin = 4 * ax.figure.dpi / 72
    ends = [0.0]
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        for _ in range(30):
            axis.get_tightbbox(renderer)  # places the tick labels and the label
            label = axis.label
            lo, hi = sorted(axis.get_view_interval())
            ticks = [t.label1.get_window_extent(renderer) for t in axis.get_major_ticks()
                     if lo <= t.get_loc() <= hi and t.label1.get_visible()
                     and t.label1.get_text()]
            if axis is ax.zaxis:
                ends = [b.x1 for b in ticks] + ([label.get_window_extent(renderer).x1]
                                                if label.get_text() else [])
            slant = abs(float(label.get_rotation()) % 90.0)
            if not label.get_text() or 15.0 < slant < 75.0:
                break
            text = label.get_window_extent(renderer).padded(margin)
            if not any(b.overlaps(text) for b in ticks):
                break
            axis.labelpad += 1.5
    if not ends:  # a top view: no z labels
        return 1.0
    return float(ax.transAxes.inverted().transform((max(ends), 0.0))[0])


def _member_points(structure: Structure, N: np.ndarray, framed: list[np.ndarray]) -> np.ndarray:
    """Points along every member (nine each), the nodes and the load tails: what a legend covers."""
    t = np.linspace(0.0, 1.0, 9)
    a, b = N[:, structure.members[:, 0]], N[:, structure.members[:, 1]]
    along = a[:, :, None] + (b - a)[:, :, None] * t
    return np.hstack([along.reshape(N.shape[0], -1), *framed])


def _display(ax: Any, P: np.ndarray) -> np.ndarray:
    """Points (d, m) in display coordinates, (m, 2)."""
    if P.shape[0] == 3:
        from mpl_toolkits.mplot3d import proj3d

        ax.apply_aspect()
        x, y, _ = proj3d.proj_transform(*P, ax.get_proj())
        return np.asarray(ax.transData.transform(np.column_stack([x, y])))
    ax.apply_aspect()
    return np.asarray(ax.transData.transform(P.T))


def _axis_texts(ax: Any, renderer: Any) -> list[Any]:
    """Window extents of the tick labels and axis labels of a 3-D axes (inside its box)."""
    out = []
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.get_tightbbox(renderer)  # places them
        texts = [t.label1 for t in axis.get_major_ticks()] + [axis.label]
        out += [x.get_window_extent(renderer) for x in texts
                if x.get_visible() and x.get_text()]
    return out


def _emptiest_corner(ax: Any, leg: Any, renderer: Any, points: np.ndarray) -> None:
    """Put the legend in the corner of the axes over the fewest of ``points``.

    matplotlib's ``loc="best"`` sees the nodes but not the lines between them.
    In 3-D the axes' tick labels lie inside the axes too, and the legend keeps
    off them; there the top left corner (usually an empty pane) is tried first.
    """
    xy = _display(ax, points)
    obstacles = _axis_texts(ax, renderer) if points.shape[0] == 3 else []
    corners = ["upper right", "upper left", "lower left", "lower right"]
    if points.shape[0] == 3:
        corners[:2] = corners[1::-1]
    best, fewest = corners[0], None
    for loc in corners:
        leg.set_loc(loc)
        bb = leg.get_window_extent(renderer)
        inside = int(np.count_nonzero((xy[:, 0] >= bb.x0) & (xy[:, 0] <= bb.x1)
                                      & (xy[:, 1] >= bb.y0) & (xy[:, 1] <= bb.y1)))
        # a label under the legend is worse than a few members
        inside += 100 * sum(bool(o.overlaps(bb)) for o in obstacles)
        if fewest is None or inside < fewest:
            best, fewest = loc, inside
        if inside == 0:
            break
    leg.set_loc(best)


def _legend_handles(*, bars: bool, strings: int, slack: int, coloured: bool, bar_width: float,
                    string_width: float, held: tuple[bool, bool] | None, loads: bool,
                    alpha: float) -> list[Any]:
    """Legend entries for what :func:`draw` drew.

    Coloured by value, bars and strings are told apart by their widths (grey
    entries); by kind, by their colours too.
    """
    from matplotlib.lines import Line2D

    grey = "0.3"
    out = []
    if bars:
        out.append(Line2D([], [], color=grey if coloured else BAR_COLOR, lw=bar_width,
                          solid_capstyle="round", alpha=alpha, label="bars"))
    if strings:
        out.append(Line2D([], [], color=grey if coloured else STRING_COLOR, lw=string_width,
                          alpha=alpha, label="strings"))
    if slack:
        out.append(Line2D([], [], color=SLACK_COLOR, lw=string_width, alpha=alpha,
                          label="slack strings"))
    if held is not None:
        full, partial = held
        if full:
            out.append(Line2D([], [], ls="none", marker="^", ms=7, color=SUPPORT_COLOR,
                              label="supports"))
        if partial:
            out.append(Line2D([], [], ls="none", marker="^", ms=7, mfc="none",
                              color=SUPPORT_COLOR, mew=1.5, label="sliding supports"))
    if loads:
        out.append(Line2D([], [], color=LOAD_COLOR, lw=1.5, marker=">", ms=5, markevery=[-1],
                          label="loads"))
    return out


def figure_size(structure: Structure, *, base: float = 6.0, panels: int = 1,
                view: tuple[float, float] | None = None) -> tuple[float, float]:
    """A figure size (inches) shaped like the structure: tall for a tower, wide for a plate.

    ``view`` is the 3-D ``(elev, azim)`` the figure will use (default
    matplotlib's 30, -60); a top view (elev 90) of a plate is square-ish.
    ``panels`` figures of that shape are put side by side.  The aspect is
    kept between 0.55 (0.85 in 3-D) and 1.8 so that labels and titles still fit.
    """
    N = structure.nodes
    r = np.ptp(N, axis=1)
    if N.shape[0] == 3:
        elev = np.radians(30.0 if view is None else view[0])
        horizontal = float(np.hypot(r[0], r[1]))
        wide = horizontal
        tall = float(r[2] * np.cos(elev) + horizontal * np.sin(elev) * 0.5)
    else:
        wide, tall = float(r[0]), float(r[1])
    # matplotlib fits a 3-D box into a square viewport: a wide 3-D panel is empty at the sides
    low = 0.85 if N.shape[0] == 3 else 0.55
    ratio = float(np.clip((tall + 1e-12) / (wide + 1e-12), low, 1.8))
    w, h = (base / ratio ** 0.5, base * ratio ** 0.5)
    return (round(w * panels, 2), round(h, 2))


def _new_axes(structure: Structure) -> Any:
    """A figure whose shape follows the structure's (a tall one for a tower)."""
    fig = _pyplot().figure(figsize=figure_size(structure))
    return fig.add_subplot(111, projection="3d" if structure.dim == 3 else None)


def default_scale(structure: Structure, H: np.ndarray) -> float:
    """Scale making the largest nodal displacement entry 15 % of the structure's size."""
    span = _span(structure.nodes) or 1.0
    peak = float(np.abs(H).max(initial=0.0))
    return 0.15 * span / peak if peak > 0 else 1.0


def scale_text(scale: float) -> str:
    """How a drawn displacement states its magnification: ``"displacement x 25.3"``."""
    return f"displacement x {scale:.3g}"


def draw_displacement(structure: Structure, displacement: np.ndarray, ax: Any = None, *,
                      scale: float | None = None, title: str | None = None,
                      label: str | None = None) -> Any:
    """Draw the structure faintly and its displaced shape ``N + scale * H`` on top.

    ``displacement`` has shape (d, n).  The default scale makes the largest
    nodal displacement 15 % of the structure's size.  The legend states the
    scale (``"displacement x 25.3"``, or ``label`` followed by it).
    """
    H = np.asarray(displacement, dtype=float)
    if H.shape != structure.nodes.shape:
        raise StructureError(
            f"displacement has shape {H.shape}; expected {structure.nodes.shape}"
        )
    if not np.all(np.isfinite(H)):
        raise StructureError("displacement has entries that are not finite (nan or inf)")
    if scale is None:
        scale = default_scale(structure, H)
    elif not np.isfinite(scale):
        raise StructureError(f"scale={scale!r} must be a finite number")
    moved = structure.nodes + scale * H
    ax = draw(structure, ax, alpha=0.25, show_loads=False, legend=False)
    draw(structure, ax, nodes=moved, title=title, show_loads=False, legend=False)
    frame(ax, np.hstack([structure.nodes, moved]))
    _scale_legend(ax, scale_text(scale) if label is None else f"{label}, {scale_text(scale)}")
    return ax


def _scale_legend(ax: Any, text: str) -> None:
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=BAR_COLOR, lw=2.5, alpha=0.25, label="undeformed"),
               Line2D([], [], color=BAR_COLOR, lw=2.5, label=text)]
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.8)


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
