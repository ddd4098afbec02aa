"""What a drawn displaced shape must contain (helpers for the tests of ``.plot()``)."""

from __future__ import annotations

from typing import Any

import numpy as np

import tenseg

__all__ = ["check_displacement_plot"]


def check_displacement_plot(ax: Any, s: tenseg.Structure, H: np.ndarray,
                            title: str | None = None) -> np.ndarray:
    """Assert that ``ax`` shows ``s`` faintly and displaced by ``H`` (d, n) on top, at the
    documented default scale (largest nodal displacement 15 % of the structure's size),
    the scale stated in the legend.

    Returns the displaced nodes.
    """
    N = s.nodes
    H = np.asarray(H, dtype=float)
    assert np.abs(H).max() > 0, "a zero displacement draws nothing to check"
    moved = N + 0.15 * np.ptp(N, axis=1).max() / np.abs(H).max() * H
    # one draw: strings, bars, nodes, and the supports when there are any
    per_draw = int(s.n_strings > 0) + int(s.n_bars > 0) + 1 + int(s.supports.any())
    assert len(ax.collections) == 2 * per_draw
    faint, shown = ax.collections[:per_draw], ax.collections[per_draw:]
    assert [c.get_alpha() for c in faint[:2]] == [0.25, 0.25]
    if s.dim == 2:
        np.testing.assert_allclose(shown[2].get_offsets(), moved.T, atol=1e-12)
        np.testing.assert_allclose(faint[2].get_offsets(), N.T, atol=1e-12)
        bars = np.array(shown[1].get_segments())
        np.testing.assert_allclose(bars[:, 0], moved[:, s.bars[:, 0]].T, atol=1e-12)
        np.testing.assert_allclose(bars[:, 1], moved[:, s.bars[:, 1]].T, atol=1e-12)
    limits = [ax.get_xlim(), ax.get_ylim()] + ([ax.get_zlim()] if s.dim == 3 else [])
    points = np.hstack([N, moved])
    for (lo, hi), x in zip(limits, points, strict=True):
        assert lo < x.min() and x.max() < hi, "the frame cuts the drawing"
    if title is not None:
        assert ax.get_title() == title
    scale = 0.15 * np.ptp(N, axis=1).max() / np.abs(H).max()
    shown_texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert shown_texts[-1].endswith(f"displacement x {scale:.3g}"), "the scale is not stated"
    return moved
