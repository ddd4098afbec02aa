r"""The interactive 3-D view: one self-contained HTML file made with plotly.

:func:`structure_figure` builds a plotly figure of a structure: bars as thick
lines, strings as thin ones, both coloured by the member force
:math:`f_k = \sigma_k\|\mathbf m_k\|` (tension positive, so compression is red
and tension blue) with a colour bar, nodes and supports as markers.  Hovering
a member shows its label, end nodes, force, force density, length, rest
length and stiffness; hovering a node shows its index, name, position and
supports.  Axes have one scale (a prism looks like a prism); a planar
structure is drawn in the plane z = 0, seen from above.

Animations are plotly frames:

- *modes*: :math:`\mathbf N + a\sin(\omega t)\,\mathbf H_i` for the lowest
  elastic modes :math:`\mathbf H_i` of :math:`\mathbf K_E` (Sec. 2.5.2,
  :func:`tenseg.stability`), or of a given :class:`~tenseg.statics.modal.ModesResult`,
  with the amplitude :math:`a` chosen so that the largest nodal displacement is
  15 % of the structure's size; a menu picks the mode and plays it;
- *simulations*: the node histories :math:`\mathbf N(t)` (5.17) of a
  :class:`~tenseg.dynamics.SimulationResult`, subsampled to at most
  :data:`MAX_FRAMES` frames, with the strings coloured by their tension
  (5.18) at each time and a time slider.

:func:`view_html` returns the page as text, with plotly.js embedded so that
it opens without a network; :func:`write_view` writes it atomically.  plotly
is imported only here (the ``view`` extra, ``pip install tenseg[view]``).
"""

from __future__ import annotations

import html
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._colors import BAR_COLOR, STRING_COLOR, SUPPORT_COLOR
from ..errors import StructureError
from ..results import format_number
from ..structure import Structure
from ..validation import check_member_values, check_real

__all__ = ["COLOR_BY", "MAX_FRAMES", "MAX_MODE_FRAMES", "figure_html", "frame_points",
           "modal_inputs", "mode_frame_count",
           "structure_figure", "view_html", "write_view"]

#: Accepted values of ``color_by``.
COLOR_BY = ("force", "force_density", None)

#: Most frames of an animated simulation (the history is subsampled evenly).
MAX_FRAMES = 200

#: Most member-and-node points over all frames; larger structures get fewer frames so
#: that the page stays a few megabytes.
MAX_FRAME_POINTS = 600_000

#: Frames per period of an animated mode (a multiple of 4: the extremes are frames), and the
#: periods one click plays.
MODE_FRAMES = 32
MODE_PERIODS = 3

#: Most frames over all animated modes: many modes get fewer frames each (at least 8), so
#: that 50 modes build in seconds (plotly validates every frame's traces) and the page
#: stays small.
MAX_MODE_FRAMES = 480

#: Largest nodal displacement of an animated mode, as a fraction of the structure's size
#: (the same as :func:`tenseg.plot.draw_displacement`).
MODE_AMPLITUDE = 0.15

BAR_WIDTH = 10
STRING_WIDTH = 3
# Compression (negative) red, tension (positive) blue: the colours of bars and strings
# in the matplotlib drawings.
FORCE_SCALE = "RdBu"
TENSION_SCALE = [[0.0, "#b8c9e6"], [1.0, "#08306b"]]


def _plotly() -> Any:
    from .._optional import require

    return require("plotly.graph_objects", "view", "the interactive view")


# --------------------------------------------------------------------------- data
@dataclass(frozen=True)
class _Members:
    """Per-member numbers shown by the view (nan where unknown)."""

    sigma: np.ndarray
    force: np.ndarray
    stiffness: np.ndarray
    rest_length: np.ndarray
    source: str


def _members(structure: Structure, force_density: Any) -> _Members:
    props = structure.member_properties
    m = structure.n_members
    if force_density is not None:
        sigma = check_member_values(force_density, m, "force_density", structure.member_label)
        source = "as given to the view"
    else:
        sigma = np.array(props.force_density, dtype=float)
        source = "" if np.isnan(sigma).all() else "of the structure"
    lengths = structure.lengths
    return _Members(sigma=sigma, force=sigma * lengths, stiffness=np.asarray(props.stiffness),
                    rest_length=np.asarray(props.rest_length), source=source)


def _node_names(structure: Structure) -> list[str]:
    names = structure.node_names
    if names is not None:
        # plotly reads hover and title text as (a subset of) HTML: names are shown as typed
        return [html.escape(str(v), quote=False) for v in names]
    return [f"n{i}" for i in range(structure.n_nodes)]


