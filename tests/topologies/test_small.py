"""Small structures: clothesline, two-bar unit, pinned rod, Example 5.4 prism, six-bar ball."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from tenseg import StructureError, nodal_forces
from tenseg.cli import main
from tenseg.statics.selfstress import self_stress
from tenseg.topologies.registry import build
from tenseg.topologies.small import (
    class1_prism,
    clothesline,
    clothesline_pole_angle,
    pinned_rod,
    six_bar_ball,
    two_bar_unit,
)


def free_residual(s):
    """Largest unbalanced force at a free coordinate, relative to the member forces."""
    F = nodal_forces(s)
    return np.abs(F[~s.supports]).max() / np.abs(s.member_forces).max()


def test_clothesline_errata_1():
    # Fig. 1.7 (book line 113, ERRATA 1): alpha = 45 deg gives beta = 9.95 deg from
    # the vertical (80.05 deg from the ground), root of 4 tan^2 b + 5 tan a tan b = 1
    b = clothesline_pole_angle(np.radians(45))
    assert np.degrees(b) == pytest.approx(9.95, abs=5e-3)
    assert 4 * np.tan(b) ** 2 + 5 * np.tan(b) == pytest.approx(1.0)
    # it minimises the buckling mass L^2 sqrt(C) of the pole at fixed height
    def mass(beta):
        s = clothesline(np.radians(45), beta)
        return s.lengths[0] ** 2 * np.sqrt(-s.member_forces[0])
    assert mass(b) < min(mass(b - 0.01), mass(b + 0.01))
    s = clothesline(t=3.0, h=2.0)
    assert free_residual(s) < 1e-14
    assert s.member_forces[2] == pytest.approx(3.0)
    assert s.class_k == 1 and s.lambda_[0] > 0 and np.all(s.gamma > 0)


def test_two_bar_unit_fig_118():
    for L, W in ((1.0, 1.0), (3.0, 0.5)):
        for dim in (2, 3):
            s = two_bar_unit(L, W, lambda_=2.0, dim=dim)
            assert (s.n_bars, s.n_strings, s.dim) == (2, 4, dim)
            assert free_residual(s) < 1e-15
            np.testing.assert_allclose(s.gamma, 2.0)
    r = self_stress(two_bar_unit())
    assert (r.n_self_stress, r.n_mechanisms) == (1, 3)


@pytest.mark.parametrize("b", [None, (1.0, 1.0, 1.0), (1.0, np.sqrt(2), np.sqrt(2)), (0, 1, -2)])
def test_pinned_rod_example_61(b):
    # Example 6.1 (book line 4144, ERRATA 26): anchors at radius 1.2, C = [1 -I]
    s = pinned_rod(b)
    np.testing.assert_allclose(s.nodes[:, 2], [1.2, 0.0, 0.0])
    np.testing.assert_allclose(np.linalg.norm(s.nodes[:, 1]), 1.0)
    assert free_residual(s) < 1e-14
    np.testing.assert_allclose(s.gamma, 1 / 3)


def test_class1_prism_example_54_and_62():
    # Example 5.4 (line 3596, ERRATA 23): 6 nodes, 3 rods, 12 strings, every pair of
    # nodes on different rods joined; Example 6.2 states (4 printed digits, ERRATA 27)
    s = class1_prism()
    assert (s.n_nodes, s.n_bars, s.n_strings, s.class_k) == (6, 3, 12, 1)
    pairs = {frozenset(e) for e in s.strings.tolist()}
    rods = [{0, 1}, {2, 3}, {4, 5}]
    assert pairs == {frozenset((i, j)) for i in range(6) for j in range(i + 1, 6)
                     if not any({i, j} <= rod for rod in rods)}
    np.testing.assert_allclose(s.B[:, 0], [0.4243, 0.4243, 0.8], atol=5e-5)
    np.testing.assert_allclose(s.B[:, 1], [-0.5796, 0.1553, 0.8], atol=5e-5)
    np.testing.assert_allclose(s.nodes[:2, 2], [0.4659, 0.2690], atol=5e-5)
    np.testing.assert_allclose(s.nodes[:, 4], [0.0, 0.5379, 0.0], atol=5e-5)
    np.testing.assert_allclose(s.nodes[:, 0], 0.0, atol=1e-15)
    t = class1_prism(0.6)
    np.testing.assert_allclose(t.B[:, 0], [0.5657, 0.5657, 0.6], atol=5e-5)
    np.testing.assert_allclose(t.nodes[1, 4], 0.7173, atol=5e-5)
    for x in (s, t, class1_prism(alpha=1.2)):
        assert free_residual(x) < 1e-14
        np.testing.assert_allclose(x.bar_lengths, 1.0)
    r = self_stress(s)
    assert (r.n_self_stress, r.n_internal_mechanisms) == (3, 0)


def test_six_bar_ball():
    s = six_bar_ball(length=2.0, gamma=2.0)
    assert (s.n_nodes, s.n_bars, s.n_strings, s.class_k) == (12, 6, 24, 1)
    assert np.all(np.bincount(s.strings.ravel()) == 4)
    np.testing.assert_allclose(s.bar_lengths, 2.0)
    assert free_residual(s) < 1e-15
    np.testing.assert_allclose(s.force_density[:6], -3.0)
    # the derivation: only b = a/2 balances; compute the explicit self-stress check
    r = self_stress(s)
    assert (r.n_self_stress, r.n_mechanisms) == (1, 7)  # 6 rigid + 1 infinitesimal
    x = r.self_stress[:, 0]
    np.testing.assert_allclose(x / x[-1], s.force_density / s.force_density[-1], rtol=1e-10)


def test_registry_names():
    for name, kw in (("clothesline", {"alpha_deg": 30.0}), ("two-bar-unit", {}),
                     ("pinned-rod", {}), ("class1-prism", {"h": 0.6}), ("ball", {})):
        assert free_residual(build(name, **kw)) < 1e-13


def test_bad_input():
    cases = [(clothesline, {"alpha": 0.0}, "alpha"), (clothesline, {"beta": 1.6}, "beta"),
             (clothesline, {"h": -1.0}, "h must"), (clothesline, {"t": 0.0}, "t must"),
             (two_bar_unit, {"length": 0.0}, "length"), (two_bar_unit, {"dim": 4}, "dim"),
             (pinned_rod, {"b": (0, 0, 0)}, "non-zero"), (pinned_rod, {"radius": -1}, "radius"),
             (pinned_rod, {"b": (1.2, 0, 0), "length": 1.2}, "anchor"),
             (class1_prism, {"h": 2.0}, "exceed"), (class1_prism, {"alpha": 0.2},
                                                   "admissible range"),
             (six_bar_ball, {"length": -2.0}, "length")]
    for f, kw, msg in cases:
        with pytest.raises(StructureError, match=msg):
            f(**kw)


def test_six_bar_ball_against_the_literature():
    """Expanded octahedron, bars 2a long and a apart: strings sqrt(6)/4 of the bar
    length, bar/string force density 3/2, i.e. bar force = sqrt(6) x string force
    (the known equilibrium); the general self-stress is one state with exactly
    these ratios, and ``tenseg analyze ball`` reports it stable."""
    length = 3.0
    s = build("ball", length=length)
    np.testing.assert_allclose(s.lengths[s.n_bars:], math.sqrt(6) / 4 * length, rtol=1e-14)
    f = np.abs(s.force_density) * s.lengths
    np.testing.assert_allclose(f[: s.n_bars] / f[s.n_bars:].mean(), math.sqrt(6), rtol=1e-13)
    res = CliRunner().invoke(main, ["analyze", "ball", "--length", "3", "--json",
                                    "--prestress", "lp"])
    out = json.loads(res.output)
    assert (out["self_stress_count"], out["stable"], out["prestress_feasible"]) == (1, True, True)
    sigma = np.array(out["force_density"])
    np.testing.assert_allclose(sigma[:6] / sigma[6:].mean(), -1.5, rtol=1e-12)
