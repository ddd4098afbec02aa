"""Figure helpers (tenseg.plot.figures): backend choice, atomic rendering, curve families."""

from __future__ import annotations

import os
import subprocess
import sys

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from tenseg.design import optimal_complexity
from tenseg.errors import StructureError
from tenseg.plot import (
    MU_LABEL,
    ORDER_LABEL,
    MarkedPoints,
    drawn_figure,
    evaluate_curves,
    example_figure,
    labelled_lines,
    marked_lines,
    plot_curves_over,
    plot_mass_ratio_curves,
    render_figure,
)


def _curve(eps: float = 0.05):
    # (3.17) at 15 deg: a T-Bar column, optimum at n = 3 for eps = 0.05
    t = np.tan(np.radians(15.0))
    return optimal_complexity(
        lambda n: 2.0**-n + t**2.5 * (1 - 2.0**-n) + n * eps * (1 + t * t), n_max=10)


def _backend_after(env_backend: str | None) -> str:
    """The backend use_headless_backend leaves in a fresh interpreter."""
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    if env_backend is not None:
        env["MPLBACKEND"] = env_backend
    code = "from tenseg.plot import use_headless_backend; print(use_headless_backend())"
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, check=True)
    return done.stdout.strip().lower()


def test_headless_backend_only_when_none_is_chosen():
    assert _backend_after(None) == "agg"
    # a backend the user chose stays (svg stands in for an interactive one: no display here)
    assert _backend_after("svg") == "svg"


def _draw(values):
    fig, ax = plt.subplots()
    ax.plot(values)
    return fig


def test_render_figure_saves_atomically_and_closes(tmp_path):
    before = set(plt.get_fignums())
    path = tmp_path / "f.png"
    assert render_figure(_draw, path, [1, 2, 3]) == str(path)
    assert path.stat().st_size > 0
    assert set(plt.get_fignums()) == before                  # the figure was closed
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".tmp-")]


def test_render_figure_rejects_bad_paths_and_draws(tmp_path):
    with pytest.raises(StructureError, match="path = ''"):
        render_figure(_draw, "", [1])
    with pytest.raises(StructureError, match=r"folder .* does not exist"):
        render_figure(_draw, tmp_path / "missing" / "f.png", [1])
    with pytest.raises(StructureError, match="returned int, not a matplotlib Figure"):
        render_figure(lambda: 1, tmp_path / "f.png")


def test_curves_with_optimum_squares_marks_and_proxies():
    curve = _curve()
    n = np.arange(1, 11)
    other = (n, 0.5 + 0.01 * (n - 6.0) ** 2, 6, 0.5)
    fig, ax = plt.subplots()
    out = plot_mass_ratio_curves(
        ax, [curve, other], labels=["a", "b"],
        marks=[MarkedPoints([2.5, None], "stationary point")],
        companions=[None, (n, other[1] + 0.1)], companion_labels="companion")
    assert out is ax
    a, b = labelled_lines(ax, "a") + labelled_lines(ax, "b")
    np.testing.assert_array_equal(a.get_ydata(), curve.mass_ratio)
    squares = marked_lines(ax, "s")
    assert [(ln.get_xdata()[0], ln.get_ydata()[0]) for ln in squares] == [
        (curve.optimal_n, curve.optimal_mass_ratio), (6, 0.5)]
    # open squares in the colour of their curve
    assert [ln.get_color() for ln in squares] == [a.get_color(), b.get_color()]
    assert all(ln.get_markerfacecolor() == "none" for ln in squares)
    # the mark without y is read off its curve; None draws nothing on the second curve
    (cross,) = marked_lines(ax, "x")
    assert cross.get_ydata()[0] == pytest.approx(np.interp(2.5, curve.n, curve.mass_ratio))
    # legend: the curves, then one black proxy per kind (not an artist of the axes)
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["a", "b", "companion", "integer optimum $n^*$", "stationary point"]
    assert len(ax.lines) == 2 + 1 + 2 + 1 + 1               # curves, companion, squares, x, mu = 1
    assert ax.get_xlabel() == ORDER_LABEL and ax.get_ylabel() == MU_LABEL
    assert list(ax.get_xticks()) == list(range(1, 11))       # every integer up to 16
    plt.close(fig)


