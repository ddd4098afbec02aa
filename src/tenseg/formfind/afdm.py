r"""The adaptive force density method, and force densities fitted to target lengths.

*Adaptive force density method* (free-standing structures): Y. Zhang and
M. Ohsaki, "Adaptive force density method for form-finding problem of
tensegrity structures", Int. J. Solids Struct. 43 (2006) 5658-5673.  Force
densities that do not satisfy the rank condition (rank D = n - d - 1,
:mod:`~tenseg.formfind.matrix`) are adjusted iteratively, within a given
*grouping* (members of one group share one force density, the way symmetry
ties them):

1. eigendecompose :math:`\mathbf D(\mathbf q)`; the eigenvectors of its d + 1
   smallest eigenvalues (ascending, so a positive semidefinite D, the
   super-stability condition of Connelly, is sought), the translation
   :math:`\mathbf 1` and the d lowest orthogonal to it, span the coordinates:
   those d give the nodes :math:`\mathbf X` (the paper's step of setting those
   eigenvalues to zero);
2. the force densities of that shape, :math:`\mathbf q = \mathbf G\mathbf t` with
   the group matrix G, are the least-squares solution of the equilibrium
   :math:`\mathbf A(\mathbf X)\mathbf G\mathbf t = \mathbf 0` at the current norm: the
   right singular vector of :math:`\mathbf A\mathbf G` of the smallest singular value,
   with the sign making the bars' sum negative;
3. repeat until the relative equilibrium residual of the shape is below ``tol``,
   then on while it still falls (to rounding: the rank tests of the statics count
   a self-stress only to about 1e-14).

Why an attempt stalls, and the restarts.  Step 1 can only bring to zero
eigenvalues that are already among the d + 1 lowest of D.  From a random start
the eigenvalue that must vanish may lie high in the spectrum: in a p-prism with
groups bars / rings / verticals, the axial mode of the cyclic symmetry has
eigenvalue :math:`2(q_v + q_b)`, positive and far from the lowest whenever the
verticals pull harder than the bars push (:math:`q_v > |q_b|`).  The d lowest
then hold an indefinite pair of another harmonic and one vector of a degenerate
pair; the shape taken from them is no equilibrium of any grouped force
densities and the iteration stalls at a residual of a few per cent (14 of 20
random starts of the 12-prism did, before the restarts below).  Strut-dominated
force densities put the d lowest eigenvalues below zero (D indefinite) and the
iteration raises them to zero from below, the way to a positive semidefinite D
(super-stability).  So an attempt that has not gained a factor 10 in 40
iterations is restarted from magnitudes nearer to uniform, :math:`|q_k|^{2^{-a}}`,
with the bars' scaled by :math:`2^a` (restart a, each member type first scaled to
geometric mean 1), up to 6 times; the result notes it.  A run that still stalls
says so in its reason, with the lowest eigenvalue of D.  Measured (seeds 0-19 of
standard-normal start coordinates, tests/formfind/test_afdm_random_starts.py):
every prism p = 3..12, the 6-strut octahedron and the 12- and 30-strut spheres
converge to the known shape, within two restarts.

The translation :math:`\mathbf 1` is always in the null space (:math:`\mathbf D\mathbf
1 = \mathbf 0`) and is never a direction of the shape: step 1 takes the d lowest
eigenvectors of :math:`\mathbf D + c\,\mathbf 1\mathbf 1^T/n` (c above the spectrum
of D), the d lowest orthogonal to :math:`\mathbf 1`, even where D has more than d
negative eigenvalues.

Groups that leave freedom: the rank condition fixes only as many ratios of the
group force densities as it has equations.  The 30-strut sphere with the groups
of its names (bars and two string kinds) has a one-parameter family of
super-stable shapes; the run finds one member, depending on the start.  With
one group for the bars and one for the strings the known sphere (equal string
force densities) is the only one.

The start: the given force densities, or (``start="coordinates"``) those of
the start coordinates by step 2 with each group's sign set to its member type
(bars pushing, strings pulling): random start coordinates give random
positive magnitudes.  The shape returned is the canonical or reference shape
of the converged null space (:mod:`~tenseg.formfind.fdm`).

*Target lengths* (fixed nodes): the force densities are scaled member by
member, :math:`q_k \leftarrow q_k\,l_k/L_k` (force :math:`q_k l_k` kept while the
member approaches its target length :math:`L_k`), and the shape solved again by
the force density method, until every length is within ``tol`` of its target
(the iterative force density method of Linkwitz and Schek, Ingenieur-Archiv 40
(1971) 145-158; as in compas_fd's constrained form finding).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg as sla

from .._progress import stage
from .._threads import blas_threads
from ..errors import StructureError
from ..kernels import equilibrium_columns, member_lengths, member_vectors
from ..members import member_force_densities
from ..structure import Structure, as_structure
from ..validation import check_choice, check_int, check_rtol
from .fdm import _fixed_nodes, canonical_shape, force_density_method, reference_shape
from .matrix import DENSE_MAX_NODES, NULL_RTOL, force_density_matrix, null_space
from .result import FormFindingResult, relative_residual

__all__ = ["adaptive_force_density", "check_dense_size", "group_matrix", "groups_by_name",
           "target_length_fdm"]


def groups_by_name(structure: Structure) -> np.ndarray:
    """One group per member name with its trailing digits removed (``sb3`` -> ``sb``).

    The generators name members by kind (``b0``, ``sb0``, ``st0``, ``sv0`` for a
    prism), so this groups them by kind; without names, bars form one group and
    strings another.
    """
    s = as_structure(structure)
    names = list(s.bar_names or ()) + list(s.string_names or ())
    if len(names) != s.n_members:
        return np.where(s.is_bar, 0, 1)
    keys = [("b" if s.is_bar[k] else "s") + n.rstrip("0123456789") for k, n in enumerate(names)]
    _, inv = np.unique(keys, return_inverse=True)
    return np.asarray(inv, dtype=np.intp)


def group_matrix(groups: Any, structure: Structure) -> np.ndarray:
    """The (m, g) 0/1 group matrix G of ``groups`` (one group id per member, bars first).

    Raises
    ------
    StructureError
        Wrong length, or a group holding both bars and strings.
    """
    s = as_structure(structure)
    g = np.asarray(groups).ravel()
    if g.size != s.n_members:
        raise StructureError(f"groups must give one group per member ({s.n_members}, bars "
                             f"first); got {g.size}")
    _, inv = np.unique(g, return_inverse=True)
    G = np.zeros((s.n_members, int(inv.max()) + 1))
    G[np.arange(s.n_members), inv] = 1.0
    mixed = np.flatnonzero((G[s.is_bar].sum(axis=0) > 0) & (G[~s.is_bar].sum(axis=0) > 0))
    if mixed.size:
        raise StructureError(f"group {g[np.flatnonzero(inv == mixed[0])[0]]!r} holds bars and "
                             "strings: a group shares one force density, so it must be of one "
                             "member type")
    return G


def check_dense_size(n: int, d: int, g: int) -> None:
    """Refuse an adaptive run beyond the dense eigendecomposition's sizes, before it starts.

    Every iteration eigendecomposes the dense n x n force density matrix (O(n^3)) and
    takes the SVD of the dense (d n, g) matrix A G: at most :data:`DENSE_MAX_NODES` nodes
    (the dense limit of :func:`~tenseg.formfind.matrix.null_space`), and the memory of
    those matrices (five n x n and two d n x g arrays of 8 bytes, with the SVD's
    workspace) within :func:`tenseg.resources.memory_limit`.

    Raises
    ------
    ResourceLimitError
        Beyond either bound, naming the size and the remedy.
    """
    from ..errors import ResourceLimitError
    from ..resources import check_memory

    if n > DENSE_MAX_NODES:
        raise ResourceLimitError(
            f"the adaptive force density method eigendecomposes the dense {n:,} x {n:,} force "
            f"density matrix in every iteration; it takes at most {DENSE_MAX_NODES:,} nodes: "
            "give force densities that meet the rank condition and use the force density "
            "method (method='fdm', sparse), or fix nodes")
    check_memory(8.0 * (5.0 * n * n + 2.0 * d * n * g + g * g),
                 f"the adaptive force density method on {n:,} nodes and {g:,} groups (dense "
                 "matrices)", "give fewer groups or nodes")


def _least_squares_q(N: np.ndarray, members: np.ndarray, G: np.ndarray, is_bar: np.ndarray,
                     norm: float) -> tuple[np.ndarray, float]:
    """Step 2: q = G t of the smallest singular value of A(X) G, bars negative; and the
    relative size of that singular value."""
    n = N.shape[1]
    M = member_vectors(N, members)
    A = equilibrium_columns(M, members, n)
    # columns in force units (t_g times the group's RMS length): a group whose members
    # shrink cannot win the least squares by a huge force density
    ell = member_lengths(M)
    w = np.sqrt((G.T @ ell ** 2) / G.sum(axis=0))
    w = np.where(w > 0, w, 1.0)
    AG = np.asarray(A @ G) / w
    with blas_threads(AG.shape[0]):
        _, sv, Vt = np.linalg.svd(AG, full_matrices=False)
    t = Vt[-1] / w
    q = G @ t
    if q[is_bar].sum() > 0 or (not is_bar.any() and q.sum() < 0):
        q = -q
    return norm * q / np.linalg.norm(q), float(sv[-1] / max(sv[0], 1e-300))


def _start_q(s: Structure, G: np.ndarray, start: str, force_density: Any) -> np.ndarray:
    if start == "force-density":
        q = member_force_densities(s, force_density)
        return G @ np.linalg.lstsq(G, q, rcond=None)[0]  # one value per group
    q, _ = _least_squares_q(s.nodes, s.members, G, s.is_bar, 1.0)
    mag = np.abs(q)
    mag = np.where(mag > 1e-8 * mag.max(), mag, 1e-8 * mag.max())
    return np.where(s.is_bar, -mag, mag)


def _shape(D: Any, d: int) -> np.ndarray:
    """Step 1: the eigenvectors of the d lowest eigenvalues of D orthogonal to 1, as nodes
    (d, n) of RMS radius 1 (module notes: the translation shifted above the spectrum)."""
    n = D.shape[0]
    Dd = D.toarray()
    c = 2.0 * float(np.abs(Dd).sum(axis=1).max()) + 1.0  # above every eigenvalue of D
    with blas_threads(n):
        _, vec = sla.eigh(Dd + c / n)  # + c 1 1^T / n: the translation goes to the top
    V = vec[:, :d]
    V = V - V.mean(axis=0, keepdims=True)  # orthogonal to 1 already, to rounding
    U, _, _ = np.linalg.svd(V, full_matrices=False)
    return U[:, :d].T * np.sqrt(n / d)


def adaptive_force_density(structure: Structure, *, groups: Any = None,
                           force_density: Any = None, start: str = "coordinates",
                           tol: float = 1e-10, max_iterations: int = 500,
                           shape: str = "canonical", reference: Any = None) -> FormFindingResult:
    """Zhang and Ohsaki's adaptive force density method (module notes).

    Parameters
    ----------
    structure : Structure
        Free-standing (no support); its nodes are the start coordinates.
    groups : array_like of int, shape (m,), optional
        The group of every member (members of one group share a force
        density); default :func:`groups_by_name`.
    force_density : array_like, optional
        Start force densities for ``start="force-density"`` (default the
        structure's own).
    start : {"coordinates", "force-density"}
        Start from the force densities of the start coordinates, or from given ones.
    tol : float
        Relative equilibrium residual to reach.
    max_iterations : int
    shape, reference
        The choice of the shape in the converged null space
        (:func:`~tenseg.formfind.fdm.force_density_method`); ``"reference"``
        fits the start coordinates (or ``reference``).

    Returns
    -------
    FormFindingResult
        ``converged`` False (with the reason and the last shape) when ``tol``
        was not reached.

    Raises
    ------
    StructureError
        A supported structure, bad groups or options.
    """
    s = as_structure(structure)
    check_choice("start", start, ("coordinates", "force-density"))
    check_choice("shape", shape, ("reference", "canonical"))
    max_iterations = check_int("max_iterations", max_iterations, 1, "iterations")
    tol = check_rtol(tol, name="tol")
    if _fixed_nodes(s).any() or np.asarray(s.supports).any():
        raise StructureError("the adaptive force density method finds free-standing shapes; "
                             "this structure has supports: use force_density_method (fixed "
                             "nodes) or target_length_fdm")
    G = group_matrix(groups_by_name(s) if groups is None else groups, s)
    check_dense_size(s.n_nodes, s.dim, G.shape[1])
    q0 = _start_q(s, G, start, force_density)
    history: list[float] = []
    total, attempt, notes = 0, 0, []
    while True:
        q, X, converged, its = _iterate(s, G, _toward_uniform(q0, s.is_bar, attempt), tol,
                                        max_iterations - total, history)
        total += its
        if converged or total >= max_iterations or attempt == _RESTARTS:
            break
        attempt += 1
    if attempt:
        notes.append(f"restarted {attempt} time(s) from start force densities nearer to "
                     "uniform magnitudes with the bars' scaled up (the iteration from the "
                     "start stalled)")
    reason = (f"relative residual {history[-1]:.3g} <= {tol:.3g}" if converged else
              _stall_reason(s, q, tol, total, attempt, history[-1]))
    return _finish(s, q, X, history, converged, reason, shape, reference, total, notes)


def _stall_reason(s: Structure, q: np.ndarray, tol: float, total: int, attempt: int,
                  last: float) -> str:
    """Why the run stopped short of ``tol``: the iterations spent, and whether D is
    indefinite (the eigenvalues to zero were not the lowest: module notes)."""
    lam = np.linalg.eigvalsh(force_density_matrix(s.members, s.n_nodes, q).toarray())
    scale = max(float(np.abs(lam).max()), np.finfo(float).tiny)
    text = (f"did not reach the tolerance {tol:.3g} in {total} iterations and {attempt} "
            f"restart(s): stalled at relative residual {last:.3g}")
    if lam[0] < -NULL_RTOL * scale:
        text += (f"; the force density matrix is indefinite (lowest eigenvalue "
                 f"{lam[0] / scale:.3g} of its largest): the eigenvalues the rank condition "
                 "needs at zero are not the lowest from this start; give other start force "
                 "densities (start='force-density') or other groups")
    return text


#: Restarts of the adaptive iteration (each nearer to uniform magnitudes, bars stronger).
_RESTARTS = 6
#: An attempt stagnates when 40 iterations have not gained a factor 10.
_STAGNATION = 40


def _toward_uniform(q0: np.ndarray, is_bar: np.ndarray, attempt: int) -> np.ndarray:
    """The start force densities of restart ``attempt`` (module notes): each member type
    normalised to geometric mean 1, magnitudes |q0|^(2^-attempt), the bars' times
    2^attempt (attempt 0: q0 itself)."""
    if attempt == 0:
        return q0
    mag = np.abs(q0)
    for part in (is_bar, ~is_bar):
        if part.any():
            mag[part] /= np.exp(np.mean(np.log(mag[part])))
    mag = mag ** (0.5 ** attempt)
    return np.where(is_bar, -mag * 2.0 ** attempt, mag)


def _iterate(s: Structure, G: np.ndarray, q: np.ndarray, tol: float, budget: int,
             history: list[float]) -> tuple[np.ndarray, np.ndarray, bool, int]:
    """Steps 1-3 from ``q`` until ``tol``, the ``budget`` of iterations or a stagnation."""
    norm = float(np.linalg.norm(q))
    d, n, members = s.dim, s.n_nodes, s.members
    W0 = np.zeros((d, n))
    X = s.nodes
    for it in range(1, max(budget, 0) + 1):
        D = force_density_matrix(members, n, q)
        X = _shape(D, d)
        q, _ = _least_squares_q(X, members, G, s.is_bar, norm)
        res = _residual(s, X, q, W0)
        history.append(res)
        stage(_percent(history[0], res, tol))
        if res <= tol:
            return (*_polish(s, G, q, X, res, norm, history), True, it)
        if it >= _STAGNATION and history[-1] > 0.1 * history[-_STAGNATION]:
            return q, X, False, it
    return q, X, False, max(budget, 0)


def _polish(s: Structure, G: np.ndarray, q: np.ndarray, X: np.ndarray, res: float,
            norm: float, history: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Iterate on past the tolerance while the residual still falls (at most 300 more, to
    1e-15): the shape then balances to rounding, as the rank tests of the statics expect."""
    W0 = np.zeros(X.shape)
    for _ in range(300):
        if res <= 1e-15:
            break
        X1 = _shape(force_density_matrix(s.members, s.n_nodes, q), s.dim)
        q1, _ = _least_squares_q(X1, s.members, G, s.is_bar, norm)
        r1 = _residual(s, X1, q1, W0)
        if not r1 < res:
            break
        q, X, res = q1, X1, r1
        history.append(res)
    return q, X


def _percent(first: float, now: float, tol: float) -> str:
    """Progress of a linearly converging iteration: the digits gained over those to gain."""
    span = np.log(max(first, tol) / tol)
    done = np.log(max(first, tol) / max(now, tol)) / span if span > 0 else 1.0
    return f"{min(100, max(0, int(100 * done)))}%"


def _residual(s: Structure, X: np.ndarray, q: np.ndarray, W: np.ndarray) -> float:
    return relative_residual(s.replace(nodes=X, force_density=q, rest_length=None,
                                       stiffness=None).resolved(), q, W)


def _finish(s: Structure, q: np.ndarray, X: np.ndarray, history: list[float], converged: bool,
            reason: str, shape: str, reference: Any, iterations: int, notes: list[str]
            ) -> FormFindingResult:
    D = force_density_matrix(s.members, s.n_nodes, q)
    null = null_space(D, s.dim + 1)
    if null.deficiency >= s.dim + 1:
        if shape == "reference":
            ref = s.nodes if reference is None else np.asarray(reference, dtype=float)
            X = reference_shape(null.basis, ref)
        else:
            X = canonical_shape(null.basis, s.dim)
    else:
        notes.append(f"the force density matrix keeps rank deficiency {null.deficiency} < "
                     f"{s.dim + 1}: the shape is the last iterate")
    if not null.positive_semidefinite:
        notes.append("the force density matrix is not positive semidefinite: the shape is not "
                     "super-stable (its stability rests on the material stiffness)")
    out = s.replace(nodes=X, force_density=q, rest_length=None, stiffness=None, loads=None)
    res = relative_residual(out.resolved(), q, np.zeros(s.nodes.shape))
    return FormFindingResult(structure=out, method="afdm", converged=converged,
                             iterations=iterations, residual=res, reason=reason,
                             history=np.array(history), force_density=q,
                             deficiency=null.deficiency, eigenvalues=null.eigenvalues[:s.dim + 3],
                             notes=tuple(notes))


def target_length_fdm(structure: Structure, target_lengths: Any, *, force_density: Any = None,
                      tol: float = 1e-10, max_iterations: int = 200) -> FormFindingResult:
    """Force densities fitted to target member lengths, nodes fixed (module notes).

    Parameters
    ----------
    structure : Structure
        With nodes fixed in every direction by its supports.
    target_lengths : array_like, shape (m,)
        The length L_k each member should reach (m); ``nan`` leaves a member's
        force density as it is.
    force_density : array_like, optional
        Start force densities; default the structure's own.

    Returns
    -------
    FormFindingResult
        ``residual`` is the equilibrium residual; ``history`` the largest
        relative length error of every iteration.
    """
    s = as_structure(structure)
    tol = check_rtol(tol, name="tol")
    max_iterations = check_int("max_iterations", max_iterations, 1, "iterations")
    L = np.asarray(target_lengths, dtype=float).ravel()
    if L.size != s.n_members or np.any(L[np.isfinite(L)] <= 0):
        raise StructureError(f"target_lengths must give one positive length (m, or nan) per "
                             f"member ({s.n_members}, bars first)")
    if not _fixed_nodes(s).any():
        raise StructureError("target_length_fdm needs fixed nodes (supports in every "
                             "direction); a free-standing shape is found by "
                             "adaptive_force_density")
    q = member_force_densities(s, force_density).astype(float)
    on = np.isfinite(L)
    history, converged, reason = [], False, ""
    res = force_density_method(s, q)
    it = 0
    for it in range(1, max_iterations + 1):  # noqa: B007 (the count is reported)
        ell = member_lengths(member_vectors(res.structure.nodes, s.members))
        err = float(np.abs(ell[on] / L[on] - 1.0).max(initial=0.0))
        history.append(err)
        if err <= tol:
            converged, reason = True, f"every length within {err:.3g} of its target"
            break
        q = np.where(on, q * ell / np.where(on, L, 1.0), q)
        res = force_density_method(s, q)
    else:
        reason = f"lengths within {history[-1]:.3g} of their targets after {max_iterations} " \
                 "iterations"
    return FormFindingResult(structure=res.structure, method="afdm", converged=converged,
                             iterations=it, residual=res.residual, reason=reason,
                             history=np.array(history), force_density=q)
