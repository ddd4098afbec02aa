r"""Helpers for the book's figures: off-screen rendering and mass-ratio curves.

The Chapter 3 figures (Figs. 3.6-3.42 of Skelton & de Oliveira 2009) all plot a
mass ratio

.. math:: \mu_n = \frac{m_n}{m(\ell_0)}

over a complexity n (self-similar iterations, units, rings) or over an angle,
one curve per parameter value, with the optimum of each curve marked by an
open square of the curve's colour.  :func:`plot_mass_ratio_curves` draws such a
family of curves with its markers, legend and labels.  The Chapter 4 figures
(Figs. 4.7-4.12) plot one quantity of the Michell truss over the radius ratio
:math:`\rho = r_q/r_0` on a log axis, one curve per order q, with the region
:math:`\rho \leq e^{-\pi}` of overlapping material shaded:
:func:`evaluate_curves` computes such a family and :func:`plot_curves_over`
draws it;
:func:`render_figure` draws a figure off-screen and saves it atomically;
:func:`drawn_figure`, :func:`example_figure`, :func:`labelled_lines` and
:func:`marked_lines` let a test look at what a figure holds.

matplotlib is imported only inside the functions: ``tenseg`` itself never
needs it.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ..errors import StructureError

__all__ = [
    "MU_LABEL",
    "ORDER_LABEL",
    "MarkedPoints",
    "drawn_figure",
    "evaluate_curves",
    "example_figure",
    "labelled_lines",
    "marked_lines",
    "plot_curves_over",
    "plot_mass_ratio_curves",
    "render_figure",
    "use_headless_backend",
]

#: The y label of every mass-ratio figure of Chapter 3.
MU_LABEL = "mass ratio $\\mu_n = m_n/m(\\ell_0)$"
#: The x label of the self-similar (T-Bar, D-Bar) figures.
ORDER_LABEL = "order n (self-similar iterations)"

# Above this many integers on the x axis every integer tick would crowd the axis.
_MAX_INTEGER_TICKS = 16


def use_headless_backend() -> str:
    """Select matplotlib's Agg backend unless a backend is already set up.

    A backend counts as set up when the user chose one (``MPLBACKEND``, a
    ``matplotlibrc``, :func:`matplotlib.use`) or when pyplot already resolved
    one; that choice, an interactive one included, is kept.  Only when
    matplotlib would still auto-select (and might open a window or fail on a
    machine without a display) is Agg chosen.

    Returns
    -------
    str
        The name of the backend in use afterwards.

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed (the ``plot`` extra).
    """
    from .._optional import require

    matplotlib = require("matplotlib", "plot", "tenseg.plot")

    try:
        # matplotlib >= 3.10: None while the backend is still to be auto-selected
        chosen = matplotlib.get_backend(auto_select=False)
    except TypeError:  # matplotlib 3.8-3.9: the same test, through rcParams
        chosen = getattr(matplotlib.rcParams, "_get_backend_or_none", lambda: None)()
    if chosen is None:
        matplotlib.use("Agg")
    return str(matplotlib.get_backend())


def render_figure(draw: Callable[..., Any], path: str | os.PathLike[str], *args: Any,
                  **kwargs: Any) -> str:
    """Draw a figure off-screen, save it atomically and close it.

    Parameters
    ----------
    draw : callable
        Called as ``draw(*args, **kwargs)``; returns a matplotlib Figure.
    path : str or path-like
        Where to save (the format follows the suffix; PNG without one).  The
        file appears complete or not at all (:func:`tenseg.plot.save_figure`).
    *args, **kwargs
        Passed to ``draw``.

    Returns
    -------
    str
        ``path`` as a string.

    Raises
    ------
    StructureError
        If ``path`` is empty or its folder does not exist, or ``draw`` does not
        return a Figure.
    """
    target = os.fspath(path)
    if not isinstance(target, str) or not target:
        raise StructureError(f"path = {target!r} is not admissible: a non-empty file name "
                             "is needed to save the figure")
    folder = os.path.dirname(os.path.abspath(target))
    if not os.path.isdir(folder):
        raise StructureError(f"path = {target!r} is not admissible: its folder {folder!r} "
                             "does not exist")
    use_headless_backend()
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    from .structure import save_figure

    fig = draw(*args, **kwargs)
    if not isinstance(fig, Figure):
        raise StructureError(f"draw = {draw!r} returned {type(fig).__name__}, not a "
                             "matplotlib Figure")
    try:
        save_figure(fig, target)
    finally:
        plt.close(fig)   # a loop over many figures must not keep them all alive
    return target


@contextmanager
def drawn_figure(draw: Callable[..., Any], *args: Any, **kwargs: Any) -> Iterator[Any]:
    """Draw a figure off-screen for inspection and close it afterwards.

    ``with drawn_figure(draw, out) as fig: ax = fig.axes[0]`` - for tests that
    check the lines a figure holds.  The backend is chosen as in
    :func:`use_headless_backend`.
    """
    use_headless_backend()
    import matplotlib.pyplot as plt

    fig = draw(*args, **kwargs)
    try:
        yield fig
    finally:
        plt.close(fig)


@contextmanager
def example_figure(main: Callable[[str], Any], draw: Callable[[Any], Any],
                   path: str | os.PathLike[str]) -> Iterator[tuple[Any, Any]]:
    """Run an example's ``main(path)``, check the file it saved, and draw its figure again.

    For the tests of the ``examples/ex_*.py`` scripts:
    ``with example_figure(main, draw, tmp_path / "f.png") as (out, ax): ...``
    yields the numbers ``main`` returned and the first axes of ``draw(out)``,
    and closes that figure afterwards.

    Raises
    ------
    AssertionError
        If ``main`` left no file, or an empty one, at ``path``.
    """
    target = os.fspath(path)
    out = main(target)
    if not os.path.isfile(target) or os.path.getsize(target) == 0:
        raise AssertionError(f"main({target!r}) saved no figure (or an empty file) there")
    with drawn_figure(draw, out) as fig:
        yield out, fig.axes[0]


def labelled_lines(ax: Any, prefix: str) -> list[Any]:
    """The lines of ``ax`` whose legend label starts with ``prefix``, in drawing order."""
    return [ln for ln in ax.lines if str(ln.get_label()).startswith(prefix)]


def marked_lines(ax: Any, marker: str) -> list[Any]:
    """The lines of ``ax`` drawn with ``marker`` that hold data, in drawing order.

    Legend proxies (lines without data) are left out, so
    ``marked_lines(ax, "s")`` are the optimum squares of
    :func:`plot_mass_ratio_curves`.
    """
    return [ln for ln in ax.lines if ln.get_marker() == marker and len(ln.get_xdata())]


class MarkedPoints(NamedTuple):
    """Points marked on each curve of :func:`plot_mass_ratio_curves`, in its colour.

    An immutable value (a named tuple: a drawing option, not a result).

    Parameters
    ----------
    x : sequence
        One entry per curve: the abscissa (a number or an array) of the points
        on that curve, or None (or an empty array) for no point.
    label : str
        The one legend entry of these points (drawn in black).
    y : sequence, optional
        One entry per curve: the ordinates.  None (the default), or a None
        entry, reads them off the curve (linear interpolation in n), which is
        exact at integer n.
    marker : str
        matplotlib marker, e.g. ``"x"``, ``"^"``, ``"*"``, ``"o"``.
    size : float
        Marker size in points.
    filled : bool
        False draws open markers (``mfc="none"``).
    """

    x: Sequence[ArrayLike | None]
    label: str
    y: Sequence[ArrayLike | None] | None = None
    marker: str = "x"
    size: float = 6.0
    filled: bool = True


_Curve = tuple[np.ndarray, np.ndarray, "float | None", "float | None"]


def _curve_data(curve: Any, name: str) -> _Curve:
    """(n, mu, optimal n, optimal mu) of a ComplexityCurve or a 2- or 4-tuple."""
    if hasattr(curve, "mass_ratio") and hasattr(curve, "n"):
        raw: tuple[Any, ...] = (curve.n, curve.mass_ratio, getattr(curve, "optimal_n", None),
                                getattr(curve, "optimal_mass_ratio", None))
    elif isinstance(curve, (tuple, list)) and len(curve) in (2, 4):
        raw = (*curve, None, None) if len(curve) == 2 else tuple(curve)
    else:
        raise StructureError(f"{name} = {type(curve).__name__} is not admissible: a "
                             "ComplexityCurve, (n, mu) or (n, mu, optimal_n, optimal_mu) "
                             "is needed")
    n = np.asarray(raw[0], dtype=float).ravel()
    mu = np.asarray(raw[1], dtype=float).ravel()
    if n.shape != mu.shape or n.size == 0:
        raise StructureError(f"{name} has {n.size} abscissae and {mu.size} mass ratios: "
                             "the same positive number is needed")
    if (raw[2] is None) != (raw[3] is None):
        raise StructureError(f"{name}: optimal_n = {raw[2]!r} and optimal_mu = {raw[3]!r} "
                             "must be given together or both be None")
    opt_n = None if raw[2] is None else float(raw[2])
    opt_mu = None if raw[3] is None else float(raw[3])
    return n, mu, opt_n, opt_mu


def _per_curve(value: Any, count: int, name: str) -> list[Any]:
    """A scalar option repeated for every curve, or a sequence of one per curve."""
    if value is None or isinstance(value, (str, bool, int, float)):
        return [value] * count
    items = list(value)
    if len(items) != count:
        raise StructureError(f"{name} has {len(items)} entries: one per curve ({count}) "
                             "is needed")
    return items


def _points(x: ArrayLike | None, y: ArrayLike | None, n: np.ndarray,
            mu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    xs = np.atleast_1d(np.asarray([] if x is None else x, dtype=float))
    ys = np.interp(xs, n, mu) if y is None else np.atleast_1d(np.asarray(y, dtype=float))
    return xs, ys


def plot_mass_ratio_curves(
    ax: Any, curves: Sequence[Any], *, labels: Sequence[str],
    colors: Sequence[Any] | None = None, styles: str | Sequence[str] = "-",
    linewidths: float | Sequence[float] = 1.5, marker: str | None = ".",
    marker_size: float | None = None, optimum: bool | Sequence[bool] = True,
    optimum_label: str | Sequence[str] | None = "integer optimum $n^*$",
    optimum_size: float = 8.0, companions: Sequence[Any] | None = None,
    companion_labels: str | Sequence[str] | None = None, companion_style: str = "--",
    companion_width: float = 1.0, marks: Sequence[MarkedPoints] = (),
    figsize: tuple[float, float] = (7.0, 4.8), reference: float | None = 1.0,
    reference_style: str = "--", reference_label: str | None = None,
    xlabel: str = ORDER_LABEL, ylabel: str = MU_LABEL, title: str | None = None,
    title_size: float = 11.0, xscale: str = "linear", yscale: str = "linear",
    xticks: str | Sequence[float] | None = "auto", xlim: tuple[float, float] | None = None,
    ylim: tuple[float, float] | None = None, legend: Mapping[str, Any] | None = None,
) -> Any:
    r"""Draw several mass-ratio curves :math:`\mu_n` with their optima, as in Figs. 3.6-3.42.

    Each curve is drawn in its colour, then its companion (a second curve of the same
    colour, e.g. the dashed :math:`\phi(n, n)` of Fig. 3.11 or the T-Bar of Fig. 3.20),
    its :class:`MarkedPoints` and its optimum as an open square.  Markers that mean the
    same on every curve get one legend entry in black (a proxy that is not an artist of
    ``ax``), after the labelled artists already on ``ax`` (draw a labelled guide first
    to list it first).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; None draws on a new figure of size ``figsize`` (inches)
        and lays it out (``tight_layout``) at the end.
    curves : sequence
        Each a :class:`~tenseg.design.complexity.ComplexityCurve` (its ``n``,
        ``mass_ratio``, ``optimal_n``, ``optimal_mass_ratio``), a tuple ``(n, mu,
        optimal_n, optimal_mu)``, or ``(n, mu)`` (no optimum).  The abscissa need not
        be an integer (an angle, an aspect ratio).
    labels, colors : sequence
        One legend label and one matplotlib colour per curve (default colours
        ``"C0"``, ``"C1"``, ...).
    styles, linewidths, marker, marker_size : optional
        Line style and width of the curves (one, or one per curve); the marker
        on every point of the curves (None: a plain line) and its size.
    optimum, optimum_label, optimum_size : optional
        Whether to mark the optimum (where the curve has one; one, or one per
        curve); its legend entry: a str for all squares, a sequence one per
        square, None none; the size of the squares in points.
    companions, companion_labels, companion_style, companion_width : optional
        One per curve (or None): a second curve in the same colour, in this
        style and width, without optimum; its labels as ``optimum_label``.
    marks : sequence of MarkedPoints
        Further points on the curves (stationary points, limits, local minima).
    reference, reference_style, reference_label : optional
        A horizontal guide (grey, in this style, with this legend entry) at this
        mass ratio; the default 1 is "as heavy as the reference bar".  None: none.
    xlabel, ylabel, title, title_size, xscale, yscale, xlim, ylim : optional
        Axis labels and title (the title should cite the book's figure); the
        scales (``"linear"`` or ``"log"``) and limits ((float, float)).
    xticks : "auto", None or a sequence
        ``"auto"``: every integer of the first curve when it has at most 16
        integer abscissae, else matplotlib's integer locator (linear axes only);
        None: matplotlib's default; a sequence: those ticks.
    legend : mapping, optional
        Keyword arguments of :meth:`~matplotlib.axes.Axes.legend`
        (``fontsize`` defaults to 8).  ``{"show": False}`` draws no legend;
        ``{"below": k}`` puts it under the axes in k columns.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on (``ax.figure`` is the figure).  Each curve's lines follow one
        another in ``ax.lines`` (curve, companion, marks, square): find the curves by
        label (:func:`labelled_lines`).

    Raises
    ------
    StructureError
        If a curve is not one of the forms above, or a per-curve option does not have one
        entry per curve.
    """
    from .._optional import require

    require("matplotlib", "plot", "tenseg.plot")
    family = _curve_family(curves, labels, colors, styles, linewidths, optimum, optimum_label,
                           companions, companion_labels, marks)
    _check_xticks(xticks)
    ax, fresh = _axes_or_new(ax, figsize)
    _draw_family(ax, family, marker, marker_size, optimum_size, companion_style,
                 companion_width)
    if reference is not None:  # after the curves: ax.lines[0] is the first curve
        ax.axhline(reference, color="0.4", lw=0.8, ls=reference_style,
                   label=reference_label or "_nolegend_")
    proxies = _proxies(family, companion_style, companion_width)
    _scales_and_ticks(ax, family.data[0][0], xscale, yscale, xticks)
    _limits(ax, xlim, ylim)  # after the ticks, which may widen the axis
    _label_axes(ax, xlabel, ylabel, title, {"fontsize": title_size})
    ax.grid(alpha=0.3, which="both" if "log" in (xscale, yscale) else "major")
    _legend(ax, legend, proxies)
    if fresh:
        ax.figure.tight_layout()
    return ax


class _Family(NamedTuple):
    """The curves of :func:`plot_mass_ratio_curves` and their per-curve options, checked."""

    data: list[_Curve]
    names: list[Any]
    colors: list[Any]
    styles: list[Any]
    widths: list[Any]
    show_optimum: list[Any]
    optimum_labels: list[Any] | None
    optimum_label: Any
    partners: list[_Curve | None]
    partner_labels: list[Any] | None
    partner_label: Any
    marks: Sequence[MarkedPoints]


def _curve_family(curves: Sequence[Any], labels: Any, colors: Any, styles: Any,
                  linewidths: Any, optimum: Any, optimum_label: Any, companions: Any,
                  companion_labels: Any, marks: Sequence[MarkedPoints]) -> _Family:
    """The curves and one of each option per curve; refused unless one per curve."""
    count = len(curves)
    if count == 0:
        raise StructureError("curves = [] is not admissible: at least one curve is needed")
    data = [_curve_data(c, f"curves[{j}]") for j, c in enumerate(curves)]
    names, cols = _labels(labels, count), _colors(colors, count)
    line_styles = _per_curve(styles, count, "styles")
    widths = _per_curve(linewidths, count, "linewidths")
    show_opt = _per_curve(optimum, count, "optimum")
    opt_labels = _each(optimum_label, count, "optimum_label")
    partners = [None] * count if companions is None else _per_curve(
        companions, count, "companions")
    partner_data = [None if p is None else _curve_data(p, f"companions[{j}]")
                    for j, p in enumerate(partners)]
    partner_labels = _each(companion_labels, count, "companion_labels")
    for k, mk in enumerate(marks):
        _per_curve(mk.x, count, f"marks[{k}].x")
        if mk.y is not None:
            _per_curve(mk.y, count, f"marks[{k}].y")
    return _Family(data, names, cols, line_styles, widths, show_opt, opt_labels, optimum_label,
                   partner_data, partner_labels, companion_labels, marks)


def _labels(labels: Any, count: int) -> list[Any]:
    return _per_curve([labels] if isinstance(labels, str) else labels, count, "labels")


def _colors(colors: Any, count: int) -> list[Any]:
    """One colour per curve: those given, else ``C0``, ``C1``, ..."""
    if colors is not None:
        return _per_curve(colors, count, "colors")
    return [f"C{j % 10}" for j in range(count)]


def _each(labels: Any, count: int, name: str) -> list[Any] | None:
    """One legend label per curve where a sequence gives them (a str is one entry for all)."""
    if labels is None or isinstance(labels, str):
        return None
    return _per_curve(labels, count, name)


def _check_xticks(xticks: Any) -> None:
    if isinstance(xticks, str) and xticks != "auto":
        raise StructureError(f"xticks = {xticks!r} is not admissible: 'auto', None or a "
                             "sequence of ticks is needed")


def _axes_or_new(ax: Any, figsize: tuple[float, float]) -> tuple[Any, bool]:
    """``ax``, or the axes of a new figure of ``figsize``; whether it is new."""
    if ax is not None:
        return ax, False
    from .._optional import require

    plt = require("matplotlib.pyplot", "plot", "tenseg.plot")
    return plt.subplots(figsize=figsize)[1], True


def _draw_family(ax: Any, family: _Family, marker: str | None, marker_size: float | None,
                 optimum_size: float, companion_style: str, companion_width: float) -> None:
    """Each curve, its companion, its marked points and its optimum, in its colour."""
    for j, (n, mu, opt_n, opt_mu) in enumerate(family.data):
        color = family.colors[j]
        style: dict[str, Any] = {} if marker is None else {"marker": marker}
        if marker_size is not None:
            style["ms"] = marker_size
        ax.plot(n, mu, family.styles[j], color=color, lw=family.widths[j],
                label=family.names[j], **style)
        partner = family.partners[j]
        if partner is not None:
            ax.plot(partner[0], partner[1], companion_style, color=color, lw=companion_width,
                    label=family.partner_labels[j] if family.partner_labels else "_nolegend_")
        for mk in family.marks:
            xs, ys = _points(mk.x[j], None if mk.y is None else mk.y[j], n, mu)
            if xs.size:
                ax.plot(xs, ys, mk.marker, ms=mk.size, color=color, ls="none",
                        mfc=color if mk.filled else "none", mew=1.5, label="_nolegend_")
        if family.show_optimum[j] and opt_n is not None:
            ax.plot([opt_n], [opt_mu], "s", ms=optimum_size, mfc="none", mew=1.5, color=color,
                    label=family.optimum_labels[j] if family.optimum_labels else "_nolegend_")


def _proxies(family: _Family, companion_style: str, companion_width: float) -> list[Any]:
    """One black legend proxy per kind of marker: the legend explains each symbol once."""
    from matplotlib.lines import Line2D

    out = []
    if isinstance(family.partner_label, str) and any(p is not None for p in family.partners):
        out.append(Line2D([], [], color="k", ls=companion_style, lw=companion_width,
                          label=family.partner_label))
    if isinstance(family.optimum_label, str) and any(family.show_optimum):
        out.append(Line2D([], [], color="k", marker="s", ls="none", mfc="none", mew=1.5,
                          label=family.optimum_label))
    for mk in family.marks:
        out.append(Line2D([], [], color="k", marker=mk.marker, ls="none",
                          mfc="k" if mk.filled else "none", label=mk.label))
    return out


def _limits(ax: Any, xlim: tuple[float, float] | None,
            ylim: tuple[float, float] | None) -> None:
    if xlim is not None:
        ax.set_xlim(*xlim)
    if ylim is not None:
        ax.set_ylim(*ylim)


def _scales_and_ticks(ax: Any, n0: np.ndarray, xscale: str, yscale: str, xticks: Any) -> None:
    """The scales and x ticks: ``"auto"`` gives an integer abscissa on a linear axis integer
    ticks."""
    ax.set_xscale(xscale)
    ax.set_yscale(yscale)
    if isinstance(xticks, str):
        from matplotlib.ticker import MaxNLocator

        if xscale == "linear" and np.all(n0 == np.round(n0)):
            if n0.size <= _MAX_INTEGER_TICKS:
                ax.set_xticks(n0)
            else:
                # round steps (1, 2, 5, 10 times a power of ten) read best on an n axis
                ax.xaxis.set_major_locator(MaxNLocator(integer=True, steps=[1, 2, 5, 10]))
    elif xticks is not None:
        ax.set_xticks(list(xticks))


def _label_axes(ax: Any, xlabel: str, ylabel: str, title: str | None,
                title_style: Mapping[str, Any]) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title is not None:
        ax.set_title(title, **title_style)


def _legend(ax: Any, legend: Mapping[str, Any] | None, proxies: Sequence[Any]) -> None:
    """The legend of the labelled artists and ``proxies``, as ``legend`` asks.

    ``{"show": False}`` draws none, ``{"below": k}`` puts it under the axes in
    k columns; other keys go to :meth:`~matplotlib.axes.Axes.legend`.
    """
    options = {"fontsize": 8, **(legend or {})}
    below = options.pop("below", None)
    if below is not None:   # under the axes, in columns: room for long labels
        options = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.13), "ncol": below,
                   **options}
    if options.pop("show", True):
        handles, texts = ax.get_legend_handles_labels()
        ax.legend(handles + list(proxies), texts + [p.get_label() for p in proxies], **options)


def evaluate_curves(func: Callable[[Any, Any], Any], x: ArrayLike, params: Sequence[Any], *,
                    scale: float = 1.0) -> dict[Any, Any]:
    r"""Evaluate a family of curves: one curve :math:`y_p(x)` per parameter value p.

    .. math:: y_p = s\, f(x, p), \qquad p \in \text{params},

    e.g. the optimal angle :math:`\phi^*(\rho, q)` of (4.26) over
    :math:`\rho` for q = 1, 2, 3, ... (Fig. 4.7), in degrees with
    :math:`s = 180/\pi`.

    Parameters
    ----------
    func : callable
        Called as ``func(x, p)`` for each p; vectorised over ``x``.
    x : array_like or float
        The abscissae, passed to ``func`` as given.
    params : sequence
        The parameter values, in order (they become the keys).
    scale : float
        A factor applied to every value (a unit conversion); default 1.

    Returns
    -------
    dict
        ``{p: func(x, p) * scale}`` in the order of ``params``; where ``func``
        returns a scalar (a scalar ``x``: one point per curve) the value is a
        Python float ``float(func(x, p)) * scale``.

    Raises
    ------
    StructureError
        If ``func`` is not callable, ``params`` is empty or ``scale`` is not a
        finite number.
    """
    if not callable(func):
        raise StructureError(f"func = {func!r} is not admissible: a callable f(x, p) is needed")
    values = list(params)
    if not values:
        raise StructureError("params = [] is not admissible: at least one parameter value "
                             "is needed")
    if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not np.isfinite(scale):
        raise StructureError(f"scale = {scale!r} is not admissible: a finite number is needed")
    out: dict[Any, Any] = {}
    for p in values:   # one call per curve: each call is vectorised over x
        y = func(x, p)
        out[p] = float(y) * scale if np.ndim(y) == 0 else y * scale
    return out


# The dotted grey guide lines of plot_curves_over, unless a line's style says otherwise.
_GUIDE_STYLE: dict[str, Any] = {"color": "0.4", "ls": ":", "lw": 1}


def _guides(lines: Sequence[float] | Mapping[float, Mapping[str, Any]],
            name: str) -> list[tuple[float, dict[str, Any]]]:
    """(position, style) of each guide line: a sequence of positions or {position: style}."""
    items = (list(lines.items()) if isinstance(lines, Mapping)
             else [(value, {}) for value in lines])
    out = []
    for value, style in items:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(
                value):
            raise StructureError(f"{name} holds {value!r}: a finite position is needed")
        out.append((float(value), {**_GUIDE_STYLE, **style}))
    return out


def plot_curves_over(
    ax: Any, x: ArrayLike, curves: Sequence[ArrayLike], *, labels: Sequence[str],
    colors: Sequence[Any] | None = None, limit: tuple[ArrayLike, str] | None = None,
    points: tuple[ArrayLike, ArrayLike, str] | None = None, point_size: float = 6.0,
    shade: tuple[float, float, str] | None = None,
    hlines: Sequence[float] | Mapping[float, Mapping[str, Any]] = (),
    vlines: Sequence[float] | Mapping[float, Mapping[str, Any]] = (),
    xscale: str = "log", yscale: str = "linear", xlim: tuple[float, float] | None = None,
    ylim: tuple[float, float] | None = None, xlabel: str = "", ylabel: str = "",
    title: str | None = None, legend: Mapping[str, Any] | None = None,
    figsize: tuple[float, float] = (7.0, 4.8),
) -> Any:
    r"""Draw one curve per parameter over a common abscissa, as in Figs. 4.7-4.12.

    In this order: the shaded band ``shade`` (first, so that it lies under
    the curves and heads the legend), the curves in the colours ``C0``,
    ``C1``, ..., the limit curve (black, dashed, e.g. :math:`q \to \infty`),
    the marked points (open black circles), then the guide lines (grey,
    dotted, unless styled) at ``hlines`` and ``vlines``.  The legend lists the
    labelled artists in that order.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Where to draw; None draws on a new figure of size ``figsize`` (inches)
        and lays it out (``tight_layout``) at the end.
    x : array_like
        The common abscissa, e.g. :math:`\rho = r_q/r_0`.
    curves : sequence of array_like
        The ordinates of each curve, each of the shape of ``x``.
    labels : sequence of str
        One legend label per curve.
    colors : sequence, optional
        One matplotlib colour per curve; default ``"C0"``, ``"C1"``, ...
    limit : (array_like, str), optional
        A limit curve over ``x`` and its label, drawn ``"k--"``.
    points : (array_like, array_like, str), optional
        Abscissae, ordinates (either may be a scalar, broadcast against the
        other) and the one label of points marked by open black circles of
        size ``point_size`` (points).
    shade : (float, float, str), optional
        A vertical band ``lo <= x <= hi`` in light grey and its label, e.g.
        the material overlap :math:`\rho \leq e^{-\pi}`.
    hlines, vlines : sequence of float, or mapping of float to style
        Horizontal / vertical guide lines at these positions; a mapping gives
        each one keyword arguments of :meth:`~matplotlib.axes.Axes.axhline`
        (``label``, ``color``, ``ls``, ``lw``) over the dotted grey default.
    xscale, yscale : str
        ``"log"`` or ``"linear"``; the x axis is logarithmic by default.
    xlim, ylim : (float, float), optional
        Axis limits.
    xlabel, ylabel, title : str, optional
        Axis labels and title (the title should cite the book's figure).
    legend : mapping, optional
        Keyword arguments of :meth:`~matplotlib.axes.Axes.legend`
        (``fontsize`` defaults to 9); ``{"show": False}`` draws no legend.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on; ``ax.lines`` begins with the curves, in order.

    Raises
    ------
    StructureError
        If there is no curve, ``labels`` or ``colors`` do not have one entry
        per curve, a curve does not have the shape of ``x``, ``shade`` is not
        ``lo < hi``, or a guide position is not finite.
    """
    xs, ys, names, cols = _curves_over(x, curves, labels, colors, shade)
    rows, columns = _guides(hlines, "hlines"), _guides(vlines, "vlines")
    ax, fresh = _axes_or_new(ax, figsize)
    if shade is not None:
        ax.axvspan(shade[0], shade[1], color="0.88", label=shade[2])
    for y, color, name in zip(ys, cols, names, strict=True):
        ax.plot(xs, y, color=color, label=name)
    _limit_and_points(ax, xs, limit, points, point_size)
    for value, style in rows:
        ax.axhline(value, **style)
    for value, style in columns:
        ax.axvline(value, **style)
    ax.set_xscale(xscale)
    ax.set_yscale(yscale)
    _limits(ax, xlim, ylim)
    _label_axes(ax, xlabel, ylabel, title, {})
    options = {"fontsize": 9, **(legend or {})}
    if options.pop("show", True):
        ax.legend(**options)
    ax.grid(True, which="major", alpha=0.3)
    if fresh:
        ax.figure.tight_layout()
    return ax


def _curves_over(x: ArrayLike, curves: Sequence[ArrayLike], labels: Any, colors: Any,
                 shade: tuple[float, float, str] | None
                 ) -> tuple[np.ndarray, list[np.ndarray], list[Any], list[Any]]:
    """The abscissa, the curves, their labels and colours; refused unless one of each."""
    xs = np.asarray(x, dtype=float)
    ys = [np.asarray(y, dtype=float) for y in curves]
    count = len(ys)
    if count == 0:
        raise StructureError("curves = [] is not admissible: at least one curve is needed")
    names, cols = _labels(labels, count), _colors(colors, count)
    for j, y in enumerate(ys):
        if y.shape != xs.shape:
            raise StructureError(f"curves[{j}] has shape {y.shape}: the shape of x, "
                                 f"{xs.shape}, is needed")
    if shade is not None and not float(shade[0]) < float(shade[1]):
        raise StructureError(f"shade = ({shade[0]!r}, {shade[1]!r}, ...) is not admissible: "
                             "lo < hi is needed")
    return xs, ys, names, cols


def _limit_and_points(ax: Any, xs: np.ndarray, limit: tuple[ArrayLike, str] | None,
                      points: tuple[ArrayLike, ArrayLike, str] | None,
                      point_size: float) -> None:
    """The limit curve (black, dashed) and the marked points (open black circles)."""
    if limit is not None:
        ax.plot(xs, np.asarray(limit[0], dtype=float), "k--", label=limit[1])
    if points is not None:
        px, py = np.broadcast_arrays(np.asarray(points[0], dtype=float),
                                     np.asarray(points[1], dtype=float))
        ax.plot(px, py, "o", mfc="none", mec="k", ms=point_size, label=points[2])
