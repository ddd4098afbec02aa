r"""Natural frequencies: the generalized eigenproblem of stiffness and mass.

Small vibrations about an equilibrium,
:math:`\mathbf M\ddot{\mathbf h} + \mathbf K\mathbf h = \mathbf 0` on the free
coordinates, have the modes

.. math:: \mathbf K\,\mathbf h = \omega^2\,\mathbf M\,\mathbf h, \qquad
          f = \frac{\omega}{2\pi},

with :math:`\mathbf K` the stiffness matrix of Sec. 2.5
(:func:`~tenseg.statics.stiffness.stiffness_matrix`) and :math:`\mathbf M` the
members' lumped or consistent mass matrix (:func:`tenseg.members.mass_matrix`).
The modal vectors are :math:`\mathbf M`-orthonormal,
:math:`\mathbf H^T\mathbf M\mathbf H = \mathbf I`.  Rigid motions the
supports leave free have :math:`\omega = 0` (values of :math:`|\omega^2|` below
the rounding level :math:`1000\,\varepsilon\|\mathbf K\|_\infty/\min_i M_{ii}` are
reported as 0); an unstable equilibrium has
negative :math:`\omega^2`, reported as a negative frequency
:math:`f = -\sqrt{|\omega^2|}/2\pi` and said so in the notes.

Dense problems use :func:`scipy.linalg.eigh` with both matrices; large ones
shift-invert ARPACK (:func:`scipy.sparse.linalg.eigsh` with ``M``) about a
shift just below zero, with one sparse LU of :math:`\mathbf K - s\mathbf M`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import ConvergenceError, SolverError, StructureError
from ..members import lumped_node_masses, mass_matrix
from ..resolved import ResolvedStructure
from ..results import Result, strict_data
from ..structure import Structure, as_structure
from .stiffness import stiffness_data, stiffness_matrix_of

__all__ = ["VibrationResult", "natural_frequencies"]

#: |omega^2| at most ``ZERO_RTOL ||K||_inf / min diag(M)`` is rounding: reported as 0.
ZERO_RTOL = 1000 * float(np.finfo(float).eps)

#: Largest number of free coordinates solved densely under ``method="auto"``.
DENSE_MAX_DOFS = 600


@dataclass(frozen=True, eq=False)
class VibrationResult(Result):
    r"""Natural frequencies and modal vectors (see the module notes).

    Attributes
    ----------
    eigenvalues : numpy.ndarray, shape (k,)
        :math:`\omega^2` ascending, 1/s^2.
    frequencies : numpy.ndarray, shape (k,)
        :math:`f = \operatorname{sign}(\omega^2)\sqrt{|\omega^2|}/2\pi`, Hz.
    vectors : numpy.ndarray, shape (n_free, k)
        M-orthonormal modal vectors on the free coordinates.
    mass : str
        ``"lumped"`` or ``"consistent"``.
    total_mass : float
        Sum of the member masses, kg.
    method : str
    notes : tuple of str

    ``.plot(i=None, ax=None, scale=None)`` draws the frequencies, or the
    structure displaced along mode ``i`` (:func:`tenseg.plot.plot_vibration`).
    """

    eigenvalues: np.ndarray
    frequencies: np.ndarray
    vectors: np.ndarray
    mass: str
    total_mass: float
    method: str
    structure: Structure = field(repr=False)
    notes: tuple[str, ...] = ()

    @property
    def angular_frequencies(self) -> np.ndarray:
        r""":math:`\omega = 2\pi f`, rad/s (negative for negative :math:`\omega^2`)."""
        return 2.0 * np.pi * self.frequencies

    def shape(self, i: int) -> np.ndarray:
        """Displacement (d, n) of mode ``i`` (zero along fixed directions)."""
        k = len(self.eigenvalues)
        if not isinstance(i, int | np.integer) or not -k <= int(i) < k:
            raise StructureError(f"mode index {i!r} out of range; {k} modes were computed")
        return self.structure.expand(self.vectors[:, int(i)])

    def to_dict(self, *, include_vectors: bool = False) -> dict[str, Any]:
        """Strict JSON data; ``include_vectors=True`` adds the mode shapes (k, d, n)."""
        return strict_data(self._export(include_vectors=include_vectors))

    def _export(self, *, include_vectors: bool = False) -> dict[str, Any]:
        out: dict[str, Any] = {
            "mass": self.mass, "method": self.method, "total_mass": self.total_mass,
            "eigenvalues": self.eigenvalues, "frequencies": self.frequencies,
            "notes": list(self.notes)}
        if include_vectors:
            out["shapes"] = [self.shape(i) for i in range(len(self.eigenvalues))]
        return out


def natural_frequencies(structure: Structure, *, mass: str = "lumped", k: int | None = None,
                        method: str = "auto", force_density: Any = None,
                        stiffness: Any = None, member_mass: Any = None) -> VibrationResult:
    r"""Natural frequencies, :math:`\mathbf K\mathbf h = \omega^2\mathbf M\mathbf h`.

    Parameters
    ----------
    structure : Structure
        With force densities and stiffnesses (given, or from the elastic law)
        and member masses (given, or rho A l from materials and sections).
    mass : {"lumped", "consistent"}
        The mass matrix (:func:`tenseg.members.mass_matrix`).
    k : int, optional
        Number of lowest modes; all when omitted (dense).
    method : {"auto", "dense", "sparse"}
    force_density, stiffness, member_mass : array_like, optional
        Override the structure's own.

    Returns
    -------
    VibrationResult

    Raises
    ------
    StructureError
        Missing data, bad arguments, or a free coordinate without mass
        (naming the node).
    ConvergenceError
        ARPACK did not converge.

    Examples
    --------
    >>> import numpy as np
    >>> from tenseg import Structure
    >>> s = Structure(np.array([[0.0, 1.0], [0.0, 0.0]]), strings=[[0, 1]],
    ...               supports=[(0, "xy"), (1, "y")], stiffness=[4.0], mass=[2.0],
    ...               force_density=[0.0])
    >>> r = natural_frequencies(s)   # one free coordinate of mass 1 kg on a 4 N/m spring
    >>> round(float(r.angular_frequencies[0]), 12)
    2.0
    """
    s = as_structure(structure)
    if method not in ("auto", "dense", "sparse"):
        raise StructureError(f"method must be 'auto', 'dense' or 'sparse'; got {method!r}")
    r, sigma, kappa = stiffness_data(s, force_density, stiffness)
    K = stiffness_matrix_of(r, sigma, kappa)
    M = mass_matrix(s, mass, mass=member_mass)
    n = K.shape[0]
    if n == 0:
        raise StructureError("every coordinate is fixed by the supports: there are no modes")
    diag = M.diagonal()
    _check_masses(r, diag)
    if k is not None and (isinstance(k, bool) or not isinstance(k, int | np.integer)
                          or not 1 <= k <= n):
        raise StructureError(f"k = {k!r} must be an integer between 1 and {n}")
    dense = method == "dense" or (method == "auto" and (k is None or n <= DENSE_MAX_DOFS))
    if not dense and (k is None or k >= n - 1):
        raise StructureError(f"the sparse solver needs k < {n - 1}; give a smaller k or use "
                             "method='dense'")
    if dense:
        vals, vecs = _dense_pairs(K, M, k)
    else:
        assert k is not None  # the sparse solver needs k (checked above)
        vals, vecs = _sparse_pairs(K, M, diag, int(k))
    vals, freq, notes = _frequencies(vals, K, diag)
    total = float(lumped_node_masses(s, member_mass).sum())
    return VibrationResult(eigenvalues=vals, frequencies=freq, vectors=vecs, mass=mass,
                           total_mass=total, method="dense" if dense else "sparse",
                           structure=s, notes=notes)


def _check_masses(r: ResolvedStructure, diag: np.ndarray) -> None:
    """Every free coordinate has mass (else M is singular): the message names the node."""
    empty = np.flatnonzero(diag <= 0)
    if empty.size:
        e = np.zeros(diag.size)
        e[empty[0]] = 1.0
        node = int(np.flatnonzero(np.abs(r.topology.expand(e)).sum(axis=0))[0])
        raise StructureError(
            f"{r.node_label(node)} has no mass (no member with mass meets it): the "
            "mass matrix is singular; give its members a mass or fix the node")


def _dense_pairs(K: sp.csr_matrix, M: sp.csr_matrix, k: int | None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The k lowest (all when k is None) pairs of K h = omega^2 M h by the dense ``eigh``."""
    n = K.shape[0]
    lo, hi = (0, n - 1) if k is None else (0, int(k) - 1)
    try:
        return sla.eigh(K.toarray(), M.toarray(), subset_by_index=[lo, hi])
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"the generalized eigenproblem failed: {exc}") from None