def _fmt(value: float, unit: str) -> str:
    if not math.isfinite(value):
        return "not known"
    return f"{format_number(value)} {unit}"


def _member_texts(structure: Structure, data: _Members) -> list[str]:
    """Hover text of every member: label, nodes, force, sigma, length, rest length, kappa."""
    names = _node_names(structure)
    pairs = structure.members
    lengths = structure.lengths
    texts = []
    for k in range(structure.n_members):  # text formatting, not arithmetic
        f = float(data.force[k])
        kind = "" if not math.isfinite(f) or f == 0 else (" tension" if f > 0 else " compression")
        texts.append(
            f"<b>{html.escape(structure.member_label(k), quote=False)}</b> "
            f"({names[pairs[k, 0]]}–{names[pairs[k, 1]]}): "
            f"force {_fmt(f, 'N')}{kind}<br>"
            f"force density σ {_fmt(float(data.sigma[k]), 'N/m')}<br>"
            f"length {lengths[k]:.4g} m, rest length {_fmt(float(data.rest_length[k]), 'm')}<br>"
            f"stiffness κ {_fmt(float(data.stiffness[k]), 'N/m')}")
    return texts


def _support_texts(structure: Structure) -> list[str]:
    axes = "xyz"
    out = ["free"] * structure.n_nodes
    sup = structure.topology.supports
    for i in np.flatnonzero(sup.any(axis=0)):
        fixed = ", ".join(axes[c] for c in np.flatnonzero(sup[:, i]))
        out[int(i)] = f"fixed in {fixed}"
    for r in structure.rollers:
        k = r.fixed.shape[0]
        what = "slides on a plane" if k == structure.dim - 1 else "slides along a line" \
            if k == 1 else f"held along {k} directions"
        out[r.node] = f"roller: {what}"
    return out


def _node_texts(structure: Structure, N: np.ndarray) -> list[str]:
    names = _node_names(structure)
    support = _support_texts(structure)
    return [f"<b>node {i}</b> '{names[i]}'<br>"
            f"({', '.join(f'{v:.4g}' for v in N[:, i])}) m<br>supports: {support[i]}"
            for i in range(structure.n_nodes)]


def modal_inputs(structure: Structure) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """Force densities, stiffnesses and loads for the modes of a structure, and their source.

    The numbers :func:`tenseg.report.analyze` (``tenseg analyze``) uses: the
    structure's own force densities (given, or by the elastic law (2.6) from
    its rest lengths), else those of the prestress LP (Sec. 2.6); its
    stiffnesses (given, or E A / l0), else a default well above the
    prestress so that every rest length stays positive (2.7).  The loads are
    those the force densities balance (zero for a self-stress).

    Returns
    -------
    sigma, kappa : numpy.ndarray, shape (m,)
    loads : numpy.ndarray, shape (d, n)
    description : str
    """
    from ..report import analyze

    report = analyze(structure, n_modes=1)
    m = structure.n_members
    sigma = np.zeros(m) if report.force_density is None else \
        np.asarray(report.force_density, dtype=float)
    kappa = np.asarray(report.stiffness, dtype=float)
    carried = report.load_case == "carried" and structure.loads is not None
    loads = np.array(structure.loads) if carried else np.zeros_like(structure.nodes)
    what = (f"force densities: {report.prestress_used}, stiffness: {report.stiffness_used}, "
            "as tenseg analyze")
    return sigma, kappa, loads, what


@dataclass(frozen=True)
class _Mode:
    label: str
    shape: np.ndarray  # (d, n), scaled to its displayed amplitude


