"""D-Bar generators, Sec. 3.3 (book lines 1876-2075): equilibrium, counts, closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support import check_counts, residual
from tenseg.errors import StructureError
from tenseg.topologies.dbars import dbar
from tenseg.topologies.registry import build
from tenseg.validation import MAX_BARS

# rounding of sums of O(1) forces over a few members: 1e-12 relative
RTOL = 1e-12


@pytest.mark.parametrize("n", range(1, 7))
@pytest.mark.parametrize("alpha_deg", [5.0, 15.0, 29.0, 60.0])
@pytest.mark.parametrize("case", ["loaded", "unloaded"])
def test_planar_dbar_equilibrium(n: int, alpha_deg: float, case: str) -> None:
    s = dbar(n, math.radians(alpha_deg), length=2.0, f=1.5, case=case)
    assert residual(s) < RTOL
    assert s.n_bars == 4**n                                     # line 1990
    assert s.n_strings == 4 * sum(4 ** (i - 1) for i in range(1, n + 1))


def test_dbar_forces_3_31_3_32_3_38() -> None:
    """(3.31)-(3.32) per level and (3.38) for the last bars, alpha_1 > alpha_2 (Fig. 3.18)."""
    alphas = np.radians([25.0, 10.0])
    f, l0 = 2.0, 1.0
    s = dbar(2, alphas, length=l0, f=f)
    assert residual(s) < RTOL
    force = np.abs(s.force_density * s.lengths)
    prod = np.prod(2 * np.cos(alphas))
    np.testing.assert_allclose(force[: s.n_bars], f / prod, rtol=1e-14)          # (3.38)
    l1 = l0 / (2 * math.cos(alphas[0]))
    l2 = l1 / (2 * math.cos(alphas[1]))
    np.testing.assert_allclose(s.lengths[: s.n_bars], l2, rtol=1e-14)
    st = s.lengths[s.n_bars:]
    np.testing.assert_allclose(st[:2], l1 * math.cos(alphas[0]), rtol=1e-14)    # s_1 = l0/2
    np.testing.assert_allclose(st[2:4], l1 * math.sin(alphas[0]), rtol=1e-14)   # s_v1
    ts = force[s.n_bars:]
    assert np.all(ts[:2] == 0)                                                   # t(s_1) = 0
    np.testing.assert_allclose(ts[2:4], 2 * f / (2 * math.cos(alphas[0])) * math.sin(alphas[0]))
    u = dbar(2, alphas, length=l0, f=f, case="unloaded")
    tu = np.abs(u.force_density * u.lengths)[u.n_bars:]
    np.testing.assert_allclose(tu[:2], f, rtol=1e-14)        # t_bar(s_1) = f(l0), line 1910
    np.testing.assert_allclose(tu[2:], ts[2:], rtol=1e-14)


def test_example_3_10_unit_mass() -> None:
    """Example 3.10 (line 1941): alpha = 10 deg, eps = 0.001 gives mu_1 = 0.73 by (3.37)."""
    alpha, eps = math.radians(10.0), 1e-3
    loaded = dbar(1, alpha)
    unloaded = dbar(1, alpha, case="unloaded")
    force = np.maximum(np.abs(loaded.force_density), np.abs(unloaded.force_density)) * \
        loaded.lengths
    nb = loaded.n_bars
    mu = np.sum(loaded.lengths[:nb] ** 2 * np.sqrt(force[:nb])) + \
        eps * np.sum(loaded.lengths[nb:] * force[nb:])
    assert mu == pytest.approx((2 * math.cos(alpha) ** 5) ** -0.5 + eps / math.cos(alpha) ** 2,
                               rel=1e-12)
    assert mu == pytest.approx(0.73, abs=0.01)      # printed with 2 digits


@pytest.mark.parametrize("n", [1, 2])
@pytest.mark.parametrize("N", range(3, 7))
@pytest.mark.parametrize("case", ["loaded", "unloaded"])
def test_3d_dbar_equilibrium(n: int, N: int, case: str) -> None:
    s = dbar(n, math.radians(15.0), N=N, case=case)
    assert s.dim == 3 and residual(s) < RTOL
    assert s.n_bars == (2 * N) ** n


def test_3d_dbar_order_3_equilibrium() -> None:
    s = dbar(3, [0.3, 0.2, 0.1], N=3, case="unloaded")
    assert residual(s) < RTOL and s.n_bars == 216


@pytest.mark.parametrize("N", range(3, 7))
def test_3d_dbar_ring_force_errata_14(N: int) -> None:
    """Sec. 3.3.4 (line 2044): f(l_1) = f/(N cos a); the ring needs
    t(s_v) = f(l_1) sin(a) / sin(pi/N) (ERRATA 14), s_v = 2 l0 sin(pi/N) sin(a)/(2 cos a)."""
    alpha, f, l0 = math.radians(15.0), 1.0, 1.0
    s = dbar(1, alpha, N=N, f=f, length=l0)
    force = np.abs(s.force_density * s.lengths)
    f1 = f / (N * math.cos(alpha))
    np.testing.assert_allclose(force[: s.n_bars], f1, rtol=1e-14)
    ring = slice(s.n_bars + 1, None)
    t_ring = f1 * math.sin(alpha) / math.sin(math.pi / N)
    np.testing.assert_allclose(force[ring], t_ring, rtol=1e-13)
    np.testing.assert_allclose(s.lengths[ring],
                               2 * l0 * math.sin(math.pi / N) * math.sin(alpha)
                               / (2 * math.cos(alpha)), rtol=1e-14)
    printed = f1 * math.sin(alpha) / math.cos(math.pi / (2 * N))
    if N == 3:
        assert printed == pytest.approx(t_ring, rel=1e-14)     # the two forms agree for N = 3
    else:
        assert abs(printed - t_ring) > 1e-3 * t_ring
        sigma = s.force_density.copy()
        sigma[ring] = printed / s.lengths[ring]
        assert residual(s, sigma) > 1e-3


def test_3d_dbar_unit_mass_3_47() -> None:
    """(3.47) (line 2066): mu_1 = (3/(4 cos^5 a))^(1/2) + eps (1 + tan^2 a) for N = 3."""
    alpha, eps = math.radians(12.0), 0.01
    lo = dbar(1, alpha, N=3)
    un = dbar(1, alpha, N=3, case="unloaded")
    force = np.maximum(np.abs(lo.force_density), np.abs(un.force_density)) * lo.lengths
    nb = lo.n_bars
    mu = np.sum(lo.lengths[:nb] ** 2 * np.sqrt(force[:nb])) + \
        eps * np.sum(lo.lengths[nb:] * force[nb:])
    assert mu == pytest.approx(math.sqrt(3 / (4 * math.cos(alpha) ** 5))
                               + eps * (1 + math.tan(alpha) ** 2), rel=1e-12)
    # mass reduction needs 4 cos^5 a > 3: alpha < 19.25 deg (line 2070)
    assert math.degrees(math.acos((3 / 4) ** 0.2)) == pytest.approx(19.25, abs=5e-3)


@pytest.mark.parametrize("n", range(1, 4))
def test_planar_counts(n: int) -> None:
    """One self-stress per unit, (4^n - 1)/3; no mechanism."""
    check_counts(dbar(n, 0.3), (4**n - 1) // 3, 0)


@pytest.mark.parametrize("N", range(3, 7))
def test_3d_counts(N: int) -> None:
    """The unit is a rigid bipyramid with one self-stress; order 2 has 1 + 2N units, one
    self-stress each, and each of the 2N level-2 units spins about its own axis."""
    check_counts(dbar(1, 0.3, N=N), 1, 0)
    check_counts(dbar(2, 0.3, N=N), 1 + 2 * N, 2 * N)


def test_registry_builds_dbar() -> None:
    s = build("dbar", n=2, alpha_deg=10.0, N=4)
    assert s.dim == 3 and residual(s) < RTOL


@pytest.mark.parametrize("kwargs,match", [
    (dict(n=0), "n must be an integer >= 1"),
    (dict(N=0), "N must be an integer >= 2"),
    (dict(alpha=-0.1), "between 0 and 90 deg"),
    (dict(alpha=1.6), "between 0 and 90 deg"),
    (dict(n=3, alpha=[0.1, 0.2]), "3 angles"),
    (dict(length=-1.0), "length must be a positive finite number"),
    (dict(f=0.0), "f must be a positive finite number"),
    (dict(case="prestress"), "case must be"),
    (dict(n=9, N=6), "choose a smaller order"),
])
def test_dbar_bad_input(kwargs: dict, match: str) -> None:
    with pytest.raises(StructureError, match=match):
        dbar(**kwargs)


def test_dbar_with_too_many_bars_per_node_names_N() -> None:
    with pytest.raises(StructureError, match="fewer bars per node"):
        dbar(n=1, N=MAX_BARS)
