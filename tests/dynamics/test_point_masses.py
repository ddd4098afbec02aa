"""Point masses and bars held still in the rod model (issue 9, item 2).

A node on no rod that is not fixed in every direction is a point mass: a column
p of :math:`\\mathbf Q = [\\mathbf R\\ \\mathbf B\\ \\mathbf P]` with
:math:`\\boldsymbol\\Psi` holding 1 at its node, so :math:`\\mathbf N = \\mathbf Q
\\boldsymbol\\Psi^T + \\mathbf Y` (5.17) still holds; its mass :math:`m_p` is half the
mass of every string that meets it (the lumped model of
:func:`tenseg.members.lumped_node_masses`), and it moves by
:math:`m_p\\ddot{\\mathbf p} = \\mathbf f_{\\mathbf p}` (restricted to its free directions
under a support).  A bar with both nodes fixed is no rod: its nodes join Y.

Measured (DOP853 at rtol 1e-12, atol 1e-13): the hanging mass and the mass between
two anchors follow a cos(omega t) to 3e-13 m (amplitude 1e-2 m), and the fitted
frequency agrees with sqrt(kappa/m) and sqrt(2 kappa/m) to 4e-13; the transverse
mode of the prestressed string agrees with sqrt(2 T / (m L)) to 3.6e-6 at an
amplitude of 1e-3 L (the O((a/L)^2 kappa L / T) nonlinearity: about 3/8 x 1e-6 x 19);
the model and the nodal reference of tests/dynamics/reference.py agree to 1e-14 to
3e-14 m over 1 s (the nodes moved 0.015 to 4.9 m); the free and the constrained
formulations to 1e-14 m; undamped, the energy holds to 1e-12 of its size; the damped
tripod comes to rest (3e-10 m/s) with tensions that differ from those of
solve_member_forces by 2e-9 (relative).
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from dynamics.reference import NodalModel
from tenseg import Structure, lumped_node_masses, solve_member_forces
from tenseg.dynamics.integrate import RK4, Adaptive, simulate
from tenseg.dynamics.model import DEFAULT_STRING_RADIUS, rod_model
from tenseg.errors import StructureError
from tenseg.materials import STEEL
from tenseg.supports import Roller
from tenseg.topologies import pinned_rod, regular_prism

TIGHT = Adaptive(rtol=1e-12, atol=1e-13)
AGREE = 1e-9  # m: the bound for the independent formulation over 1 s
G = np.array([0.0, 0.0, -9.81])


def _extend(s: Structure, nodes, strings, *, kappa, stretch, string_mass,
            supports=(), rollers=(), bars=()) -> Structure:
    """s with new nodes, strings (kappa N/m, rest length l / (1 + stretch), the given
    masses) and bars (1e6 N/m, 1 kg); s's own strings are massless."""
    nodes = np.hstack([s.nodes, np.asarray(nodes, dtype=float).reshape(s.dim, -1)])
    bars_all = np.vstack([s.bars, np.asarray(bars, dtype=np.intp).reshape(-1, 2)])
    strings_all = np.vstack([s.strings, np.asarray(strings, dtype=np.intp).reshape(-1, 2)])
    props = s.member_properties
    nb, ns = s.n_bars, s.n_strings
    nb_new, ns_new = len(bars_all) - nb, len(strings_all) - ns
    new_len = np.linalg.norm(nodes[:, strings_all[ns:, 1]] - nodes[:, strings_all[ns:, 0]],
                             axis=0)
    bar_len = np.linalg.norm(nodes[:, bars_all[nb:, 1]] - nodes[:, bars_all[nb:, 0]], axis=0)
    stiffness = np.r_[props.stiffness[:nb], np.full(nb_new, 1e6), props.stiffness[nb:],
                      np.broadcast_to(kappa, (ns_new,))]
    rest = np.r_[props.rest_length[:nb], bar_len, props.rest_length[nb:],
                 new_len / (1.0 + np.broadcast_to(stretch, (ns_new,)))]
    mass = np.r_[props.mass[:nb], np.ones(nb_new), np.zeros(ns),
                 np.broadcast_to(string_mass, (ns_new,))]
    old_sup = [(int(i), "".join("xyz"[a] for a in np.flatnonzero(s.supports[:, i])))
               for i in np.flatnonzero(s.supports.any(axis=0))]
    return Structure(nodes, bars=bars_all, strings=strings_all,
                     supports=old_sup + list(supports), rollers=list(s.rollers) + list(rollers),
                     stiffness=stiffness, rest_length=rest, mass=mass)


