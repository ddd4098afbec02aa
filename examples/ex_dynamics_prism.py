r"""Motion of the class-1 prism of Example 5.4 (Fig. 5.3, book line 3596): trajectory and energy.

The prism of Fig. 5.3 (3 rods, 12 strings; the three diagonals carry no
self-stress, ERRATA 23) with the force densities of (3.66) scaled to a bar
force density of 1000 N/m, steel rods (radius 10 mm) and steel strings
(radius 1 mm, the model's documented defaults).  Every node is displaced by
a reproducible random amount of relative size 5e-5 (rod lengths kept), and
the rods are released at rest, without gravity:

- undamped, the motion is an oscillation about the prestressed
  configuration (Theorem 5.1, (5.37), RK4 with dt = 1e-4 s): kinetic and
  string energy trade places and their sum stays constant up to the
  integration error; the diagonals, unstressed in equilibrium, go slack
  and taut again (5.18);
- with linear string damping c = 200 N s/m (active only while a string is
  taut) the prism settles back to a prestressed equilibrium: the kinetic
  energy decays and the total energy falls to the string energy of the
  equilibrium configuration.

The figure: (a) the prism with the paths of its nodes (displacements
magnified), (b) the displacement of the top of rod 1 (book node
:math:`\mathbf n_2`), (c) the energies.  Run it to draw the figure::

    .venv/bin/python examples/ex_dynamics_prism.py [out.png]
"""

from __future__ import annotations

import functools
import sys
from typing import Any

import numpy as np

from tenseg.dynamics.integrate import RK4, simulate
from tenseg.dynamics.model import rod_model
from tenseg.plot import render_figure
from tenseg.topologies import class1_prism

LAMBDA = 1000.0      # bar force density (N/m) of the prestress (3.66)
EPS = 5e-5           # relative size of the initial displacement
SEED = 0
DT = 1e-4            # s
T_END = 0.1          # s, undamped
T_DAMPED = 0.4       # s, damped: the soft (prestress-stabilised) mode settles last
DAMPING = 200.0      # N s/m
SAVE_EVERY = 1       # undamped: every step (the fastest period is about 2 ms)
SAVE_DAMPED = 4
NODE = 1             # 0-based: the top of rod 1, the book's n_2
MAGNIFY = 1000.0     # of the node paths in panel (a)


def main(path: str | None = None) -> dict[str, Any]:
    out = dict(_runs())
    if path:
        render_figure(draw, path, out)
    return out


@functools.cache
def _runs() -> dict[str, Any]:
    """The two simulations (run once per process: the tests share them)."""
    s = class1_prism(lambda_=LAMBDA)
    free = rod_model(s)
    damped = rod_model(s, damping=DAMPING)
    x0 = free.perturbed_state(EPS, seed=SEED)
    rk4 = RK4(DT)
    undamped_run = simulate(free, T_END, x0, integrator=rk4, save_every=SAVE_EVERY)
    damped_run = simulate(damped, T_DAMPED, x0, integrator=rk4, save_every=SAVE_DAMPED)
    rest = free.energy(free.initial_state())
    out = {
        "structure": s, "undamped": undamped_run, "damped": damped_run,
        "equilibrium_string_energy": float(rest.strings),
        "initial_energy": float(undamped_run.energy[0, 3]),
        "undamped_drift": float(undamped_run.energy_drift()),
        "damped_final_energy": float(damped_run.energy[-1, 3]),
        "damped_final_kinetic": float(damped_run.energy[-1, 0]),
        "max_unit_error": float(max(undamped_run.unit_error.max(), damped_run.unit_error.max())),
        "slack_events": int(undamped_run.slack_events),
        "notes": free.notes,
    }
    return out


