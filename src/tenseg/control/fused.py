r"""The law of Theorem 6.1 and the dynamics (6.10) in one pass per state: the closed loop's cost.

:meth:`LyapunovDesign.terms <tenseg.control.lyapunov.LyapunovDesign.terms>` and
:meth:`AffineDynamics.rhs <tenseg.control.affine.AffineDynamics.rhs>` follow the book
term by term; at the sizes of Chapter 6 (n_q = 3 to a few hundred) each of their
some sixty small numpy operations costs more in Python overhead than in
arithmetic.  :class:`FusedLaw` gives the same numbers (tests to 1e-12) from one
kinematics and two products with one small matrix per rod.

**One matrix per rod.**  With :math:`\hat{\mathbf b} = \mathbf b/\|\mathbf b\|`,
:math:`\mathbf P = \mathbf I - \hat{\mathbf b}\hat{\mathbf b}^T` (6.3),
:math:`\boldsymbol\Pi = \mathbf E\mathbf E^T`, :math:`\alpha = m - f^2/J`,
:math:`\beta = f^2/J` and :math:`g = f/J`, the closed-form solve of (6.10) per rod
(Sherman-Morrison, as in :mod:`~tenseg.control.affine`) is linear in the full
generalized forces :math:`(\mathbf F_{\mathbf r}, \mathbf F_{\mathbf b})`, the
:math:`\omega^2` terms aside:

.. math:: \begin{pmatrix}\ddot{\mathbf r}\\ \ddot{\mathbf b}\end{pmatrix}
          = \mathbf T\begin{pmatrix}\mathbf F_{\mathbf r} + \omega^2 f\mathbf b\\
          \mathbf F_{\mathbf b}\end{pmatrix} - \begin{pmatrix}\mathbf 0\\
          \omega^2\mathbf b\end{pmatrix},\qquad
          \mathbf T = \mathbf W^T\mathbf S\mathbf W + \begin{bmatrix}\mathbf 0 & \mathbf 0\\
          \mathbf 0 & J^{-1}\mathbf P\end{bmatrix},

with :math:`\mathbf W = [\mathbf I\ \ -g\mathbf P]` and
:math:`\mathbf S = \alpha^{-1}(\boldsymbol\Pi - \frac{\beta}{\alpha + \beta
\|\boldsymbol\Pi\hat{\mathbf b}\|^2}\boldsymbol\Pi\hat{\mathbf b}\hat{\mathbf b}^T
\boldsymbol\Pi)`, so :math:`\mathbf T = \mathbf L\mathbf M^{-1}\mathbf H\mathbf L^T`
in full coordinates (:math:`\mathbf L` the configuration map) and it is symmetric.
The law needs the same matrix transposed: :math:`\mathbf L\mathbf H^T\mathbf a =
\mathbf T^T\mathbf L\mathbf w` with :math:`\mathbf a = \mathbf M^{-T}\mathbf w`,
:math:`\mathbf w = \mathbf Z^T\dot{\mathbf q} + \mathbf Y^T\mathbf e` (6.21), and the
input-free part of :math:`\beta` (6.19) is the power of the input-free accelerations
:math:`\mathbf k = \mathbf M^{-1}(\mathbf g + \mathbf H\boldsymbol\Phi^T\mathbf w_{ext})`:
:math:`\mathbf a^T(\mathbf g + \mathbf H\boldsymbol\Phi^T\mathbf w_{ext}) =
\mathbf w^T\mathbf k` (the rods' :math:`\mathbf E_j` are orthonormal).  So a pass is

1. one product of a constant matrix with :math:`(\mathbf e, \dot{\mathbf q})`: the
   weighted errors of V and :math:`\gamma` (6.12), (6.21), the rod vectors and their
   rates, the string vectors :math:`\mathbf s_i` and :math:`\mathbf L\mathbf w`;
2. :math:`\mathbf T` per rod, and one batched product of it with the external
   forces and :math:`\mathbf L\mathbf w` together: :math:`\mathbf k` and
   :math:`\mathbf L\mathbf H^T\mathbf a`; then :math:`\mathbf f` (6.20) is one product
   with :math:`\mathbf C_S\boldsymbol\Psi` and :math:`\beta = \gamma + \mathbf w^T
   \mathbf k`;
3. once the inputs u are chosen, (6.10) is :math:`\ddot{\mathbf q} = \mathbf L^T(\mathbf k
   - \mathbf T\,\boldsymbol\Psi^T\mathbf C_S^T\operatorname{diag}(\mathbf u)\mathbf S^T)`.

The rows are ordered rod by rod, :math:`(\mathbf r_j, \mathbf b_j)` together, so that
:math:`\mathbf T` acts on contiguous blocks; the constant matrices are dense when small
(:func:`~tenseg.control.affine.operator`).

**Two implementations.**  Where numba is installed (the ``fast`` extra) the pass
runs as the compiled loops of :mod:`tenseg.control.compiled` (``backend="numba"``,
the default ``"auto"`` takes it); otherwise, or with ``backend="numpy"``, as the
numpy operations above.  Both give the numbers of the book path to 1e-12.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from .._optional import install_hint
from ..errors import MissingDependencyError
from .affine import operator
from .errors import ControlError

if TYPE_CHECKING:
    from .lyapunov import LyapunovDesign

__all__ = ["BACKENDS", "FusedLaw", "FusedTerms", "compiled_available"]

#: The implementations of the pass: ``"numba"`` (:mod:`tenseg.control.compiled`, the
#: ``fast`` extra) and ``"numpy"``; ``"auto"`` takes numba where it imports.
BACKENDS = ("auto", "numba", "numpy")


class FusedTerms(NamedTuple):
    r"""What a pass of :class:`FusedLaw` finds at a state.

    Attributes
    ----------
    V, beta : float
        (6.12) and (6.19).
    f : numpy.ndarray, shape (M,)
        (6.20).
    T : numpy.ndarray, shape (k, 2d, 2d)
        The rods' :math:`\mathbf T` (module notes).
    k0 : numpy.ndarray, shape (k, 2d)
        The input-free accelerations :math:`\mathbf L\mathbf k`, rod by rod.
    St : numpy.ndarray, shape (M, d)
        The string vectors :math:`\mathbf s_i^T`.
    """

    V: float
    beta: float
    f: np.ndarray
    T: np.ndarray
    k0: np.ndarray
    St: np.ndarray


class FusedLaw:
    """V, beta, f of Theorem 6.1 and the accelerations (6.10) of a design, one pass per state.

    Parameters
    ----------
    design : LyapunovDesign
        The weights and target (and through them the :class:`AffineDynamics`).
    backend : {"auto", "numba", "numpy"}
        Which implementation runs the pass (:data:`BACKENDS`); ``"numba"`` raises
        :class:`~tenseg.errors.MissingDependencyError` without numba.

    Attributes
    ----------
    backend : {"numba", "numpy"}
        The implementation chosen.
    """

    def __init__(self, design: LyapunovDesign, *, backend: str = "auto") -> None:
        dyn = design.dynamics
        arr = dyn.arrays
        self.n_rods = k = dyn.n_rods
        self.dim = d = dyn.dim
        self.n_coordinates = nq = dyn.n_coordinates
        self.n_strings = dyn.n_strings
        rm = np.arange(2 * k).reshape(2, k).T.ravel()        # rows r_0, b_0, r_1, b_1, ...
        L = sp.csr_matrix(arr.L)
        Lrm = L[(rm[:, None] * d + np.arange(d)).ravel()]
        A, self._c, self._at = _pass_map(design, L, Lrm, rm)
        self._A = operator(A)
        self._x_d = np.r_[design.target, np.zeros(nq)]
        CP = arr.CP[:, rm]
        self._CP, self._CPT = _thin(CP), _thin(CP.T)
        self._LT = operator(Lrm.T)
        # q from full coordinates: a gather where every q is one full coordinate (axes)
        self._gather = _selection(Lrm)
        m, f, J = arr.m, arr.f, arr.J
        self._f = f
        self._free = not f.any()           # Theorem 5.1's rods (f = 0): T is block-diagonal
        alpha, beta = m - f * f / J, f * f / J
        Pi = arr.Pi
        eye = np.eye(d)
        diag = np.einsum("kii->ki", Pi).copy()
        # Pi u: u itself (free rods), a product by the diagonal (axis supports), or in full
        self._Pi_mode = ("identity" if np.array_equal(Pi, np.broadcast_to(eye, Pi.shape))
                         else "diagonal" if np.array_equal(Pi, diag[:, :, None] * eye)
                         else "full")
        self._Pi, self._Pd = Pi, diag
        self._PdPd = diag[:, :, None] * diag[:, None, :]
        # S = Pi / alpha - c Pu Pu^T with c = beta / (alpha^2 + alpha beta ||Pu||^2)
        self._Pi_alpha = Pi / alpha[:, None, None]
        self._beta, self._aa, self._ab = beta, alpha * alpha, alpha * beta
        self._eye = np.broadcast_to(eye, (k, d, d))
        self._minus_g = -(f / J)[:, None, None]
        self._inv_J = (1.0 / J)[:, None, None]
        # G = [I, -g P; 0, P] and D = blkdiag(S, I/J) about their constant parts; T of f = 0
        self._G0 = np.zeros((k, 2 * d, 2 * d))
        self._G0[:, :d, :d] = eye
        self._D0 = np.zeros((k, 2 * d, 2 * d))
        self._D0[:, d:, d:] = eye * self._inv_J
        self._T0 = self._D0.copy()
        self._T0[:, :d, :d] = self._Pi_alpha
        self.backend, self._kernels = _backend(backend)
        if self._kernels is not None:
            dims = np.array([nq, k, d, dyn.n_strings, *self._at], dtype=np.int64)
            rod = np.column_stack([beta, alpha * alpha, alpha * beta, f / J, 1.0 / J, f])
            self._pass_args = (*_csr_arrays(A), self._c, dims, rod,
                               np.stack([Pi, self._Pi_alpha]), *_csr_arrays(CP))
            self._rhs_args = (*_csr_arrays(CP.T), *_csr_arrays(Lrm.T))

    def rod_operator(self, unit: np.ndarray) -> np.ndarray:
        r"""The rods' :math:`\mathbf T` (k, 2d, 2d) for the unit rod vectors (k, d).

        :math:`\mathbf T = \mathbf G^T\operatorname{blkdiag}(\mathbf S, J^{-1}\mathbf I)
        \mathbf G` with :math:`\mathbf G = [\mathbf I\ \ -g\mathbf P;\ \mathbf 0\ \ \mathbf P]`;
        for rods with f = 0 (Theorem 5.1's) :math:`\mathbf T = \operatorname{blkdiag}
        (\boldsymbol\Pi/m, \mathbf P/J)`.
        """
        k, d = self.n_rods, self.dim
        U = unit.reshape(k, d, 1) * unit.reshape(k, 1, d)
        if self._free:
            T = self._T0.copy()
            T[:, d:, d:] -= self._inv_J * U
            return T
        if self._Pi_mode == "identity":
            Pu, PuPu = unit, U
        elif self._Pi_mode == "diagonal":
            Pu = unit * self._Pd
            PuPu = U * self._PdPd
        else:
            Pu = (self._Pi @ unit.reshape(k, d, 1)).reshape(k, d)
            PuPu = Pu.reshape(k, d, 1) * Pu.reshape(k, 1, d)
        c = self._beta / (self._aa + self._ab * np.vecdot(Pu, Pu))
        D = self._D0.copy()
        D[:, :d, :d] = self._Pi_alpha - c.reshape(k, 1, 1) * PuPu
        P = self._eye - U
        G = self._G0.copy()
        G[:, d:, d:] = P
        G[:, :d, d:] = self._minus_g * P
        return G.transpose(0, 2, 1) @ (D @ G)

    def terms(self, x: np.ndarray) -> FusedTerms:
        """V, beta, f at the state ``x`` (n_state,) and what (6.10) needs of the pass."""
        if self._kernels is not None:
            x = np.ascontiguousarray(x, dtype=np.float64)
            return FusedTerms(*self._kernels.law_pass(x, self._x_d, *self._pass_args))
        k, d, nq = self.n_rods, self.dim, self.n_coordinates
        xe = x - self._x_d
        z = self._A @ xe
        z += self._c
        a, b, c = self._at
        twice_V, gamma = (z[:4 * nq].reshape(2, 2 * nq) @ xe).tolist()
        BB = z[a:b].reshape(2, k, d)
        bb, bdbd = np.vecdot(BB, BB)
        B = BB[0]
        w2 = bdbd / bb
        T = self.rod_operator(B / np.sqrt(bb).reshape(k, 1))
        # the external forces (with the omega^2 f b term) and L w, contiguous in z: T on both
        R = z[c:].reshape(2, k, 1, 2 * d)
        if not self._free:
            R[0, :, 0, :d] += (w2 * self._f).reshape(k, 1) * B
        TR = R @ T
        k0 = TR[0].reshape(k, 2 * d)
        k0[:, d:] -= w2.reshape(k, 1) * B
        St = z[b:c].reshape(self.n_strings, d)
        f = np.vecdot(St, self._CP @ TR[1].reshape(2 * k, d))
        beta = gamma + float(np.vecdot(k0.ravel(), R[1].ravel()))
        return FusedTerms(0.5 * twice_V, beta, f, T, k0, St)

    def accelerations(self, terms: FusedTerms, u: np.ndarray) -> np.ndarray:
        r""":math:`\ddot{\mathbf q}` of (6.10) under the inputs u at the pass's state (n_q,)."""
        if self._kernels is not None:
            return np.asarray(self._kernels.accelerations(
                np.ascontiguousarray(u, dtype=np.float64), terms.T, terms.k0, terms.St,
                *self._rhs_args))
        k, d = self.n_rods, self.dim
        F = (self._CPT @ (u.reshape(-1, 1) * terms.St)).reshape(k, 1, 2 * d)
        acc = (terms.k0 - (F @ terms.T).reshape(k, 2 * d)).ravel()
        if self._gather is not None:
            return acc[self._gather]
        return np.asarray(self._LT @ acc)

    def rhs(self, x: np.ndarray, terms: FusedTerms, u: np.ndarray) -> np.ndarray:
        r"""The state derivative :math:`(\dot{\mathbf q}, \ddot{\mathbf q})` of (6.10) under u."""
        return np.concatenate((x[self.n_coordinates:], self.accelerations(terms, u)))


def compiled_available() -> bool:
    """Whether the compiled pass (numba, the ``fast`` extra) imports."""
    return _compiled() is not None


def _compiled() -> Any:
    """:mod:`tenseg.control.compiled`, or None where numba does not import."""
    try:
        return importlib.import_module(f"{__package__}.compiled")
    except ImportError:
        return None


def _backend(name: str) -> tuple[str, Any]:
    """The backend chosen for ``name`` and its kernels (None for numpy)."""
    if name not in BACKENDS:
        raise ControlError(f"backend = {name!r} is not one of {', '.join(BACKENDS)}")
    if name == "numpy":
        return "numpy", None
    kernels = _compiled()
    if kernels is None and name == "numba":
        raise MissingDependencyError(f"backend='numba' needs numba: {install_hint('fast')}")
    return ("numpy", None) if kernels is None else ("numba", kernels)


def _csr_arrays(A: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(indptr, indices, data) of ``A`` in CSR as int64, int64, float64 (one kernel type)."""
    C = sp.csr_matrix(A)
    return (C.indptr.astype(np.int64), C.indices.astype(np.int64),
            C.data.astype(np.float64))


#: Matrices times a thin (n, d) array are dense up to this many entries (beyond, numpy's
#: small-matrix product costs more than a sparse one).
THIN_DENSE_ENTRIES = 4_000


def _thin(A: sp.csr_matrix) -> np.ndarray | sp.csr_matrix:
    """``A`` dense when small enough for products with a thin array, else CSR."""
    if A.shape[0] * A.shape[1] <= THIN_DENSE_ENTRIES:
        return np.asarray(A.toarray(), dtype=float)
    return sp.csr_matrix(A)


def _selection(L: sp.csr_matrix) -> np.ndarray | None:
    r"""Where every column of L is a single 1 (each q one full coordinate), the rows it picks:
    then :math:`\mathbf L^T\mathbf v` is ``v[rows]`` exactly; else None."""
    C = sp.csc_matrix(L)
    C.eliminate_zeros()
    if np.all(np.diff(C.indptr) == 1) and np.all(C.data == 1.0):
        return np.asarray(C.indices, dtype=np.intp)
    return None


def _pass_map(design: LyapunovDesign, L: sp.csr_matrix, Lrm: sp.csr_matrix, rm: np.ndarray
              ) -> tuple[sp.csr_matrix, np.ndarray, tuple[int, int, int]]:
    r"""The constant map :math:`\mathbf z = \mathbf A(\mathbf e, \dot{\mathbf q}) + \mathbf c` of a
    pass and where its parts start.

    Rows: :math:`\mathbf X\mathbf e + \mathbf Y\dot{\mathbf q}`,
    :math:`\mathbf w = \mathbf Y^T\mathbf e + \mathbf Z\dot{\mathbf q}`, n_q zeros,
    :math:`\mathbf X\mathbf e + \mathbf Y^T\dot{\mathbf q}` (so that one product with
    :math:`(\mathbf e, \dot{\mathbf q})` gives 2V and :math:`\gamma`, (6.12), (6.21)); then
    the rod vectors and their rates, the string vectors (row-major (M, d)), the external
    forces (a constant) and :math:`\mathbf L\mathbf w`, both rod by rod.
    """
    dyn = design.dynamics
    arr = dyn.arrays
    k, d, nq, ms = dyn.n_rods, dyn.dim, dyn.n_coordinates, dyn.n_strings
    Lb = L[k * d:]
    CPd = sp.kron(arr.CP, sp.identity(d), format="csr")  # vec S^T = (C_S Psi x I) vec Q^T
    X, Y, Z = design.X, design.Y, design.Z
    zero = sp.csr_matrix((nq, nq))
    none = sp.csr_matrix((2 * k * d, 2 * nq))
    rows = [[X, Y], [Y.T, Z], [zero, zero], [X, Y.T], [Lb, None], [None, Lb], [CPd @ L, None],
            [none[:, :nq], none[:, nq:]], [Lrm @ Y.T, Lrm @ Z]]
    A = sp.bmat(rows, format="csr")
    q_d = design.target
    full_d = L @ q_d + np.r_[arr.q0.ravel(), np.zeros(k * d)]
    c = np.concatenate([np.zeros(4 * nq), Lb @ q_d, np.zeros(k * d),
                        CPd @ full_d + arr.CY.ravel(), arr.external[rm].ravel(),
                        np.zeros(2 * k * d)])
    at = tuple(int(i) for i in np.cumsum([4 * nq, 2 * k * d, ms * d]))
    return A, c, (at[0], at[1], at[2])