def _modes(structure: Structure, modes: Any) -> tuple[list[_Mode], str]:
    """The modes to animate: (label, scaled displacement) and a line saying where they came from."""
    from ..statics.modal import ModesResult
    from ..statics.stability_check import StabilityResult, stability

    if isinstance(modes, bool) or not isinstance(modes, int | np.integer | ModesResult
                                                 | StabilityResult):
        raise StructureError(f"modes must be a number of modes, a ModesResult or a "
                             f"StabilityResult; got {type(modes).__name__}")
    if isinstance(modes, int | np.integer):
        if modes < 1:
            raise StructureError(f"modes = {modes} must be at least 1 (the number of lowest "
                                 "elastic modes to animate)")
        sigma, kappa, loads, what = modal_inputs(structure)
        modes = stability(structure, k=int(modes), force_density=sigma, stiffness=kappa,
                          loads=loads)
        where = f"lowest elastic modes of K_E ({what})"
    else:
        where = "given modes"
    if isinstance(modes, StabilityResult):
        values = np.asarray(modes.lowest_elastic_eigenvalues)
        shapes = [modes.mode_shape(i) for i in range(values.size)]
        labels = [f"mode {i + 1}: ξ = {v:.4g} N/m" for i, v in enumerate(values)]
    else:
        values = np.asarray(modes.eigenvalues)
        shapes = [modes.shape(i) for i in range(values.size)]
        if modes.frequencies is not None:
            labels = [f"mode {i + 1}: f = {v:.4g} Hz" for i, v in enumerate(modes.frequencies)]
        else:
            labels = [f"mode {i + 1}: ξ = {v:.4g} N/m" for i, v in enumerate(values)]
    span = _span(structure.nodes)
    out = []
    for label, H in zip(labels, shapes, strict=True):
        H = np.asarray(H, dtype=float)
        if H.shape != structure.nodes.shape:
            raise StructureError(f"the modes have node shape {H.shape}, the structure "
                                 f"{structure.nodes.shape}: give modes of this structure")
        peak = float(np.abs(H).max())
        out.append(_Mode(label, H * (MODE_AMPLITUDE * span / peak if peak > 0 else 0.0)))
    if not out:
        raise StructureError("there are no modes to animate")
    return out, where


def _span(N: np.ndarray) -> float:
    return float(np.ptp(N, axis=1).max()) or 1.0


def _xyz(N: np.ndarray) -> np.ndarray:
    """Nodes (d, n) as (3, n): planar structures lie in z = 0."""
    if N.shape[0] == 3:
        return N
    return np.vstack([N, np.zeros((1, N.shape[1]))])


