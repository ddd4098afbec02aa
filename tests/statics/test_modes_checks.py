"""Modes (tenseg.statics.modal): what the drawn spectrum and mode shapes contain."""

from __future__ import annotations

import matplotlib
import numpy as np

from plot_checks import check_displacement_plot
from tenseg.statics.modal import modes
from tenseg.topologies import planar_cross, prism_tower

matplotlib.use("Agg")


def test_plot_of_the_spectrum_and_of_a_mode():
    """Example 2.8 (book line 1035): the cross with kB = 5, kS = 2, gamma = 0.5 has the
    modes 0, 0, 0, 3, 5, 5, 11, 14; mode 3 (xi = 2 (kS - gamma) = 3) is drawn as a shape."""
    import matplotlib.pyplot as plt

    s = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    res = modes(s, k=4)
    ax = res.plot()
    assert ax.get_title() == "4 modes (dense)"
    points = ax.lines[0]
    np.testing.assert_array_equal(points.get_xdata(), [0, 1, 2, 3])
    np.testing.assert_allclose(points.get_ydata(), [0, 0, 0, 3], atol=1e-12)
    plt.close(ax.figure)
    ax = res.plot(3)
    check_displacement_plot(ax, s, res.shape(3), title="mode 3: xi = 3")
    plt.close(ax.figure)


def test_plot_of_a_tower_mode():
    import matplotlib.pyplot as plt

    t = prism_tower(n=2)
    t = t.with_force_density(t.force_density / np.abs(t.force_density).max())
    t = t.with_stiffness(np.ones(t.n_members))
    res = modes(t, k=7)
    ax = res.plot(6)
    check_displacement_plot(ax, t, res.shape(6), title=f"mode 6: xi = {res.eigenvalues[6]:.4g}")
    # the first elastic mode of the tower: above the six rigid ones (zero, rounding)
    np.testing.assert_allclose(res.eigenvalues[:6], 0.0, atol=1e-12)
    assert res.eigenvalues[6] > 1e-6
    plt.close(ax.figure)
