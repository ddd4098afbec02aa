r"""The interactive 3-D view: one self-contained HTML file made with plotly.

:func:`structure_figure` builds a plotly figure of a structure: bars as thick
lines, strings as thin ones, both coloured by the member force
:math:`f_k = \sigma_k\|\mathbf m_k\|` (tension positive, so compression is red
and tension blue) with a colour bar, nodes and supports as markers.  Hovering
a member shows its label, end nodes, force, force density, length, rest
length and stiffness; hovering a node shows its index, name, position and
supports (the numbers and texts of :mod:`tenseg.view.hover`).  Axes have one
scale (a prism looks like a prism); a planar structure is drawn in the plane
z = 0, seen from above.

Animations are plotly frames:

- *modes*: :math:`\mathbf N + a\sin(\omega t)\,\mathbf H_i` for the lowest
  elastic modes :math:`\mathbf H_i` of :math:`\mathbf K_E` (Sec. 2.5.2: those of
  the stability test of an analysis report, :mod:`tenseg.view.modes`), or of a
  given :class:`~tenseg.statics.modal.ModesResult`, with the amplitude :math:`a`
  chosen so that the largest nodal displacement is 15 % of the structure's
  size; a menu picks the mode and plays it;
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
import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._colors import BAR_COLOR, STRING_COLOR, SUPPORT_COLOR
from ..errors import StructureError
from ..structure import Structure
from ..validation import check_real
from .hover import (
    MemberNumbers,
    member_numbers,
    member_texts,
    node_texts,
    simulation_texts,
)
from .modes import MODE_AMPLITUDE, AnimatedMode, animated_modes, extent

if TYPE_CHECKING:
    from ..report import AnalysisReport

__all__ = ["COLOR_BY", "MAX_FRAMES", "MAX_MODE_FRAMES", "figure_html", "frame_points",
           "mode_frame_count", "structure_figure", "view_html", "write_view"]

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

BAR_WIDTH = 10
STRING_WIDTH = 3
# Compression (negative) red, tension (positive) blue: the colours of bars and strings
# in the matplotlib drawings.
FORCE_SCALE = "RdBu"
TENSION_SCALE = [[0.0, "#b8c9e6"], [1.0, "#08306b"]]


def _plotly() -> Any:
    from .._optional import require

    return require("plotly.graph_objects", "view", "the interactive view")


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
def _colouring(data: MemberNumbers, color_by: str | None) -> tuple[np.ndarray | None, str]:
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


@dataclass(frozen=True)
class _Look:
    """How members are coloured: values (bars first; None: by kind), colour bar, notes."""

    values: np.ndarray | None
    title: str
    scale: Any = FORCE_SCALE
    crange: tuple[float, float] = (0.0, 1.0)
    notes: tuple[str, ...] = ()


def _static_look(data: MemberNumbers, color_by: str | None) -> _Look:
    """Members coloured by force or force density on a range symmetric about zero."""
    values, title = _colouring(data, color_by)
    if values is None:
        # the title then says why the members are coloured by kind (or is empty)
        return _Look(None, title, notes=(title,) if title else ())
    peak = float(np.abs(values).max()) or 1.0
    return _Look(values, title, crange=(-peak, peak))


def _traces(go: Any, structure: Structure, geo: dict[str, np.ndarray], look: _Look,
            member_text: list[str], node_text: list[str]) -> list[Any]:
    """The five traces, in a fixed order that the frames follow."""
    nb = structure.n_bars
    values, scale, (lo, hi) = look.values, look.scale, look.crange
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

    bar_v = None if values is None else values[:nb]
    string_v = None if values is None else values[nb:]
    marker: dict[str, Any] = {"size": 4, "symbol": "diamond", "opacity": 0.9}
    if values is not None:
        marker |= {"color": values, "colorscale": scale, "cmin": lo, "cmax": hi,
                   "showscale": True,
                   "colorbar": {"title": {"text": look.title, "side": "right"}, "len": 0.6,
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
    span = extent(P)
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
                     magnify: float | None = None, report: AnalysisReport | None = None) -> Any:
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
        :math:`\mathbf K_E` (those of the stability test of ``report``, with the
        force densities and stiffnesses of :func:`modal_inputs`); a result
        animates its modes.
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
    report : AnalysisReport, optional
        The analysis of this structure (:func:`tenseg.report.analyze`), whose
        stability test gives the modes of a count (it is tested again, with
        the report's numbers, only for more modes than it has).  Without it a
        count of modes analyses the structure once, for that many modes.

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
    _check_figure(structure, max_frames)
    data = member_numbers(structure, force_density)
    look = _static_look(data, color_by)
    member_text = member_texts(structure, data)
    node_text = node_texts(structure, structure.nodes)
    clouds = [structure.nodes]
    sim: _Simulation | None = None
    if simulation is not None:
        sim = _simulation(structure, simulation, max_frames, magnify)
        clouds.append(np.hstack([f[2] for f in sim.frames]))
        look = _Look(values=np.concatenate([np.zeros(structure.n_bars), sim.frames[0][3]]),
                     title="string tension (N)", scale=TENSION_SCALE, crange=(0.0, sim.peak),
                     notes=(*look.notes, sim.note))
    mode_list: list[AnimatedMode] = []
    if modes is not None:
        mode_list, where = animated_modes(structure, modes, report)
        clouds += [structure.nodes + s * m.shape for m in mode_list for s in (-1.0, 1.0)]
        look = replace(look, notes=(
            *look.notes, f"{len(mode_list)} {where}; amplitude {MODE_AMPLITUDE:.0%} of the size"))
    traces = _figure_traces(go, structure, look, sim, member_text, node_text)
    fig = go.Figure(data=traces + _legend(go, traces))
    head = html.escape(title, quote=False) if title else "tenseg structure"
    _lay_out(fig, structure, head, look.notes, clouds)
    _animate(go, fig, structure, head, mode_list, sim)
    return fig


def _check_figure(structure: Any, max_frames: Any) -> None:
    if not isinstance(structure, Structure):
        raise StructureError(f"structure_figure needs a Structure; got {type(structure).__name__}")
    if isinstance(max_frames, bool) or not isinstance(max_frames, int | np.integer) \
            or max_frames < 2:
        raise StructureError(f"max_frames = {max_frames!r} must be an integer >= 2")


def _figure_traces(go: Any, structure: Structure, look: _Look, sim: _Simulation | None,
                   member_text: list[str], node_text: list[str]) -> list[Any]:
    """The five traces at the first frame (the structure, or the simulation's start)."""
    if sim is None:
        return _traces(go, structure, _geometry(structure, structure.nodes), look, member_text,
                       node_text)
    start = sim.frames[0]
    traces = _traces(go, structure, _geometry(structure, start[2]), look,
                     simulation_texts(structure, start, start[2], sim.magnify), node_text)
    traces[0].line = {"color": BAR_COLOR, "width": BAR_WIDTH}
    # the time-varying hover texts ride on the midpoints only: a third of the page size
    for line in traces[:2]:
        line.hoverinfo, line.hovertext = "skip", None
    return traces


def _lay_out(fig: Any, structure: Structure, head: str, notes: tuple[str, ...],
             clouds: list[np.ndarray]) -> None:
    """Title with the counts and notes, the scene over every frame, the legend."""
    counts = (f"{structure.n_nodes} nodes, {structure.n_bars} bars, {structure.n_strings} "
              f"strings; hover a member or node for its numbers")
    sub = "<br>".join([counts, *notes])
    fig.update_layout(
        title={"text": head, "subtitle": {"text": sub}, "x": 0.01, "xanchor": "left"},
        scene=_scene(structure, clouds), margin={"l": 0, "r": 0, "t": 90, "b": 0},
        legend={"x": 0.01, "y": 0.86, "bgcolor": "rgba(255,255,255,0.7)"},
        paper_bgcolor="white", hoverlabel={"align": "left"}, uirevision="keep")


def _animate(go: Any, fig: Any, structure: Structure, head: str, mode_list: list[AnimatedMode],
             sim: _Simulation | None) -> None:
    """The frames of the modes and of the simulation, with their menus and slider."""
    frames: list[Any] = []
    menus: list[dict[str, Any]] = []
    sliders: list[dict[str, Any]] = []
    if mode_list:
        f, menu = _mode_animation(go, structure, mode_list, head)
        frames += f
        menus += menu
    if sim is not None:
        f, menu, slider = _simulation_animation(go, structure, sim.frames, sim.magnify, head,
                                                sim.duration)
        frames += f
        menus += menu
        sliders.append(slider)
    if frames:
        fig.frames = frames
        # the controls sit below the scene, not over it
        fig.update_layout(updatemenus=menus, sliders=sliders, scene_domain={"y": [0.1, 1.0]})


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


def _mode_animation(go: Any, structure: Structure, mode_list: list[AnimatedMode], head: str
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


@dataclass(frozen=True)
class _Simulation:
    """The frames of a simulation as drawn, their peak tension, magnification and note."""

    frames: list[tuple[str, float, np.ndarray, np.ndarray]]
    peak: float
    magnify: float
    duration: float
    note: str


def _simulation(structure: Structure, simulation: Any, max_frames: int,
                magnify: float | None) -> _Simulation:
    frames, peak, mag = _simulation_frames(structure, simulation, max_frames, magnify)
    note = (f"simulation: {simulation.integrator}, {simulation.n_saved} saved states, "
            f"{len(frames)} frames" + ("" if mag == 1.0 else
                                       f"; motion drawn {mag:.3g} times larger"))
    return _Simulation(frames, peak, mag, float(simulation.times[-1] - simulation.times[0]),
                       note)


def _simulation_animation(go: Any, structure: Structure,
                          sim: list[tuple[str, float, np.ndarray, np.ndarray]], magnify: float,
                          head: str,
                          duration_s: float) -> tuple[list[Any], list[dict[str, Any]],
                                                      dict[str, Any]]:
    frames = [go.Frame(name=name, traces=_TRACES,
                       data=_frame_data(go, structure, N, tension,
                                        simulation_texts(structure, (name, t, N, tension),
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
              magnify: float | None = None, report: AnalysisReport | None = None) -> str:
    """The view as one self-contained HTML page (plotly.js embedded; no network needed).

    Parameters as for :func:`structure_figure`.
    """
    fig = structure_figure(structure, color_by=color_by, force_density=force_density,
                           modes=modes, simulation=simulation, title=title,
                           max_frames=max_frames, magnify=magnify, report=report)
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
               max_frames: int = MAX_FRAMES, magnify: float | None = None,
               report: AnalysisReport | None = None) -> Path:
    """Write the interactive view to ``path`` (HTML) atomically and return the path.

    Parameters as for :func:`structure_figure`; ``modes`` is a count, a
    :class:`~tenseg.statics.modal.ModesResult` or a
    :class:`~tenseg.statics.stability_check.StabilityResult`, ``simulation`` a
    :class:`~tenseg.dynamics.SimulationResult`, ``report`` the
    :class:`~tenseg.report.AnalysisReport` of the structure whose modes to show.

    Raises
    ------
    OutputError
        The file cannot be written (:func:`tenseg.io.atomic.atomic_write`).
    """
    from ..io.atomic import atomic_write

    html = view_html(structure, modes=modes, simulation=simulation, title=title,
                     color_by=color_by, force_density=force_density, max_frames=max_frames,
                     magnify=magnify, report=report)
    atomic_write(path, html.encode("utf-8"))
    return Path(path)