def _segments(P: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """Line vertices (3, 3 k): start, end, gap (nan) for every pair."""
    k = pairs.shape[0]
    out = np.full((3, k, 3), np.nan)
    out[:, :, 0] = P[:, pairs[:, 0]]
    out[:, :, 1] = P[:, pairs[:, 1]]
    return out.reshape(3, 3 * k)


def _per_vertex(values: np.ndarray) -> np.ndarray:
    """A value per member repeated on its two vertices and its gap."""
    return np.repeat(values, 3)


def _geometry(structure: Structure, N: np.ndarray) -> dict[str, np.ndarray]:
    P = _xyz(N)
    return {"bars": _segments(P, structure.bars), "strings": _segments(P, structure.strings),
            "mid": 0.5 * (P[:, structure.members[:, 0]] + P[:, structure.members[:, 1]]),
            "nodes": P, "supports": P[:, structure.topology.supported_nodes]}


# --------------------------------------------------------------------------- figure
def _colouring(structure: Structure, data: _Members, color_by: str | None
               ) -> tuple[np.ndarray | None, str]:
    if color_by not in COLOR_BY:
        raise StructureError(f"color_by must be 'force', 'force_density' or None; got "
                             f"{color_by!r}")
    if color_by is None:
        return None, ""
    values = data.force if color_by == "force" else data.sigma
    if not np.isfinite(values).all():
        return None, "no force densities known: members coloured by kind"
    title = "force (N)" if color_by == "force" else "force density σ (N/m)"
    return values, title


def _traces(go: Any, structure: Structure, geo: dict[str, np.ndarray],
            values: np.ndarray | None, bar_values: np.ndarray | None,
            member_text: list[str], node_text: list[str], cbar_title: str,
            scale: Any, crange: tuple[float, float]) -> list[Any]:
    """The five traces, in a fixed order that the frames follow."""
    nb = structure.n_bars
    lo, hi = crange
    cmid = 0.0 if scale == FORCE_SCALE else None

    def line(name: str, pts: np.ndarray, v: np.ndarray | None, plain: str, width: int,
             texts: list[str]) -> Any:
        colour: Any = plain if v is None else _per_vertex(v)
        spec = {"color": colour, "width": width}
        if v is not None:
            spec |= {"colorscale": scale, "cmin": lo, "cmax": hi}
            if cmid is not None:
                spec["cmid"] = cmid
        return go.Scatter3d(x=pts[0], y=pts[1], z=pts[2], mode="lines", name=name, line=spec,
                            hovertext=[t for t in texts for _ in range(3)], hoverinfo="text")

    bar_v = bar_values if bar_values is not None else (None if values is None else values[:nb])
    string_v = None if values is None else values[nb:]
    marker: dict[str, Any] = {"size": 4, "symbol": "diamond", "opacity": 0.9}
    mid_values = None
    if values is not None:
        mid_values = values if bar_values is None else np.concatenate([bar_values, values[nb:]])
    if mid_values is not None:
        marker |= {"color": mid_values, "colorscale": scale, "cmin": lo, "cmax": hi,
                   "showscale": True,
                   "colorbar": {"title": {"text": cbar_title, "side": "right"}, "len": 0.6,
                                "thickness": 16}}
        if cmid is not None:
            marker["cmid"] = cmid
    else:
        marker["color"] = np.where(structure.is_bar, BAR_COLOR, STRING_COLOR)
    mid = geo["mid"]
    nodes, sup = geo["nodes"], geo["supports"]
    sup_text = [node_text[i] for i in np.flatnonzero(structure.topology.supported_nodes)]
    return [
        line("bars", geo["bars"], bar_v, BAR_COLOR, BAR_WIDTH, member_text[:nb]),
        line("strings", geo["strings"], string_v, STRING_COLOR, STRING_WIDTH, member_text[nb:]),
        go.Scatter3d(x=mid[0], y=mid[1], z=mid[2], mode="markers", name="member midpoints",
                     marker=marker, hovertext=member_text, hoverinfo="text", showlegend=False),
        go.Scatter3d(x=nodes[0], y=nodes[1], z=nodes[2], mode="markers", name="nodes",
                     marker={"size": 4, "color": "black"}, hovertext=node_text,
                     hoverinfo="text"),
        go.Scatter3d(x=sup[0], y=sup[1], z=sup[2], mode="markers", name="supports",
                     marker={"size": 9, "color": SUPPORT_COLOR, "symbol": "diamond-open"},
                     hovertext=sup_text, hoverinfo="text", showlegend=bool(sup.shape[1])),
    ]


def _legend(go: Any, traces: list[Any]) -> list[Any]:
    """Legend entries in plain colours for lines coloured by value (whose own entry is black).

    Each entry shares a legend group with its line, so clicking it still hides the line.
    """
    out = []
    for trace, colour in zip(traces[:2], (BAR_COLOR, STRING_COLOR), strict=True):
        if isinstance(trace.line.color, str):
            continue
        trace.legendgroup, trace.showlegend = trace.name, False
        out.append(go.Scatter3d(x=[None], y=[None], z=[None], mode="lines", name=trace.name,
                                legendgroup=trace.name, hoverinfo="skip",
                                line={"color": colour, "width": trace.line.width}))
    return out


def _scene(structure: Structure, clouds: list[np.ndarray]) -> dict[str, Any]:
    """Fixed axis ranges over every frame, one scale on all axes."""
    P = np.hstack([_xyz(c) for c in clouds])
    lo, hi = P.min(axis=1), P.max(axis=1)
    span = _span(P)
    pad = 0.06 * span
    lo, hi = lo - pad, hi + pad
    ext = hi - lo
    ratio = ext / ext.max()
    axis = {"showbackground": True, "backgroundcolor": "#f4f6fa", "gridcolor": "#d5dae3"}
    scene: dict[str, Any] = {
        "xaxis": axis | {"range": [lo[0], hi[0]], "title": {"text": "x (m)"}},
        "yaxis": axis | {"range": [lo[1], hi[1]], "title": {"text": "y (m)"}},
        "zaxis": axis | {"range": [lo[2], hi[2]], "title": {"text": "z (m)"}},
        # equal scale: the aspect of the (fixed) ranges, as aspectmode="data" would give
        "aspectmode": "manual",
        "aspectratio": {"x": ratio[0], "y": ratio[1], "z": ratio[2]},
    }
    if structure.dim == 2:
        scene["zaxis"] |= {"visible": False}
        scene["camera"] = {"eye": {"x": 0, "y": 0, "z": 1.0}, "up": {"x": 0, "y": 1, "z": 0},
                           "projection": {"type": "orthographic"}}
    return scene


def structure_figure(structure: Structure, *, color_by: str | None = "force",
                     force_density: Any = None, modes: Any = None, simulation: Any = None,
                     title: str | None = None, max_frames: int = MAX_FRAMES,
                     magnify: float | None = None) -> Any:
    r"""A plotly figure of a structure, optionally with animated modes and a simulation.

    Parameters
    ----------
    structure : Structure
    color_by : {"force", "force_density", None}
        Colour members by their force :math:`\sigma_k\|\mathbf m_k\|` (N), their
        force density :math:`\sigma_k` (N/m) (both tension positive: blue,
        compression red, with a colour bar), or by kind (bars dark red,
        strings blue).  Members are coloured by kind when no force densities
        are known (given, or from the rest lengths by (2.6)).
    force_density : array_like (m,), optional
        Force densities to show instead of the structure's (bars first).
    modes : int, ModesResult or StabilityResult, optional
        Animate modes: a count animates the lowest elastic modes of
        :math:`\mathbf K_E` (:func:`tenseg.stability`, with the force densities and
        stiffnesses of :func:`modal_inputs`); a result animates its modes.
    simulation : SimulationResult, optional
        Animate a run of :func:`tenseg.dynamics.simulate` of this structure
        (at most ``max_frames`` frames; strings coloured by their tension).
    title : str, optional
    max_frames : int
        Most frames of the simulation.
    magnify : float, optional
        The simulation's motion is drawn this many times larger, about its
        first frame (hover texts give the true lengths).  Default: as
        ``SimulationResult.plot(kind="nodes")`` draws it
        (:func:`tenseg.dynamics.result.motion_magnification`: the largest
        motion shows as a tenth of the structure's size, never smaller than it
        is); the title says the factor.

    Returns
    -------
    plotly.graph_objects.Figure

    Raises
    ------
    StructureError
        A bad option, or modes or a simulation of another structure.
    MissingDependencyError
        plotly is not installed (a :class:`~tenseg.errors.TensegError`).
    """
    go = _plotly()
    if not isinstance(structure, Structure):
        raise StructureError(f"structure_figure needs a Structure; got {type(structure).__name__}")
    if isinstance(max_frames, bool) or not isinstance(max_frames, int | np.integer) \
            or max_frames < 2:
        raise StructureError(f"max_frames = {max_frames!r} must be an integer >= 2")
    data = _members(structure, force_density)
    values, cbar_title = _colouring(structure, data, color_by)
    member_text = _member_texts(structure, data)
    node_text = _node_texts(structure, structure.nodes)
    notes = [] if not cbar_title or values is not None else [cbar_title]
    clouds = [structure.nodes]
    scale: Any = FORCE_SCALE
    bar_values = None
    crange = (0.0, 1.0)
    sim_frames: list[tuple[str, float, np.ndarray, np.ndarray]] = []
    if simulation is not None:
        sim_frames, tension_peak, mag = _simulation_frames(structure, simulation, max_frames,
                                                           magnify)
        clouds.append(np.hstack([f[2] for f in sim_frames]))
        # the dynamics records string tensions only; the rods keep the bar colour
        scale, cbar_title = TENSION_SCALE, "string tension (N)"
        values = np.concatenate([np.zeros(structure.n_bars), sim_frames[0][3]])
        bar_values = None
        crange = (0.0, tension_peak)
        notes.append(f"simulation: {simulation.integrator}, {simulation.n_saved} saved states, "
                     f"{len(sim_frames)} frames"
                     + ("" if mag == 1.0 else f"; motion drawn {mag:.3g} times larger"))
    elif values is not None:
        peak = float(np.abs(values).max()) or 1.0
        crange = (-peak, peak)
    mode_list: list[_Mode] = []
    if modes is not None:
        mode_list, where = _modes(structure, modes)
        clouds += [structure.nodes + s * m.shape for m in mode_list for s in (-1.0, 1.0)]
        notes.append(f"{len(mode_list)} {where}; amplitude {MODE_AMPLITUDE:.0%} of the size")
    first = sim_frames[0][2] if sim_frames else structure.nodes
    geo = _geometry(structure, first)
    if simulation is not None:
        traces = _traces(go, structure, geo, values, None,
                         _sim_texts(structure, sim_frames[0], sim_frames[0][2], mag),
                         node_text, cbar_title, scale, crange)
        traces[0].line = {"color": BAR_COLOR, "width": BAR_WIDTH}
        # the time-varying hover texts ride on the midpoints only: a third of the page size
        for line in traces[:2]:
            line.hoverinfo, line.hovertext = "skip", None
    else:
        traces = _traces(go, structure, geo, values, bar_values, member_text, node_text,
                         cbar_title, scale, crange)
    fig = go.Figure(data=traces + _legend(go, traces))
    head = html.escape(title, quote=False) if title else "tenseg structure"
    counts = (f"{structure.n_nodes} nodes, {structure.n_bars} bars, {structure.n_strings} "
              f"strings; hover a member or node for its numbers")
    sub = "<br>".join([counts, *notes])
    fig.update_layout(
        title={"text": head, "subtitle": {"text": sub}, "x": 0.01, "xanchor": "left"},
        scene=_scene(structure, clouds), margin={"l": 0, "r": 0, "t": 90, "b": 0},
        legend={"x": 0.01, "y": 0.86, "bgcolor": "rgba(255,255,255,0.7)"},
        paper_bgcolor="white", hoverlabel={"align": "left"}, uirevision="keep")
    frames: list[Any] = []
    menus: list[dict[str, Any]] = []
    sliders: list[dict[str, Any]] = []
    if mode_list:
        f, menu = _mode_animation(go, structure, mode_list, head)
        frames += f
        menus += menu
    if sim_frames:
        f, menu, slider = _simulation_animation(go, structure, sim_frames, mag, head,
                                                float(simulation.times[-1]
                                                      - simulation.times[0]))
        frames += f
        menus += menu
        sliders.append(slider)
    if frames:
        fig.frames = frames
        # the controls sit below the scene, not over it
        fig.update_layout(updatemenus=menus, sliders=sliders, scene_domain={"y": [0.1, 1.0]})
    return fig


# --------------------------------------------------------------------------- animations
_TRACES = [0, 1, 2, 3, 4]


def _frame_data(go: Any, structure: Structure, N: np.ndarray,
                string_values: np.ndarray | None = None,
                texts: list[str] | None = None) -> list[Any]:
    # single precision (7 digits) is plenty on screen and halves the size of every frame
    geo = {k: v.astype(np.float32) for k, v in _geometry(structure, N).items()}
    strings: dict[str, Any] = {"x": geo["strings"][0], "y": geo["strings"][1],
                               "z": geo["strings"][2]}
    mid: dict[str, Any] = {"x": geo["mid"][0], "y": geo["mid"][1], "z": geo["mid"][2]}
    if string_values is not None:
        strings["line"] = {"color": _per_vertex(string_values)}
        mid["marker"] = {"color": np.concatenate([np.zeros(structure.n_bars), string_values])}
        mid["hovertext"] = texts
    pts = [geo["bars"], None, None, geo["nodes"], geo["supports"]]
    out = []
    for i, p in enumerate(pts):
        if i == 1:
            out.append(go.Scatter3d(**strings))
        elif i == 2:
            out.append(go.Scatter3d(**mid))
        else:
            assert p is not None
            out.append(go.Scatter3d(x=p[0], y=p[1], z=p[2]))
    return out


def _play(names: list[str], duration: float) -> dict[str, Any]:
    return {"frame": {"duration": duration, "redraw": True}, "mode": "immediate",
            "transition": {"duration": 0}, "fromcurrent": False}


def frame_points(structure: Structure) -> int:
    """The points one animation frame draws: three per member (two ends and a gap), two
    per node (the markers and their hover points)."""
    return 3 * structure.n_members + 2 * structure.n_nodes


def mode_frame_count(structure: Structure, modes: int) -> int:
    """Frames per period of each of ``modes`` animated modes (a multiple of 4, 8 to 32).

    Large structures and many modes get fewer: at most :data:`MAX_FRAME_POINTS`
    points and :data:`MAX_MODE_FRAMES` frames over all modes, but never fewer
    than 8 frames a period (so a page of many modes of a large structure can be
    large: the view command estimates its memory from this count first).
    """
    budget = min(MAX_FRAME_POINTS // max(frame_points(structure) * modes, 1),
                 MAX_MODE_FRAMES // max(modes, 1))
    return int(max(8, min(MODE_FRAMES, 4 * (budget // 4))))


def _mode_animation(go: Any, structure: Structure, mode_list: list[_Mode], head: str
                    ) -> tuple[list[Any], list[dict[str, Any]]]:
    """Frames N + sin(phase) H for each mode; a menu that plays one mode, play-all and stop."""
    # large structures and many modes get fewer frames per period (a multiple of 4, at
    # least 8), so that the page stays a few megabytes and builds in seconds; each frame
    # then shows for longer, the period is kept
    count = mode_frame_count(structure, len(mode_list))
    ms = 40.0 * MODE_FRAMES / count
    phases = np.sin(2 * np.pi * np.arange(count) / count)
    frames, buttons, every = [], [], []
    for i, mode in enumerate(mode_list):
        names = [f"mode{i + 1}-{j:02d}" for j in range(count)]
        for name, a in zip(names, phases, strict=True):
            moved = structure.nodes + a * mode.shape
            frames.append(go.Frame(name=name, traces=_TRACES,
                                   data=_frame_data(go, structure, moved),
                                   layout={"title": {"text": f"{head} — {mode.label}"}}))
        every += names
        buttons.append({"label": mode.label, "method": "animate",
                        "args": [names * MODE_PERIODS, _play(names, ms)]})
    menus = [
        {"type": "dropdown", "buttons": buttons, "x": 0.01, "y": 0.06, "xanchor": "left",
         "yanchor": "bottom", "showactive": True, "active": 0, "direction": "up",
         "pad": {"r": 4, "t": 4}, "bgcolor": "#eef1f7"},
        {"type": "buttons", "direction": "left", "x": 0.01, "y": 0.0, "xanchor": "left",
         "yanchor": "bottom", "pad": {"r": 4, "t": 4}, "showactive": False,
         "buttons": [
             {"label": "▶ play all modes", "method": "animate",
              "args": [every, _play(every, ms)]},
             {"label": "■ stop", "method": "animate",
              "args": [[None], {"frame": {"duration": 0, "redraw": False},
                                "mode": "immediate"}]},
             {"label": "rest shape", "method": "animate",
              "args": [[every[0]], _play(every[:1], 0)]},
         ]},
    ]
    return frames, menus


def _simulation_frames(structure: Structure, simulation: Any, max_frames: int,
                       magnify: float | None = None
                       ) -> tuple[list[tuple[str, float, np.ndarray, np.ndarray]], float, float]:
    """(name, t, nodes as drawn (d, n), string tensions) at evenly spaced saved states, the
    peak tension and the magnification of the motion (see :func:`structure_figure`)."""
    from ..dynamics.result import SimulationResult, motion_magnification

    if not isinstance(simulation, SimulationResult):
        raise StructureError(f"simulation must be a SimulationResult (tenseg.dynamics.simulate); "
                             f"got {type(simulation).__name__}")
    nodes = np.asarray(simulation.nodes)
    if nodes.shape[1:] != structure.nodes.shape:
        raise StructureError(f"the simulation moves nodes of shape {nodes.shape[1:]}, the "
                             f"structure has {structure.nodes.shape}: simulate this structure")
    tensions = np.asarray(simulation.tensions)
    if tensions.shape[1] != structure.n_strings:
        raise StructureError(f"the simulation has {tensions.shape[1]} strings, the structure "
                             f"{structure.n_strings}: simulate this structure")
    T = nodes.shape[0]
    points = frame_points(structure)
    count = int(min(max_frames, T, max(2, MAX_FRAME_POINTS // max(points, 1))))
    picks = np.unique(np.linspace(0, T - 1, count).round().astype(int))
    if not (np.isfinite(nodes[picks]).all() and np.isfinite(tensions[picks]).all()):
        raise StructureError("the simulation holds non-finite nodes or tensions; it cannot "
                             "be drawn")
    peak = float(tensions[picks].max(initial=0.0)) or 1.0
    times = np.asarray(simulation.times)
    base = nodes[picks[0]]
    if magnify is None:
        # the factor of SimulationResult.plot(kind="nodes"): the same picture of the motion
        mag = motion_magnification(nodes[picks])
    else:
        mag = check_real("magnify", magnify, low=0.0, low_open=True,
                         hint="factor of the drawn motion")
    return [(f"t{j:03d}", float(times[i]), base + mag * (nodes[i] - base), tensions[i])
            for j, i in enumerate(picks)], peak, mag


def _sim_texts(structure: Structure, frame: tuple[str, float, np.ndarray, np.ndarray],
               base: np.ndarray, magnify: float) -> list[str]:
    _, t, shown, tension = frame
    N = base + (shown - base) / magnify  # the true nodes: lengths as simulated
    names = _node_names(structure)
    pairs = structure.members
    lengths = np.linalg.norm(N[:, pairs[:, 1]] - N[:, pairs[:, 0]], axis=0)
    nb = structure.n_bars
    texts = []
    for k in range(structure.n_members):
        head = (f"<b>{html.escape(structure.member_label(k), quote=False)}</b> "
                f"({names[pairs[k, 0]]}–{names[pairs[k, 1]]})"
                f" at t = {t:.4g} s<br>length {lengths[k]:.4g} m")
        if k >= nb:
            v = float(tension[k - nb])
            head += f"<br>tension {v:.4g} N" + (" (slack)" if v == 0 else "")
        else:
            head += "<br>rigid rod"
        texts.append(head)
    return texts


def _simulation_animation(go: Any, structure: Structure,
                          sim: list[tuple[str, float, np.ndarray, np.ndarray]], magnify: float,
                          head: str,
                          duration_s: float) -> tuple[list[Any], list[dict[str, Any]],
                                                      dict[str, Any]]:
    frames = [go.Frame(name=name, traces=_TRACES,
                       data=_frame_data(go, structure, N, tension,
                                        _sim_texts(structure, (name, t, N, tension),
                                                   sim[0][2], magnify)),
                       layout={"title": {"text": f"{head} — t = {t:.4g} s"
                                         + ("" if magnify == 1.0 else
                                            f" (motion × {magnify:.3g})")}})
              for name, t, N, tension in sim]
    names = [f[0] for f in sim]
    # about real time, within what a browser redraws smoothly
    ms = float(np.clip(1000.0 * duration_s / max(len(names) - 1, 1), 30.0, 250.0))
    menu = {"type": "buttons", "direction": "left", "x": 0.99, "y": 0.0, "xanchor": "right",
            "yanchor": "bottom", "pad": {"r": 4, "t": 4}, "showactive": False,
            "buttons": [
                {"label": "▶ play simulation", "method": "animate",
                 "args": [names, _play(names, ms)]},
                {"label": "■ pause", "method": "animate",
                 "args": [[None], {"frame": {"duration": 0, "redraw": False},
                                   "mode": "immediate"}]}]}
    # one tick per frame: the tick labels would overlap, so only the current time is written
    slider = {"active": 0, "x": 0.15, "len": 0.55, "y": 0.0, "yanchor": "bottom",
              "pad": {"t": 10, "b": 4}, "font": {"color": "rgba(0,0,0,0)"},
              "currentvalue": {"prefix": "t = ", "suffix": " s", "visible": True,
                               "font": {"color": "#2a3f5f", "size": 13}},
              "steps": [{"label": f"{t:.3g}", "method": "animate",
                         "args": [[name], _play([name], 0)]} for name, t, _, _ in sim]}
    return frames, [menu], slider


# --------------------------------------------------------------------------- output
def view_html(structure: Structure, *, modes: Any = None, simulation: Any = None,
              title: str | None = None, color_by: str | None = "force",
              force_density: Any = None, max_frames: int = MAX_FRAMES,
              magnify: float | None = None) -> str:
    """The view as one self-contained HTML page (plotly.js embedded; no network needed).

    Parameters as for :func:`structure_figure`.
    """
    fig = structure_figure(structure, color_by=color_by, force_density=force_density,
                           modes=modes, simulation=simulation, title=title,
                           max_frames=max_frames, magnify=magnify)
    return figure_html(fig)


#: A script for pages with animations.  ``Plotly.animate`` rejects the promise of an
#: animation that a click interrupts (pause, another mode, the slider) with no reason, and
#: plotly's buttons and slider leave it unhandled: Chromium would log "Uncaught (in promise)
#: undefined" as an error at each such click.  Rejections with a reason are left alone.
QUIET_INTERRUPTS = ("<script>window.addEventListener('unhandledrejection', function (e) "
                    "{ if (e.reason === undefined) { e.preventDefault(); } });</script>")


def figure_html(fig: Any) -> str:
    """A plotly figure as one self-contained page: plotly.js inside, filling the window.

    The animation waits for the page's controls (no auto-play); an interrupted
    animation logs no error (:data:`QUIET_INTERRUPTS`).
    """
    page: str = fig.to_html(full_html=True, include_plotlyjs=True, auto_play=False,
                            default_width="100%", default_height="100vh",
                            config={"responsive": True, "displaylogo": False})
    # no page margin, so that the figure fills the window without a scroll bar
    return page.replace("</head>", "<style>html, body {margin: 0; height: 100%; "
                        f"overflow: hidden}}</style>{QUIET_INTERRUPTS}</head>", 1)


def write_view(structure: Structure, path: str | os.PathLike[str], *, modes: Any = None,
               simulation: Any = None, title: str | None = None,
               color_by: str | None = "force", force_density: Any = None,
               max_frames: int = MAX_FRAMES, magnify: float | None = None) -> Path:
    """Write the interactive view to ``path`` (HTML) atomically and return the path.

    Parameters as for :func:`structure_figure`; ``modes`` is a count, a
    :class:`~tenseg.statics.modal.ModesResult` or a
    :class:`~tenseg.statics.stability_check.StabilityResult`, ``simulation`` a
    :class:`~tenseg.dynamics.SimulationResult`.

    Raises
    ------
    OutputError
        The file cannot be written (:func:`tenseg.io.atomic.atomic_write`).
    """
    from ..io.atomic import atomic_write

    html = view_html(structure, modes=modes, simulation=simulation, title=title,
                     color_by=color_by, force_density=force_density, max_frames=max_frames,
                     magnify=magnify)
    atomic_write(path, html.encode("utf-8"))
    return Path(path)
