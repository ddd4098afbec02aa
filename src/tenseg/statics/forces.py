r"""Member forces of a design load case from equilibrium (Secs. 2.6, 3.2-3.8).

The book designs a structure for load cases in which some members are chosen
slack (the strings of a loaded T-Bar, (3.4) with :math:`t(s_1) = 0`, book
line 1580) and some carry a chosen prestress (the unloaded case,
:math:`\bar t(s_1) = f(\ell_0)/(2\cos\alpha_1)`, line 1582).  The other member
forces then follow from equilibrium.  With member forces :math:`x_k` (tension
positive, :math:`x_k = \sigma_k\ell_k`) and the normalised equilibrium matrix
:math:`\bar{\mathbf A}` (unit member directions, restricted to the free
coordinates; :func:`~tenseg.statics.equilibrium_matrix`),

.. math:: \bar{\mathbf A}_U\mathbf x_U = \mathbf w - \bar{\mathbf A}_G\mathbf x_G,
          \qquad \mathbf x_Z = \mathbf 0,

for the unknown (U), given (G) and slack (Z) members.  The answer is a design
case only when it is *unique* (:math:`\bar{\mathbf A}_U` has full column rank:
no self-stress or undetermined force among the unknowns) and *in equilibrium*
(the residual vanishes: the pattern can carry the loads); otherwise
:func:`solve_member_forces` raises and names the members or the node.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._progress import stage
from ..errors import StaticsError, StructureError
from ..resolved import ResolvedStructure
from ..resources import check_memory, normal_matrix_bytes
from ..results import Result
from ..structure import Structure, as_structure
from ..validation import check_rtol
from .equilibrium import loads_of, shared_equilibrium_matrix

__all__ = ["MemberForces", "solve_member_forces"]

#: Largest unknown block (rows x columns) solved densely with an SVD rank check.
DENSE_LIMIT = 250_000


@dataclass(frozen=True, eq=False)
class MemberForces(Result):
    """Member forces of one load case, from :func:`solve_member_forces`.

    Attributes
    ----------
    force : numpy.ndarray, shape (m,)
        Member forces (N), tension positive, bars first.
    force_density : numpy.ndarray, shape (m,)
        ``force / length`` (N/m).
    residual : float
        Largest unbalanced free-coordinate force, relative to the largest of
        the loads and the member forces.
    n_unknown : int
        Members whose force equilibrium determined.
    condition : float
        Condition number of the unknown members' block of the normalised
        equilibrium matrix (1 when there are no unknowns).
    compressed_strings : numpy.ndarray of int
        Members (indices, bars first) that are strings yet pushed in this case
        (force below ``-rtol`` times the largest force): not a tensegrity
        design case; :func:`tenseg.design.sizing.size_members` refuses it.
    is_bar : numpy.ndarray of bool, shape (m,)
        Which members are bars.
    """

    force: np.ndarray
    force_density: np.ndarray
    residual: float
    n_unknown: int
    condition: float
    compressed_strings: np.ndarray
    is_bar: np.ndarray


def _member_mask(data: ResolvedStructure, value: Any, what: str) -> np.ndarray:
    m = data.n_members
    if value is None:
        return np.zeros(m, dtype=bool)
    arr = np.asarray(value)
    if arr.dtype == bool:
        if arr.shape != (m,):
            raise StructureError(f"{what} mask has shape {arr.shape}; expected ({m},) (bars first)")
        return arr.copy()
    if arr.size and arr.dtype.kind not in "iu":
        raise StructureError(f"{what} must be member indices (bars first) or a boolean mask; "
                             f"got {value!r}")
    idx = arr.astype(np.int64).ravel()
    bad = idx[(idx < 0) | (idx >= m)]
    if bad.size:
        raise StructureError(f"{what} names member {int(bad[0])}; members are 0..{m - 1} "
                             "(bars first)")
    mask = np.zeros(m, dtype=bool)
    mask[idx] = True
    return mask


def _given(data: ResolvedStructure, given: Any) -> tuple[np.ndarray, np.ndarray]:
    m = data.n_members
    if given is None:
        return np.zeros(0, dtype=np.int64), np.zeros(0)
    if not hasattr(given, "items"):
        raise StructureError("given must be a mapping {member index: force in N, tension "
                             f"positive}}; got {type(given).__name__}")
    idx = np.fromiter((int(k) for k in given), dtype=np.int64, count=len(given))
    vals = np.fromiter((float(v) for v in given.values()), dtype=float, count=len(given))
    bad = idx[(idx < 0) | (idx >= m)]
    if bad.size:
        raise StructureError(f"given names member {int(bad[0])}; members are 0..{m - 1} "
                             "(bars first)")
    nonfinite = np.flatnonzero(~np.isfinite(vals))
    if nonfinite.size:
        k = int(idx[nonfinite[0]])
        raise StructureError(f"given force of {data.member_label(k)} is "
                             f"{vals[nonfinite[0]]!r}; it must be finite (N)")
    return idx, vals


def _names(data: ResolvedStructure, members: np.ndarray, limit: int = 6) -> str:
    shown = ", ".join(data.member_label(int(k)) for k in members[:limit])
    return shown + (f" and {members.size - limit} more" if members.size > limit else "")


def _solve(A: Any, b: np.ndarray, data: ResolvedStructure, unknown: np.ndarray
           ) -> tuple[np.ndarray, float]:
    """Least squares with a rank check: dense SVD for moderate sizes, sparse LU beyond."""
    rows, cols = A.shape
    if cols == 0:
        return np.zeros(0), 1.0
    if rows < cols:
        raise StaticsError(
            f"{cols} member forces are unknown but only {rows} free coordinates balance them: "
            f"equilibrium cannot determine them; give more forces (given=) or leave more members "
            f"slack (zero=)")
    if rows * cols <= DENSE_LIMIT:
        D = A.toarray()
        U, s, Vt = sla.svd(D, full_matrices=False)
        tol = max(rows, cols) * np.finfo(float).eps * 1e3 * s[0] if s[0] > 0 else 1.0
        if s[-1] <= tol:
            v = np.abs(Vt[-1])
            worst = unknown[np.argsort(-v)[: max(1, int((v > 0.1 * v.max()).sum()))]]
            raise StaticsError(
                f"equilibrium does not determine the forces of {_names(data, worst)}: they "
                f"hold a self-stress or an undetermined force (smallest singular value "
                f"{s[-1]:.3g} of {s[0]:.3g}); give one of their forces (given=) or make one slack "
                "(zero=)")
        x = Vt.T @ ((U.T @ b) / s)
        return x, float(s[0] / s[-1])
    # Normal equations with a sparse LU: its pivots reveal a lost rank (squared condition)
    A = sp.csc_matrix(A)               # a column slice of the csc equilibrium matrix already
    check_memory(normal_matrix_bytes(A), f"the sparse solve for the forces of {cols:,} members "
                 "(dense where many members meet at a node)",
                 "give a structure with fewer members at each node")
    At = A.T.tocsr()
    N = (At @ A).tocsc()
    try:
        lu = spla.splu(N, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except RuntimeError:
        lu = None
    piv = np.abs(lu.U.diagonal()) if lu is not None else np.zeros(1)
    if lu is None or not piv.min() > 1e-13 * piv.max():
        raise StaticsError(
            f"equilibrium does not determine the forces of the {cols} unknown members (the "
            "normal equations are singular): they hold a self-stress or an undetermined force; "
            "give some of their forces (given=) or make some slack (zero=)")
    x = lu.solve(At @ b)
    x += lu.solve(At @ (b - A @ x))          # one step of refinement
    return x, float(np.sqrt(piv.max() / piv.min()))


def solve_member_forces(structure: Structure, *, loads: Any = None, given: Any = None,
                        zero: Any = None, rtol: float = 1e-9) -> MemberForces:
    r"""Member forces of a load case with chosen slack and chosen prestressed members.

    Solves :math:`\bar{\mathbf A}_U\mathbf x_U = \mathbf w - \bar{\mathbf A}_G\mathbf x_G`
    (module notes) on the free coordinates: supports take what reaches them.

    Parameters
    ----------
    structure : Structure
    loads : array_like, shape (d, n), or 0, optional
        External loads W (N); default ``structure.loads`` (zero when it has
        none); ``0`` for an unloaded (prestress) case.
    given : mapping, optional
        ``{member index: force}`` (N, tension positive, bars first): members
        whose force the design chooses, e.g. the prestressed strings.
    zero : array_like of int or bool, optional
        Members that carry nothing in this case (indices or a mask over the
        members, bars first).
    rtol : float
        Largest accepted equilibrium residual, relative to the largest load or
        member force.

    Returns
    -------
    MemberForces

    Raises
    ------
    StaticsError
        When the unknown members' forces are not determined (naming members
        that take part in the self-stress or mechanism), or when the result is
        not in equilibrium (naming the node and coordinate worst balanced).
    StructureError
        For bad indices, a member both given and slack, non-finite forces.

    Examples
    --------
    A T-Bar unit under its design load with the strings and the radial bars
    slack: the two axial bars carry the load (book line 1580).

    >>> from tenseg.topologies import tbar
    >>> s = tbar(1, 0.3, f=2.0)
    >>> r = solve_member_forces(s, zero=[0, 1, *range(s.n_bars, s.n_members)])
    >>> [round(float(x), 12) for x in r.force[2:4]]
    [-2.0, -2.0]
    """
    stage("solve")  # for the progress bar of tenseg design
    s = as_structure(structure)
    rtol = check_rtol(rtol)
    data = s.resolved()
    if isinstance(loads, int | float) and not isinstance(loads, bool) and loads == 0:
        W = np.zeros((data.dim, data.n_nodes))
    else:
        W = loads_of(data, loads)
    Z = _member_mask(data, zero, "zero")
    gi, gv = _given(data, given)
    both = gi[Z[gi]]
    if both.size:
        raise StructureError(f"{data.member_label(int(both[0]))} is both given a force and "
                             "slack (zero); choose one")
    G = np.zeros(data.n_members, dtype=bool)
    G[gi] = True
    unknown = np.flatnonzero(~(Z | G))
    A = shared_equilibrium_matrix(data, normalized=True).tocsc()
    w = data.topology.restrict(W)
    x = np.zeros(data.n_members)
    x[gi] = gv
    b = w - A[:, gi] @ gv if gi.size else w.copy()
    xu, cond = _solve(A[:, unknown], b, data, unknown)
    x[unknown] = xu
    r = A @ x - w
    scale = max(float(np.abs(w).max(initial=0.0)), float(np.abs(x).max(initial=0.0)))
    if scale == 0.0:
        raise StaticsError("no load and no given force: every member force is zero; give the "
                           "loads or a prestressed member (given=)")
    residual = float(np.abs(r).max(initial=0.0)) / scale
    if not residual <= rtol:
        k = int(np.argmax(np.abs(r)))
        if data.has_rollers:
            where = f"free coordinate {k} is"
        else:
            node, axis = divmod(int(data.free_dofs[k]), data.dim)
            where = f"{data.node_label(node)} is along {'xyz'[axis]}"
        raise StaticsError(
            f"the members left free cannot carry these loads: {where} out of balance by "
            f"{abs(r[k]):.3g} N (relative residual {residual:.3g} > rtol = {rtol:g}); leave fewer "
            "members slack (zero=) or change the loads")
    pushed = np.flatnonzero((~data.is_bar) & (x < -rtol * scale))
    return MemberForces(force=x, force_density=x / data.lengths, residual=residual,
                        n_unknown=int(unknown.size), condition=cond, compressed_strings=pushed,
                        is_bar=data.is_bar)
