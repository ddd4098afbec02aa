r"""The force density method: the equilibrium shape of given force densities (Schek 1974).

For force densities :math:`\mathbf q` the equilibrium :math:`\mathbf D\mathbf N^T =
\mathbf W^T` is linear in the node coordinates (:mod:`tenseg.formfind.matrix`).

*With fixed nodes* (nodes held in every direction by the structure's supports),
the free nodes follow from one sparse LU factorisation of :math:`\mathbf D_{ff}`
(SuperLU) and d solves: H.-J. Schek, "The force density method for form finding
and computation of general networks", Comput. Methods Appl. Mech. Eng. 3 (1974)
115-134.  When :math:`\mathbf D_{ff}` is singular (pivots at rounding level) and
the equations still have solutions, the one nearest the reference is returned
and noted.  Loads on the free nodes enter the right-hand side.

*Free-standing* (no node fixed): the shape is taken from the null space of
:math:`\mathbf D`, which must have dimension at least d + 1 (the rank
condition, :mod:`~tenseg.formfind.matrix`).  Which shape of the null space is
returned is a documented choice (``shape=``):

``"reference"`` (the default when a reference is given or the structure's own
    nodes are used): the least-squares affine image of the reference nodes,
    :math:`\mathbf N^T = \boldsymbol\Phi\boldsymbol\Phi^T\mathbf N_{ref}^T` with
    :math:`\boldsymbol\Phi` an orthonormal basis of the null space: the orthogonal
    projection of the reference onto the shapes in equilibrium.  When the
    reference is itself an equilibrium of these force densities it is returned
    unchanged; the result does not depend on the basis the eigensolver returns.
``"canonical"``: the reference-free normal form.  With :math:`\mathbf U` an
    orthonormal basis of the null space orthogonal to :math:`\mathbf 1`, the shape
    :math:`\sqrt n\,\mathbf U\mathbf R` has its centroid at the origin and the
    identity as covariance (the shape is *whitened*, then scaled to the RMS radius
    ``scale``); the rotation :math:`\mathbf R` makes the rows of d pivot nodes
    (chosen by column-pivoted QR of :math:`\mathbf U^T`, which depends on the null
    space only, not on its basis) lower triangular with a positive diagonal:
    the first pivot node lies on the +x axis, the second in the xy-plane with
    y > 0, and so on.  Any two runs that reach the same null space give the
    same coordinates.

A rank deficiency below d + 1 is an error (there is no d-dimensional shape;
the adaptive method, :func:`~tenseg.formfind.afdm.adaptive_force_density`, adjusts
the force densities until there is).  Above d + 1, the shape is no longer unique
up to an affine map; the reference or canonical choice is still made and the
result notes it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from ..errors import SolverError, StructureError
from ..members import member_force_densities
from ..structure import Structure, as_structure
from ..validation import check_choice
from .matrix import NULL_RTOL, NullSpace, force_density_matrix, null_space
from .result import FormFindingResult, relative_residual

__all__ = ["canonical_shape", "force_density_method", "reference_shape"]

SHAPES = ("reference", "canonical")

#: A pivot of the LU of D_ff below PIVOT_RTOL times the largest counts as zero: D_ff is
#: singular (far above the rounding of a factorisation, far below the smallest pivot of a
#: well-posed net: the 10^4-member grid's is 0.39 of its largest).
PIVOT_RTOL = 1e-10


def _fixed_nodes(s: Structure) -> np.ndarray:
    """Boolean (n,): nodes held in every direction; a partly held node is an error."""
    if s.rollers:
        raise StructureError("the force density method fixes whole nodes; the structure has "
                             "rollers (oblique supports): fix those nodes in every direction")
    sup = np.asarray(s.supports, dtype=bool)
    full, some = sup.all(axis=0), sup.any(axis=0)
    partial = np.flatnonzero(some & ~full)
    if partial.size:
        i = int(partial[0])
        raise StructureError(
            f"{s.resolved().node_label(i)} is held along some axes only: the force density "
            "method fixes whole nodes; fix it in every direction or solve the elastic problem "
            "(tenseg.statics.nonlinear_statics)")
    return np.asarray(full, dtype=bool)


def _checked_q(s: Structure, force_density: Any) -> np.ndarray:
    q = member_force_densities(s, force_density)
    zero = np.flatnonzero(q == 0)
    if zero.size and zero.size == q.size:
        raise StructureError("every force density is zero: the force density matrix is zero "
                             "and fixes no shape; give force densities (bars negative, strings "
                             "positive)")
    return q


def force_density_method(structure: Structure, force_density: Any = None, *,
                         loads: Any = None, reference: Any = None, shape: str = "reference",
                         scale: float | None = None) -> FormFindingResult:
    r"""The equilibrium shape of the given force densities (module notes).

    Parameters
    ----------
    structure : Structure
        Topology, supports (nodes fixed in every direction keep their
        coordinates) and, as the default reference, its nodes.
    force_density : array_like, shape (m,), optional
        Force densities q (N/m, tension positive, bars first); default the
        structure's own.
    loads : array_like, shape (d, n), optional
        Loads on the free nodes (N); default the structure's loads, else none.
        A free-standing structure takes no loads.
    reference : array_like, shape (d, n), optional
        The nodes the free-standing shape is fitted to (``shape="reference"``),
        and with fixed nodes whose :math:`\mathbf D_{ff}` is singular the nodes the
        chosen member of the family of equilibria is nearest to; default the
        structure's nodes.
    shape : {"reference", "canonical"}
        The choice of the free-standing shape (module notes).
    scale : float, optional
        RMS distance of the nodes from their centroid for ``"canonical"`` (m);
        default that of the reference.

    Returns
    -------
    FormFindingResult
        ``structure`` holds the found nodes and the force densities.

    Raises
    ------
    StructureError
        Bad force densities; a free-standing rank deficiency below d + 1
        (the message gives it and the remedy); loads on a free-standing structure.
    SolverError
        :math:`\mathbf D_{ff}` singular (no unique shape with these fixed nodes).
    """
    s = as_structure(structure)
    check_choice("shape", shape, SHAPES)
    q = _checked_q(s, force_density)
    fixed = _fixed_nodes(s)
    W = np.zeros(s.nodes.shape) if loads is None and s.loads is None else \
        np.asarray(s.loads if loads is None else loads, dtype=float)
    if W.shape != s.nodes.shape or not np.all(np.isfinite(W)):
        raise StructureError(f"loads must be a finite {s.nodes.shape} array (one column per "
                             "node), N")
    D = force_density_matrix(s.members, s.n_nodes, q)
    notes: list[str]
    if fixed.any():
        ref = s.nodes if reference is None else _reference(reference, s)
        (N, notes), null = _fixed_shape(s, D, fixed, W, ref), None
    else:
        if np.abs(W).max(initial=0.0) > 0:
            raise StructureError("a free-standing structure (no node fixed) takes no loads in "
                                 "the force density method: fix some nodes, or use "
                                 "tenseg.statics.nonlinear_statics")
        ref = s.nodes if reference is None else _reference(reference, s)
        N, null, notes = free_standing_shape(D, s.dim, ref, shape, scale, s.n_nodes)
    out = s.replace(nodes=N, force_density=q, rest_length=None, stiffness=None,
                    loads=None if not np.abs(W).max(initial=0.0) else W)
    res = relative_residual(out.resolved(), q, W)
    return FormFindingResult(
        structure=out, method="fdm", converged=True, iterations=1, residual=res,
        reason="solved", history=np.array([res]), force_density=q,
        deficiency=-1 if null is None else null.deficiency,
        eigenvalues=np.zeros(0) if null is None else null.eigenvalues[:s.dim + 3],
        notes=tuple(notes))


def _reference(reference: Any, s: Structure) -> np.ndarray:
    ref = np.asarray(reference, dtype=float)
    if ref.shape != s.nodes.shape or not np.all(np.isfinite(ref)):
        raise StructureError(f"reference must be a finite {s.nodes.shape} node array, m")
    return ref


def _fixed_shape(s: Structure, D: Any, fixed: np.ndarray, W: np.ndarray,
                 reference: np.ndarray) -> tuple[np.ndarray, list[str]]:
    r"""The nodes with the fixed ones kept, and notes (module notes).

    A :math:`\mathbf D_{ff}` singular to rounding (SuperLU factors it and returns one
    of infinitely many shapes) shows as pivots at rounding level; the equations are
    then solved for the member of the family of equilibria nearest the reference
    (its null space projected out and the reference's part put back), as for
    free-standing shapes, and the result notes it.
    """
    free = ~fixed
    N = s.nodes.copy()
    if not free.any():
        return N, []
    Dc = D.tocsc()
    Dff = Dc[free][:, free].tocsc()
    rhs = W[:, free].T - Dc[free][:, fixed] @ s.nodes[:, fixed].T
    try:
        lu = spla.splu(Dff)
        X = lu.solve(np.ascontiguousarray(rhs))
    except RuntimeError:  # SuperLU: exactly singular
        X = None
    notes: list[str] = []
    if X is not None and np.all(np.isfinite(X)):
        u = np.abs(lu.U.diagonal())
        k = int(np.count_nonzero(u <= PIVOT_RTOL * u.max()))
        if k:
            X, notes = _nearest_equilibrium(Dff, rhs, X, reference[:, free].T, k)
    if X is None or not np.all(np.isfinite(X)):
        raise SolverError(
            "the force density matrix of the free nodes is singular: these force densities "
            "leave part of the structure without a unique position (a node or group of nodes "
            "whose force densities sum to zero, or with no path to a fixed node); change the "
            "force densities or fix more nodes")
    N[:, free] = X.T
    return N, notes


def _nearest_equilibrium(Dff: Any, rhs: np.ndarray, X: np.ndarray, ref: np.ndarray,
                         k: int) -> tuple[np.ndarray | None, list[str]]:
    """The solution of a singular, consistent D_ff X = rhs nearest ``ref`` (None when the
    equations have no solution)."""
    null = null_space(Dff, k)
    Z = null.basis
    if Z.shape[1]:
        X = X - Z @ (Z.T @ X)  # the rounding-amplified part along the null space
        X = X + Z @ (Z.T @ ref)
    scale = null.scale * max(float(np.abs(X).max(initial=0.0)), 1e-300) + float(
        np.abs(rhs).max(initial=0.0))
    if float(np.abs(Dff @ X - rhs).max(initial=0.0)) > 1e-9 * scale:
        return None, []
    return X, [f"the free nodes' force density matrix is singular (a {Z.shape[1]}-dimensional "
               "family of equilibria with these fixed nodes): the shape returned is the one "
               "nearest the reference (the given nodes)"]


def free_standing_shape(D: Any, d: int, reference: np.ndarray, shape: str = "reference",
                        scale: float | None = None, n: int | None = None
                        ) -> tuple[np.ndarray, NullSpace, list[str]]:
    """The shape of a free-standing structure from the null space of ``D`` (module notes).

    Returns the nodes (d, n), the null space and notes.

    Raises
    ------
    StructureError
        When the rank deficiency is below d + 1.
    """
    null = null_space(D, d + 1)
    k = null.deficiency
    if k < d + 1:
        raise StructureError(
            f"the force density matrix has rank deficiency {k}, below d + 1 = {d + 1}: these "
            f"force densities admit no {d}-dimensional shape (every equilibrium lies in a "
            f"{max(k - 1, 0)}-dimensional subspace; the nearest non-zero eigenvalue is "
            f"{_nearest(null)} ||D||); adjust them to the rank condition with "
            "method='afdm' (adaptive_force_density)")
    notes: list[str] = []
    if k > d + 1:
        notes.append(f"rank deficiency {k} exceeds d + 1 = {d + 1}: the shape is not unique up "
                     "to an affine map; the one chosen is the " + shape + " shape")
    if shape == "reference":
        N = reference_shape(null.basis, reference)
    else:
        N = canonical_shape(null.basis, d, _rms(reference) if scale is None else scale)
    return N, null, notes


def _nearest(null: NullSpace) -> str:
    return f"{null.gap:.3g}" if np.isfinite(null.gap) else "none"


def _rms(N: np.ndarray) -> float:
    X = N - N.mean(axis=1, keepdims=True)
    r = float(np.sqrt(np.mean(np.einsum("ij,ij->j", X, X))))
    return r if r > 0 else 1.0


def reference_shape(basis: np.ndarray, reference: np.ndarray) -> np.ndarray:
    r"""The orthogonal projection of ``reference`` (d, n) onto the shapes spanned by the
    null-space ``basis`` (n, k): :math:`\boldsymbol\Phi\boldsymbol\Phi^T\mathbf N_{ref}^T`."""
    return (basis @ (basis.T @ reference.T)).T


def canonical_shape(basis: np.ndarray, d: int, scale: float = 1.0) -> np.ndarray:
    """The reference-free normal form of the null space spanned by ``basis`` (module notes).

    Raises
    ------
    StructureError
        When the null space orthogonal to the translations has fewer than d dimensions.
    """
    n = basis.shape[0]
    one = np.full((n, 1), 1.0 / np.sqrt(n))
    P = basis - one @ (one.T @ basis)  # translations projected out
    U, sv, _ = np.linalg.svd(P, full_matrices=False)
    U = U[:, sv > NULL_RTOL ** 0.5]
    if U.shape[1] < d:
        raise StructureError(f"the null space holds only {U.shape[1]} directions besides the "
                             f"translations; a {d}-dimensional shape needs {d}")
    U = U[:, :d] if U.shape[1] == d else U
    _, _, piv = sla.qr(U.T, mode="economic", pivoting=True)
    rows = U[piv[:d]]  # (d, k)
    Q, R = np.linalg.qr(rows.T)  # rows^T = Q R, so rows Q = R^T, lower triangular
    Q = Q * np.sign(np.where(np.diag(R) == 0, 1.0, np.diag(R)))
    X = U @ Q  # (n, d): the pivot rows lower triangular, positive diagonal
    X = X[:, :d] * np.sqrt(n / d)  # RMS distance from the centroid 1
    return (scale * X).T
