"""T-Bar generators, Sec. 3.2 (book lines 1561-1875): equilibrium, counts, closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tenseg
from support import check_counts, residual
from tenseg.errors import StructureError
from tenseg.topologies.registry import build
from tenseg.topologies.tbars import (
    constant_width_angles,
    tbar,
    tbar_constant_width,
    tbar_unit_forces,
)

# rounding of sums of O(1) forces over a few members: 1e-12 relative
RTOL = 1e-12


@pytest.mark.parametrize("n", range(1, 7))
@pytest.mark.parametrize("alpha_deg", [5.0, 14.036, 30.0, 44.0, 70.0])
@pytest.mark.parametrize("case", ["loaded", "unloaded"])
def test_planar_tbar_equilibrium(n: int, alpha_deg: float, case: str) -> None:
    s = tbar(n, math.radians(alpha_deg), length=2.5, f=3.0, case=case)
    assert residual(s) < RTOL
    assert s.n_bars == 2**n + sum(2**i for i in range(1, n + 1))       # Sec. 3.2.2
    assert s.n_strings == sum(2 ** (i + 1) for i in range(1, n + 1))
    W = s.loads
    if case == "loaded":
        assert W[0, 0] == 3.0 and W[0, 1] == -3.0 and np.abs(W[:, 2:]).max() == 0
    else:
        assert not W.any()


def test_planar_tbar_level_angles_and_geometry() -> None:
    """Fig. 3.7: l_i = l0 2^-i, l_vi = l_i tan(alpha_i), s_i = l_i / cos(alpha_i)."""
    alphas = np.radians([30.0, 20.0, 10.0])
    s = tbar(3, alphas, length=1.0, case="unloaded")
    assert residual(s) < RTOL
    lengths = s.lengths
    radial = lengths[: 2 + 4 + 8]
    for i, (lo, hi) in enumerate([(0, 2), (2, 6), (6, 14)], start=1):
        np.testing.assert_allclose(radial[lo:hi], 2.0**-i * math.tan(alphas[i - 1]), rtol=1e-14)
    np.testing.assert_allclose(lengths[14: s.n_bars], 1 / 8, rtol=1e-14)
    strings = lengths[s.n_bars:]
    np.testing.assert_allclose(strings[:4], 0.5 / math.cos(alphas[0]), rtol=1e-14)
    # the book's prestress (line 1582): t = f / (2 cos a1), f(l_v1) = f tan a1
    fd = s.force_density
    np.testing.assert_allclose(fd[s.n_bars:][:4] * strings[:4], 1 / (2 * math.cos(alphas[0])))
    np.testing.assert_allclose(-fd[:2] * radial[:2], math.tan(alphas[0]))
    assert np.all(fd[s.n_bars:][4:] == 0)


def test_example_3_1_and_3_3_mass_from_built_structure() -> None:
    """Examples 3.1 (line 1624: mu_1 = 0.517) and 3.3 (line 1726: mu_6 = 0.0528),
    tan(alpha) = 0.25, eps = 0.001, members sized by buckling m = c_b l^2 sqrt(f)
    and yield m = c_s s t over the loaded and unloaded cases of each level."""
    alpha, eps = math.atan(0.25), 1e-3

    def mu(n: int) -> float:
        loaded = tbar(n, alpha)
        axial = loaded.is_bar & (loaded.force_density < 0)
        total = float(np.sum(loaded.lengths[axial] ** 2 * np.sqrt(
            -loaded.force_density[axial] * loaded.lengths[axial])))
        for i in range(1, n + 1):     # level i: 2^(i-1) units of length l_(i-1), prestressed
            unit = tbar(1, alpha, length=2.0 ** (1 - i), case="unloaded")
            force = np.abs(unit.force_density * unit.lengths)
            radial = np.arange(2)
            total += 2 ** (i - 1) * (np.sum(unit.lengths[radial] ** 2 * np.sqrt(force[radial]))
                                     + eps * np.sum((unit.lengths * force)[unit.n_bars:]))
        return total

    assert mu(1) == pytest.approx(0.517, abs=5e-4)       # printed with 3 digits
    assert mu(6) == pytest.approx(0.0528, abs=5e-5)
    # (3.17) exactly
    t = 0.25
    for n in (1, 3, 6):
        assert mu(n) == pytest.approx(2.0**-n + t**2.5 * (1 - 2.0**-n) + n * eps * (1 + t * t),
                                      rel=1e-12)
    # ERRATA 9: the "q = 190 components" of Example 3.3 are the bars
    assert tbar(6, alpha).n_bars == 190


def test_example_3_2_zero_prestress_has_no_side_stiffness() -> None:
    """Line 1642: with t(s) = 0 the loaded T-Bar carries its load in the axial bars only."""
    s = tbar(1, math.atan(0.25))
    assert np.all(s.force_density[s.n_bars:] == 0)
    assert np.all(s.force_density[:2] == 0)          # radial bars


@pytest.mark.parametrize("n", range(1, 4))
@pytest.mark.parametrize("N", range(3, 7))
@pytest.mark.parametrize("case", ["loaded", "unloaded"])
@pytest.mark.parametrize("tips", [False, True])
def test_3d_tbar_equilibrium(n: int, N: int, case: str, tips: bool) -> None:
    s = tbar(n, math.radians(25.0), N=N, case=case, tip_strings=tips, f=2.0)
    assert s.dim == 3
    assert residual(s) < RTOL
    units = 2**n - 1
    assert s.n_bars == 2**n + N * units
    assert s.n_strings == 2 * N * units + (N * units if tips else 0)


@pytest.mark.parametrize("N", range(3, 7))
def test_3d_tbar_printed_forces_are_not_in_equilibrium(N: int) -> None:
    """ERRATA 12: (3.27) keeps the planar forces t = f/(2 cos a), f_v = f tan a.
    In the built unit the N strings then pull each end node with (N/2) f, not f."""
    alpha, f = math.radians(30.0), 1.0
    s = tbar(1, alpha, N=N, case="unloaded", f=f)
    printed = tbar_unit_forces(alpha, f, N=N, printed=True)
    consistent = tbar_unit_forces(alpha, f, N=N)
    assert consistent.string == pytest.approx(f / (N * math.cos(alpha)), rel=1e-14)
    assert consistent.radial == pytest.approx(2 * f * math.tan(alpha) / N, rel=1e-14)
    # the generator carries the consistent forces
    np.testing.assert_allclose(s.force_density[s.n_bars:] * s.lengths[s.n_bars:],
                               consistent.string, rtol=1e-14)
    sigma = s.force_density.copy()
    sigma[:N] = -printed.radial / s.lengths[:N]
    sigma[s.n_bars:] = printed.string / s.lengths[s.n_bars:]
    F = tenseg.nodal_forces(s, sigma)
    # end node 0 sits at z = -l0/2: bar pushes it down with f, strings pull up with N/2 f
    assert F[2, 0] == pytest.approx((N / 2 - 1) * f, rel=1e-12)
    assert residual(s, sigma) > 0.4


def test_3d_tbar_mass_threshold_errata_12() -> None:
    """Line 1864: (3.27) gives tan(alpha) < (2/N)^(2/5) (40.374 deg for N = 3); the built
    unit's forces give tan(alpha) < (2/N)^(1/5) (42.68 deg), ERRATA 12."""
    N = 3

    def bar_mass_ratio(alpha: float) -> float:     # eps = 0, order 1, built unit
        s = tbar(1, alpha, N=N, case="unloaded")
        force = -s.force_density[: s.n_bars] * s.lengths[: s.n_bars]
        return float(np.sum(s.lengths[: s.n_bars] ** 2 * np.sqrt(force)))

    printed = math.degrees(math.atan((2 / N) ** 0.4))
    built = math.degrees(math.atan((2 / N) ** 0.2))
    assert printed == pytest.approx(40.374, abs=1e-3)
    assert built == pytest.approx(42.68, abs=1e-2)
    # the built unit saves mass exactly below the consistent threshold
    assert bar_mass_ratio(math.radians(built) * (1 - 1e-9)) < 1.0
    assert bar_mass_ratio(math.radians(built) * (1 + 1e-9)) > 1.0
    t = math.tan(math.radians(35.0))
    assert bar_mass_ratio(math.radians(35.0)) == pytest.approx(
        0.5 + math.sqrt(N / 2) * t**2.5 / 2, rel=1e-12)
    assert 0.5 + (N / 2) * t**2.5 / 2 != pytest.approx(bar_mass_ratio(math.radians(35.0)))