def _prism_with_mass() -> Structure:
    """The prism of test_reference with a point mass at its centre on six soft strings."""
    s = regular_prism(3, lambda_=10.0).with_stiffness(bars=1e6, strings=200.0)
    s = s.with_mass(np.r_[1.0, 1.5, 2.0, np.zeros(s.n_strings)])
    # node 6 at the centre, equidistant from all six nodes: in equilibrium by symmetry
    return _extend(s, [0.0, 0.0, 0.5], [[0, 6], [1, 6], [2, 6], [3, 6], [4, 6], [5, 6]],
                   kappa=50.0, stretch=0.03, string_mass=0.2)


@cache
def _pinned_mix() -> Structure:
    """The pinned rod of Example 6.1 with: node 5 hanging from its tip (a point mass),
    node 6 sliding on the plane z = 0 (a point mass with a support), and a bar held still
    between the fixed nodes 7 and 8, which also holds node 5; at rest under gravity (the
    nodes where a damped run settles), so that small motions about it keep every string
    taut."""
    s = pinned_rod(lambda_=50.0).with_stiffness(bars=1e6, strings=1000.0)
    s = s.with_mass(np.r_[0.2, np.zeros(s.n_strings)])
    tip = s.nodes[:, 1]
    new = np.column_stack([tip + np.array([0.0, 0.1, -0.6]), [0.2, -0.6, 0.0], [0.6, 0.0, -0.9],
                           [-0.3, 0.4, -0.9]])
    s = _extend(s, new, [[1, 5], [7, 5], [8, 5], [1, 6], [2, 6], [4, 6]],
                kappa=100.0, stretch=0.05, string_mass=np.r_[0.3, 0.2, 0.2, 0.1, 0.1, 0.1],
                supports=[(6, "z"), (7, "xyz"), (8, "xyz")], bars=[[7, 8]])
    model = rod_model(s, gravity=G, damping=5.0)
    run = simulate(model, 3.0, integrator=RK4(1e-3), save_every=1000)
    return s.replace(nodes=model.nodes(run.states[-1]))


def _point_masses(s: Structure) -> np.ndarray:
    """Half of each string's mass at its ends, only at the nodes on no bar (the test's own
    count, for the reference)."""
    nb = s.n_bars
    m = np.zeros(s.n_nodes)
    for (a, b), mass in zip(s.strings, s.member_properties.mass[nb:], strict=True):
        m[a] += 0.5 * mass
        m[b] += 0.5 * mass
    m[s.bars.ravel()] = 0.0
    return m


def _line(L=1.0, tension=20.0, kappa=400.0, m=0.5, dim=3) -> Structure:
    """A point mass (node 1) between the fixed nodes 0 and 2 on two equal prestressed
    strings along x, each of mass 2 m / 2 (so m_p = m)."""
    nodes = np.zeros((dim, 3))
    nodes[0] = [-L, 0.0, L]
    l0 = L - tension / kappa
    return Structure(nodes, strings=[[0, 1], [1, 2]],
                     supports=[(0, "xyz"[:dim]), (2, "xyz"[:dim])], stiffness=kappa,
                     rest_length=l0, mass=m)


def _fit_omega(t, u, a, omega0) -> float:
    """The frequency that best fits u = a cos(omega t): Gauss-Newton from omega0 (a
    minimiser of the squared misfit would find omega to only sqrt(eps))."""
    w = omega0
    for _ in range(5):
        r = u - a * np.cos(w * t)
        jac = a * t * np.sin(w * t)
        w -= float(jac @ r) / float(jac @ jac)
    return w


# ------------------------------------------------------------------ frequencies
def test_hanging_mass_oscillates_at_sqrt_k_over_m():
    # one string of kappa from a fixed node, gravity: the motion along the string is
    # exactly harmonic about the static stretch m g / kappa, omega = sqrt(kappa / m)
    kappa, m, l0, a = 250.0, 0.4, 1.0, 0.01
    z_eq = -(l0 + m * 9.81 / kappa)
    s = Structure(np.array([[0.0, 0.0], [0.0, 0.0], [0.0, z_eq - a]]), strings=[[0, 1]],
                  supports=[(0, "xyz")], stiffness=kappa, rest_length=l0, mass=2.0 * m)
    model = rod_model(s, gravity=G)
    assert model.n_rods == 0 and model.point_nodes.tolist() == [1]
    np.testing.assert_allclose(model.point_masses, [m], rtol=1e-15)
    omega = np.sqrt(kappa / m)
    run = simulate(model, 3.0, integrator=TIGHT)
    u = run.nodes[:, 2, 1] - z_eq
    err = np.abs(u + a * np.cos(omega * run.times)).max()
    assert err < 1e-10 * 3 * omega, err   # about 1e-12 m measured
    assert abs(_fit_omega(run.times, -u, a, omega) / omega - 1.0) < 1e-9
    assert not run.slack.any()
    # the motion stays on the string: no sideways drift
    assert np.abs(run.nodes[:, :2, 1]).max() < 1e-14


