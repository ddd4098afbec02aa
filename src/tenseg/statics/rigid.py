r"""Rigid-body motions (Sec. 2.5.2).

The rigid modal vectors of a structure in d dimensions are the translations
:math:`\mathbf 1_n\otimes\mathbf I_d` and the infinitesimal rotations
:math:`\mathrm{vec}[\mathrm{skew}(\mathbf e)\mathbf N]`:

.. math::
    \mathbf B_R = [\,\mathbf 1_n\otimes\mathbf I_3,\
    \mathrm{vec}[\mathrm{skew}(\mathbf e_x)\mathbf N],\
    \mathrm{vec}[\mathrm{skew}(\mathbf e_y)\mathbf N],\
    \mathrm{vec}[\mathrm{skew}(\mathbf e_z)\mathbf N]\,]

(in the plane, two translations and the rotation :math:`(x, y) \mapsto (-y, x)`).
Displacements are ordered as ``vec(H)`` for ``H`` of shape (d, n): node-major,
coordinate ``c`` of node ``i`` at index ``d*i + c``.

Rotations are taken about the centroid, which spans the same space as the
book's rotations about the origin but is better conditioned far from it, and
are divided by the RMS distance of the nodes from the centroid before the
orthonormalisation, so that the rank decision (how many rigid modes) does not
depend on the units or the size of the structure.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from ..resolved import ResolvedStructure
from ..structure import Structure, as_structure

__all__ = ["rigid_body_basis", "rigid_body_motions", "rigid_motions"]


def rigid_body_basis(structure: Structure, *, orthonormal: bool = True) -> np.ndarray:
    r"""Basis of the rigid-body displacements :math:`\mathbf B_R`, shape (d n, r).

    Parameters
    ----------
    structure : Structure
    orthonormal : bool
        Return an orthonormal basis (default).  Otherwise the book's columns
        (translations, then rotations about the centroid) are returned as they
        are, which may be rank deficient for degenerate geometry.

    Returns
    -------
    numpy.ndarray
        ``r`` columns: 3 in 2-D and 6 in 3-D, fewer when the geometry is
        degenerate (all nodes on one line in 3-D leaves 5; a single node
        leaves only the translations).
    """
    return _basis(as_structure(structure).nodes, orthonormal)


def _basis(N: np.ndarray, orthonormal: bool = True) -> np.ndarray:
    """:func:`rigid_body_basis` of the node matrix N (d, n)."""
    d, n = N.shape
    X = N - N.mean(axis=1, keepdims=True)
    cols = []
    for c in range(d):
        H = np.zeros((d, n))
        H[c] = 1.0
        cols.append(H)
    if d == 2:
        cols.append(np.vstack([-X[1], X[0]]))
    else:
        for e in np.eye(3):
            cols.append(np.cross(e[:, None], X, axis=0))
    BR = np.column_stack([H.T.ravel() for H in cols])
    if not orthonormal:
        return BR
    # The rotation columns grow with the size of the structure and the translations do
    # not; dividing them by the RMS radius makes both O(sqrt(n)), so the relative rank
    # cut below sees the geometry (collinear, single node), never the units.
    radius = float(np.sqrt(np.mean(np.sum(X * X, axis=0))))
    if radius > 0.0:
        BR[:, d:] /= radius
    return sla.orth(BR, rcond=1e-10)


def rigid_body_motions(structure: Structure) -> np.ndarray:
    """Orthonormal basis of the rigid motions the supports allow, on the free coordinates.

    A rigid motion is allowed when it moves no fixed coordinate.  Returns an
    array of shape (number of free coordinates, r); ``r`` is 0 for a
    structure whose supports prevent every rigid motion, and 3 or 6 for a
    free structure with non-degenerate geometry.  A fresh array: the basis is
    computed once per geometry and shared (:func:`rigid_motions`).
    """
    return np.array(rigid_motions(as_structure(structure).resolved()))


def rigid_motions(structure: Structure | ResolvedStructure) -> np.ndarray:
    """:func:`rigid_body_motions`, computed once per geometry; read-only and shared."""
    r = ResolvedStructure.of(structure)
    return r.derived("rigid_body_motions", lambda: _rigid_motions(r))


def _rigid_motions(r: ResolvedStructure) -> np.ndarray:
    BR = _basis(r.nodes)
    topo = r.topology
    if topo.has_rollers:
        # the part of each motion along the fixed (oblique) directions must vanish
        T = topo.free_basis
        Z = sla.null_space(BR - T @ (T.T @ BR), rcond=1e-10)
        return _orth_or_empty(T.T @ (BR @ Z))
    fixed = r.supports.T.ravel()
    if fixed.any():
        Z = sla.null_space(BR[fixed], rcond=1e-10)
        BR = BR @ Z
    free = BR[r.free_dofs]
    if free.shape[1]:
        free = sla.orth(free, rcond=1e-10)
    free.flags.writeable = False
    return free


def _orth_or_empty(X: np.ndarray) -> np.ndarray:
    return X if X.shape[1] == 0 else sla.orth(X, rcond=1e-10)