@pytest.mark.parametrize("n", range(1, 5))
def test_planar_counts(n: int) -> None:
    """One self-stress per unit (2^n - 1), no mechanism."""
    check_counts(tbar(n, math.radians(20.0)), 2**n - 1, 0)


@pytest.mark.parametrize("N", range(3, 7))
def test_3d_counts(N: int) -> None:
    """Without tip strings each radial bar spins about the axis: N (2^n - 1) - 1
    internal mechanisms; with them whole units spin: 2^n - 2.

    Self-stress per unit: the N radial bar forces at the hub must balance in its plane
    (N unknowns, 2 equations): N - 2 states; the ring of tip strings adds one (it pulls
    every tip in against its radial bar), N - 1."""
    for n in (1, 2):
        units = 2**n - 1
        check_counts(tbar(n, math.radians(20.0), N=N), units * (N - 2), N * units - 1)
        check_counts(tbar(n, math.radians(20.0), N=N, tip_strings=True), units * (N - 1),
                     2**n - 2)
    check_counts(tbar(1, 0.3, N=3), 1, 2)
    check_counts(tbar(1, 0.3, N=3, tip_strings=True), 2, 0)


def test_constant_width_angles_3_22() -> None:
    """(3.22), Figs. 3.10 (l0/w = 2.3: k = 2) and 3.13 (l0/w = 10: k = 4)."""
    alphas, k = constant_width_angles(3, 2.3, 1.0)
    assert k == 2
    np.testing.assert_allclose(np.tan(alphas), [1 / 2.3, 2 / 2.3, 1 / 2.3], rtol=1e-14)
    alphas, k = constant_width_angles(5, 10.0, 1.0)
    assert k == 4
    np.testing.assert_allclose(np.tan(alphas), [0.1, 0.2, 0.4, 0.8, 0.1], rtol=1e-14)
    assert constant_width_angles(4, 8.0, 1.0)[1] == 4        # alpha_4 = 45 deg exactly
    assert constant_width_angles(1, 1.0, 1.0)[1] == 1


