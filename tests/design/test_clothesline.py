"""Clothesline closed forms (tenseg.design.clothesline) against the built clothesline, Fig. 1.7."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import STEEL, Material, StructureError
from tenseg.design.clothesline import (
    check_clothesline,
    clothesline_design,
    clothesline_forces,
    clothesline_mass,
    clothesline_optimal_angle,
    clothesline_pole_angle,
    clothesline_yield_angle,
)
from tenseg.design.verification import verify_design
from tenseg.statics import solve_member_forces
from tenseg.topologies import clothesline
from tenseg.topologies.small import clothesline_pole_angle as old_name


def test_generator_keeps_the_pole_angle_and_forces():
    assert old_name is clothesline_pole_angle
    a, b, t = math.radians(40.0), math.radians(12.0), 3.0
    s = clothesline(a, b, t=t, h=2.0)
    C, T = clothesline_forces(a, b, t)
    np.testing.assert_allclose(np.abs(s.member_forces), [C, T, t], rtol=1e-13)
    # the equilibrium solver finds the same from the line tension alone
    r = solve_member_forces(s, loads=0, given={2: t})
    np.testing.assert_allclose(r.force, [-C, T, t], rtol=1e-12)


@pytest.mark.parametrize("mode", ["buckling", "yield"])
@pytest.mark.parametrize(("alpha_deg", "beta_deg"), [(45.0, None), (30.0, 20.0), (60.0, 5.0)])
def test_cross_validation(mode, alpha_deg, beta_deg):
    # build, solve, size, sum: the derived mass, exact apart from rounding
    c = check_clothesline(alpha_deg=alpha_deg, beta_deg=beta_deg, mode=mode, t=7.0, h=2.5)
    assert c.agrees and c.relative_difference < 1e-12, c.summary()


def test_mass_is_vectorised_and_vertical_pole_is_heavier():
    b = np.radians(np.linspace(0, 60, 13))
    m = clothesline_mass(b, math.pi / 4)
    np.testing.assert_allclose(m.total, m.pole + m.guy, rtol=1e-15)
    assert m.total[0] > clothesline_mass(clothesline_pole_angle(math.pi / 4), math.pi / 4).total


def test_optimum_with_the_guy_depends_on_load_and_material():
    a = math.pi / 4
    book = clothesline_pole_angle(a)
    light = clothesline_optimal_angle(a, t=1.0)
    heavy = clothesline_optimal_angle(a, t=1e4)
    # eps_c = c_s sqrt(t) / (c_b h): 5.8e-4 for 1 N, 0.058 for 10 kN; the optimum rises with it
    assert book < light < heavy
    assert math.degrees(heavy) == pytest.approx(11.72, abs=5e-3)
    # the yield optimum depends only on k = c_y / c_s
    spectra = Material("spectra", density=970.0, youngs_modulus=1.1e11, yield_strength=3.0e9)
    k = STEEL.c_yield / spectra.c_string
    assert clothesline_optimal_angle(a, mode="yield", strings=spectra) == pytest.approx(
        clothesline_yield_angle(a, k), rel=1e-15)


def test_clothesline_design():
    r = clothesline_design()
    assert r.family == "clothesline" and r.n is None and r.curve is None
    assert r.parameters["beta_deg"] == pytest.approx(9.966, abs=5e-4)
    assert 0 < r.mass_ratio < 1
    assert r.structure is not None
    assert r.structure.total_mass == pytest.approx(r.total_mass, rel=1e-12)
    assert any("9.94795" in note for note in r.notes)
    ry = clothesline_design(mode="yield")
    assert ry.parameters["beta_deg"] == pytest.approx(45.0, abs=1e-12)
    assert ry.mass_ratio == pytest.approx(2 / 3, rel=1e-12)  # (2 + 2)/2 over (2 + 1)/1
    rb = clothesline_design(beta_deg=0.0, build=False)
    assert rb.mass_ratio == 1.0 and rb.structure is None
    assert verify_design("clothesline", mode="yield").agrees


def test_bad_input():
    with pytest.raises(StructureError, match=r"alpha_deg must be .* 0 < alpha_deg < 90"):
        clothesline_design(alpha_deg=90.0)
    with pytest.raises(StructureError, match="mode must be one of"):
        clothesline_design(mode="bending")
    with pytest.raises(StructureError, match=r"beta_deg must be .* 0 <= beta_deg < 90"):
        clothesline_design(beta_deg=-5.0)
    with pytest.raises(StructureError, match="t must be a positive finite number"):
        clothesline_design(t=0.0)
    with pytest.raises(StructureError, match=r"alpha = 0 deg is outside \(0, 90\) deg"):
        clothesline_pole_angle(0.0)
    with pytest.raises(StructureError, match=r"beta\[1\] = 100 deg is outside \[0, 90\) deg"):
        clothesline_mass(np.radians([10.0, 100.0]))
    with pytest.raises(StructureError, match="ratio must be positive"):
        clothesline_yield_angle(0.5, ratio=0.0)


def test_extreme_inputs_are_range_errors_before_any_overflow():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # was: RuntimeWarning (overflow in scalar divide)
        with pytest.raises(StructureError, match=r"^alpha_deg = \S+ deg is below 1e-50 deg"):
            clothesline_design(alpha_deg=1e-320)
        with pytest.raises(StructureError, match=r"h must lie within 1e-50\.\.1e\+50"):
            clothesline_design(h=1e300)
        with pytest.raises(StructureError, match=r"t must lie within 1e-50\.\.1e\+50"):
            clothesline_design(t=1e-300)
        with pytest.raises(StructureError, match=r"span must lie within 1e-50\.\.1e\+50"):
            clothesline_design(span=1e60)
        assert clothesline_design(alpha_deg=1e-50, build=False).mass_ratio > 0
