"""Rigid-body motions B_R (tenseg.statics.rigid, Sec. 2.5.2, book line 1076)."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import Structure
from tenseg.statics import rigid_body_motions, self_stress, stability
from tenseg.statics.equilibrium import equilibrium_matrix
from tenseg.topologies import planar_cross, prism_tower, simple_planar

# Sizes where the rotation columns of B_R (Sec. 2.5.2, book line 1080) are ~1e-11 or
# ~1e11 times the translation columns: nanometre (DNA-origami) and planetary scales in SI.
EXTREME_SCALES = [1e-11, 1e11]


def _stretching(s: Structure, BR: np.ndarray) -> float:
    """Largest first-order member length change u_k^T (h_j - h_i) over the columns of B_R:
    A^T of the normalised equilibrium matrix (zero for a rigid motion, B_R is orthonormal)."""
    return float(np.abs(equilibrium_matrix(s, normalized=True).T @ BR).max())


@pytest.mark.parametrize("scale", [*EXTREME_SCALES, 1e-6, 1e6])
@pytest.mark.parametrize(("make", "r"), [(planar_cross, 3), (lambda: prism_tower(1), 6)])
def test_rigid_mode_count_does_not_depend_on_units(make, r, scale):
    """B_R of Sec. 2.5.2 (line 1080) has 3 / 6 columns whatever the size of the structure.

    The rotations vec[skew(e) N] grow with the coordinates while the translations do not;
    a relative rank cut on the raw columns dropped one family at extreme sizes.
    """
    s = make()
    big = s.with_nodes(s.nodes * scale)
    BR = rigid_body_motions(big)
    assert BR.shape[1] == r
    np.testing.assert_allclose(BR.T @ BR, np.eye(r), atol=1e-12)
    assert _stretching(big, BR) < 1e-12  # they are rigid: no member changes length
    res = self_stress(big)
    ref = self_stress(s)
    assert (res.rank, res.n_rigid_modes, res.n_internal_mechanisms) == \
        (ref.rank, ref.n_rigid_modes, ref.n_internal_mechanisms)


def test_collinear_structure_in_space_has_five_rigid_modes_everywhere():
    """Collinear nodes in 3-D: the rotation about the line moves nothing (5 rigid modes);
    self_stress and stability must agree on that count."""
    s2 = simple_planar(0.3)
    N = np.vstack([s2.nodes, np.zeros(s2.n_nodes)])
    s = Structure(N, bars=s2.bars, strings=s2.strings, force_density=s2.force_density,
                  stiffness=np.full(s2.n_members, 100.0))
    for scale in (1.0, *EXTREME_SCALES):
        t = s.with_nodes(s.nodes * scale)
        BR = rigid_body_motions(t)
        assert BR.shape[1] == 5
        assert _stretching(t, BR) < 1e-12
        assert self_stress(t).n_rigid_modes == stability(t).n_rigid_modes == 5
