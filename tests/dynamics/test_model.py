"""The rod model (tenseg.dynamics.model): formulations, energy, constraints, states, errors."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import Structure
from tenseg.dynamics.model import (
    DEFAULT_BAR_RADIUS,
    STANDARD_GRAVITY,
    rod_model,
)
from tenseg.errors import StructureError
from tenseg.materials import STEEL
from tenseg.supports import Roller
from tenseg.topologies import (
    class1_prism,
    pinned_rod,
    planar_cross,
    prism_tower,
    six_bar_ball,
    snelson_tower_geometry,
)


def _soft(s: Structure, mass: float = 1.0, kappa: float = 50.0) -> Structure:
    """Unit masses and soft strings: motions of O(1) in O(1) s."""
    return s.with_mass(np.r_[np.full(s.n_bars, mass), np.zeros(s.n_strings)]).with_stiffness(
        bars=1e6, strings=kappa)


def _moving(model, seed=0, eps=0.05, speed=1.0):
    rng = np.random.default_rng(seed)
    x = model.perturbed_state(eps, seed=seed).copy()
    nq = model.n_coordinates
    x[nq:] = speed * rng.standard_normal(nq)
    return model.project(x)


def _node_acc(model, x):
    """N'' = Q'' Psi^T: the node accelerations of the state derivative."""
    nq = model.n_coordinates
    dx = model.rhs(0.0, x)
    return model.node_velocities(np.concatenate([x[nq:], dx[nq:]]))


def _prism_loaded():
    s = _soft(class1_prism(lambda_=5.0))
    return s.with_loads(np.random.default_rng(9).standard_normal((3, 6)))


CASES = {
    "prism": lambda: _prism_loaded(),
    "ball": lambda: _soft(six_bar_ball(gamma=3.0)),
    "cross-2d": lambda: _soft(planar_cross(gamma=2.0)),
    "tower": lambda: _soft(snelson_tower_geometry(3, 4)),
}


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("reference", ["center", "start", 0.8])
def test_free_and_constrained_formulations_give_the_same_node_accelerations(name, reference):
    s = CASES[name]()
    free = rod_model(s, gravity=True, damping=0.3)
    other = rod_model(s, formulation="constrained", gravity=True, damping=0.3,
                      reference=reference)
    assert free.formulation == "free" and other.formulation == "constrained"
    x = _moving(free, seed=4)
    y = other.initial_state(free.nodes(x), free.node_velocities(x))
    np.testing.assert_allclose(other.nodes(y), free.nodes(x), atol=1e-13)
    a, b = _node_acc(free, x), _node_acc(other, y)
    np.testing.assert_allclose(b, a, rtol=1e-10, atol=1e-10 * np.abs(a).max())
    # same tensions and energy
    np.testing.assert_allclose(other.string_tensions(y), free.string_tensions(x), rtol=1e-10,
                               atol=1e-12)
    assert other.energy(y).total == pytest.approx(free.energy(x).total, rel=1e-10)


def _example_5_8():
    return _soft(class1_prism(lambda_=5.0)).with_supports([(0, "xyz"), (2, "z"), (4, "xz")])


def _oblique():
    # rod 0 slides on an oblique plane at node 0, rod 1 along an oblique line at node 3
    s = _soft(class1_prism(lambda_=5.0))
    return s.with_supports([Roller.plane(0, [1.0, 1.0, 2.0]),
                            Roller.line(3, [0.3, -1.0, 0.5])])


ENERGY_CASES = {
    "free prism, loads, gravity": lambda: rod_model(_prism_loaded(), gravity=True),
    "free sigma=0.3": lambda: rod_model(_prism_loaded(), reference=0.3, gravity=True),
    "Example 5.8": lambda: rod_model(_example_5_8(), gravity=[0.3, -1.0, -9.0]),
    "pinned rod": lambda: rod_model(_soft(pinned_rod(lambda_=5.0)), gravity=True),
    "rollers": lambda: rod_model(_oblique(), gravity=True),
    "plane": lambda: rod_model(_soft(planar_cross(gamma=2.0)), gravity=2.0),
    "ball": lambda: rod_model(_soft(six_bar_ball(gamma=3.0))),
}


@pytest.mark.parametrize("name", sorted(ENERGY_CASES))
def test_undamped_rhs_conserves_energy(name):
    # d/dt E(x) along x' = rhs(x) is zero: central difference of E on x +- h rhs, error O(h^2)
    model = ENERGY_CASES[name]()
    x = _moving(model, seed=1)
    dx = model.rhs(0.0, x)
    nq = model.n_coordinates
    h = 1e-6
    dE = (model.energy(x + h * dx).total - model.energy(x - h * dx).total) / (2 * h)
    # scale of the power: sum |f_q . qdot| (each term alone would change E at that rate)
    power = np.abs(model.coordinate_forces(x) * x[nq:]).sum() + abs(
        model.energy(x).kinetic)
    assert abs(dE) < 1e-7 * power
    # and the rods' constraint to second order, (5.25): b . b'' + |b'|^2 = 0
    k = model.n_rods
    R, B = model.rod_coordinates(x)
    _, Bd = model.rod_velocities(x)
    xx = np.concatenate([x[nq:], dx[nq:]])
    _, Bdd = model.rod_velocities(xx)
    np.testing.assert_allclose((B * Bdd).sum(0) + (Bd * Bd).sum(0), 0.0,
                               atol=1e-10 * (np.abs(Bdd).max() + 1.0))
    assert R.shape == (model.dim, k)


def test_damping_dissipates_c_ldot_squared():
    # at 40 deg twist every string carries prestress (at 30 deg the diagonals carry none)
    s = _soft(class1_prism(lambda_=20.0, alpha=np.deg2rad(40.0)), kappa=200.0)
    c = 0.7
    model = rod_model(s, damping=c)
    x = _moving(model, seed=2, eps=0.0, speed=0.05)
    assert not model.slack(x).any()
    dx = model.rhs(0.0, x)
    nq = model.n_coordinates
    h = 1e-6
    dE = (model.energy(x + h * dx).total - model.energy(x - h * dx).total) / (2 * h)
    # ldot_i = s_i . sdot_i / l_i
    N, V = model.nodes(x), model.node_velocities(x)
    Cs = model.C_s
    S, Sd = (Cs @ N.T), (Cs @ V.T)
    ldot = (S * Sd).sum(1) / np.linalg.norm(S, axis=1)
    assert dE < 0
    assert dE == pytest.approx(-c * np.sum(ldot ** 2), rel=1e-6)
    assert np.allclose(model.string_tensions(x),
                       rod_model(s).string_tensions(x) + c * ldot, rtol=1e-12)
    assert any("damping" in note for note in model.notes)
    del nq


def test_supported_nodes_keep_their_constraints():
    for s in (_example_5_8(), _oblique()):
        model = rod_model(s, gravity=True)
        x = _moving(model, seed=3)
        acc = _node_acc(model, x)
        N, V = model.nodes(x), model.node_velocities(x)
        for con in model.constraints:
            if con.node is None:
                continue
            i = con.node
            np.testing.assert_allclose(con.D @ N[:, i], con.r_bar, atol=1e-13)
            np.testing.assert_allclose(con.D @ V[:, i], 0.0, atol=1e-13)
            np.testing.assert_allclose(con.D @ acc[:, i], 0.0, atol=1e-9 * np.abs(acc).max())
            np.testing.assert_allclose(con.E.T @ con.E, np.eye(con.E.shape[1]), atol=1e-14)
            np.testing.assert_allclose(con.D @ con.E, 0.0, atol=1e-14)
    # fixed nodes (on no rod) never move
    model = rod_model(_soft(pinned_rod(lambda_=5.0)))
    x = _moving(model)
    np.testing.assert_array_equal(model.nodes(x)[:, 2:], model.structure.nodes[:, 2:])


def test_states_round_trip():
    model = rod_model(_example_5_8())
    x0 = model.initial_state()
    np.testing.assert_allclose(model.nodes(x0), model.structure.nodes, atol=1e-15)
    assert model.energy(x0).kinetic == 0.0
    x = _moving(model, seed=5)
    y = model.initial_state(model.nodes(x), model.node_velocities(x))
    np.testing.assert_allclose(y, x, atol=1e-13)
    # perturbed states: reproducible, rods keep their lengths and supports, velocities zero
    a, b = model.perturbed_state(0.1, seed=3), model.perturbed_state(0.1, seed=3)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, model.perturbed_state(0.1, seed=4))
    assert model.unit_error(a) < 1e-15
    N = model.nodes(a)
    bars = model.structure.bars
    np.testing.assert_allclose(np.linalg.norm(N[:, bars[:, 1]] - N[:, bars[:, 0]], axis=0),
                               model.lengths, rtol=1e-14)
    moved = np.linalg.norm(N - model.structure.nodes, axis=0)
    assert 0.01 < moved.max() < 1.0
    np.testing.assert_array_equal(model.perturbed_state(0.0), x0)
    np.testing.assert_array_equal(a[model.n_coordinates:], 0.0)


def test_unit_error_and_projection():
    model = rod_model(_prism_loaded())
    x = _moving(model)
    assert model.unit_error(x) < 1e-15
    y = x.copy()
    y[model.n_coordinates - 3:model.n_coordinates] *= 1.01  # stretch b_3
    y[-3:] += 0.2
    assert model.unit_error(y) == pytest.approx(0.01, rel=1e-12)
    z = model.project(y)
    assert model.unit_error(z) < 1e-15
    _, B = model.rod_coordinates(z)
    _, Bd = model.rod_velocities(z)
    np.testing.assert_allclose((B * Bd).sum(0), 0.0, atol=1e-15)
    assert model.unit_error(y) == pytest.approx(0.01, rel=1e-12)  # y is untouched


def test_string_tensions_and_slack():
    s = _soft(class1_prism(lambda_=5.0))
    model = rod_model(s)
    props = model.structure.member_properties
    kappa, l0 = props.stiffness[3:], props.rest_length[3:]
    x = model.initial_state()
    length = model.string_lengths(x)
    np.testing.assert_allclose(length, s.string_lengths, rtol=1e-14)
    # the prestress of the structure is the initial tension: t = gamma l (rest lengths (2.7))
    np.testing.assert_allclose(model.string_tensions(x), np.maximum(s.gamma, 0) * length,
                               rtol=1e-9, atol=1e-9)
    # squeeze the prism: strings shorter than l0 are slack and carry nothing
    N = model.structure.nodes.copy()
    N[2] *= 0.5
    squeezed = rod_model(s.replace(nodes=N, force_density=None,
                                   rest_length=model.structure.rest_length))
    y = squeezed.initial_state()
    slack = squeezed.slack(y)
    t = squeezed.string_tensions(y)
    assert slack.any() and not slack.all()
    np.testing.assert_array_equal(t[slack], 0.0)
    ln = squeezed.string_lengths(y)
    np.testing.assert_allclose(t[~slack], (kappa * (ln - l0))[~slack], rtol=1e-12)
    assert np.all(t >= 0)
    del l0, kappa


def test_defaults_are_applied_and_noted():
    s = class1_prism()  # force densities only
    model = rod_model(s)
    ell = s.bar_lengths
    np.testing.assert_allclose(model.masses, STEEL.density * np.pi * DEFAULT_BAR_RADIUS ** 2 * ell,
                               rtol=1e-14)
    assert len(model.notes) == 3 and "steel" in model.notes[0]
    props = model.structure.member_properties
    assert props.known("stiffness") and props.known("rest_length") and props.known("mass")
    # the structure's prestress is kept: the used member data give back its force densities
    np.testing.assert_allclose(props.force_density[3:], s.force_density[3:], rtol=1e-9,
                               atol=1e-12)
    unit = rod_model(s.replace(force_density=None), defaults="unit")
    np.testing.assert_array_equal(unit.masses, 1.0)
    np.testing.assert_array_equal(unit.structure.member_properties.stiffness[3:], 1.0)
    assert any("unstressed" in note for note in unit.notes)
    with pytest.raises(StructureError, match=r"mass of bar 0 .* is unknown"):
        rod_model(s, defaults="none")
    # given data win over defaults
    given = rod_model(_soft(s, mass=2.5, kappa=80.0))
    np.testing.assert_array_equal(given.masses, 2.5)
    np.testing.assert_array_equal(given.structure.member_properties.stiffness[3:], 80.0)
    assert not any("mass" in note and "bars" in note for note in given.notes)


def test_gravity_options():
    s = _soft(class1_prism())
    assert rod_model(s).gravity.tolist() == [0.0, 0.0, 0.0]
    assert rod_model(s, gravity=True).gravity.tolist() == [0.0, 0.0, -STANDARD_GRAVITY]
    assert rod_model(s, gravity=9.0).gravity.tolist() == [0.0, 0.0, -9.0]
    assert rod_model(s, gravity=[1.0, 2.0, 3.0]).gravity.tolist() == [1.0, 2.0, 3.0]
    assert rod_model(_soft(planar_cross()), gravity=1.0).gravity.tolist() == [0.0, -1.0]
    # a free body under gravity alone falls at g
    model = rod_model(s, gravity=True)
    rods = Structure(s.nodes, bars=s.bars, mass=2.0)  # no strings at all
    free_fall = rod_model(rods, gravity=[0.0, 0.0, -4.0])
    x = _moving(free_fall, seed=1)
    acc = _node_acc(free_fall, x)
    R, _ = free_fall.rod_velocities(np.concatenate([x[free_fall.n_coordinates:],
                                                   free_fall.rhs(0.0, x)[18:]]))
    np.testing.assert_allclose(R, [[0.0] * 3, [0.0] * 3, [-4.0] * 3], atol=1e-14)
    assert np.all(np.isfinite(acc))
    del model


def test_large_class1_tower_builds_and_is_vectorised():
    s = snelson_tower_geometry(20, 3)
    model = rod_model(s, damping=0.1)
    assert model.n_rods == 60 and model.formulation == "free"
    x = model.perturbed_state(0.01)
    assert np.all(np.isfinite(model.rhs(0.0, x)))


def _bad(name):
    s = _soft(class1_prism())
    return {
        # (with unsupported nodes these would be point masses: a cable net)
        "no bars": lambda: rod_model(Structure(np.eye(3), strings=[[0, 1], [1, 2]],
                                               supports=[(i, "xyz") for i in range(3)])),
        "zero mass": lambda: rod_model(s.with_mass(np.r_[1.0, 0.0, 1.0, np.zeros(12)])),
        "class 2": lambda: rod_model(prism_tower(3)),
        "loose node": lambda: rod_model(Structure(
            np.array([[0.0, 1.0, 0.5], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]), bars=[[0, 1]],
            strings=[[0, 2], [1, 2]], mass=[1.0, 0.0, 0.0], stiffness=1.0)),
        "two supports": lambda: rod_model(s.with_supports([(0, "z"), (1, "x")])),
        "free with supports": lambda: rod_model(s.with_supports([(0, "z")]), formulation="free"),
        "free off centre": lambda: rod_model(s, formulation="free", reference="start"),
        "formulation": lambda: rod_model(s, formulation="fast"),
        "defaults": lambda: rod_model(s, defaults="wood"),
        "damping": lambda: rod_model(s, damping=-1.0),
        "gravity": lambda: rod_model(s, gravity=[0.0, 1.0]),
        "reference": lambda: rod_model(s, reference=[0.5, 0.5]),
        "state": lambda: rod_model(s).rhs(0.0, np.zeros(5)),
        "nodes": lambda: rod_model(s).initial_state(s.nodes * 2.0),
        "velocities": lambda: rod_model(s).initial_state(velocities=s.nodes),
        "off support": lambda: rod_model(s.with_supports([(0, "z")])).initial_state(
            s.nodes + np.array([[0.0], [0.0], [0.1]])),
        "rest length": lambda: rod_model(class1_prism(lambda_=10.0), defaults="unit"),
        "eps": lambda: rod_model(s).perturbed_state(-0.1),
    }[name]


@pytest.mark.parametrize(("name", "match"), [
    ("no bars", "no bars"),
    ("zero mass", r"mass of bar 1 .* is 0 kg"),
    ("class 2", r"the structure is class 2: 2 bars meet at node 3"),
    ("loose node", r"node 2 is on no rod and has no support"),
    ("two supports", r"bar 0 .* has supports at both nodes \[0, 1\]"),
    ("free with supports", "formulation='free'"),
    ("free off centre", "reference must be 'center'"),
    ("formulation", "formulation must be one of"),
    ("defaults", "defaults must be one of"),
    ("damping", "damping must be"),
    ("gravity", "gravity"),
    ("reference", "reference has 2 values; expected 3"),
    ("state", r"state x has shape \(5,\)"),
    ("nodes", r"bar 0 .* m long in the given nodes"),
    ("velocities", "velocities stretch bar"),
    ("off support", "violates its support"),
    ("rest length", r"rest length of string .* would be"),
    ("eps", "eps must be"),
])
def test_bad_input_gives_a_clear_error(name, match):
    with pytest.raises(StructureError, match=match):
        _bad(name)()


def test_prestress_from_the_statics_when_none_is_given():
    # issue 9 item 3: without force densities or rest lengths the rod model takes the
    # prestress the statics finds (the LP), and the structure starts at rest in equilibrium
    from tenseg.dynamics import rod_model
    from tenseg.topologies import regular_prism

    bare = regular_prism(3).replace(force_density=None)
    m = rod_model(bare)
    assert "tenseg.prestress" in m.notes[0]
    x0 = m.initial_state()
    assert np.all(m.string_tensions(x0) > 0)
    acc = m.rhs(0.0, x0)[m.n_state // 2:]
    assert np.abs(acc).max() < 1e-8 * np.abs(m.string_tensions(x0)).max() / m.masses.min()
    unstressed = rod_model(bare, prestress="none")
    assert np.all(unstressed.string_tensions(unstressed.initial_state()) == 0)
    assert "unstressed" in unstressed.notes[-1]