@pytest.mark.parametrize("ratio,n", [(2.3, 3), (10.0, 5), (10.0, 2), (4.0, 6)])
@pytest.mark.parametrize("case", ["loaded", "unloaded"])
def test_constant_width_column(ratio: float, n: int, case: str) -> None:
    s = tbar_constant_width(n, length=ratio, width=1.0, case=case)
    assert residual(s) < RTOL
    assert constant_width_angles(n, ratio, 1.0)[1] >= 1
    y = np.abs(s.nodes[1])
    assert y.max() == pytest.approx(0.5, rel=1e-14)        # tips of levels <= k on the boundary
    assert np.all(y <= 0.5 * (1 + 1e-14))


def test_registry_builds_tbar() -> None:
    s = build("tbar", n=2, alpha_deg=20.0, N=3, case="unloaded")
    assert s.dim == 3 and residual(s) < RTOL
    assert build("tbar-constant-width", n=3).n_bars == 8 + 14


@pytest.mark.parametrize("kwargs,match", [
    (dict(n=0), "n must be an integer >= 1"),
    (dict(n=1.5), "n must be an integer"),
    (dict(n=True), "n must be an integer"),
    (dict(N=1), "N must be an integer >= 2"),
    (dict(alpha=0.0), "between 0 and 90 deg"),
    (dict(alpha=math.pi / 2), "between 0 and 90 deg"),
    (dict(n=2, alpha=[0.1, 0.2, 0.3]), "2 angles"),
    (dict(n=2, alpha=[0.1, 2.0]), r"alpha\[1\] \(level 2\)"),
    (dict(length=0.0), "length must be a positive finite number"),
    (dict(f=-1.0), "f must be a positive finite number"),
    (dict(case="both"), "case must be 'loaded' or 'unloaded'"),
    (dict(tip_strings=True), "tip_strings needs N >= 3"),
])
def test_tbar_bad_input(kwargs: dict, match: str) -> None:
    with pytest.raises(StructureError, match=match):
        tbar(**kwargs)


def test_constant_width_bad_input() -> None:
    with pytest.raises(StructureError, match="width 2 exceeds length 1"):
        tbar_constant_width(2, length=1.0, width=2.0)
    with pytest.raises(StructureError, match="width must be positive"):
        tbar_constant_width(2, width=0.0)
    with pytest.raises(StructureError, match="n must be an integer >= 1"):
        constant_width_angles(0, 1.0, 0.5)
    with pytest.raises(StructureError, match="case must be"):
        tbar_unit_forces(0.3, case="x")
