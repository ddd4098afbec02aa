"""Modal vectors drawn on the structure, as the book's Figs. 2.5-2.7 (matplotlib, lazily).

A modal vector :math:`\\mathbf h` of the stiffness matrix (Sec. 2.5.1,
:math:`\\mathbf K\\mathbf h = \\xi\\mathbf h`) is a nodal displacement
:math:`\\mathbf H` with :math:`\\operatorname{vec}\\mathbf H = \\mathbf h`.
:func:`draw_mode` draws the undeformed structure faintly and
:math:`\\mathbf N + c\\,\\mathbf H` on top, the magnification :math:`c` stated
in the legend; :func:`draw_modes` puts several modes side by side, one panel
each, as the book does for the planar cross.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .._colors import LOAD_COLOR
from ..errors import StructureError
from ..structure import Structure
from .structure import default_scale, draw_displacement, scale_text

__all__ = ["draw_mode", "draw_modes", "mode_displacement"]


def mode_displacement(structure: Structure, vector: Any) -> np.ndarray:
    """A modal vector as the nodal displacement ``H`` (d, n).

    ``vector`` may be ``H`` itself (d, n), :math:`\\operatorname{vec}\\mathbf H`
    (d n entries, node by node) or a vector on the free coordinates
    (``structure.n_free`` entries, expanded with zeros along the fixed
    directions, :meth:`Structure.expand`).

    Raises
    ------
    StructureError
        For any other shape, or entries that are not finite.
    """
    v = np.asarray(vector, dtype=float)
    d, n = structure.nodes.shape
    if v.shape == (d, n):
        H = v
    elif v.ndim == 1 and v.size == d * n:
        H = v.reshape(n, d).T
    elif v.ndim == 1 and v.size == structure.n_free:
        H = structure.expand(v)
    else:
        raise StructureError(f"a modal vector of shape {v.shape} does not fit this structure: "
                             f"give H ({d}, {n}), vec(H) ({d * n},) or the free coordinates "
                             f"({structure.n_free},)")
    if not np.all(np.isfinite(H)):
        raise StructureError("the modal vector has entries that are not finite (nan or inf)")
    return np.asarray(H)


def draw_mode(structure: Structure, vector: Any, ax: Any = None, *, scale: float | None = None,
              title: str | None = None, label: str | None = None, arrows: bool = False) -> Any:
    """Draw the undeformed structure faintly and the one displaced along a modal vector.

    Parameters
    ----------
    structure : Structure
    vector : array_like
        The modal vector: ``H`` (d, n), ``vec(H)`` or on the free coordinates
        (see :func:`mode_displacement`).
    ax : matplotlib axes, optional
        2-D for a planar structure, 3-D for a spatial one; new when omitted.
    scale : float, optional
        Magnification ``c`` of the displacement; by default the largest nodal
        displacement is drawn as 15 % of the structure's size.  The legend
        states it: ``"displacement x 0.51"``.
    title, label : str, optional
        Axes title; ``label`` goes before the scale in the legend.
    arrows : bool
        Also draw the nodal displacements ``c H`` as arrows from the
        undeformed nodes (as in the book's figures).

    Returns
    -------
    matplotlib axes
    """
    H = mode_displacement(structure, vector)
    if scale is None:
        scale = default_scale(structure, H)
    ax = draw_displacement(structure, H, ax, scale=scale, title=title, label=label)
    if arrows:
        N, V = structure.nodes, scale * H
        moving = np.flatnonzero(np.linalg.norm(V, axis=0) > 1e-9 * np.abs(V).max(initial=0.0))
        if moving.size:
            if structure.dim == 3:
                ax.quiver(*N[:, moving], *V[:, moving], color=LOAD_COLOR, linewidth=1.0,
                          arrow_length_ratio=0.2)
            else:
                ax.quiver(*N[:, moving], *V[:, moving], color=LOAD_COLOR, angles="xy",
                          scale_units="xy", scale=1, width=0.005, zorder=5)
    return ax


def draw_modes(structure: Structure, vectors: Sequence[Any], titles: Sequence[str] | None = None,
               *, scale: float | None = None, columns: int = 4, arrows: bool = True,
               size: float = 2.6, title: str | None = None) -> Any:
    """One panel per modal vector (a figure like the book's Figs. 2.5 and 2.6).

    Every panel uses the same ``scale`` (by default each mode its own, so
    that each fills its panel); every panel's title states the one it uses.
    ``title`` goes above all panels.

    Returns
    -------
    matplotlib Figure
    """
    from .._optional import require

    plt = require("matplotlib.pyplot", "plot", "tenseg.plot")

    k = len(vectors)
    if k == 0:
        raise StructureError("no modal vectors to draw")
    if titles is not None and len(titles) != k:
        raise StructureError(f"{len(titles)} titles for {k} modal vectors")
    cols = min(columns, k)
    rows = -(-k // cols)
    fig = plt.figure(figsize=(size * cols, size * rows + 0.3))
    for j, v in enumerate(vectors):
        ax = fig.add_subplot(rows, cols, j + 1,
                             projection="3d" if structure.dim == 3 else None)
        H = mode_displacement(structure, v)
        c = default_scale(structure, H) if scale is None else scale
        head = "" if titles is None else f"{titles[j]}\n"
        draw_mode(structure, H, ax, scale=c, arrows=arrows, title=head + scale_text(c))
        ax.title.set_fontsize(8)
        legend = ax.get_legend()
        if legend is not None:  # the title states the scale; a legend would hide the shape
            legend.remove()
        if structure.dim == 2:
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_xlabel("")
            ax.set_ylabel("")
    if title is not None:
        fig.suptitle(title, fontsize=10)
    top = 1.0 if title is None else 1.0 - 0.35 / fig.get_figheight()  # room for the title
    fig.tight_layout(rect=(0.0, 0.0, 1.0, top))
    return fig
