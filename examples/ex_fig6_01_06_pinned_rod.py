r"""Example 6.1 (book line 4142): the pinned rod steered by three strings, Figs. 6.1 and 6.3-6.6.

A rod of m = 1 kg and l = 1 m on a ball joint at the origin (:math:`\sigma = 0`,
f = 1/2, J = 1/3), three strings from its free end to anchors at radius 1.2
(ERRATA 26), driven from :math:`\mathbf b(0) = (0, -\sqrt2, 1)/\sqrt3` to
:math:`\mathbf b_d = (1, \sqrt2, \sqrt2)/\sqrt5` by the law of Theorem 6.1 with
:math:`\delta = 0.15`, :math:`\mathbf X_b = \mathbf Y_b = \mathbf I`,
:math:`\mathbf Z_b = \tfrac32\mathbf I`, for 60 s, with the inputs of least 2-, 1- and
infinity-norm of Lemma 6.2, integrated adaptively (DOP853, rtol 1e-9):

- Fig. 6.1: the landscape of :math:`V_\phi(\phi, \dot\phi)` (6.17) with the trajectory of
  a run at :math:`\delta = 0.20` (the caption's value), 2-norm;
- Fig. 6.3: the paths of the rod's end for the three norms (blue, green, red), the rod
  at t = 60 s;
- Figs. 6.4-6.6: per norm, the rod vector (x, y, z blue, green, red; the target dotted,
  :math:`\|\mathbf b\|` dashed), the inputs, the rod force (the multiplier of
  :math:`\|\mathbf b\| = 1`) and V against :math:`V(0)e^{-\delta t}`.

The 1-norm law switches between strings and, most of the time, *slides* between two
of them (their ratios :math:`f_i/\alpha` stay equal); a fixed-step integrator shows
this as chattering, an adaptive one cannot step across it.  The run here uses the
band of 1e-3 (``band=1e-3``): within 0.1 % of the switch the two strings share the
input, which keeps :math:`\mathbf f^T\mathbf u = \alpha` exactly (so V still decays at
the rate :math:`\delta`) at most 0.1 % above the least 1-norm.  Run it to draw the
figures into a folder::

    .venv/bin/python examples/ex_fig6_01_06_pinned_rod.py [folder]
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import Any

import numpy as np

from tenseg.control import B_D_6_1, example_6_1
from tenseg.plot import render_figure

T_END = 60.0           # s (Example 6.1)
DELTA_FIG_6_1 = 0.20   # the caption of Fig. 6.1
NORMS = ("2", "1", "inf")
BAND = {"1": 1e-3, "2": 0.0, "inf": 0.0}
COLORS = {"2": "tab:blue", "1": "tab:green", "inf": "tab:red"}
NAMES = {"2": r"$\|u\|_2$", "1": r"$\|u\|_1$", "inf": r"$\|u\|_\infty$"}
FIGURE_NUMBER = {"2": 4, "1": 5, "inf": 6}
FIGURES = {"2": "fig6_04_pinned_rod_p2.png", "1": "fig6_05_pinned_rod_p1.png",
           "inf": "fig6_06_pinned_rod_pinf.png"}


def main(folder: str | None = None, t: float = T_END) -> dict[str, Any]:
    out = dict(_runs(t))
    if folder:
        where = Path(folder)
        render_figure(draw_landscape, where / "fig6_01_lyapunov_landscape.png", out)
        render_figure(draw_paths, where / "fig6_03_pinned_rod_paths.png", out)
        for norm in NORMS:
            render_figure(draw_data, where / FIGURES[norm], out, norm)
    return out


@functools.cache
def _runs(t: float) -> dict[str, Any]:
    """The three runs of Example 6.1 and the run of Fig. 6.1 (once per process)."""
    problem = example_6_1()
    runs = {norm: problem.run(t=t, norm=norm, band=BAND[norm]) for norm in NORMS}
    landscape = problem.run(t=t, delta=DELTA_FIG_6_1)
    out: dict[str, Any] = {"runs": runs, "landscape": landscape, "t": t}
    for norm, r in runs.items():
        out[f"ratio_{norm}"] = float(r.V[-1] / r.V[0])
        out[f"decay_error_{norm}"] = r.decay_error()
        out[f"b_error_{norm}"] = float(np.linalg.norm(r.rod_vectors[-1, :, 0] - B_D_6_1))
        active = (r.inputs > 1e-12).sum(axis=1)
        out[f"one_string_{norm}"] = float(np.mean(active == 1))
        out[f"switches_{norm}"] = int(np.count_nonzero(np.diff(np.argmax(r.inputs, axis=1))))
    out["expected_ratio"] = float(np.exp(-problem.delta * t))
    return out


def phi_coordinates(r: Any, b_d: np.ndarray = B_D_6_1) -> tuple[np.ndarray, np.ndarray]:
    r""":math:`(\phi, \dot\phi)` of a run: the angle from :math:`\mathbf b_d` (6.15), in which
    :math:`V_b = V_\phi + V_\theta` (6.16)-(6.17)."""
    b = r.states[:, :3]
    bd = r.states[:, 3:6]
    cos = np.clip(b @ b_d, -1.0, 1.0)
    phi = np.arccos(cos)
    sin = np.sqrt(np.maximum(1.0 - cos ** 2, 1e-30))
    return phi, -(bd @ b_d) / sin


def draw_landscape(out: dict[str, Any]) -> Any:
    """Fig. 6.1: contours of V_phi (6.17), alpha = beta = 1, gamma = 3/2, and a trajectory."""
    import matplotlib.pyplot as plt

    al, be, ga = 1.0, 1.0, 1.5
    phi, rate = np.meshgrid(np.linspace(0, np.pi, 241), np.linspace(-1.2, 1.2, 241))
    V = al * (1 - np.cos(phi)) + be * np.sin(phi) * rate + 0.5 * ga * rate ** 2
    fig, ax = plt.subplots(figsize=(7, 5), layout="constrained")
    cs = ax.contour(phi, rate, V, levels=np.linspace(0.05, 2.5, 18), cmap="viridis")
    fig.colorbar(cs, ax=ax, label=r"$V_\phi$")
    r = out["landscape"]
    p, pd = phi_coordinates(r)
    ax.plot(p, pd, color="tab:blue", lw=1.8,
            label=rf"trajectory, $\delta$ = {r.delta:g}, least $\|u\|_2$")
    ax.plot(p[0], pd[0], "o", color="tab:blue", label="t = 0")
    ax.plot(0, 0, "*", ms=12, color="k", label=r"target $\phi = 0$")
    ax.set_xlabel(r"$\phi$ (rad): angle between $\mathbf{b}$ and $\mathbf{b}_d$")
    ax.set_ylabel(r"$\dot\phi$ (rad/s)")
    ax.set_title(r"Fig. 6.1: $V_\phi = \alpha(1 - \cos\phi) + \beta\sin\phi\,\dot\phi + "
                 r"\frac{\gamma}{2}\dot\phi^2$, $\alpha = \beta = 1$, $\gamma = 3/2$")
    ax.legend(loc="upper right")
    return fig


def draw_paths(out: dict[str, Any]) -> Any:
    """Fig. 6.3: the paths of the rod's end for the three norms, the rod at the end."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(7, 6), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    for norm in NORMS:
        r = out["runs"][norm]
        tip = r.nodes[:, :, 1]
        ax.plot(*tip.T, color=COLORS[norm], lw=1.4, label=f"least {NAMES[norm]}")
    last = out["runs"]["2"].nodes[-1]
    ax.plot(*np.column_stack([last[:, 0], last[:, 1]]), color="k", lw=3,
            label=f"rod at t = {out['t']:g} s")
    for a in (2, 3, 4):
        ax.plot(*np.column_stack([last[:, 1], last[:, a]]), color="0.6", lw=0.8)
    ax.scatter(*last[:, 2:], color="k", s=18, label="string anchors (radius 1.2)")
    ax.scatter(*B_D_6_1, marker="*", s=120, color="k", label=r"target $\mathbf{b}_d$")
    every = np.concatenate([out["runs"][n].nodes.transpose(1, 0, 2).reshape(3, -1)
                            for n in NORMS], axis=1)
    ax.set_box_aspect(np.ptp(every, axis=1))  # true proportions
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(r"Fig. 6.3: Example 6.1, $\delta$ = 0.15, the rod's end for three norms")
    ax.legend(loc="upper left", fontsize=8)
    return fig


