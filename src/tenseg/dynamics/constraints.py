r"""The *constrain* stage of the rod model: supports, reference points, the coordinates q.

A supported node is fixed along the orthonormal rows of :math:`\mathbf D`
(:func:`fixed_directions`); a rod with a supported node is constrained
(Sec. 5.4.1): its reference point is that node (:math:`\sigma = 0` or 1),
:math:`\mathbf D\mathbf r = \bar{\mathbf r}` (5.45), and
:math:`\mathbf r = \mathbf D^\dagger\bar{\mathbf r} + \mathbf E\mathbf z` (5.46)
with :math:`\mathbf E` an orthonormal basis of the free directions
(:func:`complement`), so that :math:`\mathbf q_j = (\mathbf z_j, \mathbf b_j)`
(5.47), or :math:`\mathbf q_j = \mathbf b_j` for a fixed point (5.48).  A
partly supported point mass keeps its free directions the same way.
:func:`coordinate_map` stacks them into :math:`\operatorname{vec}\mathbf Q^T =
\mathbf H\mathbf q + \mathbf q_0`, the block-diagonal factor of
:math:`\boldsymbol\Phi` in (5.42) (book line 3682).  See
:mod:`tenseg.dynamics.model` for the whole model.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import StructureError
from ..io.problems import counted
from ..structure import Structure
from ..validation import check_choice, check_real
from .classify import NodeRoles

__all__ = ["Constraints", "CoordinateMap", "RodConstraint", "complement", "constrain",
           "coordinate_map", "fixed_directions"]


@dataclass(frozen=True, eq=False)
class RodConstraint:
    r"""The linear constraint :math:`\mathbf D\mathbf r = \bar{\mathbf r}` of one rod (5.45)-(5.48).

    Attributes
    ----------
    rod : int
        The rod (bar index).
    node : int or None
        The supported node at which :math:`\mathbf r` sits; ``None`` for a free rod.
    D : numpy.ndarray, shape (c, d)
        Orthonormal rows: the fixed directions (c = 0 for a free rod).
    r_bar : numpy.ndarray, shape (c,)
    D_pinv : numpy.ndarray, shape (d, c)
        :math:`\mathbf D^\dagger` (:math:`\mathbf D^T`, the rows being orthonormal).
    E : numpy.ndarray, shape (d, d - c)
        Orthonormal basis of the free directions, :math:`\mathbf D\mathbf E = \mathbf 0`.
    """

    rod: int
    node: int | None
    D: np.ndarray
    r_bar: np.ndarray
    D_pinv: np.ndarray
    E: np.ndarray

    @property
    def rank(self) -> int:
        """r = rank(D): the number of fixed directions."""
        return int(self.D.shape[0])


class Constraints(NamedTuple):
    r"""What the supports make of the rods and point masses (5.45)-(5.48).

    Attributes
    ----------
    formulation : {"free", "constrained"}
        The formulation chosen (``"auto"`` resolved).
    sigma : numpy.ndarray, shape (k,)
        The reference point :math:`\mathbf r_j = \mathbf v(\sigma_j)` (5.9) of every rod.
    rods : tuple of RodConstraint
        One per rod.
    point_D, point_E : list of numpy.ndarray
        Fixed (c_p, d) and free (d, d - c_p) directions of every point mass.
    point_free : numpy.ndarray of int, shape (p,)
        d - c_p.
    """

    formulation: str
    sigma: np.ndarray
    rods: tuple[RodConstraint, ...]
    point_D: list[np.ndarray]
    point_E: list[np.ndarray]
    point_free: np.ndarray


class CoordinateMap(NamedTuple):
    r""":math:`\operatorname{vec}\mathbf Q^T = \mathbf H\mathbf q + \mathbf q_0` (row-major
    :math:`\mathbf Q^T`, (2k + p) x d) and the per-rod projections onto the free directions.

    Attributes
    ----------
    H, HT : scipy.sparse.csr_matrix or None
        :math:`\mathbf H` and its transpose; None in the free formulation (H = I).
    q0 : numpy.ndarray, shape ((2k + p) d,)
        :math:`\mathbf D^\dagger\bar{\mathbf r}` of every constrained rod and point mass.
    nq : int
        The length of q.
    b_idx : numpy.ndarray of int, shape (k, d)
        The positions of :math:`\mathbf b_j` in q.
    Pi : numpy.ndarray, shape (k, d, d), or None
        :math:`\boldsymbol\Pi_j = \mathbf E_j\mathbf E_j^T`; None when every rod is free.
    Pi_diag : numpy.ndarray, shape (k, d), or None
        Its diagonal when every :math:`\boldsymbol\Pi_j` is diagonal (axis supports).
    """

    H: sp.csr_matrix | None
    HT: sp.csr_matrix | None
    q0: np.ndarray
    nq: int
    b_idx: np.ndarray
    Pi: np.ndarray | None
    Pi_diag: np.ndarray | None


def fixed_directions(s: Structure) -> dict[int, np.ndarray]:
    """Orthonormal fixed directions (rows) of every supported node: the rows of D (5.45)."""
    d = s.dim
    out: dict[int, list[np.ndarray]] = {}
    mask = s.supports
    for node in np.flatnonzero(mask.any(axis=0)):
        out.setdefault(int(node), []).append(np.eye(d)[mask[:, node]])
    for roller in s.rollers:
        out.setdefault(roller.node, []).append(roller.fixed)
    result: dict[int, np.ndarray] = {}
    for i, parts in out.items():
        F = np.vstack(parts)
        if all(np.count_nonzero(row) == 1 for row in F):
            # axis supports: keep the axes themselves (D and E as in Example 5.8)
            axes = sorted({int(np.flatnonzero(row)[0]) for row in F})
            result[i] = np.eye(d)[axes]
            continue
        _, sv, Vt = np.linalg.svd(F)
        result[i] = Vt[: int(np.count_nonzero(sv > 1e-12 * sv[0]))]
    return result


def complement(D: np.ndarray, d: int) -> np.ndarray:
    """Orthonormal basis E (d, d - c) of the null space of D (5.46); free axes for axis
    supports."""
    if D.shape[0] == 0:
        return np.eye(d)
    if all(np.count_nonzero(row) == 1 for row in D):
        fixed = {int(np.flatnonzero(row)[0]) for row in D}
        return np.eye(d)[:, [c for c in range(d) if c not in fixed]]
    _, _, Vt = np.linalg.svd(D)
    return np.ascontiguousarray(Vt[D.shape[0]:].T)


def _reference(reference: Any, k: int) -> np.ndarray | None:
    """Per-bar sigma of the free rods (None: the centre of mass), (5.9)."""
    if isinstance(reference, str):
        choice = check_choice("reference", reference, ("center", "start", "end"))
        if choice == "center":
            return None
        return np.full(k, 0.0 if choice == "start" else 1.0)
    if np.ndim(reference) == 0:
        return np.full(k, check_real("reference", reference, low=0.0, high=1.0,
                                     hint="sigma of the reference point r = v(sigma)"))
    try:
        a = np.array(reference, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise StructureError(f"reference must be 'center', 'start', 'end', a sigma in [0, 1] or "
                             f"one sigma per rod; got {reference!r}") from None
    if a.shape != (k,) or not np.all((a >= 0) & (a <= 1)):
        raise StructureError(f"reference has {counted(a.size, 'values')}; expected {k} (one "
                             "sigma in [0, 1] per rod)")
    return a


def _formulation(formulation: str, s: Structure, roles: NodeRoles, constrained: np.ndarray,
                 point_free: np.ndarray, sigma_free: np.ndarray | None) -> str:
    """Resolve ``"auto"`` and check that ``"free"`` (Theorem 5.1) applies."""
    d = s.dim
    if formulation == "auto":
        formulation = ("free" if not constrained.any() and np.all(point_free == d)
                       and sigma_free is None else "constrained")
    if formulation == "free":
        if constrained.any():
            j = int(roles.rod_bars[np.flatnonzero(constrained)[0]])
            raise StructureError(
                f"formulation='free' (Theorem 5.1) needs free rods, but {s.member_label(j)} has "
                "a supported node; use formulation='constrained' or 'auto'")
        if np.any(point_free < d):
            i = int(roles.points[np.flatnonzero(point_free < d)[0]])
            raise StructureError(
                f"formulation='free' (Theorem 5.1) needs free point masses, but "
                f"{s.topology.node_label(i)} (a point mass) is partly supported; use "
                "formulation='constrained' or 'auto'")
        if sigma_free is not None and not np.all(sigma_free == 0.5):
            raise StructureError("formulation='free' (Theorem 5.1) puts r at the centre of mass: "
                                 "reference must be 'center'")
    return formulation


def _supported_twice(s: Structure, j: int) -> StructureError:
    """The error of bar j, a rod with supports at both nodes (not both fixed)."""
    return StructureError(
        f"{s.member_label(j)} has supports at both nodes {s.bars[j].tolist()}: a rod may be "
        "constrained at one node only (Sec. 5.4.1); fix both nodes in every direction (the "
        "bar is then held still), or support one end and hold the other with strings")


def constrain(s: Structure, roles: NodeRoles, fixed: dict[int, np.ndarray], formulation: str,
              reference: Any) -> Constraints:
    r"""The constraints of the rods and point masses, (5.45)-(5.48), and the formulation.

    A rod may be supported at one node only (Sec. 5.4.1); its reference point is
    that node.  The free rods take ``reference`` (the centre of mass by default).

    Raises
    ------
    StructureError
        A rod with supports at both nodes; a bad ``reference``; ``formulation="free"``
        with a supported rod or point mass, or a reference off the centre.
    """
    d, bars, rod_bars = s.dim, roles.bars, roles.rod_bars
    point_D = [fixed.get(int(i), np.zeros((0, d))) for i in roles.points]
    point_E = [complement(D, d) for D in point_D]
    point_free = np.array([E.shape[1] for E in point_E], dtype=np.intp)
    sup_s = np.array([int(i) in fixed for i in bars[:, 0]], dtype=bool)
    sup_e = np.array([int(i) in fixed for i in bars[:, 1]], dtype=bool)
    both = np.flatnonzero(sup_s & sup_e)
    if both.size:
        raise _supported_twice(s, int(rod_bars[both[0]]))
    sigma_free = _reference(reference, s.n_bars)
    if sigma_free is not None:
        sigma_free = sigma_free[rod_bars]
    formulation = _formulation(formulation, s, roles, sup_s | sup_e, point_free, sigma_free)
    sigma = np.full(rod_bars.size, 0.5) if sigma_free is None else sigma_free.copy()
    sigma[sup_s] = 0.0
    sigma[sup_e] = 1.0
    rods: list[RodConstraint] = []
    for j in range(rod_bars.size):
        node = int(bars[j, 0]) if sup_s[j] else int(bars[j, 1]) if sup_e[j] else None
        D = fixed[node] if node is not None else np.zeros((0, d))
        rbar = D @ s.nodes[:, node] if node is not None else np.zeros(0)
        rods.append(RodConstraint(int(rod_bars[j]), node, D, rbar, D.T.copy(),
                                  complement(D, d)))
    return Constraints(formulation, sigma, tuple(rods), point_D, point_E, point_free)


def coordinate_map(con: Constraints, points: np.ndarray, nodes: np.ndarray,
                   d: int) -> CoordinateMap:
    r""":math:`\operatorname{vec}\mathbf Q^T = \mathbf H\mathbf q + \mathbf q_0`: (5.46)-(5.48) for
    every rod (:math:`\mathbf q_j = (\mathbf z_j, \mathbf b_j)`), then every point mass
    (its :math:`\mathbf z`); the identity in the free formulation (Theorem 5.1)."""
    k, p = len(con.rods), int(points.size)
    nc = 2 * k + p
    if con.formulation == "free":
        return CoordinateMap(None, None, np.zeros(nc * d), nc * d,
                             (k * d + np.arange(k * d)).reshape(k, d), None, None)
    pr = np.array([c.E.shape[1] for c in con.rods], dtype=np.intp)
    start = np.concatenate([[0], np.cumsum(pr + d)])[:k].astype(np.intp)
    nq_rods = int((pr + d).sum())
    p_start = nq_rods + np.concatenate([[0], np.cumsum(con.point_free)])[:p].astype(np.intp)
    nq = nq_rods + int(con.point_free.sum())
    # H: vec(Q^T) rows (r_j: j d + c, b_j: k d + j d + c, p_i: 2 k d + i d + c) from q
    # (z_j then b_j per rod, then z_i per point mass)
    hr, hc, hv = [], [], []
    blocks = [(j * d, int(start[j]), c.E) for j, c in enumerate(con.rods)]
    blocks += [((2 * k + i) * d, int(p_start[i]), con.point_E[i]) for i in range(p)]
    for row0, col0, E in blocks:  # once per model build, not in the rhs
        if E.shape[1]:
            rr, cc = np.meshgrid(np.arange(d), np.arange(E.shape[1]), indexing="ij")
            hr.append((row0 + rr).ravel())
            hc.append((col0 + cc).ravel())
            hv.append(E.ravel())
    b_idx = (start[:, None] + pr[:, None] + np.arange(d)).astype(np.intp).reshape(k, d)
    hr.append(k * d + np.arange(k * d))
    hc.append(b_idx.ravel())
    hv.append(np.ones(k * d))
    H = sp.csr_matrix((np.concatenate(hv), (np.concatenate(hr), np.concatenate(hc))),
                      shape=(nc * d, nq))
    q0 = np.zeros(nc * d)
    if k:
        q0[: k * d] = np.concatenate([c.D_pinv @ c.r_bar for c in con.rods])
    for i, D in enumerate(con.point_D):  # D^+ r_bar of a partly supported point mass
        q0[(2 * k + i) * d:(2 * k + i + 1) * d] = D.T @ (D @ nodes[:, points[i]])
    Pi = np.stack([c.E @ c.E.T for c in con.rods]) if k else None
    if np.all(pr == d):
        Pi = None
    Pi_diag = None
    if Pi is not None:
        diag = np.einsum("kii->ki", Pi)
        if np.array_equal(Pi, diag[:, :, None] * np.eye(d)):
            Pi_diag = diag.copy()
    return CoordinateMap(H, H.T.tocsr(), q0, nq, b_idx, Pi, Pi_diag)
