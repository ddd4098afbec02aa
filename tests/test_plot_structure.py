"""Structure figures (tenseg.plot.draw), modal vectors (draw_mode) and .plot() on every result."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # after choosing the backend
from matplotlib.colors import to_rgba

import tenseg
from tenseg.plot import (
    draw,
    draw_displacement,
    draw_mode,
    draw_modes,
    figure_size,
    has_plot,
    mode_displacement,
    plot_result,
    result_projection,
)
from tenseg.plot.structure import BAR_COLOR, STRING_COLOR, SUPPORT_COLOR
from tenseg.results import Result
from tenseg.statics import modes, self_stress
from tenseg.structure import Structure
from tenseg.topologies import (
    class1_prism,
    dbar,
    michell_topology,
    planar_cross,
    plate,
    prism_tower,
    regular_prism,
    tbar,
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _axes3d():
    return plt.figure().add_subplot(projection="3d")


def _colorbars(ax) -> list:
    return [c for c in ax.child_axes if hasattr(c, "_colorbar")]


# --------------------------------------------------------------------------- draw
def test_plain_2d_drawing_bars_thick_strings_thin_node_labels():
    s = planar_cross()
    ax = draw(s, labels=True)
    strings, bars, nodes = ax.collections
    assert bars.get_linewidths()[0] > 2 * strings.get_linewidths()[0]
    assert len(bars.get_segments()) == 2 and len(strings.get_segments()) == 4
    np.testing.assert_allclose(nodes.get_offsets(), s.nodes.T, atol=1e-12)
    assert sorted(t.get_text().strip() for t in ax.texts) == ["0", "1", "2", "3"]
    assert ax.get_aspect() == 1.0 and _colorbars(ax) == []
    assert len(ax.get_xticks()) <= 6 and len(ax.get_yticks()) <= 6


def test_member_labels_at_the_midpoints():
    s = planar_cross()
    ax = draw(s, labels="members")
    texts = {t.get_text(): t.get_position() for t in ax.texts}
    assert set(texts) == {s.member_label(k) for k in range(s.n_members)}
    mid = (s.nodes[:, s.members[:, 0]] + s.nodes[:, s.members[:, 1]]) / 2
    np.testing.assert_allclose(texts[s.member_label(0)], mid[:, 0], atol=1e-12)


@pytest.mark.parametrize("color_by", ["force", "force_density"])
def test_colouring_by_force_is_centred_on_zero_with_a_colour_bar(color_by):
    s = planar_cross(gamma=0.5)
    ax = draw(s, color_by=color_by)
    strings, bars, _ = ax.collections
    values = s.member_forces if color_by == "force" else s.force_density
    np.testing.assert_allclose(np.r_[bars.get_array(), strings.get_array()], values)
    norm = bars.norm
    assert norm.vmin == -norm.vmax == -np.abs(values).max()
    assert strings.norm is norm
    (cbar,) = _colorbars(ax)
    assert "tension > 0" in cbar.get_ylabel()
    # compression red, tension blue, and a small force keeps its sign's hue
    red, blue = bars.cmap(norm(-1e-3 * norm.vmax)), bars.cmap(norm(1e-3 * norm.vmax))
    assert red[0] > red[2] and blue[2] > blue[0]
    assert min(red[:3]) < 0.9 and min(blue[:3]) < 0.9  # not the white of the centre
    ax2 = draw(s, color_by=color_by, colorbar=False)
    assert _colorbars(ax2) == []


def test_bad_drawing_options_are_clear_errors():
    bare = Structure(planar_cross().nodes, bars=[[0, 2]], strings=[[0, 1]])
    with pytest.raises(tenseg.StructureError, match=r"needs force densities.*with_force_density"):
        draw(bare, color_by="force")
    with pytest.raises(tenseg.StructureError, match="color_by='stress' is not known"):
        draw(planar_cross(), color_by="stress")
    with pytest.raises(tenseg.StructureError, match="labels='bars' is not known"):
        draw(planar_cross(), labels="bars")
    with pytest.raises(tenseg.StructureError, match="cmap='nope' is not a matplotlib"):
        draw(planar_cross(), color_by="force", cmap="nope")
    with pytest.raises(tenseg.StructureError, match=r"needs a 3-D axes.*projection='3d'"):
        draw(regular_prism(3), plt.figure().add_subplot())
    with pytest.raises(tenseg.StructureError, match=r"nodes has shape \(2, 3\)"):
        draw(planar_cross(), nodes=np.zeros((2, 3)))


def test_supports_filled_when_held_open_when_sliding():
    s = Structure(np.array([[0.0, 1.0, 2.0], [0.0, 0.5, 0.0]]), bars=[[0, 1]],
                  strings=[[1, 2]], supports=[(0, "xy"), (2, "y")])
    ax = draw(s)
    supports = ax.collections[-1]
    np.testing.assert_allclose(supports.get_offsets(), s.nodes[:, [0, 2]].T)
    faces = supports.get_facecolors()
    assert tuple(faces[0]) == to_rgba(SUPPORT_COLOR) and faces[1][3] == 0.0
    ax = draw(s, show_supports=False)
    assert len(ax.collections) == 3


def test_loads_are_arrows_ending_at_their_nodes_inside_the_frame():
    s = tbar(1, 0.3)  # compressed at both ends
    ax = draw(s, show_nodes=False, show_supports=False)
    arrows = ax.collections[-1]
    tails = np.asarray(arrows.get_offsets()).T
    V = np.vstack([arrows.U, arrows.V])
    loaded = np.flatnonzero(np.linalg.norm(s.loads, axis=0))
    np.testing.assert_allclose(tails + V, s.nodes[:, loaded], atol=1e-12)
    span = np.ptp(s.nodes, axis=1).max()
    assert np.linalg.norm(V, axis=0).max() == pytest.approx(0.2 * span)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 < tails[0].min() and tails[0].max() < x1 and y0 < tails[1].min() < y1
    assert len(draw(s, show_loads=False).collections) == 3


def _box_and_ranges(ax):
    ranges = np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())])
    return np.asarray(ax.get_box_aspect()), ranges


def test_a_tall_tower_gets_a_tall_box_with_equal_scales():
    s = prism_tower(8)
    ax = draw(s, _axes3d())
    box, ranges = _box_and_ranges(ax)
    assert box[2] > 3 * box[0] and box[2] > 3 * box[1]  # tall, not squashed into a cube
    np.testing.assert_allclose(box / box.max(), ranges / ranges.max(), rtol=1e-12)  # 1 m = 1 m
    for (lo, hi), x in zip([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()], s.nodes, strict=True):
        assert lo < x.min() and x.max() < hi
        assert (x.min() - lo) < 0.1 * np.ptp(s.nodes[2])  # the structure fills the box
    for ticks, (lo, hi) in zip((ax.get_xticks(), ax.get_yticks(), ax.get_zticks()),
                               (ax.get_xlim(), ax.get_ylim(), ax.get_zlim()), strict=True):
        assert 1 <= np.count_nonzero((ticks >= lo) & (ticks <= hi)) <= 4  # no tick clutter
    w, h = figure_size(s)
    assert h > 1.5 * w


def test_a_plate_lies_flat_and_fills_the_frame():
    s = plate(3, topology="A", h=0.5)
    ax = draw(s, _axes3d())
    box, ranges = _box_and_ranges(ax)
    assert 0.15 * box.max() < box[2] < 0.3 * box[0]  # flat, but not a line
    np.testing.assert_allclose(box / box.max(), ranges / ranges.max(), rtol=1e-12)
    assert np.ptp(ax.get_xlim()) < 1.2 * np.ptp(s.nodes[0])


def test_a_top_view_drops_the_z_ticks():
    ax = _axes3d()
    ax.view_init(elev=90, azim=-90)
    draw(regular_prism(3), ax)
    assert list(ax.get_zticks()) == [] and ax.get_zlabel() == ""


def test_figures_render(tmp_path):
    for i, (s, labels) in enumerate([(planar_cross(), "all"), (prism_tower(2), True),
                                     (tbar(1, 0.3), False)]):
        ax = draw(s, color_by="force", labels=labels)
        tenseg.plot.save_figure(ax.figure, tmp_path / f"{i}.png", dpi=50)
        assert (tmp_path / f"{i}.png").read_bytes()[:4] == b"\x89PNG"


# --------------------------------------------------------------------------- legend
def _legend_labels(ax) -> list[str]:
    legend = ax.get_legend()
    return [] if legend is None else [t.get_text() for t in legend.get_texts()]


def _display_points(ax, s: Structure) -> np.ndarray:
    """Nine points along every member, in display coordinates (a 2-D axes)."""
    a, b = s.nodes[:, s.members[:, 0]], s.nodes[:, s.members[:, 1]]
    t = np.linspace(0.0, 1.0, 9)
    P = (a[:, :, None] + (b - a)[:, :, None] * t).reshape(2, -1)
    return ax.transData.transform(P.T)


def test_the_legend_names_bars_strings_supports_and_loads_in_their_colours():
    ax = draw(michell_topology())  # supports on the left, a load on the right
    assert _legend_labels(ax) == ["bars", "strings", "supports", "loads"]
    bars, strings = ax.get_legend().legend_handles[:2]
    assert to_rgba(bars.get_color()) == to_rgba(BAR_COLOR)
    assert to_rgba(strings.get_color()) == to_rgba(STRING_COLOR)
    assert bars.get_linewidth() == 3.0 and strings.get_linewidth() == 1.0
    assert _legend_labels(draw(michell_topology(), show_supports=False, show_loads=False)) == [
        "bars", "strings"]
    assert draw(michell_topology(), legend=False).get_legend() is None


def test_the_legend_names_slack_strings_and_sliding_supports():
    assert _legend_labels(draw(tbar(2))) == ["bars", "slack strings", "loads"]  # no prestress
    s = Structure(np.array([[0.0, 1.0, 2.0], [0.0, 0.5, 0.0]]), bars=[[0, 1]],
                  strings=[[1, 2]], supports=[(0, "xy"), (2, "y")])
    assert _legend_labels(draw(s)) == ["bars", "strings", "supports", "sliding supports"]


def test_coloured_by_force_the_legend_tells_bars_from_strings_by_width():
    ax = draw(planar_cross(gamma=0.5), color_by="force")
    assert _legend_labels(ax) == ["bars", "strings"]
    bars, strings = ax.get_legend().legend_handles
    assert bars.get_color() == strings.get_color()  # the colour bar explains the colours
    assert bars.get_linewidth() >= 2 * strings.get_linewidth()


@pytest.mark.parametrize("make", [michell_topology, planar_cross, lambda: tbar(2)],
                         ids=["michell", "cross", "tbar"])
def test_the_legend_covers_no_member(make):
    s = make()
    ax = draw(s)
    ax.figure.canvas.draw()
    box = ax.get_legend().get_window_extent(ax.figure.canvas.get_renderer())
    xy = _display_points(ax, s)
    inside = (xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1) & (xy[:, 1] >= box.y0) \
        & (xy[:, 1] <= box.y1)
    assert not inside.any()


# --------------------------------------------------------------------------- crowded 3-D
def _members(ax):
    strings, bars = ax.collections[:2]
    return strings, bars


def test_a_crowded_3d_drawing_thins_its_bars_and_draws_its_strings_on_top():
    ax = draw(dbar(2, N=3))  # 36 bars meeting at few nodes: they hid every string
    strings, bars = _members(ax)
    assert 1.5 <= bars.get_linewidths()[0] < 2.0 and strings.get_linewidths()[0] == 1.0
    assert strings.get_zorder() > bars.get_zorder() and not ax.computed_zorder
    # a tower keeps thick bars over its strings, a prism its full 3-point bars
    strings, bars = _members(draw(prism_tower(10)))
    assert bars.get_linewidths()[0] >= 2.0 and bars.get_zorder() > strings.get_zorder()
    assert _members(draw(regular_prism(3)))[1].get_linewidths()[0] == 3.0
    # a plate's strings outweigh its bars: thin bars stay over them
    strings, bars = _members(draw(plate(3, topology="A", h=0.5), bar_width=1.5))
    assert bars.get_zorder() > strings.get_zorder()
    assert bars.get_linewidths()[0] == 1.5 and strings.get_linewidths()[0] == 1.0


def _label_hits(ax, axis) -> list[str]:
    """The tick labels (within the axis' range) that the axis label overlaps."""
    ax.figure.canvas.draw()
    renderer = ax.figure.canvas.get_renderer()
    label = axis.label.get_window_extent(renderer)
    lo, hi = sorted(axis.get_view_interval())
    return [t.label1.get_text() for t in axis.get_major_ticks()
            if lo <= t.get_loc() <= hi and t.label1.get_visible() and t.label1.get_text()
            and t.label1.get_window_extent(renderer).overlaps(label)]


@pytest.mark.parametrize("make", [lambda: dbar(2, N=3), lambda: prism_tower(10), regular_prism],
                         ids=["dbar", "tower", "prism"])
def test_the_z_label_clears_the_z_tick_labels(make):
    ax = draw(make())
    assert ax.get_zlabel() == "z (m)" and _label_hits(ax, ax.zaxis) == []


def test_a_top_view_keeps_the_x_and_y_labels_off_their_ticks():
    ax = _axes3d()
    ax.view_init(elev=90, azim=-90)
    draw(class1_prism(), ax)  # its middle ticks (0.25) sat under the labels
    assert _label_hits(ax, ax.xaxis) == [] and _label_hits(ax, ax.yaxis) == []


def test_the_3d_colour_bar_stands_clear_of_the_z_axis():
    ax = draw(regular_prism(3), color_by="force")
    ax.figure.canvas.draw()
    renderer = ax.figure.canvas.get_renderer()
    (cbar,) = _colorbars(ax)
    left = cbar.get_window_extent(renderer).x0
    lo, hi = sorted(ax.zaxis.get_view_interval())
    texts = [t.label1 for t in ax.zaxis.get_major_ticks() if lo <= t.get_loc() <= hi]
    ends = [x.get_window_extent(renderer).x1 for x in [*texts, ax.zaxis.label]]
    assert max(ends) < left


# --------------------------------------------------------------------------- modes
def _cross() -> Structure:
    return planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)