def _sparse_pairs(K: sp.csr_matrix, M: sp.csr_matrix, diag: np.ndarray, k: int
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The k lowest pairs by shift-invert ARPACK about a shift just below zero."""
    n = K.shape[0]
    scale = float(abs(K).sum(axis=1).max()) / float(diag.max())
    shift = -1e-9 * scale
    try:
        lu = spla.splu(sp.csc_matrix(K - shift * M))
    except RuntimeError as exc:
        raise SolverError(f"factorising K - s M failed ({exc})") from None
    op = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
    try:
        vals, vecs = spla.eigsh(K, k=k, M=M, sigma=shift, OPinv=op, which="LM")
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(
            f"ARPACK found only {len(exc.eigenvalues)} of {k} natural frequencies; ask "
            "for fewer or use method='dense'") from None
    order = np.argsort(vals)
    return vals[order], vecs[:, order]


def _frequencies(vals: np.ndarray, K: sp.csr_matrix, diag: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """omega^2 with rounding set to 0, the frequencies f (Hz, signed) and the notes."""
    # Rounding level of omega^2 = h'Kh / h'Mh: eps ||K|| / min M, with the margin of the
    # stability verdict (1000 eps); rigid motions fall below it and are reported as 0.
    tol = ZERO_RTOL * float(abs(K).sum(axis=1).max()) / float(diag.min())
    notes = []
    if np.any(vals < -tol):
        notes.append(f"{int(np.count_nonzero(vals < -tol))} negative omega^2: the "
                     "configuration is unstable (or not an equilibrium); their frequencies "
                     "are reported as negative")
    vals = np.where(np.abs(vals) <= tol, 0.0, vals)
    freq = np.sign(vals) * np.sqrt(np.abs(vals)) / (2.0 * np.pi)
    return vals, freq, tuple(notes)