@pytest.mark.parametrize("dim", [2, 3])
def test_mass_between_anchors_axial_and_transverse_frequencies(dim):
    L, T, kappa, m = 1.0, 20.0, 400.0, 0.5
    s = _line(L, T, kappa, m, dim)
    model = rod_model(s)
    assert model.formulation == "free"
    np.testing.assert_allclose(model.point_masses, [m], rtol=1e-15)
    # axial: both strings stay taut, the force is exactly -2 kappa u: omega = sqrt(2 kappa/m)
    a = 0.01
    N = s.nodes.copy()
    N[0, 1] = a
    omega = np.sqrt(2.0 * kappa / m)
    run = simulate(model, 1.0, model.initial_state(N), integrator=TIGHT)
    assert np.abs(run.nodes[:, 0, 1] - a * np.cos(omega * run.times)).max() < 1e-11
    assert abs(_fit_omega(run.times, run.nodes[:, 0, 1], a, omega) / omega - 1.0) < 1e-9
    # transverse, small: the string's geometric stiffness 2 T / L, omega = sqrt(2 T / (m L))
    # up to O((a/L)^2 kappa L / T) = 1e-5 at a = 1e-3 L
    a = 1e-3 * L
    N = s.nodes.copy()
    N[1, 1] = a
    omega = np.sqrt(2.0 * T / (m * L))
    run = simulate(model, 2.0 * 2 * np.pi / omega, model.initial_state(N), integrator=TIGHT)
    fit = _fit_omega(run.times, run.nodes[:, 1, 1], a, omega)
    assert abs(fit / omega - 1.0) < 1e-5, fit / omega - 1.0   # 3.6e-6 measured


# ------------------------------------------------------------------ energy, formulations
@pytest.mark.parametrize("gravity", [None, G])
def test_energy_is_conserved_with_point_masses(gravity):
    s = _prism_with_mass()
    model = rod_model(s, gravity=gravity)
    assert model.formulation == "free" and model.n_rods == 3 and model.n_points == 1
    x0 = model.perturbed_state(0.002, seed=3)
    run = simulate(model, 1.0, x0, integrator=TIGHT)
    assert not run.slack.any()   # a slack switch costs the adaptive solver its accuracy
    E = run.energy[:, 3]
    assert np.abs(E - E[0]).max() < 1e-10 * np.abs(run.energy[0, :3]).sum()
    assert run.energy[:, 0].max() > 1e-2       # it moves
    # RK4 too: the energy drift shrinks with dt (4th order), the point mass moves
    fixed = simulate(model, 0.2, x0, integrator=RK4(1e-3))
    assert np.abs(fixed.energy[:, 3] - E[0]).max() < 1e-6 * np.abs(run.energy[0, :3]).sum()
    assert np.ptp(fixed.nodes[:, :, 6], axis=0).max() > 1e-4


def test_free_and_constrained_formulations_agree_with_point_masses():
    s = _prism_with_mass()
    free = rod_model(s)
    con = rod_model(s, formulation="constrained")
    assert free.formulation == "free" and con.formulation == "constrained"
    N0 = free.nodes(free.perturbed_state(0.002, seed=1))
    rng = np.random.default_rng(2)
    V = rng.standard_normal(N0.shape) * 0.05
    # rigid-rod velocities: remove the stretch of each bar
    for a, b in s.bars:
        e = (N0[:, b] - N0[:, a]) / np.linalg.norm(N0[:, b] - N0[:, a])
        dv = (V[:, b] - V[:, a]) @ e
        V[:, a] += 0.5 * dv * e
        V[:, b] -= 0.5 * dv * e
    xf, xc = free.initial_state(N0, V), con.initial_state(N0, V)
    np.testing.assert_allclose(con.energy(xc), free.energy(xf), rtol=1e-13)
    rf = simulate(free, 1.0, xf, integrator=TIGHT)
    rc = simulate(con, 1.0, xc, integrator=TIGHT)
    assert not rf.slack.any()
    assert np.abs(rf.nodes[-1] - rf.nodes[0]).max() > 1e-2
    assert np.abs(rf.nodes[-1] - rc.nodes[-1]).max() < 1e-9
    # the same in reference point sigma = 0 (the start nodes)
    rs = simulate(rod_model(s, reference="start"), 1.0,
                  rod_model(s, reference="start").initial_state(N0, V), integrator=TIGHT)
    assert np.abs(rf.nodes[-1] - rs.nodes[-1]).max() < 1e-9


