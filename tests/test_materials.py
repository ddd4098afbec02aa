"""Material constants of Chapter 3 (tenseg.materials)."""

from __future__ import annotations

import math

import pytest

from tenseg import STEEL, Material, StructureError
from tenseg.materials import epsilon, load_for_epsilon, mass_reduction_threshold, material_named


def test_steel_constants_of_example_3_1():
    # Example 3.1 (book line 1624): c_s / c_b = 0.5829e-3 for the book's steel
    assert STEEL.c_string / STEEL.c_bar == pytest.approx(0.5829e-3, rel=1e-4)
    assert STEEL.c_bar == pytest.approx(2 * 7862 / math.sqrt(math.pi * 2.06e11), rel=1e-15)
    assert STEEL.c_string == STEEL.c_yield == 7862 / 6.9e8
    # ... and f(l0) = 2.942 l0^2 N gives eps = 0.001 (4 digits printed)
    for l0 in (0.5, 1.0, 3.0):
        assert epsilon(2.942 * l0**2, l0) == pytest.approx(0.001, rel=5e-4)
        assert load_for_epsilon(0.001, l0) == pytest.approx(2.942 * l0**2, rel=5e-4)
        assert epsilon(load_for_epsilon(0.37, l0), l0) == pytest.approx(0.37, rel=1e-14)


def test_threshold_3_12_is_the_corrected_value():
    # (3.12), book line 1612: f/l0^2 < rho_b^2/(pi E) (sigma_s/rho_s)^2; for steel 7.36e5 N/m^2,
    # not the printed "0.001 N/m^2" (ERRATA 8).  eps = 1/2 exactly at the threshold.
    thr = mass_reduction_threshold()
    assert thr == pytest.approx(7.36e5, rel=1e-3)
    assert epsilon(thr * 4.0, 2.0) == pytest.approx(0.5, rel=1e-14)


def test_two_materials_and_named_materials():
    alu = material_named("aluminium:2700,70e9,2.7e8")
    assert alu == Material("aluminium", 2700.0, 70e9, 2.7e8)
    assert material_named("Steel") is STEEL
    e = epsilon(10.0, 1.0, bars=STEEL, strings=alu)
    assert e == pytest.approx(alu.c_string * math.sqrt(10.0) / STEEL.c_bar, rel=1e-15)
    assert mass_reduction_threshold(bars=STEEL, strings=alu) == pytest.approx(
        STEEL.density**2 / (math.pi * STEEL.youngs_modulus) * (2.7e8 / 2700) ** 2, rel=1e-15)


def test_bad_input():
    with pytest.raises(StructureError, match="unknown material 'wood'; known: steel"):
        material_named("wood")
    with pytest.raises(StructureError, match="name:density,youngs_modulus,yield_strength"):
        material_named("x:1,2")
    with pytest.raises(StructureError, match="density"):
        material_named("x:-1,2,3")
    with pytest.raises(StructureError, match="f = -1"):
        epsilon(-1, 1.0)
    with pytest.raises(StructureError, match="eps = 0"):
        load_for_epsilon(0, 1.0)
    with pytest.raises(StructureError, match=r"tenseg.Material"):
        epsilon(1.0, 1.0, bars="steel")  # type: ignore[arg-type]
    with pytest.raises(StructureError, match="youngs_modulus"):
        Material("m", 1.0, True, 1.0)  # type: ignore[arg-type]
