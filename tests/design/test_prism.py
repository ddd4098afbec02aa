"""Prism closed forms (tenseg.design.prism) against the book and the generated prisms."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import StructureError, nodal_forces
from tenseg.design.prism import prism_admissible_twist, prism_force_densities, prism_twist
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


# ------------------------------------------------------------ design under load (Sec. 3.6.2)
from tenseg.design.prism import (  # noqa: E402
    check_loaded_twist,
    prism_bar_mass,
    prism_design,
    prism_lengths,
    prism_loaded_force_densities,
    prism_mass_ratio,
)
from tenseg.design.verification import verify_design  # noqa: E402


def test_mass_ratio_is_vectorised():
    aspects = np.array([0.5, 1.0, 3.0])
    eps = np.array([[0.0], [0.01]])
    mu = prism_mass_ratio(4, aspects, eps)
    assert mu.total.shape == (2, 3)
    for i, e in enumerate((0.0, 0.01)):
        for j, a in enumerate(aspects):
            assert mu.total[i, j] == pytest.approx(prism_mass_ratio(4, a, e).total, rel=1e-15)
    a = np.linspace(0.6, 1.0, 5)
    lo = prism_mass_ratio(3, 2.0, 0.01, alpha=a)
    assert lo.total.shape == (5,)
    fd = prism_loaded_force_densities(3, a)
    assert np.asarray(fd.lambda_b).shape == (5,)


def test_loaded_mass_exceeds_the_book_rule():
    # the exact loaded prism needs at least the bar force density of the book's rule
    # (kappa = sin a/(sin a - sin(a + 2pi/p)) >= 1), so it is never lighter in bars
    for p in (3, 4, 6):
        lo = prism_twist(p)
        a = np.linspace(lo + 1e-3, np.pi - 2 * np.pi / p, 50)
        assert np.all(prism_mass_ratio(p, 2.0, 0.0, alpha=a).bars
                      >= prism_mass_ratio(p, 2.0, 0.0).bars)


def test_design_results():
    d = prism_design()
    assert d.family == "prism" and d.n is None and d.curve is None
    assert d.parameters["alpha_deg"] == pytest.approx(30.0, rel=1e-14)
    assert d.parameters["eps"] == 0.001 and d.parameters["aspect"] == 5.0
    assert [g.count for g in d.groups] == [3, 3, 3, 3]
    assert [g.kind for g in d.groups] == ["bar", "string", "string", "string"]
    assert d.structure is not None and d.structure.total_mass == pytest.approx(d.total_mass,
                                                                                rel=1e-12)
    # a twist of 30 deg is the same design as no twist
    assert prism_design(alpha_deg=30.0).mass_ratio == d.mass_ratio
    loaded = prism_design(p=4, alpha_deg=60.0, build=False)
    assert loaded.structure is None and loaded.parameters["rule"] == "loaded (1.1)"
    assert loaded.mass_ratio == pytest.approx(
        prism_mass_ratio(4, 5.0, 0.001, alpha=np.radians(60.0)).total, rel=1e-14)
    assert verify_design("prism", p=4, alpha_deg=60.0).agrees


def test_design_bad_input():
    with pytest.raises(StructureError, match=r"p must be an integer >= 3"):
        prism_design(p=2)
    with pytest.raises(StructureError, match=r"alpha_deg = 20 deg is outside \[30, 60\] deg"):
        prism_design(alpha_deg=20.0)
    with pytest.raises(StructureError, match=r"alpha_deg = 61 deg is outside \[30, 60\] deg"):
        prism_design(alpha_deg=61.0)
    with pytest.raises(StructureError, match="eps must be positive"):
        prism_design(eps=0.0)
    with pytest.raises(StructureError, match="aspect must be a positive finite number"):
        prism_design(aspect=-1.0)
    with pytest.raises(StructureError, match="length must be positive"):
        prism_design(length=0.0)
    with pytest.raises(StructureError, match=r"material must be a tenseg\.Material"):
        prism_design(material="steel")
    with pytest.raises(StructureError, match=r"alpha = 30 deg is outside the loaded twist "
                                             r"range \(pi/2 - pi/p, pi - 2pi/p\] = \(30, 60\]"):
        prism_loaded_force_densities(3, np.pi / 6)
    with pytest.raises(StructureError, match=r"alpha\[1\] = .* is outside"):
        check_loaded_twist(3, [0.7, 2.0])
    with pytest.raises(StructureError, match=r"aspect\[0\] must be a positive finite .*got -1"):
        prism_mass_ratio(3, [-1.0, 1.0], 0.1)
    with pytest.raises(StructureError, match="eps must be a finite number with 0 <= eps"):
        prism_mass_ratio(3, 1.0, -0.1)
    with pytest.raises(StructureError, match="printed=True is"):
        prism_mass_ratio(3, 1.0, 0.1, alpha=0.7, printed=True)
    with pytest.raises(StructureError, match="load must be positive"):
        prism_bar_mass(3, 0.7, 0.0)
    with pytest.raises(StructureError, match="radius must be positive"):
        prism_lengths(3, radius=0.0)