def test_new_figure_labels_per_square_and_integer_locator():
    n = np.arange(1, 41)
    with drawn_figure(lambda: plot_mass_ratio_curves(
            None, [(n, 1.0 / n + 0.01 * n, 10, 0.2)], labels=["c"], figsize=(5.0, 3.0),
            optimum_label=["optimum n = 10"], reference=None, title="Fig. 3.33",
            legend={"below": 2}).figure) as fig:
        ax = fig.axes[0]
        assert tuple(fig.get_size_inches()) == (5.0, 3.0)
        assert [t.get_text() for t in ax.get_legend().get_texts()] == ["c", "optimum n = 10"]
        ticks = ax.get_xticks()
        assert np.all(ticks == np.round(ticks)) and len(ticks) < 16
        assert not ax.lines[-1].get_label().startswith("_") and ax.get_title() == "Fig. 3.33"


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"curves": [], "labels": []}, "curves = \\[\\]"),
    ({"curves": [object()], "labels": ["a"]}, "curves\\[0\\] = object"),
    ({"curves": [([1, 2], [1.0])], "labels": ["a"]}, "2 abscissae and 1 mass ratios"),
    ({"curves": [([1, 2], [1.0, 2.0], 1, None)], "labels": ["a"]}, "given together"),
    ({"curves": [([1, 2], [1.0, 2.0])] * 2, "labels": ["a"]}, "labels has 1 entries"),
    ({"curves": [([1, 2], [1.0, 2.0])], "labels": ["a"], "xticks": "every"}, "xticks = 'every'"),
    ({"curves": [([1, 2], [1.0, 2.0])], "labels": ["a"],
      "marks": [MarkedPoints([1, 2], "m")]}, "marks\\[0\\].x has 2 entries"),
])
def test_curves_reject_bad_input(kwargs, message):
    fig, ax = plt.subplots()
    with pytest.raises(StructureError, match=message):
        plot_mass_ratio_curves(ax, **kwargs)
    plt.close(fig)


def test_example_figure_checks_the_saved_file(tmp_path):
    def main(path=None):
        if path:
            render_figure(_draw, path, [3, 1, 2])
        return {"y": [3, 1, 2]}

    with example_figure(main, lambda out: _draw(out["y"]), tmp_path / "e.png") as (out, ax):
        assert list(ax.lines[0].get_ydata()) == out["y"]
    with pytest.raises(AssertionError, match="saved no figure"):
        with example_figure(lambda path: {}, _draw, tmp_path / "none.png"):
            pass


def _phi_star(rho, q):
    # (4.26), book line 2912: the optimal angle phi* of the Michell truss
    x = np.asarray(rho, dtype=float) ** (1.0 / q)
    return np.arccos(2.0 / (1.0 / x + x))


def test_evaluate_curves_one_per_parameter_and_floats_at_a_point():
    rho = np.geomspace(1e-3, 0.999, 7)
    deg = 180.0 / np.pi
    out = evaluate_curves(_phi_star, rho, (1, 2, 5), scale=deg)
    assert list(out) == [1, 2, 5]                              # the order of params
    for q in (1, 2, 5):
        np.testing.assert_array_equal(out[q], _phi_star(rho, q) * deg)   # bit for bit
    at = evaluate_curves(_phi_star, np.exp(-np.pi), (1, 2))
    assert all(type(v) is float for v in at.values())
    assert at[1] == float(_phi_star(np.exp(-np.pi), 1))


@pytest.mark.parametrize(("args", "kwargs", "message"), [
    ((1.0, [0.5], [1]), {}, "func = 1.0"),
    ((_phi_star, [0.5], []), {}, "params = \\[\\]"),
    ((_phi_star, [0.5], [1]), {"scale": float("nan")}, "scale = nan"),
])
def test_evaluate_curves_rejects_bad_input(args, kwargs, message):
    with pytest.raises(StructureError, match=message):
        evaluate_curves(*args, **kwargs)


