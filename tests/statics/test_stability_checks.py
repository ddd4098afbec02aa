"""Stability (tenseg.statics.stability_check): units, equilibrium notes and the drawn modes."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest

from plot_checks import check_displacement_plot
from tenseg.statics import stability
from tenseg.topologies import GENERATORS, planar_cross, prism_tower

matplotlib.use("Agg")

# Sizes where the rotation columns of B_R (Sec. 2.5.2, book line 1080) are ~1e-11 or
# ~1e11 times the translation columns: nanometre (DNA-origami) and planetary scales in SI.
EXTREME_SCALES = [1e-11, 1e11]


def cross():
    return planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)


@pytest.mark.parametrize("scale", EXTREME_SCALES)
def test_stability_verdict_does_not_depend_on_units(scale):
    """Example 2.11 (line 1133): the prestressed cross is stable at any size (K is in N/m),
    with the smallest elastic eigenvalue 2 min{kB + g, kS - g} = 2 min{5.5, 1.5} = 3."""
    s = cross()
    big = s.with_nodes(s.nodes * scale)
    ref, res = stability(s), stability(big)
    assert res.n_rigid_modes == 3 and res.verdict == ref.verdict == "stable"
    assert res.smallest_elastic_eigenvalue == pytest.approx(3.0, rel=1e-9)
    # same K_E spectrum (Example 2.8, line 1035): K depends on directions and force
    # densities only (rounding)
    np.testing.assert_allclose(res.lowest_elastic_eigenvalues, [3, 5, 5, 11, 14], rtol=1e-9)


def test_stability_says_when_the_structure_is_not_in_equilibrium():
    """Sec. 2.5.3 (line 1127) defines stability at an equilibrium point; off equilibrium
    K B_R != 0 (Sec. 2.8.4) and K_E describes no equilibrium: the result must say so."""
    s = prism_tower(3).with_stiffness(bars=100.0, strings=10.0)
    ok = stability(s)
    assert ok.equilibrium_residual < 1e-12 and ok.notes == ()
    rng = np.random.default_rng(0)
    sigma = s.force_density * (1 + 0.3 * rng.standard_normal(s.n_members))
    off = stability(s, force_density=sigma)
    assert off.equilibrium_residual > 1e-3
    assert any("not in equilibrium" in note for note in off.notes)
    d = off.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["equilibrium_residual"] == off.equilibrium_residual and d["notes"]


def test_stability_of_a_loaded_equilibrium_is_not_flagged():
    """The T-bar carries its loads in equilibrium (N C^T Sigma C = W): no note."""
    s = GENERATORS["tbar"]().with_stiffness(bars=1e3, strings=1e2)
    res = stability(s)
    assert res.equilibrium_residual < 1e-12 and res.notes == ()


def test_plot_draws_the_mode_shape():
    """The drawn shape is the elastic mode: planar cross (mode 0, xi = 3) and a tower."""
    import matplotlib.pyplot as plt

    res = stability(cross())
    ax = res.plot()
    check_displacement_plot(ax, res.structure, res.mode_shape(0),
                            title="stable: elastic mode 0, xi = 3")
    # Example 2.11: the softest mode of the cross moves every node, perpendicular to its bar
    H = res.mode_shape(0)
    np.testing.assert_allclose(np.einsum("ij,ij->j", H, res.structure.nodes), 0.0, atol=1e-12)
    plt.close(ax.figure)
    tower = prism_tower(2)
    tower = tower.with_force_density(tower.force_density / np.abs(tower.force_density).max())
    res = stability(tower.with_stiffness(np.ones(tower.n_members)), k=3)
    ax = res.plot(2)
    check_displacement_plot(ax, res.structure, res.mode_shape(2))
    assert ax.get_title().startswith(f"{res.verdict}: elastic mode 2")
    plt.close(ax.figure)