def _pairwise(nodes: np.ndarray) -> np.ndarray:
    """Distances between all node pairs: unchanged by a rigid motion."""
    return np.linalg.norm(nodes[:, :, None] - nodes[:, None, :], axis=0)


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    from tenseg.plot import draw as draw_structure

    s, und, dam = out["structure"], out["undamped"], out["damped"]
    fig = plt.figure(figsize=(14, 10))
    ax3 = fig.add_subplot(2, 2, 1, projection="3d")
    ax_d = fig.add_subplot(2, 2, 2)
    ax_e = fig.add_subplot(2, 2, 3)
    ax_l = fig.add_subplot(2, 2, 4)
    # (a) the prism and its node paths, displacements magnified
    draw_structure(s, ax3, nodes=und.nodes[0], alpha=0.5)
    n0 = und.nodes[0]
    for i in range(s.n_nodes):
        path = n0[:, i, None] + MAGNIFY * (und.nodes[:, :, i].T - n0[:, i, None])
        ax3.plot(*path, lw=0.8, color="tab:green",
                 label=f"node paths (undamped), displacement x {MAGNIFY:g}" if i == 0 else None)
    ax3.plot(*n0[:, NODE, None], "o", ms=9, mfc="none", mec="tab:purple", mew=2,
             label=r"$\mathbf{n}_2$ (panel b)")
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    ax3.set_title("(a) prism of Fig. 5.3 (Ex. 5.4), node paths")
    ax3.legend(loc="upper left", bbox_to_anchor=(0.0, 0.96), fontsize=8)
    # (b) the displacement of one node
    for run, style, name in ((und, "-", "undamped"), (dam, "--", f"c = {DAMPING:g} N s/m")):
        u = 1e6 * (run.nodes[:, :, NODE] - run.nodes[0, :, NODE])
        for c, axis in enumerate("xyz"):
            ax_d.plot(1e3 * run.times, u[:, c], style, color=f"C{c}",
                      label=f"{axis}, {name}")
    ax_d.set_xlabel("t (ms)")
    ax_d.set_ylabel(r"$\mathbf{n}_2(t) - \mathbf{n}_2(0)$ ($\mu$m)")
    ax_d.set_title(r"(b) displacement of $\mathbf{n}_2$ (top of rod 1)")
    ax_d.legend(fontsize=8, ncol=2)
    ax_d.grid(alpha=0.3)
    # (c) the undamped energies, above the string energy of the equilibrium (which is
    # 100 times the energy of the motion: the exchange would not show on an absolute scale)
    v_eq = out["equilibrium_string_energy"]
    t_u, t_d = 1e3 * und.times, 1e3 * dam.times
    ax_e.plot(t_u, 1e3 * und.energy[:, 0], color="tab:orange", label="kinetic T")
    ax_e.plot(t_u, 1e3 * (und.energy[:, 1] - v_eq), color="tab:blue",
              label=r"string potential $V_s - V_{s,eq}$")
    ax_e.plot(t_u, 1e3 * (und.energy[:, 3] - v_eq), color="k", lw=2,
              label=r"total $E - V_{s,eq}$, undamped")
    ax_e.set_xlim(0, 1e3 * T_END / 4)
    ax_e.set_xlabel("t (ms)")
    ax_e.set_ylabel(f"energy above $V_{{s,eq}}$ = {v_eq:.4g} J (mJ)")
    ax_e.set_title(f"(c) undamped: energy exchange, drift {out['undamped_drift']:.1e} "
                   f"(RK4, dt = {DT:g} s)")
    ax_e.legend(fontsize=8, loc="upper right")
    ax_e.grid(alpha=0.3)
    # (d) the damped run settles: energy above the equilibrium on a log scale
    ax_l.semilogy(t_u, 1e3 * np.maximum(und.energy[:, 3] - v_eq, 1e-12), color="k", lw=2,
                  label=r"total $E - V_{s,eq}$, undamped")
    ax_l.semilogy(t_d, 1e3 * np.maximum(dam.energy[:, 3] - v_eq, 1e-12), "--",
                  color="tab:red", label=f"total $E - V_{{s,eq}}$, c = {DAMPING:g} N s/m")
    ax_l.semilogy(t_d, 1e3 * np.maximum(dam.energy[:, 0], 1e-12), ":", color="tab:orange",
                  label=f"kinetic T, c = {DAMPING:g} N s/m")
    ax_l.set_ylim(1e-7, 30)
    ax_l.set_xlabel("t (ms)")
    ax_l.set_ylabel("energy above the equilibrium (mJ)")
    ax_l.set_title("(d) damped (taut strings only): settles to the prestressed equilibrium")
    ax_l.legend(fontsize=8, loc="upper right")
    ax_l.grid(alpha=0.3, which="both")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- tests
def test_undamped_motion_conserves_energy():
    out = main()
    # Undamped strings are conservative (slack or taut), so the total energy is constant;
    # what changes is RK4's error (O(dt^4) between slack switches, a little more at each
    # switch of a diagonal, whose force has a kink at l0): 1e-4 of the energy in motion.
    assert out["undamped_drift"] < 1e-4
    # the rod-length constraint (5.6) holds without projection
    assert out["max_unit_error"] < 1e-9
    # the unstressed diagonals go slack and taut (zero-strings of Example 5.4, ERRATA 23)
    assert out["slack_events"] > 0
    und = out["undamped"]
    # the energy of the motion (above the equilibrium) really moves between T and V_s
    above = out["initial_energy"] - out["equilibrium_string_energy"]
    assert und.energy[:, 0].max() > 0.5 * above


def test_damped_prism_settles_to_the_prestressed_equilibrium():
    out = main()
    dam, und = out["damped"], out["undamped"]
    above_0 = out["initial_energy"] - out["equilibrium_string_energy"]
    above_1 = out["damped_final_energy"] - out["equilibrium_string_energy"]
    # at rest again: the energy above the equilibrium has fallen 1000-fold in 0.4 s, and the
    # kinetic energy is 1e-5 of the energy the undamped motion carries
    assert 0 < above_1 < 1e-3 * above_0
    assert out["damped_final_kinetic"] < 1e-5 * und.energy[:, 0].max()
    # the shape is the structure's again (node distances, blind to a rigid motion): within
    # 20 % of the initial displacement, what is left being the prestress-stabilised
    # mechanism, the slowest and least damped mode (see the module notes)
    s = out["structure"]
    shape = np.abs(_pairwise(dam.nodes[-1]) - _pairwise(s.nodes)).max()
    start = np.abs(_pairwise(dam.nodes[0]) - _pairwise(s.nodes)).max()
    assert shape < 0.2 * start


def test_figure(tmp_path):
    from tenseg.plot.figures import example_figure

    with example_figure(main, draw, tmp_path / "prism.png") as (_out, ax):
        fig = ax.figure
        assert len(fig.axes) == 4
        labels = [str(ln.get_label()) for ln in fig.axes[2].lines]
        assert labels == ["kinetic T", r"string potential $V_s - V_{s,eq}$",
                          r"total $E - V_{s,eq}$, undamped"]
        labels = [str(ln.get_label()) for ln in fig.axes[3].lines]
        assert len(labels) == 3 and "c = 200 N s/m" in labels[1]
        assert fig.axes[3].get_yscale() == "log"
        assert len(fig.axes[1].lines) == 6          # x, y, z undamped and damped
        assert "Fig. 5.3" in fig.axes[0].get_title()


if __name__ == "__main__":
    r = main(sys.argv[1] if len(sys.argv) > 1 else "dynamics_prism.png")
    print({k: v for k, v in r.items() if isinstance(v, float | int)})