def draw_data(out: dict[str, Any], norm: str) -> Any:
    """Figs. 6.4-6.6: coordinates, inputs, rod force and V of one norm."""
    import matplotlib.pyplot as plt

    r = out["runs"][norm]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), layout="constrained")
    r.plot("coordinates", axes[0, 0])
    r.plot("inputs", axes[0, 1])
    ax = axes[1, 0]
    ax.plot(r.times, r.rod_forces[:, 0], color="k", label=r"$\lambda$ (rod force, N m)")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(r"$\lambda$ (N m), < 0: compression")
    ax.set_title("rod force (the multiplier of ||b|| = 1)")
    ax.grid(alpha=0.3)
    ax.legend()
    r.plot("lyapunov", axes[1, 1])
    band = f", band {r.band:g}" if r.band else ""
    fig.suptitle(f"Fig. 6.{FIGURE_NUMBER[norm]}: Example 6.1, least "
                 f"{NAMES[norm]}{band}: V(60)/V(0) = {out[f'ratio_{norm}']:.6g} "
                 f"(e^-9 = {out['expected_ratio']:.6g})")
    return fig


# --------------------------------------------------------------------------- tests
def test_figures(tmp_path):
    out = main(str(tmp_path), t=3.0)
    for name in ("fig6_01_lyapunov_landscape.png", "fig6_03_pinned_rod_paths.png",
                 *FIGURES.values()):
        assert (tmp_path / name).stat().st_size > 0
    for norm in NORMS:
        # V(t) = V(0) e^(-delta t) (Theorem 6.1), feasible throughout
        assert out[f"decay_error_{norm}"] < 1e-8
        assert out["runs"][norm].all_feasible
    # p = inf: every active string carries the same force density (Lemma 6.2 (c))
    r = out["runs"]["inf"]
    for u in r.inputs:
        active = u[u > 0]
        np.testing.assert_allclose(active, active[0], rtol=1e-12)


if __name__ == "__main__":
    result = main(sys.argv[1] if len(sys.argv) > 1 else ".")
    print({k: v for k, v in result.items() if isinstance(v, float | int)})
