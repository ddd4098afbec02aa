"""Prism closed forms (tenseg.design.prism) against the book and the generated prisms."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import StructureError, nodal_forces
from tenseg.design import prism_admissible_twist, prism_force_densities, prism_twist
from tenseg.topologies import regular_prism


def test_twist_3_50_book_values():
    # book line 2164: 30, 45 and 60 deg for p = 3, 4, 6
    assert np.degrees([prism_twist(3), prism_twist(4), prism_twist(6)]) == pytest.approx(
        [30.0, 45.0, 60.0], rel=1e-14)


@pytest.mark.parametrize("p", [3, 4, 5, 8])
@pytest.mark.parametrize("rho", [0.5, 1.0, 1.7])
def test_force_densities_3_49_balance_the_generated_prism(p, rho):
    fd = prism_force_densities(p, rho=rho, lambda_=2.0)
    # (3.49), book line 2158, and gamma_b = rho^2 gamma_t (book line 2168)
    ring = 2.0 / (2 * np.sin(np.pi / p))
    assert (fd.gamma_t, fd.gamma_b, fd.gamma_v, fd.gamma_d) == pytest.approx(
        (ring / rho, ring * rho, 2.0, 0.0), rel=1e-14)
    assert fd.gamma_b == pytest.approx(rho**2 * fd.gamma_t, rel=1e-14)
    s = regular_prism(p, rt=rho, lambda_=2.0)
    sigma = np.concatenate([np.full(p, -fd.lambda_b), np.full(p, fd.gamma_b),
                            np.full(p, fd.gamma_t), np.full(p, fd.gamma_v)])
    F = nodal_forces(s, sigma)
    # rounding only: 4 terms of size lambda * length per node
    assert np.abs(F).max() < 1e-13 * np.abs(sigma * s.lengths).max()


@pytest.mark.parametrize("p", [3, 4, 6])
def test_force_densities_3_66_balance_the_non_minimal_prism(p):
    alpha = prism_twist(p) + 0.4 * (np.pi / 2 - prism_twist(p))
    fd = prism_force_densities(p, alpha, rho=0.8)
    s = regular_prism(p, rt=0.8, alpha=alpha, diagonal=True)
    sigma = np.concatenate([np.full(p, -fd.lambda_b)] + [np.full(p, g) for g in
                                                          (fd.gamma_b, fd.gamma_t, fd.gamma_v,
                                                           fd.gamma_d)])
    assert fd.gamma_d > 0 and fd.gamma_v > 0
    assert np.abs(nodal_forces(s, sigma)).max() < 1e-13 * np.abs(sigma * s.lengths).max()
    # at alpha = pi/2 the vertical strings are slack
    assert prism_force_densities(p, np.pi / 2).gamma_v == 0.0


def test_admissible_twist_3_50_and_3_67():
    lo = prism_twist(3)
    assert prism_admissible_twist(3, None, diagonal=False) == lo
    assert prism_admissible_twist(3, lo + 1e-12, diagonal=False) == lo  # snapped
    assert prism_admissible_twist(3, 1.2, diagonal=True) == 1.2
    with pytest.raises(StructureError, match=r"only at the twist.*\(3.50\)"):
        prism_admissible_twist(3, 1.2, diagonal=False)
    with pytest.raises(StructureError, match=r"outside the admissible range.*\(3.67\)"):
        prism_admissible_twist(4, 0.1, diagonal=True)
    with pytest.raises(StructureError, match="p must be an integer >= 2"):
        prism_twist(1)
    with pytest.raises(StructureError, match="rho must be"):
        prism_force_densities(3, rho=0.0)
