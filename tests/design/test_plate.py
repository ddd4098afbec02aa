"""Plate closed forms (tenseg.design.plate) against the book and the generated plates."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.design.plate import hexagonal_plate_units, plate_offset
from tenseg.topologies import hexagonal_lattice, plate, regular_prism

S3 = np.sqrt(3.0)


def test_offsets_at_30_deg_are_3_58_and_3_61():
    # (3.58), book line 2307, and (3.61), book line 2337 (with the factor r, ERRATA 17)
    r = 2.0
    a, b = plate_offset("A", r), plate_offset("B", r)
    assert a.beta_b == a.beta_t == pytest.approx(S3 - 1, rel=1e-14)
    np.testing.assert_allclose(a.t, 1.5 * r * np.array([-1.0, S3 - 2]), rtol=1e-14)
    assert b.beta_b == b.beta_t == pytest.approx(2 - S3, rel=1e-14)
    np.testing.assert_allclose(b.t, 1.5 * r * np.array([-1.0, 2 - S3]), rtol=1e-14)
    # ||t_3|| = 3 sqrt(2 - sqrt(3)) r for both (book line 2395)
    for off in (a, b):
        assert np.linalg.norm(off.t) == pytest.approx(3 * np.sqrt(2 - S3) * r, rel=1e-14)


@pytest.mark.parametrize("alpha", [np.pi / 6, 0.7, 1.1])
def test_offsets_put_the_nodes_on_the_strings(alpha):
    # (3.56)-(3.57) for topology A and (3.56), (3.60) for B, on the generated prism
    r = 1.3
    N = regular_prism(3, rb=r, alpha=alpha, diagonal=alpha != np.pi / 6).nodes[:2]
    a = plate_offset("A", r, alpha)
    np.testing.assert_allclose(N[:, 0] + a.t, a.beta_b * N[:, 2] + (1 - a.beta_b) * N[:, 1],
                               atol=1e-14)
    np.testing.assert_allclose(N[:, 5] + a.t, a.beta_t * N[:, 3] + (1 - a.beta_t) * N[:, 4],
                               atol=1e-14)
    b = plate_offset("B", r, alpha)
    np.testing.assert_allclose(N[:, 0] + b.t, b.beta_b * N[:, 2] + (1 - b.beta_b) * N[:, 1],
                               atol=1e-14)
    np.testing.assert_allclose(N[:, 3], b.beta_t * (N[:, 4] + b.t) + (1 - b.beta_t)
                               * (N[:, 5] + b.t), atol=1e-14)


@pytest.mark.parametrize("rings", [1, 2, 3, 4])
def test_unit_count_3_64(rings):
    n = hexagonal_plate_units(rings)  # (3.64), book line 2399
    assert n == 1 + 3 * rings * (rings - 1)
    assert len(hexagonal_lattice(rings)) == n
    if rings <= 3:
        assert plate(rings).n_bars == 3 * n


def test_bad_input():
    with pytest.raises(StructureError, match="topology must be one of"):
        plate_offset("C")
    with pytest.raises(StructureError, match="rings must be an integer >= 1"):
        hexagonal_plate_units(0)


# ------------------------------------------------------------ mass (3.62)-(3.65), design
from tenseg.design.plate import (  # noqa: E402
    hexagonal_plate_mass_ratio,
    plate_area_factor,
    plate_design,
    plate_mass_ratio,
    plate_mass_ratios,
)
from tenseg.design.verification import verify_design  # noqa: E402


def test_mass_vectorised_and_curve():
    nr = np.arange(2, 9)
    mu = hexagonal_plate_mass_ratio(nr, 10.0, 0.05)
    np.testing.assert_allclose(mu.total, [hexagonal_plate_mass_ratio(int(k), 10.0, 0.05).total
                                          for k in nr], rtol=1e-15)
    c = plate_mass_ratios(10.0, 0.05)
    assert c.n[0] == 2 and c.n[-1] == 12
    assert plate_area_factor(1) == 0.25


def test_design_results():
    d = plate_design(rings=3, area_ratio=5.0, topology="B", length=0.5)
    assert d.family == "plate" and d.n == 3 and d.parameters["units"] == 19
    assert [g.count for g in d.groups] == [57] * 4
    assert d.structure is not None
    assert d.structure.total_mass == pytest.approx(d.total_mass, rel=1e-12)
    assert plate_design(rings=3, area_ratio=5.0, build=False).mass_ratio == d.mass_ratio
    assert plate_design(rings=20, build=False).curve.n[-1] == 20
    assert verify_design("plate", rings=2, topology="B").agrees


def test_design_bad_input():
    with pytest.raises(StructureError, match="rings must be an integer >= 2"):
        plate_design(rings=1)
    with pytest.raises(StructureError, match="area_ratio must be a positive finite number"):
        plate_design(area_ratio=0.0)
    with pytest.raises(StructureError, match="eps must be positive"):
        plate_design(eps=0.0)
    with pytest.raises(StructureError, match="topology must be one of"):
        plate_design(topology="C")
    with pytest.raises(StructureError, match=r"rings\[0\] = 0: rings must be integers >= 1"):
        plate_area_factor(np.array([0, 2]))
    with pytest.raises(StructureError, match=r"xi must be a finite number with 0 < xi <= 1"):
        plate_mass_ratio(7, 10.0, 0.05, xi=1.5)
    with pytest.raises(StructureError, match=r"n must be a finite number with 1 <= n"):
        plate_mass_ratio(0.5, 10.0, 0.05, xi=0.5)
