"""Figures of a simulation (tenseg.plot.dynamics): legends kept when saved, magnified motions.

The results here are made by hand (no integration): nodes that move by a known
amount, strings of known peak tensions, so that each figure can be checked
against numbers.
"""

from __future__ import annotations

import io

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # after choosing the backend

from tenseg.dynamics.result import SimulationResult
from tenseg.errors import StructureError
from tenseg.plot import save_figure
from tenseg.plot.dynamics import motion_magnification

T = 41


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _result(*, strings: int = 9, amplitude: float = 1e-3) -> SimulationResult:
    """Six nodes on a circle of radius 1 (size 2 m), each circling with ``amplitude`` in xy;
    string i has the peak tension i + 1 N."""
    t = np.linspace(0.0, 0.2, T)
    angle = np.linspace(0.0, 2 * np.pi, 6, endpoint=False)
    N0 = np.vstack([np.cos(angle), np.sin(angle), np.zeros(6)])
    phase = 2 * np.pi * t / t[-1]
    nodes = np.repeat(N0[None], T, axis=0)
    nodes[:, 0, :] += amplitude * (np.cos(phase)[:, None] - 1.0)
    nodes[:, 1, :] += amplitude * np.sin(phase)[:, None]
    tensions = (np.arange(strings) + 1.0)[None, :] * np.sin(np.pi * t / t[-1])[:, None]
    return SimulationResult(
        times=t, states=np.zeros((T, 1)), nodes=nodes, rod_points=np.zeros((T, 3, 1)),
        rod_vectors=np.zeros((T, 3, 1)), tensions=tensions,
        slack=np.zeros((T, strings), dtype=bool), energy=np.ones((T, 4)),
        unit_error=np.zeros(T), steps=T - 1, rhs_calls=4 * (T - 1), wall_s=0.0,
        integrator="RK4(dt=0.005)", slack_events=0)


def _legend_inside_saved_figure(fig, save) -> None:
    """Save the figure as ``save`` does, then check the legend lies inside what was saved."""
    buffer = io.BytesIO()
    save(fig, buffer)
    renderer = fig.canvas.get_renderer()
    (ax,) = fig.axes
    legend = ax.get_legend().get_window_extent(renderer)
    page = fig.bbox
    assert page.x0 <= legend.x0 and legend.x1 <= page.x1, (legend, page)
    assert page.y0 <= legend.y0 and legend.y1 <= page.y1, (legend, page)


# --------------------------------------------------------------------------- tensions
@pytest.mark.parametrize("dpi", [100, 50])
def test_tension_legend_is_kept_by_a_plain_savefig(dpi):
    ax = _result().plot(kind="tensions")
    _legend_inside_saved_figure(ax.figure, lambda fig, f: fig.savefig(f, format="png", dpi=dpi))
    # beside the curves: the figure's layout engine made room for it
    assert ax.figure.get_layout_engine() is not None


def test_save_figure_needs_no_room_beyond_the_figure(tmp_path):
    ax = _result().plot(kind="tensions")
    save_figure(ax.figure, tmp_path / "t.png", dpi=60)
    height, width = plt.imread(tmp_path / "t.png").shape[:2]
    # the legend lies within the figure's 6.4 x 4.2 in: the tight box adds only its
    # 0.1 in padding on each side (it added 1 in for a legend beside the figure)
    assert width <= 6.6 * 60 + 1 and height <= 4.4 * 60 + 1


def test_up_to_ten_strings_each_have_an_entry():
    ax = _result(strings=9).plot(kind="tensions")
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [f"string {i}" for i in range(9)]
    assert len(ax.get_lines()) == 9 + 1  # and the zero line


def test_many_strings_name_the_largest_peaks_and_grey_the_rest():
    ax = _result(strings=40).plot(kind="tensions")
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    # string i peaks at i + 1 N: the five largest are 35..39
    assert labels == [f"string {i}" for i in range(35, 40)] + ["other 35 strings"]
    assert len(ax.get_lines()) == 40 + 1  # every string is still drawn
    grey = [ln for ln in ax.get_lines() if ln.get_label() == "other 35 strings"]
    assert len(grey) == 1 and grey[0].get_linewidth() < 1.0
    _legend_inside_saved_figure(ax.figure, lambda fig, f: fig.savefig(f, format="png"))


def test_chosen_strings_on_axes_of_ones_own():
    _, ax = plt.subplots()
    _result(strings=40).plot(kind="tensions", ax=ax, strings=[3, 7])
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["string 3", "string 7"]


# --------------------------------------------------------------------------- nodes
def test_small_motions_are_magnified_and_the_factor_stated():
    r = _result(amplitude=1e-3)  # circles of diameter 2e-3 m on a structure of size 2 m
    ax = r.plot(kind="nodes")
    # the largest motion (2e-3 m) becomes 10 % of the size (0.2 m): x 100
    assert ax.get_title().endswith("motion x 100")
    first = ax.get_lines()[0]  # the path of node 0
    path = np.column_stack([first.get_xdata(), first.get_ydata()])
    np.testing.assert_allclose(np.ptp(path, axis=0), [0.2, 0.2], rtol=1e-3)  # 100 x 2e-3 m
    np.testing.assert_allclose(path[0], r.nodes[0, :2, 0], atol=1e-15)  # starts at N(0)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0] == "node paths, motion x 100"


def test_an_explicit_magnification_and_one_for_large_motions():
    r = _result(amplitude=1e-3)
    ax = r.plot(kind="nodes", magnify=25)
    assert ax.get_title().endswith("motion x 25")
    path = ax.get_lines()[0]
    assert np.ptp(path.get_xdata()) == pytest.approx(25 * 2e-3, rel=1e-3)
    big = _result(amplitude=0.3)  # already 30 % of the size: drawn as it is
    ax = big.plot(kind="nodes")
    assert "motion x" not in ax.get_title()
    assert np.ptp(ax.get_lines()[0].get_xdata()) == pytest.approx(0.6, rel=1e-3)


def test_motion_magnification_rounds_down_to_two_digits():
    r = _result(amplitude=1e-3)
    assert motion_magnification(r.nodes) == 100.0
    assert motion_magnification(_result(amplitude=0.7e-3).nodes) == 140.0  # 142.9 -> 140
    assert motion_magnification(np.zeros((3, 2, 4))) == 1.0  # nothing moves


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"kind": "nodes", "magnify": -2.0}, "magnify must be positive"),
    ({"kind": "nodes", "magnify": float("nan")}, "magnify must be positive"),
    ({"kind": "tensions", "magnify": 10.0}, "magnify applies to kind='nodes' only"),
])
def test_bad_magnification(kwargs, message):
    with pytest.raises(StructureError, match=message):
        _result().plot(**kwargs)
