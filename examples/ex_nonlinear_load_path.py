r"""A prism under a growing lateral load: the load-displacement path and its slack strings.

The regular 3-bar prism of Sec. 3.8 (twist 30 deg, (3.50), force densities
(3.49), book line 2156) with its bottom triangle held in every direction, bars of
stiffness :math:`\kappa = 10^4` N/m and strings of :math:`10^3` N/m (rest lengths
from the prestress by (2.7)), and a lateral load :math:`t\,F` along +x on each of
the three top nodes, F = 10 N, the load factor t growing from 0 to 1 in 50 load
steps (:func:`tenseg.statics.nonlinear_statics`, Newton's method with a line
search on the tangent stiffness (2.5), material plus geometric).  As the top
swings, the windward strings shorten to their rest lengths and go slack one after
the other (Sec. 2.3: a string carries no compression); each slackening softens the
structure, and the load-displacement curve bends away from the linear response
:math:`\mathbf K\mathbf h = \mathbf w` of :func:`tenseg.statics.static_displacements`.

The equilibrium at the full load is checked by a second method, dynamic
relaxation with kinetic damping (Barnes 1999, :mod:`tenseg.formfind.relaxation`),
and the total potential falls along the path (:math:`d\Pi/dt = -\mathbf w^T\mathbf u
< 0`).  Run it to print the slack events and draw the figure::

    .venv/bin/python examples/ex_nonlinear_load_path.py [out.png]
"""

from __future__ import annotations

import functools
import sys
from typing import Any

import numpy as np

from tenseg.formfind.relaxation import dynamic_relaxation
from tenseg.plot import render_figure
from tenseg.statics import static_displacements
from tenseg.statics.nonlinear import nonlinear_statics
from tenseg.topologies import regular_prism

FORCE = 10.0         # N along +x on each top node at load factor 1
STEPS = 50
BARS, STRINGS = 1e4, 1e3   # axial stiffness kappa (N/m)


def loaded_prism() -> tuple[Any, np.ndarray]:
    """The supported prism and its full load W (N)."""
    s = regular_prism(3).with_stiffness(bars=BARS, strings=STRINGS)
    s = s.with_supports([(i, "xyz") for i in range(3)])
    W = np.zeros(s.nodes.shape)
    W[0, 3:] = FORCE
    return s, W


def main(path: str | None = None) -> dict[str, Any]:
    """The path, its slack events and the checks (computed once per process); the figure
    at ``path`` when given."""
    numbers = _numbers()
    if path:
        render_figure(draw, path, numbers)
    return {**numbers}


@functools.cache
def _numbers() -> dict[str, Any]:
    s, W = loaded_prism()
    p = nonlinear_statics(s, loads=W, steps=STEPS)
    names = list(s.bar_names or ()) + list(s.string_names or ())
    events = []
    for a, b in zip(p.states, p.states[1:], strict=False):
        new = sorted(set(b.slack_members.tolist()) - set(a.slack_members.tolist()))
        if new:
            events.append({"load_factor": b.load_factor, "max_displacement": b.max_displacement,
                           "new_slack": [names[k] for k in new]})
    linear = static_displacements(s, loads=W)
    u_lin = float(np.linalg.norm(linear.displacements, axis=0).max())
    dr = dynamic_relaxation(s, loads=W, tol=1e-12)
    return {
        "structure": s, "path": p, "events": events, "linear_max_displacement": u_lin,
        "max_displacement": p.final.max_displacement, "converged": p.converged,
        "iterations": p.iterations, "verdict": p.final.verdict,
        "residual": max(st.residual for st in p.states),
        "energy_falls": bool(np.all(np.diff(p.energies) < 0)),
        "slack_final": [names[k] for k in p.final.slack_members],
        "relaxation_difference": float(np.abs(dr.structure.nodes - p.final.nodes).max()
                                       / p.final.max_displacement),
        "relaxation_steps": dr.iterations,
    }


def draw(out: dict[str, Any]) -> Any:
    """(a) the load-displacement curve (``path.plot()``) against the linear response,
    (b) the final state, members coloured by force (``state.plot()``)."""
    import matplotlib.pyplot as plt

    p = out["path"]
    fig = plt.figure(figsize=(13, 5.2))
    ax = fig.add_subplot(1, 2, 1)
    p.plot(ax)
    u = out["linear_max_displacement"]
    ax.plot([0, u], [0, 1], ":", color="k", lw=1, label=r"linear $\mathbf{K h = w}$")
    for i, e in enumerate(out["events"]):
        ax.annotate(f"t = {e['load_factor']:.2f}: " + ", ".join(e["new_slack"]) + " slack",
                    (e["max_displacement"], e["load_factor"]), textcoords="offset points",
                    xytext=(-30, 40 + 22 * i), fontsize=8, color="C1",
                    arrowprops={"arrowstyle": "->", "color": "C1", "lw": 0.8})
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title(f"(a) prism, {FORCE:g} N on each top node along +x: "
                 f"{p.iterations} Newton iterations")
    ax.grid(alpha=0.3)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    p.final.plot(ax3)
    ax3.set_title(f"(b) at the full load: {p.final.verdict}, "
                  f"slack {', '.join(out['slack_final'])}")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- tests
def test_the_path_passes_the_slackenings_to_the_full_load():
    out = main()
    assert out["converged"] and out["residual"] <= 1e-10
    # two strings go slack, one after the other, and stay slack
    assert [e["new_slack"] for e in out["events"]] == [["st1"], ["sv0"]]
    assert out["slack_final"] == ["st1", "sv0"]
    assert out["energy_falls"] and out["verdict"] == "stable"
    # softer than the linear response once strings are slack
    assert out["max_displacement"] > 1.5 * out["linear_max_displacement"]
    # a second method reaches the same equilibrium
    assert out["relaxation_difference"] <= 1e-8


def test_figure(tmp_path):
    from tenseg.plot.figures import example_figure

    with example_figure(main, draw, tmp_path / "path.png") as (_out, ax):
        assert ax.get_xlabel() == "largest displacement (m)"
        labels = [str(ln.get_label()) for ln in ax.lines]
        assert "slack set changes" in labels and r"linear $\mathbf{K h = w}$" in labels


if __name__ == "__main__":
    r = main(sys.argv[1] if len(sys.argv) > 1 else "nonlinear_load_path.png")
    for e in r["events"]:
        print(f"t = {e['load_factor']:.3f}: {', '.join(e['new_slack'])} slack, largest "
              f"displacement {e['max_displacement']:.4g} m")
    print({k: v for k, v in r.items() if isinstance(v, float | int | bool)})
