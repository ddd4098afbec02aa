"""Feasible prestress by linear programming."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tenseg import InfeasibleError, Structure, StructureError
from tenseg.statics.equilibrium import free_dof_residual
from tenseg.statics.feasibility import MARGIN_TOL, prestress
from tenseg.topologies import planar_cross, prism_tower, simple_planar

LP = 1e-9  # HiGHS solves the O(1)-scaled LP to about 1e-9 and better


def _signs_ok(s: Structure, x: np.ndarray) -> bool:
    return bool(np.all(x[: s.n_bars] < 0) and np.all(x[s.n_bars:] > 0))


@pytest.mark.parametrize("n", [1, 10])
def test_tower_prestress(n):
    s = prism_tower(n=n)
    r = prestress(s)
    assert r.feasible and r.status == "feasible"
    assert _signs_ok(s, r.force_density)
    assert abs(np.abs(r.force_density).max() - 1.0) < LP
    assert "max |sigma_k| = 1" in r.normalisation
    assert r.residual < 1e-10
    # the best margin of a stacked tower: the ring force density 1/(2 sin 60 deg)
    assert r.margin == pytest.approx(1 / np.sqrt(3), abs=LP)
    assert np.all(r.reactions == 0)


def test_scale_of_lengths_does_not_matter():
    s = prism_tower(n=3)
    big = prestress(s.affine(1e4 * np.eye(3)))
    base = prestress(s)
    assert big.feasible
    assert big.margin == pytest.approx(base.margin, rel=1e-7)


def test_loaded_with_supports():
    s = planar_cross().with_supports([(0, "xy"), (2, "y")])
    W = np.zeros((2, 4))
    W[1, 1] = -1.0
    r = prestress(s, loads=W)
    assert r.loaded and r.feasible
    assert _signs_ok(s, r.force_density)
    np.testing.assert_allclose(free_dof_residual(s, r.force_density, loads=W), 0, atol=LP)
    np.testing.assert_allclose((W + r.reactions).sum(axis=1), 0, atol=LP)
    assert np.abs(r.force_density).max() <= 2.0 * r.peak * (1 + LP)
    # loads stored on the structure are used by default
    r2 = prestress(s.with_loads(W))
    np.testing.assert_allclose(r2.force_density, r.force_density, atol=LP)
    # loads on fixed coordinates only: just reactions, the unloaded problem
    W0 = np.zeros((2, 4))
    W0[1, 0] = 5.0
    r3 = prestress(s, loads=W0)
    assert not r3.loaded and r3.feasible
    assert r3.reactions[1, 0] != 0


def test_large_loads_are_scaled():
    s = planar_cross().with_supports([(0, "xy"), (2, "y")])
    W = np.zeros((2, 4))
    W[1, 1] = -1e7
    r = prestress(s, loads=W)
    assert r.feasible
    assert r.residual < 1e-9 * 1e7


def test_loaded_infeasible():
    s = simple_planar(0.3)  # collinear: cannot carry a sideways load
    W = np.zeros((2, 3))
    W[1, 2] = 1.0
    W[1, 0] = -1.0
    r = prestress(s, loads=W)
    assert r.status == "infeasible" and not r.feasible
    assert "balance the loads" in r.message
    with pytest.raises(InfeasibleError, match="balance the loads"):
        prestress(s, loads=W, require=True)


def test_no_self_stress():
    # a triangle: statically determinate, s = 0
    s = Structure(np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), bars=[[0, 1]],
                  strings=[[1, 2], [2, 0]])
    r = prestress(s)
    assert r.status == "not_strictly_feasible"
    assert "s = 0 self-stress states" in r.message
    with pytest.raises(InfeasibleError, match="s = 0"):
        prestress(s, require=True)


def test_wrong_signs_named():
    # the cross built of strings only: its single self-stress pushes the diagonals
    c = planar_cross()
    s = Structure(c.nodes, strings=c.members)
    r = prestress(s)
    assert not r.feasible
    assert r.margin <= MARGIN_TOL
    assert "s = 1" in r.message and "string 0" in r.message


def test_unstressable_member_named():
    # the cross plus a dangling string to an extra node: that string can never pull
    c = planar_cross()
    nodes = np.hstack([c.nodes, [[2.0], [0.0]]])
    s = Structure(nodes, bars=c.bars, strings=np.vstack([c.strings, [[0, 4]]]))
    r = prestress(s)
    assert r.status == "not_strictly_feasible"
    assert r.message.endswith("loads string 4")
    with pytest.raises(InfeasibleError, match="string 4"):
        prestress(s, require=True)


def test_to_dict_and_plot(tmp_path):
    r = prestress(planar_cross())
    json.dumps(r.to_dict())
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = r.plot()  # the result knows which members are bars
    labels = [c.get_label() for c in ax.containers]
    assert labels == ["bars", "strings"] and [len(c) for c in ax.containers] == [2, 4]
    assert [p.get_height() for p in ax.containers[0]] == pytest.approx([-1.0, -1.0])
    ax.figure.savefig(tmp_path / "fd.png")
    plt.close(ax.figure)
    assert not r.force_density.flags.writeable


def test_bad_input():
    s = planar_cross()
    with pytest.raises(StructureError, match="Structure"):
        prestress(None)
    with pytest.raises(StructureError, match="no members"):
        prestress(Structure(np.eye(2)))
    with pytest.raises(StructureError, match="peak_factor"):
        prestress(s, peak_factor=0.5)
    with pytest.raises(StructureError, match="peak_factor"):
        prestress(s, peak_factor="x")
    with pytest.raises(StructureError, match=r"expected \(2, 4\)"):
        prestress(s, loads=np.zeros((3, 4)))
    W = np.zeros((2, 4))
    W[0, 2] = np.inf
    with pytest.raises(StructureError, match="node 2"):
        prestress(s, loads=W)


def test_infeasible_prestress_exports_strict_json():
    """An unbalanced load on a free prism (net force 1 N up, no supports) is carried by no
    force densities: to_dict() says so with null rather than NaN (not JSON)."""
    s = prism_tower(1)
    W = np.zeros((3, s.n_nodes))
    W[2, 0] = 1.0
    res = prestress(s, loads=W)
    assert res.status == "infeasible" and not res.feasible
    d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    assert d["force_density"] is None and d["reactions"] is None and d["residual"] is None
    assert d["status"] == "infeasible" and d["loaded"] is True


@pytest.mark.parametrize("name, kwargs", [
    ("regular-prism", {}), ("regular-prism", {"p": 5}), ("regular-prism", {"p": 8}),
    ("planar-cross", {}), ("class1-prism", {}), ("six-bar-ball", {}),
])
def test_one_state_closed_form_is_the_lp_optimum(name, kwargs, monkeypatch):
    """A small unloaded structure with s = 1 skips HiGHS (issue 16: the LP's import was
    most of the start of tenseg analyze); its answer is the LP's vertex to rounding."""
    from tenseg.statics import feasibility
    from tenseg.topologies import GENERATORS

    s = GENERATORS[name](**kwargs)
    fast = feasibility.prestress(s)
    monkeypatch.setattr(feasibility, "_CLOSED_FORM_MEMBERS", -1)  # the LP for everything
    lp = feasibility.prestress(s)
    assert (fast.status, fast.feasible) == (lp.status, lp.feasible)
    if fast.feasible:
        np.testing.assert_allclose(fast.force_density, lp.force_density, atol=1e-12)
        assert fast.margin == pytest.approx(lp.margin, abs=1e-12)
        assert float(np.abs(fast.force_density).max()) == pytest.approx(1.0, abs=1e-15)
        assert fast.residual <= 1e-12


def test_infeasible_single_states_go_to_the_lp_for_their_diagnosis(monkeypatch):
    """The closed form takes strictly feasible states only: a state whose signs are wrong
    gets the LP's message naming the members (unchanged)."""
    from tenseg.statics import feasibility

    calls = []
    real = feasibility._lp
    monkeypatch.setattr(feasibility, "_lp", lambda *a: calls.append(1) or real(*a))
    assert feasibility.prestress(planar_cross()).feasible and not calls
    # one diagonal a bar, the other a string: the single state pushes that string
    pushed = planar_cross().replace(bars=[[0, 2]],
                                    strings=[[1, 3], [0, 1], [1, 2], [2, 3], [3, 0]],
                                    force_density=None)
    r = feasibility.prestress(pushed)
    assert not r.feasible and calls and "self-stress" in r.message
