"""Render the figures of the export guide (docs/export.md) with MuJoCo and matplotlib.

Run from the repository root (MuJoCo's renderer needs an OpenGL context; EGL
works without a display)::

    MUJOCO_GL=egl .venv/bin/python docs/gallery/export/make_export_figures.py

Writes, in ``docs/gallery/export/``:

- ``mujoco_prism.png``: MuJoCo's own rendering of the 3-bar prism exported by
  :func:`tenseg.export.to_mjcf` (rods as capsules, strings as tendons);
- ``mujoco_motion.png``: left, the motion of two nodes of the perturbed free
  prism in MuJoCo and in tenseg's rod model (Chapter 5) from the same state,
  with their difference; right, the exported prism with ``actuated=True``
  when a control shortens its three vertical strings by 10 %: the prism
  settles lower (string damping 2 N s/m).
"""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import mujoco
import numpy as np

from tenseg.dynamics.integrate import RK4, simulate
from tenseg.dynamics.model import rod_model
from tenseg.export import to_mjcf
from tenseg.plot import save_figure
from tenseg.topologies import regular_prism

HERE = os.path.dirname(os.path.abspath(__file__))
DT = 1e-3


def _prism():
    s = regular_prism(3)
    return s.with_stiffness(bars=1e6, strings=100.0).with_mass(np.r_[np.ones(3), np.zeros(9)])


def _site_ids(model: mujoco.MjModel, n: int) -> list[int]:
    return [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"n{i}") for i in range(n)]


def render() -> None:
    s = _prism()
    model = mujoco.MjModel.from_xml_string(to_mjcf(s))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    cam = mujoco.MjvCamera()
    cam.lookat[:] = [0.0, 0.0, 0.5]
    cam.distance, cam.elevation, cam.azimuth = 4.2, -20.0, 60.0
    with mujoco.Renderer(model, 480, 640) as renderer:
        renderer.update_scene(data, camera=cam)
        image = renderer.render()
    fig = plt.figure(figsize=(6.4, 4.8))
    ax = fig.add_axes((0, 0, 1, 1))
    ax.imshow(image)
    ax.set_axis_off()
    save_figure(fig, os.path.join(HERE, "mujoco_prism.png"), dpi=100)
    plt.close(fig)


def motion(ax_nodes, ax_diff) -> None:
    s = _prism()
    rods = rod_model(s)
    x0 = rods.perturbed_state(2e-2, seed=0)
    N0 = rods.nodes(x0)
    moved = rods.structure.replace(force_density=None).with_nodes(N0)
    model = mujoco.MjModel.from_xml_string(to_mjcf(moved, timestep=DT))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)  # site positions of the initial state
    ids = _site_ids(model, s.n_nodes)
    steps, every = 2000, 10
    run = simulate(rods, (0.0, steps * DT), x0, integrator=RK4(DT), save_every=every)
    mj = [data.site_xpos[ids].T.copy()]
    for _ in range(steps // every):
        mujoco.mj_step(model, data, every)
        mj.append(data.site_xpos[ids].T.copy())
    t = np.asarray(run.times)
    mjn = np.array(mj)
    for i, colour in ((0, "tab:blue"), (3, "tab:orange")):
        ax_nodes.plot(t, run.nodes[:, 2, i], color=colour, lw=3, alpha=0.35,
                      label=f"node {i}, tenseg")
        ax_nodes.plot(t, mjn[:, 2, i], color=colour, lw=1, ls="--", label=f"node {i}, MuJoCo")
    ax_nodes.set_xlabel("t (s)")
    ax_nodes.set_ylabel("z (m)")
    ax_nodes.set_title("perturbed free prism: node heights")
    ax_nodes.legend(fontsize=8, loc="center right")
    diff = np.abs(mjn - run.nodes).max(axis=(1, 2))
    ax_diff.semilogy(t[1:], diff[1:], color="k")
    ax_diff.set_xlabel("t (s)")
    ax_diff.set_ylabel("max |MuJoCo - tenseg| (m)")
    ax_diff.set_title("difference of the two RK4 runs")


def actuated(ax) -> None:
    s = _prism()
    model = mujoco.MjModel.from_xml_string(to_mjcf(s, actuated=True, damping=2.0))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("equilibrium").id)
    mujoco.mj_forward(model, data)
    ids = _site_ids(model, s.n_nodes)
    l0 = model.key_ctrl[0].copy()
    vertical = [6, 7, 8]  # strings sv0..sv2 (actuators a6..a8)
    t, height, ctrl = [], [], []
    for k in range(8000):
        now = k * model.opt.timestep
        ramp = np.clip((now - 0.5) / 1.0, 0.0, 1.0)
        data.ctrl[vertical] = l0[vertical] * (1.0 - 0.1 * ramp)
        if k % 20 == 0:
            z = data.site_xpos[ids, 2]
            t.append(now)
            height.append(z[3:].mean() - z[:3].mean())
            ctrl.append(data.ctrl[6] / l0[6])
        mujoco.mj_step(model, data)
    ax.plot(t, height, color="tab:green", label="prism height")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("height (m)")
    ax.set_title("actuated: vertical strings' rest length\n-10 % from t = 0.5 to 1.5 s")
    twin = ax.twinx()
    twin.plot(t, ctrl, color="tab:red", ls=":", label="data.ctrl / l0 (vertical)")
    twin.set_ylabel("rest length / initial", color="tab:red")
    lines = ax.get_lines() + twin.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="upper right")


def main() -> None:
    render()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    motion(axes[0], axes[1])
    actuated(axes[2])
    fig.tight_layout()
    save_figure(fig, os.path.join(HERE, "mujoco_motion.png"))
    plt.close(fig)


if __name__ == "__main__":
    main()
