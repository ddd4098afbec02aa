"""Tests of tenseg.statics.condensation (Sec. 2.5.4)."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.statics.condensation import CondensationResult, condense
from tenseg.statics.displacement import static_displacements
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.topologies import planar_cross, prism_tower, simple_planar


def simple(gamma: float = 0.5):
    return simple_planar(0.3, gamma).with_stiffness(bars=5.0, strings=2.0)


def test_structure_and_matrix_inputs_agree():
    s = prism_tower(n=3).with_stiffness(10.0)
    a = condense(s, [3, 4, 5, 6])
    b = condense(stiffness_matrix(s), [3, 4, 5, 6], dim=3)
    c = condense(stiffness_matrix(s).toarray(), np.array([6, 5, 4, 3]), dim=3)
    assert isinstance(a, CondensationResult)
    np.testing.assert_allclose(a.K_e, b.K_e, atol=1e-12)
    np.testing.assert_allclose(a.K_e, c.K_e, atol=1e-12)
    assert a.K_e.shape == (3 * 8, 3 * 8)
    # Rigid modes survive condensation (book, after Example 2.13).
    assert np.sum(np.abs(np.linalg.eigvalsh(a.K_e)) < 1e-10) == 6


def test_condensed_stiffness_reproduces_loaded_response():
    """Loading only external nodes: K_e h_e = w_e and the recovered h^i match the full solve."""
    s = prism_tower(n=3).with_stiffness(10.0)
    s = s.with_supports([(0, "xyz"), (1, "xyz"), (2, "xyz")])
    internal = [3, 4, 5, 6, 7, 8]
    res = condense(s, internal)
    W = np.zeros((3, s.n_nodes))
    W[:, 9:] = [[0.1, 0.0, -0.2], [0.3, -0.1, 0.0], [-1.0, -1.0, -0.5]]
    full = static_displacements(s, loads=W)
    w_free = W.T.ravel()[s.free_dofs]
    h_e = np.linalg.solve(res.K_e, w_free[res.external_dofs])
    h = res.expand(h_e)
    np.testing.assert_allclose(h, full.displacements.T.ravel()[s.free_dofs], atol=1e-10)


def test_indefinite_nonsingular_uses_lu():
    K = np.diag([1.0, 2.0, -3.0, 4.0])
    K[0, 2] = K[2, 0] = 0.5
    res = condense(K, [1], dim=2)
    assert res.method == "lu"
    Kii = K[2:, 2:]
    Kie = K[2:, :2]
    np.testing.assert_allclose(res.K_e, K[:2, :2] - Kie.T @ np.linalg.solve(Kii, Kie))


def test_singular_K_ii_uses_pinv_with_warning():
    """Footnote 1 of Sec. 2.5.4: the simple structure at gamma = 0 has K_ii singular."""
    with pytest.warns(UserWarning, match="pseudo-inverse"):
        res = condense(simple(0.0), [2])
    assert res.method == "pinv" and res.pinv_consistent
    np.testing.assert_allclose(np.linalg.eigvalsh(res.K_e), [0, 0, 0, 12.0], atol=1e-12)
    # Z: orthonormal solutions of (2.9), no force on the internal coordinates; K_ii has
    # rank 1 (only the bar direction is stiff), so 6 - 1 = 5 of them
    Z, K = res.null_space, stiffness_matrix(simple(0.0)).toarray()
    assert Z.shape == (6, 5)
    np.testing.assert_allclose(Z.T @ Z, np.eye(5), atol=1e-12)
    np.testing.assert_allclose(K[res.internal_dofs] @ Z, 0.0, atol=1e-12)
    # K_z = Z^T K Z: K_e's spectrum plus the zero mode of n3 across the line (Example 2.12)
    np.testing.assert_allclose(np.linalg.eigvalsh(res.K_z), [0, 0, 0, 0, 12.0], atol=1e-12)
    json.dumps(res.to_dict())


def test_inconsistent_pinv_says_so():
    K = np.zeros((4, 4))
    K[:2, :2] = np.eye(2)
    K[0, 3] = K[3, 0] = 1.0  # couples external x1 to the internal y2 with K_ii = 0 there
    K[2, 2] = 1.0
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        res = condense(K, [1], dim=2)
    assert res.method == "pinv" and not res.pinv_consistent
    assert "least-squares" in str(rec[0].message)


def test_fixed_coordinates_are_neither_external_nor_internal():
    s = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    s = s.with_supports([(0, "xy"), (3, "y")])
    res = condense(s, [3])
    assert len(res.internal_dofs) == 1
    assert len(res.external_dofs) == 4


@pytest.mark.parametrize(
    ("nodes", "match"),
    [
        ([], "empty"),
        ([7], "node 7 does not exist"),
        ([-1], "node -1 does not exist"),
        ([1, 1], "twice"),
        ([0.5], "integer"),
        ("n3", "list of node indices"),
        ([0, 1, 2], "keep at least one external"),
    ],
)
def test_bad_internal_nodes(nodes, match):
    with pytest.raises(StructureError, match=match):
        condense(simple(), nodes)


def test_bad_matrix_input():
    with pytest.raises(StructureError, match="dim=2 or dim=3"):
        condense(np.eye(6), [0])
    with pytest.raises(StructureError, match="square"):
        condense(np.eye(5), [0], dim=2)
    with pytest.raises(StructureError, match="non-finite"):
        condense(np.full((4, 4), np.nan), [0], dim=2)
    s = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    with pytest.raises(StructureError, match="no free coordinates"):
        condense(s.with_supports([(1, "xy")]), [1])
    res = condense(s, [1])
    with pytest.raises(StructureError, match="h_e has shape"):
        res.expand(np.zeros(3))


def test_condense_rejects_a_non_symmetric_matrix():
    """K_e = K_ee - K_ei^T K_ii^{-1} K_ei (Sec. 2.5.4, line 1184) reads only the lower
    blocks; a non-symmetric K used to be condensed silently (its upper block ignored)."""
    K = stiffness_matrix(planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0))
    K = K.toarray()
    K[0, 5] += 1.0
    with pytest.raises(StructureError, match="not symmetric"):
        condense(K, [2], dim=2)


@pytest.mark.parametrize("rtol", [-1.0, 0.0, 1.5, "tight"])
def test_condense_rejects_a_bad_rtol(rtol):
    s = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    with pytest.raises(StructureError, match="rtol"):
        condense(s, [2], rtol=rtol)