def test_curves_over_a_log_axis_with_shade_limit_points_and_guides():
    rho = np.geomspace(1e-3, 0.999, 50)
    rho_pi = float(np.exp(-np.pi))
    ys = [_phi_star(rho, q) for q in (1, 2)]
    fig, ax = plt.subplots()
    out = plot_curves_over(
        ax, rho, ys, labels=["q = 1", "q = 2"], limit=(np.zeros_like(rho), "limit"),
        points=(rho_pi, [1.0, 0.5], "at e^-pi"), point_size=7,
        shade=(1e-3, rho_pi, "overlap"), hlines={1.0: {"ls": "-.", "label": "guide"}},
        vlines=(rho_pi,), xlim=(1e-3, 1), ylim=(0, 2), xlabel="rho", ylabel="phi",
        title="Fig. 4.7", legend={"loc": "upper right"})
    assert out is ax and ax.get_xscale() == "log" and ax.get_yscale() == "linear"
    q1, q2 = labelled_lines(ax, "q = ")
    np.testing.assert_array_equal(q1.get_ydata(), ys[0])
    assert (q1.get_color(), q2.get_color()) == ("C0", "C1")
    (limit,) = labelled_lines(ax, "limit")
    assert limit.get_linestyle() == "--" and limit.get_color() == "k"
    (marks,) = labelled_lines(ax, "at e^-pi")
    # a scalar abscissa is broadcast against the ordinates; open black circles
    np.testing.assert_array_equal(marks.get_xdata(), [rho_pi, rho_pi])
    assert marks.get_marker() == "o" and marks.get_markerfacecolor() == "none"
    assert marks.get_markersize() == 7
    # the shaded band heads the legend, then curves, limit, points, styled guide
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["overlap", "q = 1", "q = 2", "limit", "at e^-pi", "guide"]
    guide, vline = ax.lines[-2:]
    assert guide.get_linestyle() == "-." and vline.get_linestyle() == ":"
    assert vline.get_color() == "0.4"                   # the dotted grey default
    assert len(ax.patches) == 1 and ax.get_xlim() == (1e-3, 1)
    assert ax.get_title() == "Fig. 4.7" and ax.get_xlabel() == "rho"
    plt.close(fig)


def test_curves_over_a_new_figure_without_legend():
    x = np.linspace(0.0, 1.0, 5)
    with drawn_figure(lambda: plot_curves_over(None, x, [x, x**2], labels=["a", "b"],
                                               xscale="linear", figsize=(5.0, 3.0),
                                               legend={"show": False}).figure) as fig:
        ax = fig.axes[0]
        assert tuple(fig.get_size_inches()) == (5.0, 3.0)
        assert ax.get_legend() is None and ax.get_xscale() == "linear"
        assert len(ax.lines) == 2 and not ax.patches


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"curves": [], "labels": []}, "curves = \\[\\]"),
    ({"curves": [[1.0, 2.0]], "labels": ["a", "b"]}, "labels has 2 entries"),
    ({"curves": [[1.0]], "labels": ["a"]}, "curves\\[0\\] has shape \\(1,\\)"),
    ({"curves": [[1.0, 2.0]], "labels": ["a"], "shade": (2.0, 1.0, "s")}, "lo < hi"),
    ({"curves": [[1.0, 2.0]], "labels": ["a"], "vlines": (float("inf"),)}, "vlines holds inf"),
    ({"curves": [[1.0, 2.0]], "labels": ["a"], "colors": ["r"] * 3}, "colors has 3 entries"),
])
def test_curves_over_reject_bad_input(kwargs, message):
    fig, ax = plt.subplots()
    with pytest.raises(StructureError, match=message):
        plot_curves_over(ax, [0.1, 0.2], **kwargs)
    plt.close(fig)
