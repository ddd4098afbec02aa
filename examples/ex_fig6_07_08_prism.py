r"""Example 6.2 (book line 4195): the constrained prism from height 0.8 to 0.6 m, Figs. 6.7-6.8.

The class-1 prism of Example 5.4 (three 1 kg, 1 m rods) with the constraints of
Example 5.8 (rod 1's bottom pinned at the origin, rod 2's on the xy-plane,
rod 3's on the y-axis), driven by the law of Theorem 6.1 with :math:`\delta = 1`,
:math:`\mathbf X = \mathbf Y = \mathbf I`, :math:`\mathbf Z = \tfrac32\mathbf I` for every
block (:math:`\mathbf Y_r = \mathbf I`, which the book does not give, ERRATA 27) and
the inputs of least 2-norm, for 10 s, from the exact 30-degree-twist minimal
prism of height 0.8 to the one of height 0.6 (the printed 4-decimal vectors
are their roundings, ERRATA 27), with the 12 strings of Example 5.4 (ERRATA 23)
and with the 9 of the printed connectivity:

- Fig. 6.7: the paths of the nodes (blue) and the rods at 10 s (black; grey at 0 s),
  12 strings;
- Fig. 6.8: the rod vectors, the error norms :math:`\|\mathbf e_{\mathbf b_j}\|` (solid)
  and :math:`\|\mathbf e_{\mathbf r_j}\|` (dashed), the inputs and V, for 12 and for 9
  strings;
- the 9-string transient: near t = 6.1 s the 9-string inputs peak and the motion
  stiffens; the adaptive integrator (DOP853, rtol 1e-9) shortens its steps there
  and V keeps decaying as :math:`e^{-t}`, while RK4 at dt = 1e-3 s loses the decay
  (ERRATA 27).

Run it to draw the figures into a folder (about two minutes: the 9-string
adaptive run takes the longest)::

    .venv/bin/python examples/ex_fig6_07_08_prism.py [folder]
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import Any

import numpy as np

from tenseg.control import example_6_2
from tenseg.dynamics import RK4
from tenseg.plot import render_figure

T_END = 10.0           # s (Example 6.2)
RK4_DT = 1e-3          # s: the step at which RK4 loses the 9-string decay (ERRATA 27)
TOPS = (1, 3, 5)       # 0-based: the top nodes n2, n4, n6


def main(folder: str | None = None, t: float = T_END, strings: tuple[int, ...] = (12, 9),
         fixed_step: bool = True) -> dict[str, Any]:
    out = dict(_runs(t, strings, fixed_step))
    if folder:
        where = Path(folder)
        render_figure(draw_paths, where / "fig6_07_prism_paths.png", out)
        for n in strings:
            render_figure(draw_data, where / f"fig6_08_prism_{n}_strings.png", out, n)
        if 9 in strings and fixed_step:
            render_figure(draw_transient, where / "fig6_08_prism_9_transient.png", out)
    return out


@functools.cache
def _runs(t: float, strings: tuple[int, ...], fixed_step: bool) -> dict[str, Any]:
    """The adaptive runs of each string set, and RK4 on the 9 strings (once per process)."""
    out: dict[str, Any] = {"t": t, "strings": strings}
    for n in strings:
        r = example_6_2(n).run(t=t)
        out[n] = r
        out[f"ratio_{n}"] = float(r.V[-1] / r.V[0])
        out[f"decay_error_{n}"] = r.decay_error()
        out[f"heights_{n}"] = r.nodes[-1, 2, list(TOPS)].copy()
        out[f"min_u_{n}"] = float(r.inputs.min())
        out[f"max_u_{n}"] = float(r.inputs.max())
        out[f"t_max_u_{n}"] = float(r.times[int(np.argmax(r.inputs.max(axis=1)))])
    if 9 in strings and fixed_step:
        r = example_6_2(9).run(t=t, integrator=RK4(RK4_DT), save_every=10)
        out["rk4_9"] = r
        out["ratio_rk4_9"] = float(r.V[-1] / r.V[0])
    out["expected_ratio"] = float(np.exp(-t))
    return out


def draw_paths(out: dict[str, Any]) -> Any:
    """Fig. 6.7: node paths (blue), rods at the end (black) and at the start (grey)."""
    import matplotlib.pyplot as plt

    r = out[out["strings"][0]]
    fig = plt.figure(figsize=(7, 6.5), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    for i in range(r.nodes.shape[2]):
        ax.plot(*r.nodes[:, :, i].T, color="tab:blue", lw=1.2,
                label="node paths" if i == 0 else None)
    for j, (a, b) in enumerate(((0, 1), (2, 3), (4, 5))):
        for k, (color, lw) in ((0, ("0.6", 2)), (-1, ("k", 3))):
            seg = r.nodes[k][:, [a, b]]
            label = (("rods at t = 0" if k == 0 else f"rods at t = {out['t']:g} s")
                     if j == 0 else None)
            ax.plot(*seg, color=color, lw=lw, label=label)
    # true proportions (1 m rods look 1 m long), seen from between the rods
    ax.set_box_aspect(np.ptp(r.nodes.transpose(1, 0, 2).reshape(3, -1), axis=1))
    ax.view_init(elev=18, azim=-100)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    h = out[f"heights_{out['strings'][0]}"]
    ax.set_title(f"Fig. 6.7: Example 6.2, {out['strings'][0]} strings, height 0.8 -> "
                 f"{h.mean():.4f} m")
    ax.legend(loc="upper left")
    return fig


def draw_data(out: dict[str, Any], n: int) -> Any:
    """Fig. 6.8: rod vectors, error norms, inputs and V of one string set."""
    import matplotlib.pyplot as plt

    r = out[n]
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), layout="constrained")
    r.plot("coordinates", axes[0, 0])
    r.plot("error", axes[0, 1])
    r.plot("inputs", axes[1, 0])
    r.plot("lyapunov", axes[1, 1])
    h = out[f"heights_{n}"]
    fig.suptitle(f"Fig. 6.8: Example 6.2, {n} strings, least ||u||_2: V(10)/V(0) = "
                 f"{out[f'ratio_{n}']:.6g} (e^-10 = {out['expected_ratio']:.6g}); top nodes "
                 f"at z = {', '.join(f'{v:.4f}' for v in h)} m")
    return fig


def draw_transient(out: dict[str, Any]) -> Any:
    """The 9-string transient: the inputs, the adaptive steps, V of adaptive and RK4."""
    import matplotlib.pyplot as plt

    r, rk = out[9], out["rk4_9"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True, layout="constrained")
    axes[0].plot(r.times, r.inputs.max(axis=1), color="k", label="largest input")
    axes[0].set_ylabel("max_i u_i (N/m)")
    axes[0].legend()
    axes[1].semilogy(r.times[1:], np.diff(r.times), color="tab:purple",
                     label=f"adaptive steps ({r.steps})")
    axes[1].set_ylabel("step (s)")
    axes[1].legend()
    axes[2].semilogy(r.times, r.V, color="k", lw=2, label="V, adaptive (DOP853)")
    axes[2].semilogy(rk.times, rk.V, color="tab:red", label=f"V, RK4 dt = {RK4_DT:g} s")
    axes[2].semilogy(r.times, r.V_expected, "--", color="tab:orange", label="V(0) e^(-t)")
    axes[2].set_xlabel("time t (s)")
    axes[2].set_ylabel("V")
    axes[2].legend()
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(f"Example 6.2, 9 strings: the stiff transient near t = {out['t_max_u_9']:.2f} s "
                 f"(ERRATA 27): V(10)/V(0) = {out['ratio_9']:.4g} adaptive, "
                 f"{out['ratio_rk4_9']:.4g} RK4 (e^-10 = {out['expected_ratio']:.4g})")
    return fig


# --------------------------------------------------------------------------- tests
def test_figures(tmp_path):
    out = main(str(tmp_path), t=1.0, strings=(12,), fixed_step=False)
    assert (tmp_path / "fig6_07_prism_paths.png").stat().st_size > 0
    assert (tmp_path / "fig6_08_prism_12_strings.png").stat().st_size > 0
    assert out["decay_error_12"] < 1e-8 and out["min_u_12"] >= 0
    assert out[12].all_feasible


if __name__ == "__main__":
    result = main(sys.argv[1] if len(sys.argv) > 1 else ".")
    print({k: v if not isinstance(v, np.ndarray) else v.tolist() for k, v in result.items()
           if isinstance(v, float | int | np.ndarray)})