# ------------------------------------------------------------------ the nodal reference
REFERENCE = {
    "prism+point mass": (_prism_with_mass, {}, 0.02),
    "prism+point mass, gravity, damping": (_prism_with_mass, {"gravity": G, "damping": 0.3},
                                          0.02),
    "pinned rod, hanging and sliding masses, bar held still": (_pinned_mix, {"gravity": G},
                                                               0.05),
}


@pytest.mark.parametrize("case", sorted(REFERENCE))
def test_point_masses_agree_with_nodal_reference(case):
    build, options, speed = REFERENCE[case]
    s = build()
    pm = _point_masses(s)
    ref = NodalModel(s, gravity=options.get("gravity"), damping=options.get("damping", 0.0),
                     point_masses=pm)
    model = rod_model(s, **options)
    np.testing.assert_allclose(model.point_masses, pm[model.point_nodes], rtol=1e-15)
    xr = ref.perturbed_state(2e-3, speed=speed, seed=4)
    x0 = model.initial_state(ref.nodes(xr), ref.node_velocities(xr))
    np.testing.assert_allclose(model.nodes(x0), ref.nodes(xr), atol=1e-12)
    np.testing.assert_allclose(model.node_velocities(x0), ref.node_velocities(xr), atol=1e-12)
    e_model, e_ref = model.energy(x0), ref.energy(xr)
    np.testing.assert_allclose(e_model.kinetic, e_ref.kinetic, rtol=1e-12)
    np.testing.assert_allclose(e_model.strings, e_ref.strings, rtol=1e-12)
    run = simulate(model, 1.0, x0, integrator=TIGHT)
    sol = ref.solve(1.0, xr)
    assert not run.slack.any(), "a slack string makes the comparison non-smooth"
    N_ref = ref.nodes(sol.y[:, -1])
    err = np.abs(run.nodes[-1] - N_ref).max()
    moved = np.abs(N_ref[:, model.point_nodes] - ref.nodes(xr)[:, model.point_nodes]).max()
    assert moved > 1e-3, "the point masses must move enough to test something"
    assert err < AGREE, (case, err, moved)
    # energies differ by the constant gravity potential of the bar held still
    drift_m = run.energy[-1, 3] - run.energy[0, 3]
    drift_r = ref.energy(sol.y[:, -1]).total - ref.energy(xr).total
    assert abs(drift_m - drift_r) < 1e-8 * max(abs(e_ref.total), 1.0)


# ------------------------------------------------------------------ statics
def test_damped_point_mass_settles_to_the_static_equilibrium():
    # a 1 kg mass under gravity on three strings from fixed anchors above it (a determinate
    # tripod): damped, it comes to rest where the statics balances its weight
    anchors = np.array([[1.0, 0.0, 1.0], [-0.5, 0.9, 1.0], [-0.4, -0.8, 1.0]]).T
    nodes = np.column_stack([anchors, [0.1, 0.0, 0.0]])
    length = np.linalg.norm(nodes[:, 3:] - anchors, axis=0)
    s = Structure(nodes, strings=[[0, 3], [1, 3], [2, 3]],
                  supports=[(i, "xyz") for i in range(3)], stiffness=[800.0, 1000.0, 1200.0],
                  rest_length=0.97 * length, mass=np.full(3, 2.0 / 3.0))
    model = rod_model(s, gravity=G, damping=15.0)
    np.testing.assert_allclose(model.point_masses, [1.0], rtol=1e-15)
    run = simulate(model, 4.0, integrator=RK4(1e-3), save_every=100)
    x = run.states[-1]
    assert np.abs(model.node_velocities(x)).max() < 1e-9
    N = model.nodes(x)
    loads = np.zeros((3, 4))
    loads[:, 3] = 1.0 * G
    statics = solve_member_forces(s.replace(nodes=N), loads=loads)
    np.testing.assert_allclose(model.string_tensions(x), statics.force, rtol=1e-8)
    # and the tensions of the elastic law at rest balance the weight exactly
    assert statics.residual < 1e-9
    # at rest to about 1e-10 m/s: the accelerations are as small (a force of ~1e-9 N)
    np.testing.assert_allclose(model.rhs(0.0, x)[model.n_coordinates:], 0.0, atol=1e-7)


