"""Helpers shared by the tests: equilibrium residuals and an independent rank count."""

from __future__ import annotations

import numpy as np
import scipy.linalg

import tenseg
from tenseg.statics.selfstress import self_stress

__all__ = ["check_counts", "qr_counts", "residual", "same_up_to_node_order"]


def residual(s: tenseg.Structure, sigma: np.ndarray | None = None) -> float:
    """Largest |F + W| relative to the largest member force (the force scale)."""
    sigma = s.force_density if sigma is None else sigma
    F = tenseg.nodal_forces(s, sigma) + s.loads
    scale = max(np.abs(sigma * s.lengths).max(), np.abs(s.loads).max())
    return float(np.abs(F).max() / scale)


def qr_counts(s: tenseg.Structure) -> tuple[int, int]:
    """(self-stresses, internal mechanisms) from a QR with column pivoting of the
    dense equilibrium matrix on unit member directions: independent of the SVD."""
    d, n = s.dim, s.n_nodes
    A = np.zeros((d * n, s.n_members))
    k = np.arange(s.n_members)
    i, j = s.members[:, 0], s.members[:, 1]
    u = s.M / s.lengths
    for c in range(d):
        A[d * i + c, k] -= u[c]
        A[d * j + c, k] += u[c]
    A = A[s.free_dofs]
    R = scipy.linalg.qr(A, mode="r", pivoting=True)[0]
    diag = np.abs(np.diag(R))
    rank = int(np.sum(diag > max(A.shape) * 1e-12 * diag[0]))
    rigid = s.n_rigid_modes if not s.supports.any() else 0
    return s.n_members - rank, len(s.free_dofs) - rank - rigid


def check_counts(s: tenseg.Structure, n_self: int, n_mech: int) -> None:
    r = self_stress(s, method="dense")
    assert (r.n_self_stress, r.n_internal_mechanisms) == (n_self, n_mech)
    assert qr_counts(s) == (n_self, n_mech)


def same_up_to_node_order(a, b, tol=1e-12):
    """Match nodes by position, then compare bar and string sets."""
    d = np.linalg.norm(a.nodes[:, :, None] - b.nodes[:, None, :], axis=0)
    perm = d.argmin(axis=1)
    assert np.all(d[np.arange(a.n_nodes), perm] < tol)
    assert len(set(perm)) == a.n_nodes
    for x, y in ((a.bars, b.bars), (a.strings, b.strings)):
        assert {frozenset(perm[e]) for e in x} == {frozenset(e) for e in y}