def test_draw_mode_states_its_scale_and_accepts_every_vector_form():
    s = _cross()
    md = modes(s)
    H = md.shape(5)
    ax = draw_mode(s, H, scale=25.0, title="mode 5")
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["undeformed", "displacement x 25"]
    per_draw = 3
    shown = ax.collections[per_draw + 2].get_offsets()
    np.testing.assert_allclose(shown, (s.nodes + 25.0 * H).T, atol=1e-12)
    assert ax.collections[0].get_alpha() == 0.25
    for v in (H.T.reshape(-1), md.vectors[:, 5]):  # vec(H), node by node; free coordinates
        np.testing.assert_allclose(mode_displacement(s, v), H, atol=1e-15)
    with pytest.raises(tenseg.StructureError, match=r"shape \(5,\) does not fit"):
        draw_mode(s, np.zeros(5))
    with pytest.raises(tenseg.StructureError, match="not finite"):
        draw_mode(s, np.full((2, 4), np.nan))


def test_draw_mode_with_arrows_and_a_held_node():
    s = Structure(np.array([[0.0, 1.0, 0.5], [0.0, 0.0, 1.0]]), bars=[[0, 2]],
                  strings=[[0, 1], [1, 2]], supports=[(0, "xy"), (1, "y")])
    z = np.array([0.1, 0.2, -0.1])  # free coordinates: x of node 1, x and y of node 2
    ax = draw_mode(s, z, arrows=True)
    arrows = ax.collections[-1]
    np.testing.assert_allclose(arrows.get_offsets(), s.nodes[:, [1, 2]].T)  # node 0 holds still
    c = 0.15 * 1.0 / 0.2
    assert ax.get_legend().get_texts()[1].get_text() == f"displacement x {c:.3g}"