# ------------------------------------------------------------------ maps and states
def test_maps_states_and_diagnostics_with_point_masses():
    s = _pinned_mix()
    model = rod_model(s, gravity=G)
    d = 3
    assert model.formulation == "constrained"
    assert model.n_rods == 1 and model.rod_bars.tolist() == [0]
    assert model.point_nodes.tolist() == [5, 6]
    # q: the pinned rod's b (3), the free point mass (3), the sliding one (2)
    assert model.n_coordinates == 3 + 3 + 2
    assert any("held still" in note for note in model.notes)
    assert any("point masses" in note for note in model.notes)
    np.testing.assert_allclose(np.diag(model.M)[-2:], [0.5 * (0.3 + 0.2 + 0.2), 0.15])
    x0 = model.initial_state()
    np.testing.assert_allclose(model.nodes(x0), s.nodes, atol=1e-15)
    # N = Q Psi^T + Y with Q = [R B P]
    R, B = model.rod_coordinates(x0)
    P, Pd = model.point_coordinates(x0)
    assert not Pd.any()
    assert R.shape == B.shape == (d, 1) and P.shape == (d, 2)
    np.testing.assert_allclose(np.asarray((model.Psi @ np.hstack([R, B, P]).T).T) + model.Y,
                               s.nodes, atol=1e-15)
    np.testing.assert_allclose(model.Y[:, [7, 8]], s.nodes[:, [7, 8]])   # the bar held still
    assert model.generalized_forces(x0).shape == (d, 2 + 2)
    # n = Phi q + y (5.42)
    np.testing.assert_allclose(model.Phi @ x0[:model.n_coordinates] + model.y,
                               s.nodes.ravel(order="F"), atol=1e-15)
    # perturbed: the sliding mass stays on z = 0, fixed nodes stay, rods keep their length
    x = model.perturbed_state(0.05, seed=2)
    N = model.nodes(x)
    assert N[2, 6] == 0.0 and np.array_equal(N[:, [0, 2, 3, 4, 7, 8]],
                                             s.nodes[:, [0, 2, 3, 4, 7, 8]])
    assert np.abs(N[:, 5] - s.nodes[:, 5]).max() > 1e-3
    assert model.unit_error(x) < 1e-15
    # project leaves the point masses alone
    xx = x.copy()
    xx[model.n_coordinates:] = 0.3
    pr = model.project(xx)
    np.testing.assert_array_equal(model.point_coordinates(pr)[1], model.point_coordinates(xx)[1])
    # the energies count the point masses' motion and weight
    V = np.zeros((d, s.n_nodes))
    V[:, 5] = [0.1, -0.2, 0.3]
    V[0, 6] = 0.4
    xv = model.initial_state(velocities=V)
    e, e0 = model.energy(xv), model.energy(x0)
    assert e.kinetic == pytest.approx(0.5 * 0.35 * 0.14 + 0.5 * 0.15 * 0.16, rel=1e-14)
    # the rod: -g . (m r + f b) = -g . m (its midpoint); the point masses: -g . m_p p
    mid = 0.5 * (s.nodes[:, 0] + s.nodes[:, 1])
    assert e0.gravity == pytest.approx(
        -G @ (0.2 * mid + 0.35 * s.nodes[:, 5] + 0.15 * s.nodes[:, 6]), rel=1e-13)
    # a velocity off the plane breaks the support
    V[2, 6] = 1.0
    with pytest.raises(StructureError, match=r"velocity of point mass node 6 violates"):
        model.initial_state(velocities=V)
    # the slack flags of a run's last evaluation (the model itself keeps nothing)
    run = model.evaluation()
    assert run.model is model and run.last_slack() is None
    np.testing.assert_array_equal(run.rhs(0.0, x), model.rhs(0.0, x))
    np.testing.assert_array_equal(run.last_slack(), model.slack(x))
    assert not hasattr(model, "last_slack")


