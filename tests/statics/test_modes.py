"""Tests of tenseg.statics.modal: dense and sparse modes, shapes, results, bad input."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest
import scipy.sparse as sp

from plot_checks import check_displacement_plot
from tenseg import ConvergenceError, StructureError
from tenseg.statics.modal import ModesResult, lowest_eigenpairs, modes
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.topologies import planar_cross, prism_tower

matplotlib.use("Agg")


def tower(n: int = 10, sign: float = 1.0):
    t = prism_tower(n=n)
    sigma = sign * t.force_density / np.abs(t.force_density).max()
    return t.with_force_density(sigma).with_stiffness(np.ones(t.n_members))


def cross():
    return planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)


def test_all_modes_dense_cross():
    res = modes(cross())
    assert isinstance(res, ModesResult) and res.method == "dense"
    np.testing.assert_allclose(res.eigenvalues, [0, 0, 0, 3, 5, 5, 11, 14], atol=1e-12)
    np.testing.assert_allclose(res.vectors.T @ res.vectors, np.eye(8), atol=1e-12)
    K = stiffness_matrix(cross()).toarray()
    np.testing.assert_allclose(K @ res.vectors, res.vectors * res.eigenvalues, atol=1e-12)


def test_lowest_and_highest_k():
    lo = modes(cross(), k=4)
    hi = modes(cross(), k=2, which="highest")
    np.testing.assert_allclose(lo.eigenvalues, [0, 0, 0, 3], atol=1e-12)
    np.testing.assert_allclose(hi.eigenvalues, [11, 14], atol=1e-12)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_sparse_matches_dense(sign):
    """Shift-invert ARPACK finds the same lowest modes, also below zero (sign = -1)."""
    t = tower(10, sign)
    dense = modes(t, k=12, method="dense")
    sparse = modes(t, k=12, method="sparse")
    assert sparse.method == "sparse"
    # ARPACK converges to machine precision relative to ||K|| (about 12 here).
    np.testing.assert_allclose(sparse.eigenvalues, dense.eigenvalues, atol=1e-10)
    hi_d = modes(t, k=3, which="highest", method="dense")
    hi_s = modes(t, k=3, which="highest", method="sparse")
    np.testing.assert_allclose(hi_s.eigenvalues, hi_d.eigenvalues, atol=1e-10)


def test_lowest_eigenpairs_with_negative_spectrum():
    """The inertia check moves the shift below negative eigenvalues far from zero."""
    diag = np.concatenate([[-50.0, -40.0], np.linspace(1.0, 2.0, 200)])
    K = sp.diags(diag).tocsr()
    vals, _ = lowest_eigenpairs(K, 3, scale=50.0)
    np.testing.assert_allclose(vals, [-50.0, -40.0, 1.0], atol=1e-10)


def test_shapes_and_supports():
    s = cross().with_supports([(0, "xy"), (2, "y")])
    res = modes(s)
    assert res.vectors.shape == (5, 5)
    H = res.shape(0)
    assert H.shape == (2, 4)
    np.testing.assert_allclose(H[:, 0], 0.0)
    assert H[1, 2] == 0.0
    assert res.shapes().shape == (5, 2, 4)
    assert res.shape(-1).shape == (2, 4)


def test_matrix_input_with_dim():
    K = stiffness_matrix(cross())
    res = modes(K.toarray(), dim=2)
    np.testing.assert_allclose(res.eigenvalues, [0, 0, 0, 3, 5, 5, 11, 14], atol=1e-12)
    assert res.shape(3).shape == (2, 4)
    bare = modes(K)
    with pytest.raises(StructureError, match="dim="):
        bare.shape(0)
    assert "vectors" in bare.to_dict()


def test_to_dict_is_json_and_plot():
    res = modes(cross(), k=4)
    d = res.to_dict()
    json.dumps(d)
    assert d["method"] == "dense" and len(d["shapes"]) == 4
    assert "shapes" not in res.to_dict(include_vectors=False)
    spectrum = res.plot()  # the spectrum: one point per mode at its eigenvalue
    np.testing.assert_allclose(spectrum.lines[0].get_ydata(), res.eigenvalues)
    check_displacement_plot(res.plot(3), res.structure, res.shape(3))
    t = modes(tower(2), k=7)
    check_displacement_plot(t.plot(6), t.structure, t.shape(6))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"k": 0}, "k = 0"),
        ({"k": 9}, "between 1 and 8"),
        ({"k": 2.5}, "k = 2.5"),
        ({"which": "smallest"}, "which"),
        ({"method": "arpack"}, "method"),
        ({"method": "sparse"}, "sparse solver needs k"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(StructureError, match=match):
        modes(cross(), **kwargs)


def test_bad_matrices():
    with pytest.raises(StructureError, match="square"):
        modes(np.ones((3, 4)))
    with pytest.raises(StructureError, match="not symmetric"):
        modes(np.array([[1.0, 2.0], [0.0, 1.0]]))
    with pytest.raises(StructureError, match="non-finite"):
        modes(np.array([[np.nan, 0.0], [0.0, 1.0]]))
    with pytest.raises(StructureError, match="dim"):
        modes(np.eye(5), dim=2)
    with pytest.raises(StructureError, match="Structure or a square"):
        modes(object())


def test_everything_fixed():
    s = cross().with_supports([(i, "xy") for i in range(4)])
    with pytest.raises(StructureError, match="every coordinate is fixed"):
        modes(s)


def test_bad_shape_index():
    res = modes(cross(), k=2)
    with pytest.raises(StructureError, match="out of range"):
        res.shape(5)


def test_no_convergence_is_reported(monkeypatch):
    import scipy.sparse.linalg as spla

    def fail(*args, **kwargs):
        raise spla.ArpackNoConvergence("no", np.zeros(0), np.zeros((0, 0)))

    monkeypatch.setattr(spla, "eigsh", fail)
    with pytest.raises(ConvergenceError, match="fewer modes"):
        modes(tower(10), k=5, method="sparse")


def test_an_arpack_error_is_retried_with_a_wider_krylov_space_then_a_convergence_error(
        monkeypatch):
    # ARPACK error 3 ("no shifts could be applied") met a structure of 700 free bars with
    # 4,200 equal mechanism eigenvalues (tenseg analyze gave a traceback): retried once with
    # ncv = max(4k, 60); a second failure is a ConvergenceError, not an ArpackError
    import scipy.sparse as sps
    import scipy.sparse.linalg as spla

    import tenseg.statics.modal as modal
    from tenseg.errors import ConvergenceError

    K = sps.diags(np.arange(1.0, 201.0)).tocsr()
    real = spla.eigsh
    seen = []

    def flaky(*args, **kwargs):
        seen.append(kwargs.get("ncv"))
        if len(seen) == 1:
            raise spla.ArpackError(3)
        return real(*args, **kwargs)

    monkeypatch.setattr(modal.spla, "eigsh", flaky)
    vals, _, _ = modal.shifted_lowest_eigenpairs(K, 4, scale=1.0)
    assert seen == [None, 60] and np.allclose(vals, [1, 2, 3, 4])

    def broken(*args, **kwargs):
        raise spla.ArpackError(3)

    monkeypatch.setattr(modal.spla, "eigsh", broken)
    with pytest.raises(ConvergenceError, match=r"ARPACK could not find the 4 lowest eigenpairs "
                                               r"of a 200 x 200 stiffness matrix \(ARPACK error 3"):
        modal.shifted_lowest_eigenpairs(K, 4, scale=1.0)
