"""Oblique supports (tenseg.supports.Roller): the same answers as axis supports after a rotation.

Acceptance of the foundation issue: a node on an oblique roller gives the
same results as the same structure rotated so that the roller is along an
axis.  Everything is compared to rounding (rtol 1e-9: the two computations
differ by an orthogonal change of coordinates).
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tenseg import (
    Structure,
    StructureError,
    prestress,
    self_stress,
    stability,
    static_displacements,
)
from tenseg.statics.equilibrium import equilibrium_matrix, support_reactions
from tenseg.statics.vibration import natural_frequencies
from tenseg.supports import Roller
from tenseg.topologies import regular_prism

R = Rotation.from_rotvec([0.3, -0.7, 0.5]).as_matrix()


def pair():
    """The same prism twice: with oblique rollers, and rotated so they are axis supports."""
    base = regular_prism(p=3).with_stiffness(bars=200.0, strings=20.0).with_mass(1.0)
    rng = np.random.default_rng(3)
    W = 0.01 * rng.standard_normal(base.nodes.shape)
    # in the rotated frame: node 0 pinned, node 1 slides on the plane z = const,
    # node 2 slides along the x axis
    rotated = base.replace(nodes=R @ base.nodes, loads=R @ W,
                           supports=[(0, "xyz"), (1, "z"), (2, "yz")])
    oblique = base.replace(loads=W, supports=[
        (0, "xyz"), Roller.plane(1, normal=R.T @ [0, 0, 1.0]),
        Roller.line(2, direction=R.T @ [1.0, 0, 0])])
    return oblique, rotated


def test_counts_and_free_coordinates():
    o, r = pair()
    assert o.n_free == r.n_free == 9 - 3 - 1 - 2 + 9
    so, sr = self_stress(o), self_stress(r)
    assert (so.rank, so.n_self_stress, so.n_mechanisms, so.n_rigid_modes) == \
        (sr.rank, sr.n_self_stress, sr.n_mechanisms, sr.n_rigid_modes)
    sv_o = np.linalg.svd(equilibrium_matrix(o).toarray(), compute_uv=False)
    sv_r = np.linalg.svd(equilibrium_matrix(r).toarray(), compute_uv=False)
    np.testing.assert_allclose(sv_o, sv_r, rtol=1e-9, atol=1e-12)


def test_prestress_stability_and_frequencies_agree():
    o, r = pair()
    po, pr = prestress(o.with_loads(None)), prestress(r.with_loads(None))
    assert po.feasible and pr.feasible
    assert po.margin == pytest.approx(pr.margin, rel=1e-7)
    st_o, st_r = stability(o, k=6), stability(r, k=6)
    np.testing.assert_allclose(st_o.lowest_elastic_eigenvalues,
                               st_r.lowest_elastic_eigenvalues, rtol=1e-9)
    assert st_o.verdict == st_r.verdict == "stable"
    fo, fr = natural_frequencies(o, mass="consistent"), natural_frequencies(r, mass="consistent")
    np.testing.assert_allclose(fo.frequencies, fr.frequencies, rtol=1e-9)


def test_displacements_and_reactions_rotate():
    o, r = pair()
    do, dr = static_displacements(o), static_displacements(r)
    np.testing.assert_allclose(R @ do.displacements, dr.displacements, rtol=1e-9,
                               atol=1e-12 * np.abs(dr.displacements).max())
    np.testing.assert_allclose(R @ do.reactions, dr.reactions, rtol=1e-9,
                               atol=1e-12 * np.abs(dr.reactions).max())
    # the roller node moves in its plane / along its line only
    assert abs(do.displacements[:, 1] @ (R.T @ [0, 0, 1.0])) < 1e-12
    e = R.T @ [1.0, 0, 0]
    h2 = do.displacements[:, 2]
    np.testing.assert_allclose(h2, (h2 @ e) * e, atol=1e-14)
    # the reaction on a plane roller is along its normal
    n1 = R.T @ [0, 0, 1.0]
    np.testing.assert_allclose(do.reactions[:, 1], (do.reactions[:, 1] @ n1) * n1, atol=1e-14)


def test_support_reactions_of_prestress_are_along_fixed_directions():
    o, _ = pair()
    rng = np.random.default_rng(0)
    # a random sigma is not in equilibrium: only the directions are checked
    rho = support_reactions(o, rng.standard_normal(o.n_members), rtol=None)
    n1 = R.T @ [0, 0, 1.0]
    np.testing.assert_allclose(rho[:, 1], (rho[:, 1] @ n1) * n1, atol=1e-12)
    assert np.all(rho[:, 3:] == 0.0)


def test_roller_arguments_are_checked():
    s = regular_prism(p=3)
    with pytest.raises(StructureError, match="dependent"):
        s.with_supports([Roller(1, [[1.0, 0, 0], [2.0, 0, 0]])])
    with pytest.raises(StructureError, match="2-D in a 3-D structure"):
        s.with_supports([Roller.plane(1, [1.0, 0])])
    with pytest.raises(StructureError, match="nonzero"):
        Roller.line(0, [0.0, 0, 0])
    with pytest.raises(StructureError, match="oblique supports"):
        _ = s.with_supports([Roller.plane(1, [1.0, 1, 0])]).free_dofs
    # the dict form of the file format
    t = s.with_supports([(1, {"normal": [0, 0, 2.0]})])
    np.testing.assert_allclose(np.abs(t.rollers[0].fixed), [[0, 0, 2.0]])


def test_roller_in_the_plane():
    # a 2-D cross with node 0 pinned and node 2 on an inclined line
    N = np.array([[1.0, 0, -1, 0], [0, 1, 0, -1]])
    s = Structure(N, bars=[[0, 2], [1, 3]], strings=[[0, 1], [1, 2], [2, 3], [3, 0]],
                  supports=[(0, "xy"), Roller.line(2, [1.0, 1.0])])
    assert s.n_free == 8 - 2 - 1
    assert self_stress(s).n_rigid_modes == 0
