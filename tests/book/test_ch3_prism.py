"""Minimal regular prisms under a crushing load: Sec. 3.6.2, (3.49)-(3.51), book lines 2172-2208.

The book's small-displacement rule keeps the geometry of the unloaded prism
(twist (3.50)) and prestresses it so that each vertical string carries the
load of its node in z: lambda_b = gamma_v = f/(l0 p) (book line 2180).  The
mass (3.51) lacks 1/z^5 in its bar term and its lower bound is sqrt(p)
(ERRATA 15).  Sec. 3.9.1's mechanism count (ERRATA 32) is tested in
tests/topologies/test_prism.py::test_nonminimal_prism_counts.
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import STEEL
from tenseg.design.families import FAMILIES
from tenseg.design.prism import (
    check_prism,
    prism_design_force_densities,
    prism_lengths,
    prism_mass_ratio,
)
from tenseg.errors import StaticsError
from tenseg.materials import load_for_epsilon
from tenseg.statics.forces import solve_member_forces
from tenseg.topologies import regular_prism


@pytest.mark.parametrize("p", range(3, 9))
def test_design_rule_book_line_2180(p):
    # lambda_b = gamma_v = f/(l0 p), gamma_t = gamma_b = f/(2 l0 p sin(pi/p))
    f, l0 = 12.0, 2.5
    fd = prism_design_force_densities(p, f, l0)
    assert (fd.lambda_b, fd.gamma_v) == pytest.approx((f / (l0 * p),) * 2, rel=1e-15)
    assert fd.gamma_t == fd.gamma_b == pytest.approx(f / (2 * l0 * p * np.sin(np.pi / p)),
                                                     rel=1e-15)
    # the vertical force of a vertical string is the load f/p of its node
    s = regular_prism(p, rb=0.3, h=l0)
    sv = s.nodes[:, s.strings[2 * p, 1]] - s.nodes[:, s.strings[2 * p, 0]]
    assert fd.gamma_v * sv[2] == pytest.approx(f / p, rel=1e-15)


@pytest.mark.parametrize("p", [3, 4, 6])
def test_lengths_book_line_2186(p):
    # ||b||^2 = l0^2 + 2 r^2 (1 + sin(pi/p)), ||s_v||^2 = l0^2 + 2 r^2 (1 - sin(pi/p)),
    # ||s_t|| = ||s_b|| = 2 r sin(pi/p), on the generated prism
    r, l0 = 0.4, 1.3
    ln = prism_lengths(p, radius=r, height=l0)
    sn = np.sin(np.pi / p)
    assert ln.bar**2 == pytest.approx(l0**2 + 2 * r**2 * (1 + sn), rel=1e-14)
    assert ln.vertical**2 == pytest.approx(l0**2 + 2 * r**2 * (1 - sn), rel=1e-14)
    assert ln.ring == pytest.approx(2 * r * sn, rel=1e-15)
    L = regular_prism(p, rb=r, h=l0).lengths
    np.testing.assert_allclose(L, np.repeat([ln.bar, ln.ring, ln.ring, ln.vertical], p),
                               rtol=1e-14)


@pytest.mark.parametrize("p", range(3, 9))
@pytest.mark.parametrize("aspect", [0.3, 1.0, 5.0])
def test_mass_3_51_corrected_errata_15(p, aspect):
    # mu_b1 = sqrt(p)/z^5 ((1 + 2 z^4 + sin(pi/p))/2)^(5/4)   (book line 2194)
    # mu_s1 = eps (1 + (1 + sin(pi/p))/(2 z^4))                 (book line 2200)
    eps = 0.01
    z = np.sqrt(aspect)
    sn = np.sin(np.pi / p)
    mu = prism_mass_ratio(p, aspect, eps)
    assert mu.bars == pytest.approx(np.sqrt(p) / z**5 * ((1 + 2 * z**4 + sn) / 2) ** 1.25,
                                    rel=1e-14)
    assert mu.strings == pytest.approx(eps * (1 + (1 + sn) / (2 * z**4)), rel=1e-14)
    # the printed (3.51) drops the 1/z^5 (ERRATA 15)
    printed = prism_mass_ratio(p, aspect, eps, printed=True)
    assert printed.bars == pytest.approx(mu.bars * z**5, rel=1e-14)
    # the bound is sqrt(p) (ERRATA 15), approached by slender prisms; the printed bound
    # sqrt(p)(1 + sin(pi/p))^(5/4) is exceeded: a slender prism is lighter than it says
    assert mu.total > np.sqrt(p)
    assert prism_mass_ratio(p, 1e3, 0.0).total == pytest.approx(np.sqrt(p), rel=2e-6)  # z^-4 = 1e-6
    assert prism_mass_ratio(p, 1e3, 0.0).total < np.sqrt(p) * (1 + sn) ** 1.25


@pytest.mark.parametrize("p", range(3, 9))
def test_mass_3_51_equals_the_generated_prism(p):
    # acceptance: generate, solve the prestress with the general solver, size, sum
    c = check_prism(p=p, eps=0.001, aspect=2.0)
    assert c.agrees and c.relative_difference < 1e-12  # rounding only
    assert c is not None and FAMILIES["prism"].check is check_prism


@pytest.mark.parametrize("p", [3, 5, 8])
def test_loaded_prism_check_at_a_twist(p):
    alpha = np.degrees(np.pi / 2 - np.pi / p) + 10.0
    c = check_prism(p=p, alpha_deg=alpha, eps=0.002, aspect=1.5)
    assert c.agrees and c.relative_difference < 1e-12


@pytest.mark.parametrize("p", [3, 4, 7])
def test_loaded_case_is_not_carried_at_the_unloaded_twist(p):
    # why Sec. 3.6.2 designs by the prestress alone: at the twist (3.50) the crushing load
    # f/p per node lies outside the range of the equilibrium matrix (it excites the twist
    # mechanism), so the general solver finds no equilibrium
    s = regular_prism(p)
    f = load_for_epsilon(0.001, 1.0)
    W = np.zeros((3, 2 * p))
    W[2, :p], W[2, p:] = f / p, -f / p
    with pytest.raises(StaticsError):
        solve_member_forces(s, loads=W)


def test_steel_prism_in_kg():
    # the ratio times m(l0) = c_b l0^2 sqrt(f) is the mass in kg
    from tenseg.design.prism import prism_design

    d = prism_design(p=3, eps=0.001, aspect=5.0, length=2.0)
    f = load_for_epsilon(0.001, 2.0)
    ref = STEEL.c_bar * 2.0**2 * np.sqrt(f)
    assert d.total_mass == pytest.approx(d.mass_ratio * ref, rel=1e-12)
    assert d.structure is not None
    assert d.structure.total_mass == pytest.approx(d.total_mass, rel=1e-12)
