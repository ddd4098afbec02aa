r"""Modes and modal vectors of the stiffness matrix (Sec. 2.5.1).

The eigenvalues :math:`\xi` of :math:`\mathbf K` are the *modes* of the
structure and its eigenvectors the *modal vectors*,

.. math:: \mathbf K\,\mathbf h_\xi = \xi\,\mathbf h_\xi, \qquad \mathbf h_\xi \ne \mathbf 0 .

A displacement along :math:`\mathbf h_\xi` changes the potential by
:math:`\tfrac12\epsilon^2\xi` and produces the restoring force
:math:`-\epsilon\xi\mathbf h_\xi`.

Solver switch (``method="auto"``): problems with at most
:data:`DENSE_MAX_DOFS` coordinates, or asking for every mode (``k=None``), use
the dense :func:`scipy.linalg.eigh`; larger ones use ARPACK
(:func:`scipy.sparse.linalg.eigsh`) in shift-invert mode with one sparse LU
factorisation.  The shift is placed just below zero and the inertia of the
shifted matrix (the signs of the pivots of a symmetric LU, Sylvester's law) is
checked, so that negative modes are never hidden behind the shift: when some
exist, the shift moves below a Gershgorin bound of the whole spectrum.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._threads import blas_threads, sparse_blas_threads
from ..errors import ConvergenceError, SolverError, StructureError
from ..results import Result, strict_data
from ..structure import Structure
from .stiffness import stiffness_data, stiffness_matrix_of

__all__ = ["DENSE_MAX_DOFS", "ModesResult", "modes"]

#: Largest number of coordinates solved with the dense eigensolver under ``method="auto"``.
DENSE_MAX_DOFS = 300

#: Shift of the deflated sparse eigensolver relative to ``||K||_inf``: -1e-12 separates the
#: elastic eigenvalues of tall towers (which fall as N^-4) from each other in the
#: inverted spectrum, where -1e-9 clustered them and ARPACK needed thousands of solves.
SHIFT_RTOL = 1e-12

_SEED = 20090101  # ARPACK's start vector: fixed, so results are reproducible


@dataclass(frozen=True, eq=False)
class ModesResult(Result):
    r"""Modes (eigenvalues) and modal vectors of a stiffness matrix.

    Attributes
    ----------
    eigenvalues : numpy.ndarray, shape (k,)
        Ascending.
    vectors : numpy.ndarray, shape (n_dofs, k)
        Orthonormal modal vectors as columns, on the coordinates of the
        matrix (the free coordinates of a structure with supports).
    method : str
        ``"dense"`` or ``"sparse"``.
    dim, n_nodes : int or None
        Shape of the node matrix; ``None`` when a bare matrix was given
        without ``dim``.
    free_dofs : numpy.ndarray or None
        Indices into ``vec(H)`` of the matrix coordinates.
    structure : Structure or None
        The structure, when the modes were computed from one (used by :meth:`plot`).
    mass : str or None
        ``"lumped"`` or ``"consistent"`` when these are natural modes
        (:math:`\mathbf K\mathbf h = \omega^2\mathbf M\mathbf h`, ``modes(s, mass=...)``):
        the eigenvalues are then :math:`\omega^2` (1/s^2) and the vectors
        M-orthonormal.
    frequencies : numpy.ndarray or None
        Natural frequencies f (Hz) of the natural modes (negative for
        negative :math:`\omega^2`, see :mod:`tenseg.statics.vibration`).

    ``.plot(i=None, ax=None, scale=None)`` draws the spectrum, or the structure
    displaced along mode ``i`` (:func:`tenseg.plot.plot_modes`).
    """

    eigenvalues: np.ndarray
    vectors: np.ndarray
    method: str
    dim: int | None = None
    n_nodes: int | None = None
    free_dofs: np.ndarray | None = None
    structure: Structure | None = field(default=None, repr=False)
    mass: str | None = None
    frequencies: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.eigenvalues)

    def shape(self, i: int) -> np.ndarray:
        """Displacement H of mode ``i`` as a (d, n) array (zero at fixed coordinates)."""
        if self.structure is not None and self.structure.topology.has_rollers:
            k = len(self.eigenvalues)
            if not isinstance(i, int | np.integer) or not -k <= int(i) < k:
                raise StructureError(f"mode index {i!r} out of range; {k} modes were computed")
            return self.structure.expand(self.vectors[:, int(i)])
        if self.dim is None or self.n_nodes is None or self.free_dofs is None:
            raise StructureError(
                "the node layout is unknown: call modes(K, dim=...) or modes(structure)"
            )
        k = len(self.eigenvalues)
        if not isinstance(i, int | np.integer) or not -k <= int(i) < k:
            raise StructureError(f"mode index {i!r} out of range; {k} modes were computed")
        return expand_dofs(self.vectors[:, int(i)], self.free_dofs, self.dim, self.n_nodes)

    def shapes(self) -> np.ndarray:
        """All modal displacements, shape (k, d, n)."""
        return np.stack([self.shape(i) for i in range(len(self))]) if len(self) else \
            np.zeros((0, self.dim or 0, self.n_nodes or 0))

    def to_dict(self, *, include_vectors: bool = True) -> dict[str, Any]:
        """Strict JSON data; ``include_vectors=False`` leaves out the modal vectors."""
        return strict_data(self._export(include_vectors=include_vectors))

    def _export(self, *, include_vectors: bool = True) -> dict[str, Any]:
        out: dict[str, Any] = {
            "method": self.method,
            "eigenvalues": self.eigenvalues,
            "n_dofs": int(self.vectors.shape[0]),
        }
        if self.mass is not None:
            out["mass"] = self.mass
            out["frequencies"] = self.frequencies
        if include_vectors:
            if self.structure is not None and self.structure.topology.has_rollers:
                out["shapes"] = self.shapes()
            elif self.dim is not None and self.free_dofs is not None:
                out["shapes"] = self.shapes()
            else:
                out["vectors"] = self.vectors.T
        return out


def expand_dofs(vec: np.ndarray, free_dofs: np.ndarray, dim: int, n_nodes: int) -> np.ndarray:
    """Scatter values on the free coordinates into a (d, n) array, zero elsewhere."""
    full = np.zeros(dim * n_nodes, dtype=np.result_type(vec, float))
    full[free_dofs] = vec
    return full.reshape(n_nodes, dim).T


def plot_displacement(structure: Structure, H: np.ndarray, *, ax: Any = None,
                      scale: float | None = None, title: str | None = None) -> Any:
    """Draw a structure faintly and its nodes displaced by ``scale * H`` on top.

    See :func:`tenseg.plot.draw_displacement`; matplotlib is imported lazily.
    """
    from ..plot import draw_displacement

    return draw_displacement(structure, H, ax, scale=scale, title=title)


def norm_inf(K: Any) -> float:
    """Largest absolute row sum, an upper bound of the spectral radius of symmetric K."""
    if sp.issparse(K):
        return float(abs(K).sum(axis=1).max()) if K.shape[0] else 0.0
    return float(np.abs(K).sum(axis=1).max()) if K.shape[0] else 0.0


def _gershgorin_lower(K: sp.spmatrix) -> float:
    diag = K.diagonal()
    off = np.asarray(abs(K).sum(axis=1)).ravel() - np.abs(diag)
    return float((diag - off).min())


def _factor(A: sp.spmatrix) -> tuple[Any, int | None]:
    """Sparse LU of symmetric A and, when no pivoting happened, its inertia (negative pivots).

    With diagonal pivots (``perm_r == perm_c``) and symmetric A, ``U = D L^T`` and the
    signs of ``diag(U)`` are the inertia (Sylvester's law).  In floating point this
    holds while the factors stay symmetric: for a definite A (the shift below the
    spectrum, where it is used) they do; for an indefinite one with pivots that grow
    (a shift among tiny eigenvalues) ``U`` departs from ``D L^T`` and the count is no
    certificate (:mod:`tenseg.statics.stability_check`).
    """
    try:
        lu = spla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except (MemoryError, SystemError) as exc:
        # SuperLU reports running out of memory as a SystemError from gstrf
        raise SolverError(
            f"the sparse factorisation of the {A.shape[0]} x {A.shape[0]} stiffness matrix ran "
            f"out of memory ({type(exc).__name__}: {exc}); analyse a smaller structure"
        ) from None
    if np.array_equal(lu.perm_r, lu.perm_c):
        # P^T A P = L U with unit L and U = D L^T: the signs of diag(U) are the inertia.
        return lu, int(np.count_nonzero(lu.U.diagonal() < 0))
    return lu, None


def lowest_eigenpairs(K: sp.spmatrix, k: int, *, scale: float, maxiter: int | None = None,
                      deflate: np.ndarray | None = None, shift_rtol: float = 1e-9
                      ) -> tuple[np.ndarray, np.ndarray]:
    r"""The ``k`` algebraically smallest eigenpairs of a sparse symmetric matrix.

    Shift-invert Lanczos (ARPACK) about the shift
    :math:`\sigma = -\text{shift\_rtol}\,\|\mathbf K\|_\infty`; if the inertia of
    :math:`\mathbf K - \sigma\mathbf I` shows eigenvalues below the shift (or cannot
    be read), the shift moves below the Gershgorin bound so that no negative
    eigenvalue is hidden (Sylvester's law).  Every step runs under one BLAS
    thread (:func:`tenseg._threads.sparse_blas_threads`): the factorisation, the
    solves and ARPACK's ``n x ncv`` Lanczos basis are sparse or a few dozen
    columns wide.

    Parameters
    ----------
    shift_rtol : float
        ``1e-9`` by default: a multiple zero eigenvalue (rigid motions not
        deflated) maps to one huge cluster of the inverse, which Lanczos resolves
        only when the shift is not too close.  With the rigid motions deflated,
        :func:`~tenseg.statics.stability_check.stability` uses :data:`SHIFT_RTOL`.
    deflate : numpy.ndarray, shape (n, r), optional
        Orthonormal columns spanning an invariant subspace of K (the rigid
        motions at an equilibrium, Sec. 2.8.4) to leave out: the iteration runs
        with :math:`\mathbf P(\mathbf K - \sigma\mathbf I)^{-1}\mathbf P`,
        :math:`\mathbf P = \mathbf I - \mathbf B\mathbf B^T`, so the zero modes of
        those motions, the largest eigenvalues of the inverse, cost no iterations.

    Raises
    ------
    ConvergenceError
        When ARPACK does not converge.
    """
    vals, vecs, _ = shifted_lowest_eigenpairs(K, k, scale=scale, maxiter=maxiter,
                                              deflate=deflate, shift_rtol=shift_rtol)
    return vals, vecs


def shifted_lowest_eigenpairs(K: sp.spmatrix, k: int, *, scale: float,
                              maxiter: int | None = None, deflate: np.ndarray | None = None,
                              shift_rtol: float = 1e-9
                              ) -> tuple[np.ndarray, np.ndarray, float]:
    """:func:`lowest_eigenpairs` and the shift whose inertia showed no eigenvalue below it.

    Every eigenvalue of K is at least the returned shift (the pivots of the
    symmetric LU of K minus the shift are all positive, Sylvester's law).
    """
    with sparse_blas_threads():
        return _lowest_eigenpairs(K, k, scale, maxiter, deflate, shift_rtol)


def _lowest_eigenpairs(K: sp.spmatrix, k: int, scale: float, maxiter: int | None,
                       deflate: np.ndarray | None, shift_rtol: float
                       ) -> tuple[np.ndarray, np.ndarray, float]:
    n = K.shape[0]
    eye = sp.identity(n, format="csr")
    shift = -shift_rtol * scale if scale > 0 else -1e-12
    try:
        lu, n_neg = _factor(K - shift * eye)
    except RuntimeError:  # exactly singular at the shift: retry lower
        lu, n_neg = None, None
    if lu is None or n_neg != 0:
        shift = min(_gershgorin_lower(K), 0.0)
        shift -= 1e-3 * scale + 1e-12
        lu, _ = _factor(K - shift * eye)
    v0 = np.random.default_rng(_SEED).standard_normal(n)
    if deflate is not None and deflate.shape[1]:
        B = deflate

        def solve(x: np.ndarray) -> np.ndarray:
            x = np.ravel(x)
            y = lu.solve(x - B @ (B.T @ x))
            return y - B @ (B.T @ y)

        v0 -= B @ (B.T @ v0)
    else:
        solve = lu.solve
    op = spla.LinearOperator((n, n), matvec=solve, dtype=float)
    try:
        try:
            vals, vecs = spla.eigsh(K, k=k, sigma=shift, OPinv=op, which="LM",
                                    maxiter=maxiter, v0=v0)
        except spla.ArpackNoConvergence:
            raise
        except spla.ArpackError:
            # "no shifts could be applied": the Krylov space is too small beside a large
            # cluster (thousands of equal eigenvalues); once more with a wider one
            vals, vecs = spla.eigsh(K, k=k, sigma=shift, OPinv=op, which="LM",
                                    maxiter=maxiter, v0=v0, ncv=min(n - 1, max(4 * k, 60)))
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(
            f"ARPACK found only {len(exc.eigenvalues)} of the {k} lowest eigenpairs of a "
            f"{n} x {n} stiffness matrix; ask for fewer modes (k), raise maxiter, or use "
            "method='dense' if the matrix is small enough"
        ) from None
    except spla.ArpackError as exc:
        raise ConvergenceError(
            f"ARPACK could not find the {k} lowest eigenpairs of a {n} x {n} stiffness matrix "
            f"({' '.join(str(exc).split())[:160]}); ask for fewer modes (k) or use "
            "method='dense' if the matrix is small enough"
        ) from None
    order = np.argsort(vals)
    return vals[order], vecs[:, order], float(shift)


def _as_matrix(K: Any) -> Any:
    if sp.issparse(K):
        K = sp.csr_matrix(K, dtype=float)
    else:
        try:
            K = np.asarray(K, dtype=float)
        except (TypeError, ValueError):
            raise StructureError(
                f"expected a Structure or a square stiffness matrix; got {type(K).__name__}"
            ) from None
    if K.ndim != 2 or K.shape[0] != K.shape[1] or K.shape[0] == 0:
        raise StructureError(f"stiffness matrix must be square and non-empty; got shape {K.shape}")
    data = K.data if sp.issparse(K) else K
    if not np.all(np.isfinite(data)):
        raise StructureError("stiffness matrix has non-finite entries")
    asym = abs(K - K.T).max() if sp.issparse(K) else np.abs(K - K.T).max()
    if asym > 1e-10 * max(norm_inf(K), 1e-300):
        raise StructureError(
            f"stiffness matrix is not symmetric (largest |K - K^T| = {asym:.3g})"
        )
    return K


def modes(structure_or_K: Structure | Any, *, k: int | None = None, which: str = "lowest",
          method: str = "auto", dim: int | None = None, force_density: Any = None,
          stiffness: Any = None, mass: str | None = None) -> ModesResult:
    r"""Modes and modal vectors, :math:`\mathbf K\mathbf h_\xi = \xi\mathbf h_\xi` (Sec. 2.5.1).

    Parameters
    ----------
    structure_or_K : Structure or (sparse) square matrix
        A structure (its stiffness matrix on the free coordinates is built with
        :func:`~tenseg.statics.stiffness.stiffness_matrix`) or a symmetric
        stiffness matrix.
    k : int, optional
        Number of modes; all of them when omitted.
    which : {"lowest", "highest"}
        The algebraically smallest or largest ``k`` modes.
    method : {"auto", "dense", "sparse"}
        ``"auto"`` uses the dense solver up to :data:`DENSE_MAX_DOFS`
        coordinates or when ``k`` is omitted, else sparse shift-invert ARPACK.
    dim : int, optional
        Spatial dimension when a matrix is given, to shape the modal vectors
        as (d, n) displacements (all coordinates free).
    force_density, stiffness : array_like, optional
        Passed to :func:`stiffness_matrix` when a structure is given.
    mass : {"lumped", "consistent"}, optional
        Natural modes instead: :math:`\mathbf K\mathbf h = \omega^2\mathbf M\mathbf h`
        with the members' mass matrix (:func:`tenseg.members.mass_matrix`;
        the structure needs masses, or materials and sections), solved by
        :func:`tenseg.statics.vibration.natural_frequencies`; the result
        carries the ``frequencies`` (Hz).  Lowest modes only.

    Returns
    -------
    ModesResult
        Eigenvalues ascending, modal vectors as columns.

    Raises
    ------
    StructureError
        Bad arguments.
    ConvergenceError
        The sparse solver did not converge.
    """
    if which not in ("lowest", "highest"):
        raise StructureError(f"which must be 'lowest' or 'highest'; got {which!r}")
    if method not in ("auto", "dense", "sparse"):
        raise StructureError(f"method must be 'auto', 'dense' or 'sparse'; got {method!r}")
    structure = structure_or_K if isinstance(structure_or_K, Structure) else None
    if mass is not None:
        return _natural_modes(structure, mass, which, k, method, force_density, stiffness)
    n_nodes: int | None
    if structure is not None:
        r, sigma, kappa = stiffness_data(structure, force_density, stiffness)
        K = stiffness_matrix_of(r, sigma, kappa)
        dim, n_nodes = r.dim, r.n_nodes
        free = None if r.has_rollers else r.free_dofs
    else:
        K, n_nodes, free = _bare_matrix(structure_or_K, dim)
    n = K.shape[0]
    if n == 0:
        raise StructureError("every coordinate is fixed by the supports: there are no modes")
    if k is not None and (not isinstance(k, int | np.integer) or isinstance(k, bool)
                          or not 1 <= k <= n):
        raise StructureError(f"k = {k!r} must be an integer between 1 and {n} (the size of K)")
    use_dense = method == "dense" or (method == "auto" and (k is None or n <= DENSE_MAX_DOFS))
    if method == "sparse" and (k is None or k >= n - 1):
        raise StructureError(
            f"the sparse solver needs k < {n - 1}; give a smaller k or use method='dense'"
        )
    if use_dense:
        vals, vecs = _dense_modes(K, k, which)
    else:
        assert k is not None  # the sparse solver needs k (checked above)
        vals, vecs = _sparse_modes(sp.csr_matrix(K), int(k), which)
    return ModesResult(eigenvalues=vals, vectors=vecs, method="dense" if use_dense else "sparse",
                       dim=dim, n_nodes=n_nodes, free_dofs=free, structure=structure)


def _natural_modes(structure: Structure | None, mass: str, which: str, k: int | None,
                   method: str, force_density: Any, stiffness: Any) -> ModesResult:
    """``modes(..., mass=...)``: the natural modes of :mod:`tenseg.statics.vibration`."""
    if structure is None:
        raise StructureError("natural modes (mass=...) need a Structure, not a matrix")
    if which != "lowest":
        raise StructureError("natural modes (mass=...) are computed lowest first; "
                             "leave which='lowest'")
    from .vibration import natural_frequencies

    vib = natural_frequencies(structure, mass=mass, k=k, method=method,
                              force_density=force_density, stiffness=stiffness)
    return ModesResult(
        eigenvalues=vib.eigenvalues, vectors=vib.vectors, method=vib.method,
        dim=structure.dim, n_nodes=structure.n_nodes,
        free_dofs=None if structure.topology.has_rollers else structure.free_dofs,
        structure=structure, mass=mass, frequencies=vib.frequencies)


def _bare_matrix(K: Any, dim: int | None) -> tuple[Any, int | None, np.ndarray | None]:
    """A stiffness matrix given as such, checked, and the node layout ``dim`` gives it."""
    K = _as_matrix(K)
    n_nodes, free = None, None
    if dim is not None:
        if dim not in (2, 3) or K.shape[0] % dim:
            raise StructureError(
                f"dim = {dim!r} does not divide the matrix size {K.shape[0]}; use 2 or 3"
            )
        n_nodes, free = K.shape[0] // dim, np.arange(K.shape[0])
    return K, n_nodes, free


def _dense_modes(K: Any, k: int | None, which: str) -> tuple[np.ndarray, np.ndarray]:
    """The k lowest or highest (all when k is None) eigenpairs by the dense ``eigh``."""
    n = K.shape[0]
    A = K.toarray() if sp.issparse(K) else K
    lo, hi = (0, n - 1) if k is None else ((0, k - 1) if which == "lowest" else (n - k, n - 1))
    with blas_threads(n):
        return sla.eigh(A, subset_by_index=[lo, hi])


def _sparse_modes(Ks: sp.csr_matrix, k: int, which: str) -> tuple[np.ndarray, np.ndarray]:
    """The k lowest (shift-invert, :func:`lowest_eigenpairs`) or highest eigenpairs, ARPACK."""
    if which == "lowest":
        return lowest_eigenpairs(Ks, k, scale=norm_inf(Ks))
    try:
        with sparse_blas_threads():  # ARPACK's n x ncv basis: a tall, narrow block
            vals, vecs = spla.eigsh(Ks, k=k, which="LA")
    except spla.ArpackNoConvergence:
        raise ConvergenceError(
            f"ARPACK did not find the {k} highest modes; ask for fewer or use "
            "method='dense'"
        ) from None
    order = np.argsort(vals)
    return vals[order], vecs[:, order]
