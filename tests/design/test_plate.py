"""Plate closed forms (tenseg.design.plate) against the book and the generated plates."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.design import hexagonal_plate_units, plate_offset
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
