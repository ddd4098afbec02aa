"""Figures of form-finding and nonlinear statics results (matplotlib, imported when drawing).

* :func:`plot_form_finding`: the found shape, its residual and iterations in the title;
* :func:`plot_nonlinear_state`: one equilibrium of a load path, members coloured by
  force, slack strings grey;
* :func:`plot_nonlinear_path`: the load-displacement curve (load factor over the
  largest displacement), with the limit point and the slackenings marked.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..formfind.result import FormFindingResult
from ..statics.nonlinear_result import NonlinearPath, NonlinearState
from .structure import draw

__all__ = ["plot_form_finding", "plot_nonlinear_path", "plot_nonlinear_state"]


def plot_form_finding(result: FormFindingResult, ax: Any = None) -> Any:
    """The shape found by ``result`` (``tenseg.formfind``), coloured by force."""
    word = "converged" if result.converged else "not converged"
    return draw(result.structure, ax=ax, color_by="force",
                title=f"{result.method}: {word}, {result.iterations} iterations, "
                      f"residual {result.residual:.2g}")


def plot_nonlinear_state(state: NonlinearState, ax: Any = None) -> Any:
    """One state of a nonlinear path, members coloured by force."""
    slack = f", {state.slack_members.size} slack" if state.slack_members.size else ""
    return draw(state.structure, ax=ax, color_by="force",
                title=f"load factor {state.load_factor:.4g}: {state.verdict}{slack}")


def plot_nonlinear_path(path: NonlinearPath, ax: Any = None) -> Any:
    """The load factor over the largest nodal displacement along the path."""
    if ax is None:
        from .._optional import require

        plt = require("matplotlib.pyplot", "plot", "tenseg.plot")
        _, ax = plt.subplots(figsize=(6.4, 4.2))
    u, t = path.max_displacements, path.load_factors
    ax.plot(u, t, "o-", ms=3, lw=1.2, color="C0", label=path.method)
    slack = np.array([st.slack_members.size for st in path.states])
    change = np.flatnonzero(np.diff(slack) != 0) + 1
    if change.size:
        ax.plot(u[change], t[change], "s", color="C1", ms=6,
                label="slack set changes")
    if path.limit_point and np.isfinite(path.limit_load_factor):
        ax.axhline(path.limit_load_factor, color="C3", ls="--", lw=1,
                   label=f"limit load factor {path.limit_load_factor:.6g}")
    ax.set_xlabel("largest displacement (m)")
    ax.set_ylabel("load factor t")
    ax.set_title(("reached the full load" if path.converged else "stopped") +
                 f": {path.iterations} Newton iterations")
    ax.legend(fontsize=8)
    return ax
