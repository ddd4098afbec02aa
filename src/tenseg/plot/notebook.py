"""Notebook views: ``Structure._repr_html_``, ``Structure._repr_png_``, ``Result._repr_html_``.

The HTML view is a small summary table (counts and class for a structure;
the result's text summary or its scalar fields for a result) followed by the
picture as an inline base64 PNG.  Pictures are drawn on a bare
:class:`matplotlib.figure.Figure` with the Agg canvas: pyplot never sees the
figure, so no figure is left open and no inline backend shows it twice.
Without matplotlib the views are the table alone, with a line naming the
extra to install in place of the picture; every text is escaped.
"""

from __future__ import annotations

import base64
import dataclasses
import html
import io
import numbers
from typing import Any

import numpy as np

from .._optional import available, install_hint

__all__ = ["result_html", "result_png", "structure_html", "structure_png"]

_DPI = 72
_SIZE = (4.8, 4.0)


#: What the views show in place of the picture without matplotlib.
NO_PICTURE = f"The picture needs matplotlib: {install_hint('plot')}"


def _matplotlib() -> bool:
    return available("matplotlib")  # without it: the table alone


def _no_picture() -> str:
    return "" if _matplotlib() else f"<p><i>{html.escape(NO_PICTURE)}</i></p>"


def _figure() -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=_SIZE, dpi=_DPI)
    FigureCanvasAgg(fig)
    return fig


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=_DPI, bbox_inches="tight")
    return buf.getvalue()


def _img(png: bytes | None, alt: str) -> str:
    if png is None:
        return ""
    data = base64.b64encode(png).decode("ascii")
    return (f'<img src="data:image/png;base64,{data}" alt="{html.escape(alt)}" '
            'style="max-width:100%">')


def _table(title: str, rows: list[tuple[str, str]]) -> str:
    cell = "text-align:left;max-width:24em"
    body = "".join(f'<tr><th style="text-align:left">{html.escape(k)}</th>'
                   f'<td style="{cell}">{html.escape(v)}</td></tr>' for k, v in rows)
    return (f"<table><caption style=\"text-align:left\"><b>{html.escape(title)}</b></caption>"
            f"{body}</table>")


def _view(table: str, picture: str, extra: str = "") -> str:
    cell = "vertical-align:top;padding-right:1em"
    return (f'<div class="tenseg-view"><table><tr><td style="{cell}">{table}{extra}</td>'
            f'<td style="vertical-align:top">{picture}</td></tr></table></div>')


# ------------------------------------------------------------------ structures
def _structure_rows(s: Any) -> list[tuple[str, str]]:
    rows = [("dimension", f"{s.dim}-D"), ("nodes", str(s.n_nodes)), ("bars", str(s.n_bars)),
            ("strings", str(s.n_strings)), ("class k", str(s.class_k))]
    n_fixed = int(np.asarray(s.supports).sum()) + sum(r.fixed.shape[0] for r in s.rollers)
    rows.append(("fixed coordinates", str(n_fixed)))
    if s.loads is not None and np.any(s.loads):
        rows.append(("loaded nodes", str(int(np.count_nonzero(np.linalg.norm(s.loads, axis=0))))))
    if s.force_density is not None:
        f = np.asarray(s.force_density, dtype=float)
        rows.append(("force density (N/m)", f"{f.min():.4g} to {f.max():.4g}"))
    for name in ("stiffness", "sections"):
        if getattr(s, name) is not None:
            rows.append((name, "given"))
    return rows


def structure_png(structure: Any) -> bytes | None:
    """The structure drawn by :func:`tenseg.plot.draw` as PNG bytes (``None`` without matplotlib).

    Coloured by member force when the structure has force densities.
    """
    if not _matplotlib():
        return None
    from .structure import draw

    fig = _figure()
    ax = fig.add_subplot(111, projection="3d" if structure.dim == 3 else None)
    draw(structure, ax, color_by="force" if structure.force_density is not None else None)
    return _png(fig)


def structure_html(structure: Any) -> str:
    """A summary table of the structure and its picture (inline PNG)."""
    table = _table("Structure", _structure_rows(structure))
    png = structure_png(structure)
    return _view(table, _img(png, repr(structure)) if png is not None else _no_picture())


# ------------------------------------------------------------------ results
def _scalar(value: Any) -> str | None:
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return f"{float(value):.6g}"
    if isinstance(value, str):
        return value if len(value) <= 120 else value[:117] + "..."
    return None


def _result_rows(result: Any) -> list[tuple[str, str]]:
    """The scalar fields of a result (numbers, flags, short texts); arrays are left out."""
    rows = []
    for f in dataclasses.fields(result):
        text = _scalar(getattr(result, f.name))
        if text is not None:
            rows.append((f.name, text))
    return rows


def _result_text(result: Any) -> str | None:
    """The result's own text summary (``to_text()`` or ``summary()``), when it has one."""
    for name in ("to_text", "summary"):
        method = getattr(result, name, None)
        if callable(method):
            try:
                text = method()
            except TypeError:  # a summary that needs arguments
                continue
            if isinstance(text, str):
                return text
    return None


def result_png(result: Any) -> bytes | None:
    """The result's default figure (``result.plot()``) as PNG bytes.

    ``None`` without matplotlib or for a result without a figure.
    """
    if not _matplotlib():
        return None
    from .results import has_plot, plot_result, result_projection

    if not has_plot(result):
        return None
    fig = _figure()
    ax = fig.add_subplot(111, projection=result_projection(result))
    plot_result(result, ax=ax)
    return _png(fig)


def result_html(result: Any) -> str:
    """The result's summary (its text, or a table of its scalar fields) and its figure."""
    name = type(result).__name__
    text = _result_text(result)
    if text is not None:
        table = _table(name, [])
        extra = f"<pre>{html.escape(text)}</pre>"
    else:
        table, extra = _table(name, _result_rows(result)), ""
    png = result_png(result)
    if png is not None:
        picture = _img(png, f"{name} figure")
    else:
        from .results import has_plot

        picture = _no_picture() if has_plot(result) else ""
    return _view(table, picture, extra)
