"""The colours of members, supports and loads: one table for every picture.

The matplotlib drawings (:func:`tenseg.plot.draw`), the interactive view
(:mod:`tenseg.view.interactive`) and the MuJoCo model
(:func:`tenseg.export.mjcf.to_mjcf`) all read these, so that a bar is dark
red and a string blue wherever it is shown.  The module imports nothing, so
the exporters use it without loading matplotlib or plotly.
"""

from __future__ import annotations

__all__ = ["BAR_COLOR", "LOAD_COLOR", "MEMBER_COLORS", "SLACK_COLOR", "STRING_COLOR",
           "SUPPORT_COLOR", "rgba_text"]

#: Bars (compression members): dark red.
BAR_COLOR = "#8b1a1a"
#: Strings (tension members): blue.
STRING_COLOR = "#1f5fbf"
#: Slack strings (force density <= 0): grey.
SLACK_COLOR = "#9a9a9a"
#: Supported nodes: green.
SUPPORT_COLOR = "#2e7d32"
#: External loads: orange (matplotlib's "darkorange").
LOAD_COLOR = "#ff8c00"

#: Member colour by kind.
MEMBER_COLORS = {"bar": BAR_COLOR, "string": STRING_COLOR, "slack": SLACK_COLOR}


def rgba_text(color: str, alpha: float = 1.0) -> str:
    """A ``"#rrggbb"`` colour as the four numbers of an MJCF ``rgba`` attribute.

    >>> rgba_text(BAR_COLOR)
    '0.545 0.102 0.102 1'
    """
    rgb = [int(color[k:k + 2], 16) / 255 for k in (1, 3, 5)]
    return " ".join(f"{v:.3g}" for v in (*rgb, alpha))
