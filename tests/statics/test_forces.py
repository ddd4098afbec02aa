"""solve_member_forces: design load cases from equilibrium (Secs. 2.6, 3.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import StaticsError, StructureError
from tenseg.statics import equilibrium_residual, solve_member_forces
from tenseg.topologies import planar_cross, regular_prism, tbar


def _idle_tbar(s, N=2):
    """Radial bars and strings of a T-Bar unit: slack in the loaded case (book line 1580)."""
    return [*range(N), *range(s.n_bars, s.n_members)]


@pytest.mark.parametrize("N", [2, 3])
def test_loaded_tbar_unit_carries_the_load_down_its_axis(N):
    s = tbar(1, 0.4, N=N, f=2.5)
    r = solve_member_forces(s, zero=_idle_tbar(s, N))
    np.testing.assert_allclose(r.force[N:s.n_bars], -2.5, rtol=1e-13)
    assert r.n_unknown == 2 and r.residual < 1e-14 and r.compressed_strings.size == 0
    # the forces are in equilibrium with the structure's loads
    R = equilibrium_residual(s, r.force_density)
    assert np.abs(R).max() < 1e-13


@pytest.mark.parametrize("N", [2, 3, 4])
def test_unloaded_tbar_unit_from_its_string_prestress(N):
    # Fig. 3.5 (book line 1575); N radial bars: t = f / (N cos a), f(l_v) = 2 f tan(a) / N
    a, f = 0.3, 2.0
    s = tbar(1, a, N=N, f=f)
    t = f / (N * math.cos(a))
    # for N = 4 the opposite tips pair up into more than one self-stress: give all the
    # strings from one end (strings run end P -> tips, then end Q -> tips)
    r = solve_member_forces(s, loads=0, given={s.n_bars + j: t for j in range(N)})
    np.testing.assert_allclose(r.force[:N], -2 * f * math.tan(a) / N, rtol=1e-12)
    np.testing.assert_allclose(r.force[N:s.n_bars], -f, rtol=1e-12)
    np.testing.assert_allclose(r.force[s.n_bars:], t, rtol=1e-12)


def test_prism_prestress_matches_the_generator():
    s = regular_prism(4)
    k = s.n_bars
    r = solve_member_forces(s, loads=0, given={k: float(s.member_forces[k])})
    np.testing.assert_allclose(r.force, s.member_forces, rtol=1e-10, atol=1e-12)


def test_supports_take_the_reactions():
    s = tbar(1, 0.4, f=1.0)
    held = s.with_supports([(0, "xy")])                     # node 0 held in every direction
    W = np.zeros((2, s.n_nodes))
    W[0, 1] = -1.0                                  # push node 1 towards node 0 only
    r = solve_member_forces(held, loads=W, zero=_idle_tbar(s))
    np.testing.assert_allclose(r.force[2:4], -1.0, rtol=1e-13)


def test_errors_name_the_problem():
    s = tbar(1, 0.3, f=2.0)
    t = 1 / math.cos(0.3)
    with pytest.raises(StaticsError, match="cannot carry these loads: node 3 is along y out of "
                                           "balance"):
        solve_member_forces(s, loads=0, given={s.n_bars: t}, zero=[0])
    with pytest.raises(StaticsError, match=r"does not determine the forces of .*self-stress"):
        solve_member_forces(s, loads=0)
    with pytest.raises(StaticsError, match="does not determine"):
        solve_member_forces(tbar(2, 0.3), loads=0, given={tbar(2, 0.3).n_bars: t})
    with pytest.raises(StaticsError, match="no load and no given force"):
        solve_member_forces(s, loads=0, zero=np.ones(s.n_members, dtype=bool))
    with pytest.raises(StructureError, match="both given a force and slack"):
        solve_member_forces(s, given={0: 1.0}, zero=[0])
    with pytest.raises(StructureError, match="zero names member 99"):
        solve_member_forces(s, zero=[99])
    with pytest.raises(StructureError, match="given must be a mapping"):
        solve_member_forces(s, given=[1.0])
    with pytest.raises(StructureError, match="must be finite"):
        solve_member_forces(s, given={4: float("nan")})
    with pytest.raises(StructureError, match="mask has shape"):
        solve_member_forces(s, zero=np.ones(3, dtype=bool))


def test_pushed_strings_are_reported():
    # with the axial bar 2 slack the load must go round through the strings, pushing them
    s = tbar(1, 0.3, f=2.0)
    r = solve_member_forces(s, zero=[2])
    assert set(r.compressed_strings.tolist()) == set(range(s.n_bars, s.n_members))


def test_large_unknown_blocks_use_the_iterative_solver(monkeypatch):
    import tenseg.statics.forces as forces

    s = planar_cross(gamma=1.5)
    dense = solve_member_forces(s, loads=0, given={2: float(s.member_forces[2])})
    monkeypatch.setattr(forces, "DENSE_LIMIT", 0)
    sparse = solve_member_forces(s, loads=0, given={2: float(s.member_forces[2])})
    np.testing.assert_allclose(sparse.force, dense.force, rtol=1e-10)
    two = tbar(2, 0.3)                              # two levels: two self-stresses
    with pytest.raises(StaticsError, match="does not determine"):
        solve_member_forces(two, loads=0, given={two.n_bars: 1.0})
    assert dense.to_dict()["null_reasons"] == {}
