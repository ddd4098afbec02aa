"""Tests of tenseg.statics.displacement: K h = w, reactions, rigid motions, mechanisms."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest

from plot_checks import check_displacement_plot
from tenseg import SolverError, Structure, StructureError
from tenseg.statics.displacement import DisplacementResult, static_displacements
from tenseg.statics.rigid import rigid_body_motions
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.topologies import planar_cross, prism_tower, simple_planar

matplotlib.use("Agg")


def supported_tower() -> Structure:
    t = prism_tower(n=3).with_stiffness(100.0)
    return t.with_supports([(0, "xyz"), (1, "xyz"), (2, "xyz")])


def top_load(s: Structure) -> np.ndarray:
    W = np.zeros((3, s.n_nodes))
    W[2, -3:] = -1.0
    return W


def test_two_springs_in_series_closed_form():
    """A string fixed at one end and pulled along its axis: h = P / kappa (linearised)."""
    s = Structure(np.array([[0.0, 1.0, 2.0], [0.0, 0.0, 0.0]]), strings=[[0, 1], [1, 2]],
                  force_density=[0.0, 0.0], stiffness=[2.0, 3.0],
                  supports=[(0, "xy"), (1, "y"), (2, "y")])
    W = np.zeros((2, 3))
    W[0, 2] = 6.0
    res = static_displacements(s, loads=W)
    np.testing.assert_allclose(res.displacements[0], [0.0, 3.0, 5.0], atol=1e-12)
    np.testing.assert_allclose(res.member_force_changes, [6.0, 6.0], atol=1e-12)
    np.testing.assert_allclose(res.elongations, [3.0, 2.0], atol=1e-12)
    # The supports push back: x at node 0, nothing in y.
    np.testing.assert_allclose(res.reactions[:, 0], [-6.0, 0.0], atol=1e-12)


def test_supported_tower_balances_loads():
    s = supported_tower()
    W = top_load(s)
    res = static_displacements(s, loads=W)
    assert isinstance(res, DisplacementResult)
    assert res.n_rigid_modes == 0
    assert res.residual < 1e-10
    # Global equilibrium: reactions plus loads sum to zero.
    np.testing.assert_allclose((res.reactions + W).sum(axis=1), 0.0, atol=1e-10)
    np.testing.assert_allclose(res.reactions[:, 3:], 0.0)
    K = stiffness_matrix(s).toarray()
    h = res.displacements.T.ravel()[s.free_dofs]
    np.testing.assert_allclose(K @ h, W.T.ravel()[s.free_dofs], atol=1e-10)


def test_stored_loads_are_used():
    s = supported_tower()
    a = static_displacements(s.with_loads(top_load(s)))
    b = static_displacements(s, loads=top_load(s))
    np.testing.assert_allclose(a.displacements, b.displacements)


def test_free_structure_with_self_equilibrated_load():
    """Squeezing a free tower: solved orthogonal to the 6 rigid motions."""
    s = prism_tower(n=3).with_stiffness(100.0)
    W = np.zeros((3, s.n_nodes))
    W[2, :3], W[2, -3:] = 1.0, -1.0
    res = static_displacements(s, loads=W)
    assert res.n_rigid_modes == 6
    assert res.residual < 1e-10
    BR = rigid_body_motions(s)
    np.testing.assert_allclose(BR.T @ res.displacements.T.ravel(), 0.0, atol=1e-12)
    np.testing.assert_allclose(res.reactions, 0.0)
    # Symmetric squeeze: the tower shortens.
    assert res.displacements[2, -3:].mean() < res.displacements[2, :3].mean()


def test_zero_load_gives_zero_displacement():
    s = supported_tower()
    res = static_displacements(s, loads=np.zeros((3, s.n_nodes)))
    np.testing.assert_allclose(res.displacements, 0.0)
    assert res.residual == 0.0


def test_unbalanced_load_on_free_structure_names_the_resultant():
    s = prism_tower(n=3).with_stiffness(100.0)
    with pytest.raises(StructureError, match=r"net force \(0, 0, -3\).*with_supports"):
        static_displacements(s, loads=top_load(s))


def test_mechanism_raises_solver_error_naming_it():
    """The simple structure without prestress has an infinitesimal mechanism (Example 2.12)."""
    s = simple_planar(0.3, 0.0).with_stiffness(bars=5.0, strings=2.0)
    W = np.zeros((2, 3))
    W[1] = [-0.3, -0.7, 1.0]  # transverse, self-equilibrated (zero force and moment)
    with pytest.raises(SolverError, match=r"mechanism.*node 2 \('n3'\)"):
        static_displacements(s, loads=W)


def test_export_and_plot():
    s = supported_tower()
    res = static_displacements(s, loads=top_load(s))
    d = res.to_dict()
    json.dumps(d)
    assert d["max_displacement"] == pytest.approx(np.abs(res.displacements).max())
    import matplotlib.pyplot as plt

    peak = np.abs(res.displacements).max()
    ax = res.plot()
    check_displacement_plot(ax, s, res.displacements,
                            title=f"static displacements (largest {peak:.3g} m)")
    plt.close(ax.figure)
    # the cross pulled apart along its bar n1-n3: n1 and n3 move apart symmetrically,
    # n2 and n4 are drawn in along the other bar
    cross = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    W = np.zeros((2, 4))
    W[0, 0], W[0, 2] = 1.0, -1.0
    res = static_displacements(cross, loads=W)
    ax = res.plot()
    H = res.displacements
    np.testing.assert_allclose(H[:, 0], -H[:, 2], atol=1e-12)
    np.testing.assert_allclose(H[0, [1, 3]], 0.0, atol=1e-12)
    moved = check_displacement_plot(ax, cross, H)
    assert moved[0, 0] > 1.0 and moved[0, 2] < -1.0  # drawn moving outwards
    assert moved[1, 1] < 1.0 and moved[1, 3] > -1.0  # and inwards
    plt.close(ax.figure)


@pytest.mark.parametrize(
    ("loads", "match"),
    [
        (None, "no loads"),
        (np.zeros((2, 12)), r"shape \(2, 12\)"),
        (np.full((3, 12), np.nan), "node 0 is not finite"),
        ("heavy", "numeric"),
    ],
)
def test_bad_loads(loads, match):
    with pytest.raises(StructureError, match=match):
        static_displacements(supported_tower(), loads=loads)


def test_bad_structure():
    with pytest.raises(StructureError, match="expected a tenseg Structure"):
        static_displacements(np.zeros((3, 3)), loads=np.zeros((3, 3)))
    with pytest.raises(StructureError, match="stiffness"):
        static_displacements(prism_tower(n=2), loads=np.zeros((3, 9)))
