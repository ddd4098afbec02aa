"""MuJoCo MJCF export (tenseg.export.to_mjcf): the file, its data, and MuJoCo's motion of it.

The acceptance test: the 3-bar prism with its self-stress, exported and loaded
by MuJoCo's own loader, stays at its equilibrium when released (the minimal
prism is prestress-stable), its strings carry the structure's forces, and a
perturbed release moves.  Beyond that, MuJoCo's motion of exported structures
(free, supported, planar, loaded, under gravity) is compared with tenseg's own
rod model (Chapter 5) from the same perturbed state: the two integrations of
the same equations agree to 1e-6 m while the nodes move by centimetres.

Tests that run MuJoCo are skipped with a reason where it is not installed
(``pip install tenseg[mujoco]``); the file's text is tested without it.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from typing import Any

import numpy as np
import pytest

from tenseg import Structure
from tenseg.errors import StructureError
from tenseg.export import to_mjcf, write_mjcf
from tenseg.export.mjcf import STANDARD_GRAVITY
from tenseg.supports import Roller
from tenseg.topologies import clothesline, planar_cross, prism_tower, regular_prism


@pytest.fixture(scope="module")
def mujoco() -> Any:
    return pytest.importorskip("mujoco", reason="MuJoCo is not installed (pip install "
                               "tenseg[mujoco]); the MJCF export is tested without it only "
                               "as text")


def _soft(s: Structure, kappa: float = 100.0) -> Structure:
    """1 kg rods and soft strings: motions of centimetres in a fraction of a second."""
    return s.with_stiffness(bars=1e6, strings=kappa).with_mass(
        np.r_[np.ones(s.n_bars), np.zeros(s.n_strings)])


def _load(mujoco: Any, xml: str) -> tuple[Any, Any, list[int]]:
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    n = sum(1 for i in range(model.nsite)
            if re.fullmatch(r"n\d+", mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, i)))
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"n{i}") for i in range(n)]
    return model, data, ids


def _nodes(data: Any, ids: list[int], d: int) -> np.ndarray:
    return data.site_xpos[ids].T[:d].copy()


# ------------------------------------------------------------------ the acceptance test
@pytest.mark.parametrize("actuated", [False, True])
def test_prestressed_prism_stays_at_its_equilibrium(mujoco, actuated):
    s = regular_prism(3)  # the self-stress (3.49), lambda = 1 N/m
    model, data, ids = _load(mujoco, to_mjcf(s, stiffness=100.0, rod_mass=1.0,
                                             actuated=actuated))
    assert (model.nbody - 1, model.njnt, model.ntendon, model.nu) == (3, 3, 9, 9 * actuated)
    np.testing.assert_allclose(_nodes(data, ids, 3), s.nodes, rtol=0, atol=1e-15)
    # the strings carry the structure's forces sigma l: prestress, not slack strings
    if actuated:
        tension = -data.actuator_force
        np.testing.assert_array_equal(data.ctrl, model.key_ctrl[0])
    else:
        l0 = model.tendon_lengthspring[:, 1]
        tension = model.tendon_stiffness * np.maximum(data.ten_length - l0, 0.0)
    np.testing.assert_allclose(tension, s.member_forces[3:], rtol=1e-10)
    assert tension.min() > 0.5
    # released at rest it stays: 3 s, 3000 RK4 steps (measured drift 1e-15 m)
    mujoco.mj_step(model, data, round(3.0 / model.opt.timestep))
    assert data.time == pytest.approx(3.0)
    np.testing.assert_allclose(_nodes(data, ids, 3), s.nodes, rtol=0, atol=1e-9)
    # released with a small velocity it moves (and the test above could fail)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    data.qvel[:] = 0.05 * np.random.default_rng(0).standard_normal(model.nv)
    mujoco.mj_step(model, data, 1000)
    assert np.abs(_nodes(data, ids, 3) - s.nodes).max() > 1e-2


def test_wrong_rest_lengths_would_move(mujoco):
    # the equilibrium needs the rest lengths of (2.7): strings 10 % shorter pull it apart
    s = regular_prism(3)
    xml = to_mjcf(s, stiffness=100.0, rod_mass=1.0)
    model, data, ids = _load(mujoco, xml)
    model.tendon_lengthspring[:, 1] *= 0.9
    mujoco.mj_step(model, data, 500)
    assert np.abs(_nodes(data, ids, 3) - s.nodes).max() > 1e-2


# ------------------------------------------------------------------ against tenseg's rods
def _loaded_box():
    from tenseg.topologies import GENERATORS

    return _soft(GENERATORS["box"]())


CASES = {
    "free prism": (lambda: _soft(regular_prism(3)), {}),
    "prism on Example 5.8's supports, gravity": (
        lambda: _soft(regular_prism(3)).with_supports([(0, "xyz"), (2, "z"), (4, "xz")]),
        {"gravity": True}),
    "prism pinned and on an oblique plane": (
        lambda: _soft(regular_prism(3)).with_supports([(0, "xyz"),
                                                       Roller.plane(2, [1.0, 1.0, 1.0])]), {}),
    "planar cross pinned at a node": (lambda: _soft(planar_cross()).with_supports([(0, "xy")]),
                                      {}),
    "loaded box (planar, external loads)": (_loaded_box, {}),
}


@pytest.mark.parametrize("case", list(CASES))
def test_mujoco_moves_like_the_rod_model(mujoco, case):
    from tenseg.dynamics.integrate import RK4, simulate
    from tenseg.dynamics.model import rod_model

    build, options = CASES[case]
    s = build()
    rods = rod_model(s, **options)
    x0 = rods.perturbed_state(1e-2, seed=0)
    N0 = rods.nodes(x0)
    # the structure the rod model uses (stiffness, rest lengths, masses) at the perturbed
    # nodes: the export keeps the rest lengths, so the strings are those of the rod model
    moved = rods.structure.replace(force_density=None).with_nodes(N0)
    model, data, ids = _load(mujoco, to_mjcf(moved, timestep=1e-3, **options))
    np.testing.assert_allclose(_nodes(data, ids, s.dim), N0, rtol=0, atol=1e-14)
    steps = 500
    run = simulate(rods, (0.0, steps * 1e-3), x0, integrator=RK4(1e-3), save_every=steps)
    mujoco.mj_step(model, data, steps)
    motion = np.abs(run.nodes[-1] - N0).max()
    assert motion > 5e-3
    # the same equations integrated by two RK4 codes (measured 4e-9 to 5e-8 m)
    np.testing.assert_allclose(_nodes(data, ids, s.dim), run.nodes[-1], rtol=0, atol=1e-6)


def test_class_2_tower_holds_its_joints(mujoco):
    s = prism_tower(2).with_stiffness(bars=1e6, strings=1000.0)
    model, data, ids = _load(mujoco, to_mjcf(s, rod_mass=1.0))
    assert model.neq == 3  # one connect per node shared by two bars
    mujoco.mj_step(model, data, 1000)
    # soft constraints (time constant 2 dt): micrometres of drift in 1 s (measured 1.5e-6)
    np.testing.assert_allclose(_nodes(data, ids, 3), s.nodes, rtol=0, atol=2e-5)
    data.qvel[:] = 0.05 * np.random.default_rng(1).standard_normal(model.nv)
    mujoco.mj_step(model, data, 1000)
    assert np.abs(_nodes(data, ids, 3) - s.nodes).max() > 1e-2
    for k in range(model.neq):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_EQUALITY, k)
        a, b = (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, x)
                for x in (name, name.split("@")[0]))
        assert np.linalg.norm(data.site_xpos[a] - data.site_xpos[b]) < 1e-4


def test_written_file_loads_from_its_path(mujoco, tmp_path):
    path = tmp_path / "prism.xml"
    write_mjcf(regular_prism(3), path, stiffness=50.0, rod_mass=2.0, gravity=True)
    model = mujoco.MjModel.from_xml_path(str(path))
    np.testing.assert_array_equal(model.opt.gravity, [0.0, 0.0, -STANDARD_GRAVITY])
    np.testing.assert_allclose(model.body_mass[1:], 2.0)
    np.testing.assert_allclose(model.tendon_stiffness, 50.0)


# ------------------------------------------------------------------ the text
def test_joints_follow_the_supports():
    s = _soft(regular_prism(3)).with_supports([(0, "xyz"), (2, "z"), (4, "xz")])
    root = ET.fromstring(to_mjcf(s))
    bodies = {b.get("name"): b for b in root.iter("body")}
    kinds = {name: [j.get("type", "hinge") for j in b.findall("joint")]
             for name, b in bodies.items()}
    # bar 0 pinned at node 0: a ball; bar 2 with node 2 on the plane z = 0: two slides and a
    # ball; bar 1 with node 4 on a line along y (x and z fixed): one slide and a ball
    assert kinds == {"b0": ["ball"], "b1": ["slide", "ball"], "b2": ["slide", "slide", "ball"]}
    slide = bodies["b1"].find("joint")
    assert slide is not None
    np.testing.assert_array_equal(np.array(str(slide.get("axis")).split(), dtype=float)[[0, 2]],
                                  [0.0, 0.0])
    ball = bodies["b0"].findall("joint")[0]
    centre = np.array(str(bodies["b0"].get("pos")).split(), dtype=float)
    np.testing.assert_allclose(np.array(str(ball.get("pos")).split(), dtype=float) + centre,
                               s.nodes[:, 0], atol=1e-15)


def test_thin_rod_inertia_and_string_data():
    s = _soft(regular_prism(3))
    root = ET.fromstring(to_mjcf(s))
    inertial = root.find(".//body[@name='b0']/inertial")
    assert inertial is not None
    I6 = np.array(str(inertial.get("fullinertia")).split(), dtype=float)
    I = np.array([[I6[0], I6[3], I6[4]], [I6[3], I6[1], I6[5]], [I6[4], I6[5], I6[2]]])
    u = s.B[:, 0] / s.bar_lengths[0]
    J = s.bar_lengths[0] ** 2 / 12  # m l^2 / 12 with m = 1 kg (5.11)
    np.testing.assert_allclose(I @ u, min(J, 0.5 * (0.02 * s.bar_lengths[0]) ** 2) * u,
                               rtol=1e-12)
    w = np.cross(u, [0.0, 0.0, 1.0])
    np.testing.assert_allclose(I @ w, J * w, rtol=1e-12, atol=1e-15)
    tendons = root.findall("tendon/spatial")
    l0 = np.array([float(str(t.get("springlength")).split()[1]) for t in tendons])
    np.testing.assert_allclose(l0, s.string_lengths * (1 - s.gamma / 100.0), rtol=1e-14)
    assert {str(t.get("springlength")).split()[0] for t in tendons} == {"0"}  # the dead band


def _hex_rgb(color: str) -> np.ndarray:
    return np.array([int(color[k:k + 2], 16) / 255 for k in (1, 3, 5)])


def test_members_have_the_colours_of_draw_and_view():
    from tenseg.plot import structure as drawing
    from tenseg.view import interactive as view

    root = ET.fromstring(to_mjcf(_soft(regular_prism(3))))
    rods = {str(g.get("rgba")) for g in root.iter("geom") if g.get("type") == "capsule"}
    tendons = {str(s.get("rgba")) for s in root.iter("spatial")}
    assert len(rods) == len(tendons) == 1
    rod, tendon = (np.array(x.pop().split(), dtype=float) for x in (rods, tendons))
    # bars dark red, strings blue, as draw and view show them (3 digits in the file)
    for module in (drawing, view):
        np.testing.assert_allclose(rod[:3], _hex_rgb(module.BAR_COLOR), atol=5e-4)
        np.testing.assert_allclose(tendon[:3], _hex_rgb(module.STRING_COLOR), atol=5e-4)
    assert rod[0] > rod[2] and tendon[2] > tendon[0] and rod[3] == tendon[3] == 1.0


def test_given_rest_lengths_are_kept():
    # a slack string keeps its rest length (no force density tells it)
    s = _soft(regular_prism(3))
    l0 = s.member_properties.rest_length.copy()
    l0[3] = 1.2 * s.lengths[3]
    loose = s.replace(force_density=None, rest_length=l0)
    root = ET.fromstring(to_mjcf(loose))
    first = root.find("tendon/spatial")
    assert first is not None
    assert float(str(first.get("springlength")).split()[1]) == l0[3]


def test_automatic_timestep():
    # stiff strings: the fastest period 2 pi sqrt(m_e / k_n), m_e = m/4 at a rod end and
    # k_n = 3 kappa at a prism node (three strings), in 40 steps
    s = regular_prism(3)
    xml = to_mjcf(s, stiffness=1e6, rod_mass=1.0)
    dt = float(re.search(r'timestep="([^"]+)"', xml).group(1))  # type: ignore[union-attr]
    assert dt == pytest.approx(2 * np.pi * np.sqrt(0.25 / 3e6) / 40, rel=1e-2)
    soft = to_mjcf(s, stiffness=5.0, rod_mass=1.0)
    assert 'timestep="0.001"' in soft  # at most 1e-3 s


def test_point_masses_and_world_sites():
    # the clothesline: a pole on supports, string-only nodes fixed (world sites)
    s = clothesline()
    xml = to_mjcf(s, stiffness=1000.0, rod_mass=1.0)
    root = ET.fromstring(xml)
    world = root.find("worldbody")
    assert world is not None
    fixed = [x.get("name") for x in world.findall("site")]
    assert len(fixed) == 1 + int((s.bars_per_node == 0).sum())  # the origin and the anchors
    free = s.replace(supports=[(int(i), "xy") for i in np.flatnonzero(s.bars_per_node > 0)])
    with pytest.raises(StructureError, match=r"node \d.* is on no bar and may move.*point_mass"):
        to_mjcf(free, stiffness=1000.0, rod_mass=1.0)
    root = ET.fromstring(to_mjcf(free, stiffness=1000.0, rod_mass=1.0, point_mass=0.5))
    points = [b for b in root.iter("body") if str(b.get("name")).startswith("p")]
    assert len(points) == 2
    assert all(len(b.findall("joint")) == 2 for b in points)  # slides x and y in the plane


@pytest.mark.parametrize("options, message", [
    ({"rod_mass": 1.0}, r"stiffness of string 0 \('sb0'\) is unknown.*--stiffness"),
    ({"stiffness": 100.0}, r"mass of bar 0 \('b0'\) is unknown.*--rod-mass"),
    ({"stiffness": 0.5, "rod_mass": 1.0}, r"rest length would be non-positive.*\(2.7\)"),
    ({"stiffness": -1.0, "rod_mass": 1.0}, "stiffness of string 0.* must be finite and positive"),
    ({"stiffness": [1.0, 2.0], "rod_mass": 1.0}, "stiffness has 2 values; expected one number"),
    ({"stiffness": 10.0, "rod_mass": 1.0, "integrator": "rk4"}, "integrator must be one of"),
    ({"stiffness": 10.0, "rod_mass": 1.0, "gravity": [0, 1]}, "gravity must be"),
    ({"stiffness": 10.0, "rod_mass": 1.0, "damping": -1}, "damping of string 0"),
    ({"stiffness": 10.0, "rod_mass": 1.0, "timestep": 0},
     "timestep must be a finite number with 1e-15 <="),
    ({"stiffness": 10.0, "rod_mass": 1.0, "actuated": "yes"}, "actuated must be True or False"),
])
def test_bad_input_names_the_member_and_the_fix(options, message):
    with pytest.raises(StructureError, match=message):
        to_mjcf(regular_prism(3), **options)


def test_no_prestress_and_two_supported_ends_are_refused():
    bare = regular_prism(3).replace(force_density=None)
    with pytest.raises(StructureError, match=r"rest length of string 0.*prestress"):
        to_mjcf(bare, stiffness=1.0, rod_mass=1.0)
    both = regular_prism(3).with_supports([(0, "z"), (3, "z")])
    with pytest.raises(StructureError, match=r"bar 0 .*supports at both nodes \[0, 3\]"):
        to_mjcf(both, stiffness=100.0, rod_mass=1.0)
    still = regular_prism(3).with_supports([(0, "xyz"), (3, "xyz")])
    root = ET.fromstring(to_mjcf(still, stiffness=100.0, rod_mass=1.0))
    assert root.find(".//body[@name='b0']/joint") is None  # held still: no joints


# ------------------------------------------------------------------ exports that run (issue 18)
def test_numbers_that_would_not_run_are_refused():
    from tenseg.export.mjcf import MIN_INERTIA, MIN_TIMESTEP, _f

    s = regular_prism(3)
    # 1e308 N/m made the automatic step 0 s (timestep="0.0": MuJoCo never advances)
    with pytest.raises(StructureError, match=r"stiffness of string 0 .* is 1e\+308, beyond 1e50"):
        to_mjcf(s, stiffness=1e308, rod_mass=1.0)
    with pytest.raises(StructureError, match=r"time step .* is 4.5e-27 s, below 1e-15 s"):
        to_mjcf(s, stiffness=1e50, rod_mass=1.0)
    # 1e-200 kg gave zero inertias, which MuJoCo refuses
    with pytest.raises(StructureError, match=r"^rod_mass of bar 0 .* below 1e-12"):
        to_mjcf(s, stiffness=100.0, rod_mass=1e-200)
    with pytest.raises(StructureError, match=r"^timestep must be a finite number with 1e-15"):
        to_mjcf(s, stiffness=100.0, rod_mass=1.0, timestep=1e-300)
    with pytest.raises(StructureError, match="gravity must be"):
        to_mjcf(s, stiffness=100.0, rod_mass=1.0, gravity=1e300)
    # the formatting never writes 0 for a nonzero number nor inf for a finite one
    assert _f([MIN_TIMESTEP, 5e-324, 1.7976931348623157e308]) == (
        "1e-15 5e-324 1.7976931348623157e+308")
    for bad in (np.inf, np.nan, [1.0, -np.inf]):
        with pytest.raises(StructureError, match="not finite"):
            _f(bad)
    assert MIN_INERTIA == 1e-12


def test_light_slender_rods_have_inertias_mujoco_takes(mujoco):
    # a slender rod of 1e-6 kg: its thin-rod axial inertia 5e-15 failed MuJoCo's eigenvalue test
    s = regular_prism(3)
    model = mujoco.MjModel.from_xml_string(to_mjcf(s, stiffness=10.0, rod_mass=1e-6, radius=1e-4))
    assert model.body_inertia[1:].min() >= 1e-12 * 0.99
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, 5)
    assert np.isfinite(data.qpos).all()


def _damped_light_tower() -> Structure:
    # 1 g rods on soft strings (100 N/m), damped at 10 N s/m
    return _soft(prism_tower(n=2)).with_mass(
        np.r_[np.full(6, 1e-3), np.zeros(prism_tower(n=2).n_strings)])


@pytest.mark.parametrize("actuated", [False, True])
def test_the_automatic_step_follows_the_damping_where_it_is_explicit(mujoco, actuated):
    # 1 g rods (m_e = 0.25 g) and c = 10 N s/m: the damping rate c_n / m_e is 10^5 1/s, far
    # above the strings' frequency; RK4 at the strings' 1e-3 s diverged (mjWARN_BADQACC)
    s = _damped_light_tower()
    xml = to_mjcf(s, damping=10.0, actuated=actuated)
    dt = float(re.search(r'timestep="([^"]+)"', xml).group(1))  # type: ignore[union-attr]
    assert dt < 1e-5
    model, data, _ = _load(mujoco, xml)
    mujoco.set_mju_user_warning(lambda text: None)
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert np.all(np.isfinite(data.qvel)) and np.abs(data.qvel).max() < 1e-3
    assert all(data.warning[w].number == 0 for w in range(len(data.warning)))
    # MuJoCo's implicit integrator takes a passive string's damping implicitly
    implicit = to_mjcf(s, damping=10.0, actuated=actuated, integrator="implicit")
    dt_implicit = float(re.search(r'timestep="([^"]+)"', implicit).group(1))  # type: ignore[union-attr]
    if actuated:  # an actuator's damping is explicit even there (measured: it diverged)
        assert dt_implicit == dt
    else:  # the strings' period alone: 2 pi sqrt(0.25 g / k_n) / 40, k_n 300 to 400 N/m
        assert 2 * np.pi * np.sqrt(2.5e-4 / 400) / 40 * 0.95 <= dt_implicit \
            <= 2 * np.pi * np.sqrt(2.5e-4 / 300) / 40 and dt_implicit > 10 * dt


def test_a_given_step_on_which_the_integration_diverges_is_refused():
    s = regular_prism(3)
    # omega = sqrt(3e6 / 0.25) = 3464 rad/s: stable to dt = 2 / omega = 5.8e-4 s
    to_mjcf(s, stiffness=1e6, rod_mass=1.0, timestep=5e-4)
    with pytest.raises(StructureError, match=r"timestep 0.001 s is too long for these strings: "
                                             r"the fastest string-rod oscillation \(3.46e\+03 "
                                             r"rad/s\) needs a step below 0.00058 s"):
        to_mjcf(s, stiffness=1e6, rod_mass=1.0, timestep=1e-3)
    with pytest.raises(StructureError, match=r"too long for the string damping: its fastest "
                                             r"rate .* --integrator implicit"):
        to_mjcf(_damped_light_tower(), damping=10.0, timestep=1e-4)
    to_mjcf(_damped_light_tower(), damping=10.0, timestep=1e-4, integrator="implicit")
