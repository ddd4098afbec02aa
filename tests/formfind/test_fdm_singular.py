"""The fixed-node force density method with a D_ff singular to rounding (issue 22).

SuperLU factors a matrix that is singular only to rounding without complaint and
returns one of infinitely many shapes, its part along the null space amplified
rounding.  Geiger's dome with its ring fixed is such a case: its prestress (the LP of
tenseg.prestress) leaves the inner hoop free to move (two zero eigenvalues of D_ff).
The method returns the equilibrium nearest the given nodes, reproducibly, and notes
that it chose one; equations with no solution remain an error.
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.errors import SolverError
from tenseg.formfind import force_density_matrix, force_density_method
from tenseg.topologies import geiger_dome, tensegrity_grid


def test_the_dome_with_its_ring_fixed_comes_back_as_the_nearest_equilibrium():
    dome = geiger_dome()
    free = ~np.asarray(dome.supports, dtype=bool).all(axis=0)
    D = force_density_matrix(dome.members, dome.n_nodes, dome.force_density).toarray()
    lam = np.linalg.eigvalsh(D[np.ix_(free, free)])
    assert np.count_nonzero(np.abs(lam) < 1e-12 * np.abs(lam).max()) == 2
    r = force_density_method(dome)
    assert r.residual <= 1e-12
    np.testing.assert_allclose(r.structure.nodes, dome.nodes, atol=1e-9)
    assert any("2-dimensional family" in note for note in r.notes)
    # another reference: another member of the family, still in equilibrium
    moved = dome.nodes.copy()
    moved[2, free] += 0.5
    other = force_density_method(dome, reference=moved)
    assert other.residual <= 1e-12
    assert np.abs(other.structure.nodes - dome.nodes).max() > 0.1


def test_singular_and_inconsistent_is_an_error():
    from tenseg import Structure

    # node 1 between two fixed nodes, pulled by +1 and -1: D_ff = [0], exactly singular
    s = Structure(np.array([[0.0, 1, 2], [0, 0, 0], [0, 0, 0]]), strings=[[0, 1], [1, 2]],
                  supports=[(0, "xyz"), (2, "xyz")])
    with pytest.raises(SolverError, match="singular"):
        force_density_method(s, [1.0, -1.0])


def test_a_well_posed_grid_still_solves():
    grid = tensegrity_grid(6)
    r = force_density_method(grid)
    assert r.residual <= 1e-12
    np.testing.assert_allclose(r.structure.nodes, grid.nodes, atol=1e-12)