def test_point_mass_from_default_steel_strings():
    # no masses given: each string is a steel wire of radius 1 mm, rho A l; half of each
    # at the point mass, and the structure records the masses used
    s = _line(1.0, 20.0, 400.0)
    s = Structure(s.nodes, strings=s.strings, supports=[(0, "xyz"), (2, "xyz")],
                  stiffness=400.0, rest_length=0.95)
    model = rod_model(s)
    wire = STEEL.density * np.pi * DEFAULT_STRING_RADIUS ** 2 * s.string_lengths
    np.testing.assert_allclose(model.point_masses, [0.5 * wire.sum()], rtol=1e-14)
    np.testing.assert_allclose(model.structure.member_properties.mass, wire, rtol=1e-14)
    np.testing.assert_allclose(lumped_node_masses(model.structure)[1], model.point_masses[0])
    assert any("steel wires" in note for note in model.notes)
    assert rod_model(s, defaults="unit").point_masses.tolist() == [1.0]
    with pytest.raises(StructureError, match=r"mass of string 0 is unknown, and node 1"):
        rod_model(s, defaults="none")


def test_bar_fixed_at_both_ends_is_held_still():
    s = pinned_rod(lambda_=50.0).with_stiffness(bars=1e6, strings=1000.0)
    s = s.with_mass(np.r_[0.0, np.zeros(s.n_strings)])          # its mass does not matter
    s = s.with_supports([(0, "xyz"), (1, "xyz"), (2, "xyz"), (3, "xyz"), (4, "xyz")])
    with pytest.raises(StructureError, match=r"no bars .* nothing moves"):
        rod_model(s)
    # with a point mass on it, the mass moves and the bar stays
    s2 = _extend(s, [0.0, 0.0, -1.0], [[1, 5]], kappa=100.0, stretch=0.1, string_mass=1.0)
    model = rod_model(s2, gravity=G)
    assert model.n_rods == 0 and model.point_nodes.tolist() == [5]
    assert model.unit_error(model.initial_state()) == 0.0
    run = simulate(model, 0.5, integrator=TIGHT)
    np.testing.assert_array_equal(run.nodes[:, :, :5], np.broadcast_to(s2.nodes[:, :5],
                                                                       (len(run.times), 3, 5)))
    assert run.rod_points.shape == (len(run.times), 3, 0)
    assert np.ptp(run.nodes[:, 2, 5]) > 1e-3


# ------------------------------------------------------------------ errors
def test_massless_point_mass_is_an_error_naming_the_node():
    s = _prism_with_mass()
    s = s.with_mass(np.r_[1.0, 1.0, 1.0, np.zeros(s.n_strings)])
    with pytest.raises(StructureError,
                       match=r"node 6 is on no rod and has no support, and it carries no mass "
                             r"\(point mass m_p = 0 kg.*give it a support.*with_mass"):
        rod_model(s)


def test_partly_supported_massless_node_is_held_fixed():
    s = _pinned_mix()
    s = s.with_mass(np.r_[0.2, 1.0, np.zeros(s.n_strings)])
    with pytest.raises(StructureError, match="node 5 is on no rod"):
        rod_model(s)
    mass = np.r_[0.2, 1.0, np.zeros(s.n_strings)]
    mass[s.n_bars + s.n_strings - 6: s.n_bars + s.n_strings - 3] = 0.3   # node 5's strings
    model = rod_model(s.with_mass(mass))
    assert model.point_nodes.tolist() == [5]
    assert any("partly supported and carry no mass" in note for note in model.notes)


@pytest.mark.parametrize(("supports", "rollers"), [
    ([(0, "xyz"), (1, "z")], []),
    ([(0, "z"), (1, "x")], []),
    ([(0, "xyz")], [Roller.plane(1, normal=[1.0, 1.0, 0.0])]),
])
def test_rod_constrained_at_both_ends_is_an_error(supports, rollers):
    s = pinned_rod(lambda_=50.0).with_stiffness(bars=1e6, strings=1000.0)
    s = s.with_supports([*supports, (2, "xyz"), (3, "xyz"), (4, "xyz")])
    if rollers:
        s = s.replace(rollers=rollers)
    with pytest.raises(StructureError,
                       match=r"bar 0 .* has supports at both nodes \[0, 1\].*fix both nodes in "
                             r"every direction"):
        rod_model(s)


def test_free_formulation_needs_free_point_masses():
    s = _prism_with_mass().with_supports([(6, "z")])
    assert rod_model(s).formulation == "constrained"
    with pytest.raises(StructureError, match=r"needs free point masses, but node 6"):
        rod_model(s, formulation="free")
