"""Chapter 1's prism and column formulas (Sec. 1.4.1, 1.4.3): (1.1)-(1.3), book lines 262-343.

(1.1)-(1.2) write n for the number of bars p (ERRATA 2).  They are the exact
loaded case of a minimal regular prism crushed by f/p on each of its 2p nodes,
which the general machinery reproduces on a generated prism.
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import STEEL
from tenseg.design.column import column_bar_optimum, column_optimal_units
from tenseg.design.prism import (
    prism_bar_mass,
    prism_lengths,
    prism_loaded_force_densities,
    prism_loaded_twist_range,
    prism_twist,
)
from tenseg.design.sizing import size_members
from tenseg.statics.forces import solve_member_forces
from tenseg.topologies.prism import loaded_prism

# a handful of float operations separate the two sides
ROUNDING = 1e-12


@pytest.mark.parametrize("p", range(3, 9))
def test_twist_range_book_line_262(p):
    # Sec. 1.4.1 (line 262): pi/2 - pi/p <= alpha <= pi - 2 pi/p; the upper bound is where
    # the bars meet on the axis and the vertical strings go slack
    lo, hi = prism_loaded_twist_range(p)
    assert lo == prism_twist(p)
    assert hi == pytest.approx(np.pi - 2 * np.pi / p, rel=1e-15)
    fd = prism_loaded_force_densities(p, hi)
    assert fd.gamma_v == pytest.approx(0.0, abs=1e-15)
    s = loaded_prism(p, hi)
    mid = s.nodes[:, :p] + 0.5 * (s.nodes[:, p:] - s.nodes[:, :p])  # bar midpoints
    np.testing.assert_allclose(mid[:2], 0.0, atol=1e-15)
    # the forces grow without bound towards the unloaded twist (3.50)
    lam = prism_loaded_force_densities(p, lo + np.array([1e-2, 1e-4, 1e-6])).lambda_b
    assert np.all(np.diff(lam) > 0) and lam[-1] > 1e4


@pytest.mark.parametrize("p", range(3, 9))
@pytest.mark.parametrize("frac", [0.1, 0.5, 1.0])
def test_equation_1_1_is_the_sized_loaded_prism(p, frac):
    # (1.1) (book line 270): m^2 = 4 f rho^2 sin(a) l^5 / (pi p h E (sin a - sin(a + 2pi/p)))
    lo, hi = prism_loaded_twist_range(p)
    alpha = lo + frac * (hi - lo)
    f, r, h = 350.0, 0.4, 1.7
    m = prism_bar_mass(p, alpha, f, radius=r, height=h)
    s = loaded_prism(p, alpha, load=f, r=r, h=h)
    case = solve_member_forces(s)  # every member free, loads f/p on the 2p nodes
    assert case.residual < ROUNDING
    sized = size_members(s, STEEL, cases=[case])
    np.testing.assert_allclose(sized.mass[:p], m, rtol=ROUNDING)
    # (1.2): l^2 = h^2 + 2 r^2 (1 - cos(alpha + 2 pi/p))
    ell = prism_lengths(p, alpha, radius=r, height=h).bar
    assert ell**2 == pytest.approx(h**2 + 2 * r**2 * (1 - np.cos(alpha + 2 * np.pi / p)),
                                   rel=1e-14)
    np.testing.assert_allclose(s.lengths[:p], ell, rtol=1e-14)
    # and the generator's force densities are the closed-form ones
    np.testing.assert_allclose(case.force_density, s.force_density, rtol=1e-9,
                               atol=1e-12 * np.abs(s.force_density).max())


def test_equation_1_1_is_vectorised():
    a = np.linspace(0.6, 1.0, 7)
    np.testing.assert_allclose(prism_bar_mass(3, a), [prism_bar_mass(3, x) for x in a],
                               rtol=1e-15)


@pytest.mark.parametrize("p", [3, 4, 5, 6, 8])
@pytest.mark.parametrize("h_over_r", [3.0, 10.0, 57.0, 200.0])
def test_equation_1_3_is_3_54(p, h_over_r):
    # (1.3) (book line 343): n* = floor(h / (r sqrt(3 (1 + sin(pi/p))))), and (3.54)
    # with h = l0, w = 2r: the same number, the floor of the real bar optimum
    r = 0.25
    h = h_over_r * r
    n13 = int(np.floor(h / (r * np.sqrt(3 * (1 + np.sin(np.pi / p))))))
    assert column_optimal_units(h, radius=r, p=p) == max(1, n13)
    assert column_optimal_units(h, 2 * r, p) == max(1, n13)
    assert max(1, int(np.floor(column_bar_optimum(h / (2 * r), p)))) == max(1, n13)
