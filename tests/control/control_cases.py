"""Structures and states shared by the control tests."""

from __future__ import annotations

import numpy as np

from tenseg import Structure
from tenseg.dynamics import RodModel, rod_model
from tenseg.topologies import class1_prism, pinned_rod

#: Example 5.8's supports (rod 1 pinned, rod 2 on the xy-plane, rod 3 on the y-axis).
SUPPORTS_5_8 = [(0, "xyz"), (2, "z"), (4, "xz")]


def soft(s: Structure, kappa: float = 10.0) -> Structure:
    """1 kg rods, massless strings of stiffness kappa: rest lengths well conditioned."""
    return s.with_mass(np.r_[np.ones(s.n_bars), np.zeros(s.n_strings)]).with_stiffness(
        bars=1e6, strings=kappa)


def models() -> dict[str, RodModel]:
    """Free, constrained (Example 5.8), mixed-reference, loaded with gravity, pinned rod."""
    prism = soft(class1_prism())
    rng = np.random.default_rng(7)
    return {
        "free": rod_model(prism),
        "constrained": rod_model(prism.with_supports(SUPPORTS_5_8)),
        "off-centre": rod_model(prism, reference=[0.0, 0.3, 1.0]),
        "loads+gravity": rod_model(prism.with_supports([(0, "xyz"), (2, "z")]).with_loads(
            rng.standard_normal((3, 6))), gravity=True),
        "pinned": rod_model(soft(pinned_rod())),
    }


def moving_state(model: RodModel, seed: int, speed: float = 0.3) -> np.ndarray:
    """A displaced state with random velocities that keep the rod lengths."""
    rng = np.random.default_rng(seed)
    x = model.perturbed_state(0.05, seed=seed)
    nq = model.n_coordinates
    x[nq:] = speed * rng.standard_normal(nq)
    return model.project(x)


def one_string_rod() -> tuple[Structure, np.ndarray]:
    """A rod pinned at the origin held by one string to (1.2, 0, 0), and a target.

    The target (the rod along -x, pulled onto the pin by the string) is an
    equilibrium, but from the start (tip at (0.6, 0, 0.8)) the string can only
    pull the wrong way: the law is infeasible at t = 0.
    """
    nodes = np.array([[0.0, 0.6, 1.2], [0.0, 0.0, 0.0], [0.0, 0.8, 0.0]])
    s = soft(Structure(nodes, bars=[[0, 1]], strings=[[2, 1]],
                       supports=[(0, "xyz"), (2, "xyz")]))
    target = nodes.copy()
    target[:, 1] = (-1.0, 0.0, 0.0)
    return s, target