def test_draw_modes_panels_like_figs_2_5_and_2_6():
    s = _cross()
    md = modes(s)
    fig = draw_modes(s, [md.shape(i) for i in range(len(md))],
                     [f"mode {i}" for i in range(len(md))], title="cross")
    assert len(fig.axes) == 8
    assert all("displacement x " in ax.get_title() for ax in fig.axes)
    assert fig.axes[0].get_title().startswith("mode 0\n")
    with pytest.raises(tenseg.StructureError, match="2 titles for 8"):
        draw_modes(s, [md.shape(i) for i in range(8)], ["a", "b"])


def test_3d_mode_plot_and_displacement_scale():
    s = regular_prism(3).with_stiffness(bars=100.0, strings=10.0)
    md = modes(s)
    ax = md.plot(7, ax=_axes3d())
    assert ax.get_legend().get_texts()[1].get_text().startswith("displacement x ")
    H = md.shape(7)
    ax = draw_displacement(s, H, _axes3d(), scale=3.0)
    assert ax.get_legend().get_texts()[1].get_text() == "displacement x 3"
    with pytest.raises(tenseg.StructureError, match="scale=inf must be a finite number"):
        draw_displacement(s, H, _axes3d(), scale=np.inf)


def test_self_stress_mechanism_drawn_on_its_structure():
    s = planar_cross()
    res = self_stress(s)
    ax = res.plot(mechanism=0, structure=s)
    assert ax.get_title() == f"mechanism 0 of {res.n_mechanisms} (3 rigid)"
    moved = ax.collections[3 + 2].get_offsets().T
    H = s.expand(res.mechanisms[:, 0])
    np.testing.assert_allclose(moved, s.nodes + 0.15 * 2.0 / np.abs(H).max() * H, atol=1e-12)
    with pytest.raises(tenseg.StructureError, match="pass plot\\(mechanism=j, structure=s\\)"):
        res.plot(mechanism=0)
    with pytest.raises(tenseg.StructureError, match="out of range; the result has 3"):
        res.plot(mechanism=3, structure=s)
    with pytest.raises(tenseg.StructureError, match="free coordinates"):
        res.plot(mechanism=0, structure=regular_prism(3))
    with pytest.raises(tenseg.StructureError, match="bases=False"):
        self_stress(s, bases=False).plot(mechanism=0, structure=s)


