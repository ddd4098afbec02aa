r"""Linearised static response to external loads (Secs. 2.5.4 and 2.6).

About an equilibrium :math:`\mathbf n`, a small load increment
:math:`\mathbf w = \mathrm{vec}(\mathbf W)` displaces the nodes by
:math:`\mathbf h` with

.. math:: \mathbf K\,\mathbf h = \mathbf w

(from :math:`\mathbf f \approx -\mathbf K\mathbf h` balancing the load,
Sec. 2.5.4, and :math:`\mathbf F = \mathbf W`, Sec. 2.6), solved on the free
coordinates.  The force densities are those of the current (prestressed)
state; the load is the increment applied to it.

When the supports leave rigid motions :math:`\mathbf B_R`, the load must do
no work on them, :math:`\mathbf B_R^T\mathbf w = \mathbf 0` (zero net force
and moment along the free rigid motions), and the displacement is sought in
the elastic subspace through the saddle-point system

.. math::

    \begin{bmatrix}\mathbf K & \mathbf B_R\\ \mathbf B_R^T & \mathbf 0\end{bmatrix}
    \begin{bmatrix}\mathbf h\\ \boldsymbol\mu\end{bmatrix} =
    \begin{bmatrix}\mathbf w\\ \mathbf 0\end{bmatrix},

which gives :math:`\mathbf B_R^T\mathbf h = \mathbf 0` and
:math:`\mathbf K_E\mathbf z_E = \mathbf B_E^T\mathbf w`.

Support reactions are :math:`\mathbf r = \mathbf K\mathbf h - \mathbf w` on
the fixed coordinates (the force the supports exert on the structure).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import SolverError, StructureError
from ..resolved import ResolvedStructure
from ..results import Result
from ..structure import Structure, as_structure
from .modal import norm_inf
from .rigid import rigid_motions
from .stiffness import stiffness_data, stiffness_matrix_of

__all__ = ["DisplacementResult", "static_displacements"]

# Amplification scale * ||h|| / ||w|| beyond which K_E counts as singular: the solve has
# lost all but ~3 of its 16 digits.
_MAX_AMPLIFICATION = 1e12


@dataclass(frozen=True, eq=False)
class DisplacementResult(Result):
    r"""Linearised static response :math:`\mathbf K\mathbf h = \mathbf w`.

    Attributes
    ----------
    displacements : numpy.ndarray, shape (d, n)
        Nodal displacements H (m), zero at fixed coordinates.
    reactions : numpy.ndarray, shape (d, n)
        Support reactions (N), non-zero only at fixed coordinates.
    elongations : numpy.ndarray, shape (m,)
        Linearised member elongations :math:`\mathbf u_k^T(\mathbf h_j - \mathbf h_i)` (m).
    member_force_changes : numpy.ndarray, shape (m,)
        Axial force increments :math:`\kappa_k\,\delta l_k` (N, tension positive).
    loads : numpy.ndarray, shape (d, n)
        The load W that was applied.
    n_rigid_modes : int
        Rigid motions left by the supports (solved in their complement).
    residual : float
        :math:`\|\mathbf K\mathbf h - \mathbf w\|/\|\mathbf w\|` on the free
        coordinates (along the elastic subspace when rigid motions remain).
    structure : Structure
        The structure that was loaded.

    ``.plot(ax=None, scale=None)`` draws the displaced shape
    (:func:`tenseg.plot.plot_displacements`).
    """

    displacements: np.ndarray
    reactions: np.ndarray
    elongations: np.ndarray
    member_force_changes: np.ndarray
    loads: np.ndarray
    n_rigid_modes: int
    residual: float
    structure: Structure = field(repr=False)

    def _export(self) -> dict[str, Any]:
        return {
            "displacements": self.displacements,
            "reactions": self.reactions,
            "elongations": self.elongations,
            "member_force_changes": self.member_force_changes,
            "loads": self.loads,
            "n_rigid_modes": self.n_rigid_modes,
            "residual": self.residual,
            "max_displacement": float(np.abs(self.displacements).max(initial=0.0)),
        }


def _loads(r: ResolvedStructure, loads: Any) -> np.ndarray:
    W = r.loads if loads is None else loads
    if W is None:
        raise StructureError(
            "no loads: pass loads=... (shape (d, n), N) or store them with with_loads"
        )
    try:
        W = np.asarray(W, dtype=float)
    except (TypeError, ValueError):
        raise StructureError("loads must be a numeric (d, n) array") from None
    d, n = r.dim, r.n_nodes
    if W.shape != (d, n):
        raise StructureError(f"loads has shape {W.shape}; expected ({d}, {n}), one column per node")
    bad = np.argwhere(~np.isfinite(W))
    if bad.size:
        raise StructureError(f"load on node {int(bad[0, 1])} is not finite")
    return W


def _resultant_message(nodes: np.ndarray, W_free: np.ndarray, r: int) -> str:
    d = nodes.shape[0]
    X = nodes - nodes.mean(axis=1, keepdims=True)
    F = W_free.sum(axis=1)
    if d == 2:
        moment = [float(np.sum(X[0] * W_free[1] - X[1] * W_free[0]))]
        m_txt = f"M = {moment[0]:.4g}"
    else:
        mv = np.cross(X, W_free, axis=0).sum(axis=1)
        m_txt = "(" + ", ".join(f"{v:.4g}" for v in mv) + ")"
    f_txt = "(" + ", ".join(f"{v:.4g}" for v in F) + ")"
    return (
        f"the loads are not self-equilibrated along the {r} rigid motion(s) the supports leave "
        f"free: net force {f_txt} N, net moment about the centroid {m_txt} N m (loads on fixed "
        "coordinates excluded); balance the loads or add supports with with_supports(...)"
    )


def _mechanism_message(structure: Structure, force_density: Any, stiffness: Any) -> str:
    from .stability_check import stability

    try:
        res = stability(structure, k=1, force_density=force_density, stiffness=stiffness)
    except Exception:  # the message must not fail because the diagnosis failed
        return "the elastic stiffness K_E is singular: the structure has a mechanism"
    H = res.mode
    i = int(np.argmax(np.linalg.norm(H, axis=0)))
    name = f" ({structure.node_names[i]!r})" if structure.node_names else ""
    return (
        f"the elastic stiffness K_E is singular: the structure has a mechanism (lowest elastic "
        f"eigenvalue {res.smallest_elastic_eigenvalue:.3g}, verdict {res.verdict!r}) that moves "
        f"node {i}{name} most; add prestress, members or supports (see tenseg.statics.stability)"
    )


def static_displacements(structure: Structure, *, loads: Any = None, force_density: Any = None,
                         stiffness: Any = None) -> DisplacementResult:
    r"""Solve the linearised statics :math:`\mathbf K\mathbf h = \mathbf w` (Sec. 2.6).

    Parameters
    ----------
    structure : Structure
        At an equilibrium, with force densities and stiffnesses.
    loads : array_like, shape (d, n), optional
        Load increment W (N); default ``structure.loads``.  Loads on fixed
        coordinates go straight into the reactions.
    force_density, stiffness : array_like, optional
        As for :func:`~tenseg.statics.stiffness.stiffness_matrix`.

    Returns
    -------
    DisplacementResult

    Raises
    ------
    StructureError
        Missing or malformed loads, or loads that do work on a rigid motion
        the supports leave free (the message gives the net force and moment).
    SolverError
        The elastic stiffness is singular (a mechanism, named in the message).
    """
    s = as_structure(structure)
    data, sigma, kappa = stiffness_data(s, force_density, stiffness)
    W = _loads(data, loads)
    d, n = data.dim, data.n_nodes
    topo = data.topology
    n_free = topo.n_free
    K_full = stiffness_matrix_of(data, sigma, kappa, keep_supports=True)
    K = topo.restrict_matrix(K_full).tocsc()
    w_all = W.T.ravel()
    w = topo.restrict(W)
    BR = rigid_motions(data)  # shared: read only
    r = BR.shape[1]
    w_norm = float(np.linalg.norm(w))
    if r and float(np.linalg.norm(BR.T @ w)) > 1e-10 * max(w_norm, 1e-300):
        W_free = topo.expand(w)
        raise StructureError(_resultant_message(data.nodes, W_free, r))
    if w_norm == 0.0 or n_free == 0:
        h = np.zeros(n_free)
    else:
        A = K if r == 0 else sp.bmat([[K, sp.csc_matrix(BR)], [sp.csc_matrix(BR.T), None]],
                                     format="csc")
        rhs = w if r == 0 else np.concatenate([w, np.zeros(r)])
        try:
            sol = spla.splu(A).solve(rhs)
        except RuntimeError:  # SuperLU: "Factor is exactly singular"
            raise SolverError(_mechanism_message(s, sigma, kappa)) from None
        h = sol[:n_free]
        scale = norm_inf(K)
        if not np.all(np.isfinite(h)) or scale * np.linalg.norm(h) > _MAX_AMPLIFICATION * w_norm:
            raise SolverError(_mechanism_message(s, sigma, kappa))
    Kh = K @ h
    resid = Kh - w
    if r:
        resid -= BR @ (BR.T @ resid)
    residual = float(np.linalg.norm(resid)) / w_norm if w_norm else 0.0
    H = topo.expand(h)
    h_all = H.T.ravel()
    # reactions: the part of K h - w along the fixed directions
    reac = topo.fixed_part((K_full @ h_all - w_all).reshape(n, d).T).T.ravel()
    mem = data.members
    elong = np.einsum("ij,ij->j", data.directions, H[:, mem[:, 1]] - H[:, mem[:, 0]])
    return DisplacementResult(
        displacements=H, reactions=reac.reshape(n, d).T, elongations=elong,
        member_force_changes=kappa * elong, loads=W, n_rigid_modes=r, residual=residual,
        structure=s,
    )