# --------------------------------------------------------------------------- every result
def _result_classes() -> set[type]:
    from test_results import _all_subclasses, _tenseg_modules

    _tenseg_modules()  # import every module, so every result class exists
    return _all_subclasses(Result)


# Results with nothing to draw (their notebook view is the summary table alone).
NO_FIGURE = {"GeometryWarning": "one sentence about some nodes or members; holds no structure"}


def test_every_result_class_has_a_figure():
    missing = sorted(c.__name__ for c in _result_classes()
                     if not has_plot(object.__new__(c)) and c.__name__ not in NO_FIGURE)
    assert missing == [], "result classes without a plotter in tenseg.plot.results"


def test_figures_are_found_by_the_result_classes_themselves():
    # type dispatch: a renamed or moved class fails at import, it cannot lose its figure
    from tenseg.plot import results

    classes = _result_classes()
    registered = set(results.plot_result.registry) - {object}
    assert registered <= classes
    # every class with a figure is registered by type, none by name (the simulate
    # command's SimulationRun is the library's tenseg.dynamics.run.SimulationRun)
    from tenseg.dynamics.run import SimulationRun

    assert SimulationRun in registered
    assert not hasattr(results, "_BY_NAME")


def test_every_result_plots_on_axes_of_the_projection_it_asks_for():
    from test_results import BUILDERS

    for cls, build in BUILDERS.items():
        r = build()
        fig = plt.figure()
        ax = fig.add_subplot(projection=result_projection(r))
        assert plot_result(r, ax=ax) is ax, cls.__name__
        plt.close(fig)
    st = tenseg.statics.stability(regular_prism(3).with_stiffness(bars=100.0, strings=10.0))
    assert result_projection(st) == "3d"
