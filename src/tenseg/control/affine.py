r"""The equations of motion affine in the string force densities: B(q) (6.9) and (6.10).

With the change of input (6.6)-(6.7), string i pulls with
:math:`\mathbf t_i = -u_i\mathbf s_i`, :math:`u_i \ge 0` its force density
(book line 3951), and the generalized forces of (5.43) become (6.8)

.. math:: \mathbf t_{\mathbf q} = \boldsymbol\Phi^T\mathbf w
          - \boldsymbol\Phi^T\mathbf B(\mathbf q)\mathbf u,\qquad
          \mathbf B(\mathbf q) = \big[(\mathbf C_{S_1}^T\mathbf C_{S_1}\otimes\mathbf I)
          (\boldsymbol\Phi\mathbf q + \mathbf y)\ \cdots\
          (\mathbf C_{S_M}^T\mathbf C_{S_M}\otimes\mathbf I)(\boldsymbol\Phi\mathbf q
          + \mathbf y)\big]\quad(6.9),

where :math:`\mathbf w` holds the constant external forces (the structure's
loads and gravity: beyond the book, which has none).  Per rod, Lemma 6.1
(6.4)-(6.5) with :math:`\mathbf P(\mathbf b) = \mathbf I - \mathbf b\mathbf b^T/
\|\mathbf b\|^2` (6.3) and :math:`\omega^2 = \|\dot{\mathbf b}\|^2/\|\mathbf b\|^2`,

.. math:: \mathbf M = \begin{bmatrix} m\mathbf I - f^2J^{-1}\mathbf E^T\mathbf P\mathbf E
          & \mathbf 0\\ fJ^{-1}\mathbf P\mathbf E & \mathbf I\end{bmatrix},\quad
          \mathbf H = \begin{bmatrix}\mathbf I & -fJ^{-1}\mathbf E^T\mathbf P\\
          \mathbf 0 & J^{-1}\mathbf P\end{bmatrix},\quad
          \mathbf g = \begin{pmatrix} f\omega^2\mathbf E^T\mathbf b\\ -\omega^2\mathbf b
          \end{pmatrix},

and the whole structure moves by (6.10)

.. math:: \mathbf M(\mathbf q)\ddot{\mathbf q} = \mathbf g(\mathbf q, \dot{\mathbf q})
          + \mathbf H(\mathbf q)\boldsymbol\Phi^T\mathbf w
          - \mathbf H(\mathbf q)\boldsymbol\Phi^T\mathbf B(\mathbf q)\mathbf u,
          \qquad \mathbf u \ge \mathbf 0 .

A free rod is the case :math:`\mathbf z = \mathbf r`, :math:`\mathbf E = \mathbf I`
(with :math:`\mathbf r` at the centre of mass, f = 0).  :class:`AffineDynamics`
reads everything it needs from a :class:`~tenseg.dynamics.RodModel` through its
public interface (the configuration map as an affine function of q is sampled
from :meth:`~tenseg.dynamics.RodModel.rod_coordinates`), and evaluates
(6.10) vectorised over the rods: :math:`\mathbf M` is inverted in closed form
as in the rod model (Sherman-Morrison on :math:`\mathbf E^T(\alpha\mathbf I +
\beta\hat{\mathbf b}\hat{\mathbf b}^T)\mathbf E`, :math:`\alpha = m - f^2/J`,
:math:`\beta = f^2/J`).  The dense book forms (:meth:`AffineDynamics.B`,
:meth:`~AffineDynamics.mass_matrix`, ...) are for checks and small structures.
With u set to the force densities of the model's own strings,
:meth:`AffineDynamics.rhs` equals :meth:`RodModel.rhs` (tests to 1e-12).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..dynamics import RodModel
from .errors import ControlError

__all__ = ["AffineArrays", "AffineDynamics", "Kinematics", "operator"]

#: Matrices with at most this many entries are kept dense: a small dense product costs
#: about a microsecond, a sparse one ten (the book's structures have n_q = 3 to 12).
DENSE_ENTRIES = 40_000


def operator(A: Any) -> Any:
    """``A`` as a dense array when small (:data:`DENSE_ENTRIES`), else as CSR."""
    if A.shape[0] * A.shape[1] <= DENSE_ENTRIES:
        return np.asarray(A.toarray() if sp.issparse(A) else A, dtype=float)
    return sp.csr_matrix(A)


class Kinematics(NamedTuple):
    r"""The rod coordinates of a state and what every term of (6.10) needs of them.

    Attributes
    ----------
    Qt, Qdt : numpy.ndarray, shape (2k, d)
        :math:`[\mathbf R\ \mathbf B]^T` and its rate (rows r_1..r_k, b_1..b_k).
    bb : numpy.ndarray, shape (k,)
        :math:`\|\mathbf b_j\|^2`.
    w2 : numpy.ndarray, shape (k,)
        :math:`\omega_j^2 = \|\dot{\mathbf b}_j\|^2/\|\mathbf b_j\|^2`.
    unit : numpy.ndarray, shape (k, d)
        :math:`\hat{\mathbf b}_j = \mathbf b_j/\|\mathbf b_j\|`.
    St : numpy.ndarray, shape (m_s, d)
        The string vectors :math:`\mathbf s_i^T` (rows), :math:`\mathbf S = \mathbf N
        \mathbf C_S^T`.
    """

    Qt: np.ndarray
    Qdt: np.ndarray
    bb: np.ndarray
    w2: np.ndarray
    unit: np.ndarray
    St: np.ndarray


class AffineArrays(NamedTuple):
    r"""The constant arrays of (6.10) for a model, in full coordinates (rows r_1..r_k, b_1..b_k).

    Attributes
    ----------
    L : scipy.sparse.csr_matrix, shape (2 k d, n_q)
        The configuration map :math:`\operatorname{vec}([\mathbf R\ \mathbf B]^T) = \mathbf L
        \mathbf q + \mathbf q_0` (the rows of :math:`\mathbf r_j` hold :math:`\mathbf E_j`,
        those of :math:`\mathbf b_j` the identity).
    q0 : numpy.ndarray, shape (k, d)
        The constant part of the :math:`\mathbf r_j` (:math:`\mathbf D_j^\dagger
        \bar{\mathbf r}_j`).
    CP, CY : scipy.sparse.csr_matrix (m_s, 2k) and numpy.ndarray (m_s, d)
        :math:`\mathbf S^T = \mathbf C_S\boldsymbol\Psi\,[\mathbf R\ \mathbf B]^T +
        \mathbf C_S\mathbf Y^T`.
    Pi : numpy.ndarray, shape (k, d, d)
        :math:`\boldsymbol\Pi_j = \mathbf E_j\mathbf E_j^T`.
    m, f, J : numpy.ndarray, shape (k,)
        The mass moments of the rods.
    external : numpy.ndarray, shape (2k, d)
        :attr:`AffineDynamics.external`.
    """

    L: sp.csr_matrix
    q0: np.ndarray
    CP: sp.csr_matrix
    CY: np.ndarray
    Pi: np.ndarray
    m: np.ndarray
    f: np.ndarray
    J: np.ndarray
    external: np.ndarray


class AffineDynamics:
    r"""The dynamics (6.10) of a rod model, affine in the string force densities u.

    Parameters
    ----------
    model : RodModel
        A class-1 structure of rods (free or constrained, any mix) and strings.
        Point masses and string damping are refused: Chapter 6 controls rods
        through force densities alone.

    Attributes
    ----------
    model : RodModel
    dim, n_rods, n_strings, n_coordinates : int
        d, k, M (the number of inputs) and the length of q.
    rod_columns : tuple of (numpy.ndarray, numpy.ndarray)
        Per rod the positions in q of :math:`\mathbf z_j` (possibly none) and of
        :math:`\mathbf b_j`.
    E : tuple of numpy.ndarray
        Per rod the orthonormal :math:`\mathbf E_j` (d, d - c_j) of (6.1).
    external : numpy.ndarray, shape (2k, d)
        The constant generalized forces of the loads and gravity,
        :math:`[\mathbf F_{\mathbf R}\ \mathbf F_{\mathbf B}]^T` in full coordinates.
    arrays : AffineArrays
        The constant arrays above and the maps, for :mod:`~tenseg.control.fused`.
    """

    def __init__(self, model: RodModel) -> None:
        if not isinstance(model, RodModel):
            raise ControlError(f"the control law needs a RodModel (tenseg.dynamics.rod_model); "
                               f"got {type(model).__name__}")
        if model.n_points:
            raise ControlError(
                f"the model has {model.n_points} point masses (nodes on no rod that move): the "
                "control law of Chapter 6 (Theorem 6.1) is written for rods; fix those nodes or "
                "put them on bars")
        if model.damping:
            raise ControlError(
                f"the model has string damping c = {model.damping:g} N s/m: under control the "
                "string forces are the inputs u (6.7); build the model with damping=0")
        if model.n_rods == 0:
            raise ControlError("the model has no rods: nothing to control")
        self.model = model
        s = model.structure
        self.dim = d = model.dim
        self.n_rods = k = model.n_rods
        self.n_strings = s.n_strings
        self.n_coordinates = nq = model.n_coordinates
        if self.n_strings == 0:
            raise ControlError("the structure has no strings: there are no inputs to control it")
        L, self._q0 = _configuration_map(model)
        self.rod_columns, self.E = _rod_blocks(L, k, d, nq)
        self._L, self._LT = operator(L), operator(L.T)
        self._Lb = operator(L[k * d:])
        self._Pi = np.stack([E @ E.T for E in self.E])
        diag = np.einsum("kii->ki", self._Pi)
        # free rods and axis supports: E E^T keeps axes, a product by its diagonal
        self._Pi_diag = diag.copy() if np.array_equal(self._Pi, diag[:, :, None] * np.eye(d)) \
            else None
        self._m = np.asarray(model.masses, dtype=float)
        self._f = np.asarray(model.f, dtype=float)
        self._J = np.asarray(model.J, dtype=float)
        self._alpha = self._m - self._f ** 2 / self._J
        self._beta = self._f ** 2 / self._J
        Cs = sp.csr_matrix(s.C_s, dtype=float)
        self._Cs = Cs
        CP = (Cs @ model.Psi).tocsr()                    # (m_s, 2k): S^T = C_S Psi Q^T + C_S Y^T
        self._CP, self._CPT = operator(CP), operator(CP.T)
        self._CY = np.asarray(Cs @ np.asarray(model.Y).T)  # (m_s, d)
        self.external = self._external_forces()
        self.arrays = AffineArrays(sp.csr_matrix(L), self._q0, CP, self._CY, self._Pi, self._m,
                                   self._f, self._J, self.external)

    # ----------------------------------------------------------------- states
    def kinematics(self, x: np.ndarray) -> Kinematics:
        """The :class:`Kinematics` of the state ``x = (q, qdot)``."""
        k, d, nq = self.n_rods, self.dim, self.n_coordinates
        Qt = (self._L @ x[:nq]).reshape(2 * k, d)
        Qt[:k] += self._q0
        Qdt = (self._L @ x[nq:]).reshape(2 * k, d)
        B, Bd = Qt[k:], Qdt[k:]
        bb = np.einsum("ij,ij->i", B, B)
        w2 = np.einsum("ij,ij->i", Bd, Bd) / bb
        St = self._CP @ Qt + self._CY
        return Kinematics(Qt, Qdt, bb, w2, B / np.sqrt(bb)[:, None], St)

    def b_of(self, q: np.ndarray) -> np.ndarray:
        r"""The rod vectors :math:`\mathbf b_j` as rows (k, d) of a configuration q."""
        return np.asarray(self._Lb @ q).reshape(self.n_rods, self.dim)

    def string_vectors(self, x: np.ndarray) -> np.ndarray:
        r"""The string vectors :math:`\mathbf s_i` as columns (d, m_s)."""
        return self.kinematics(x).St.T.copy()

    # ------------------------------------------------------------- (6.10)
    def generalized_forces(self, kin: Kinematics, u: np.ndarray) -> np.ndarray:
        r""":math:`[\mathbf F_{\mathbf R}\ \mathbf F_{\mathbf B}]^T` (2k, d) of the inputs u:
        the external forces less :math:`\boldsymbol\Psi^T\mathbf C_S^T\operatorname{diag}(\mathbf u)
        \mathbf S^T` (the full-coordinate form of (6.8))."""
        return self.external - self._CPT @ (u[:, None] * kin.St)

    def _solve_translation(self, kin: Kinematics, rho: np.ndarray) -> np.ndarray:
        r""":math:`\mathbf E\,[\mathbf E^T(\alpha\mathbf I + \beta\hat{\mathbf b}\hat{\mathbf b}^T)
        \mathbf E]^{-1}\mathbf E^T\boldsymbol\rho` per rod, by Sherman-Morrison, (k, d)."""
        if self._Pi_diag is not None:
            Pr, Pu = rho * self._Pi_diag, kin.unit * self._Pi_diag
        else:
            Pr = np.einsum("kij,kj->ki", self._Pi, rho)
            Pu = np.einsum("kij,kj->ki", self._Pi, kin.unit)
        coef = self._beta * np.einsum("ij,ij->i", Pu, rho) / (
            self._alpha + self._beta * np.einsum("ij,ij->i", Pu, Pu))
        return (Pr - coef[:, None] * Pu) / self._alpha[:, None]

    def _project(self, kin: Kinematics, v: np.ndarray) -> np.ndarray:
        r""":math:`\mathbf P(\mathbf b_j)\mathbf v_j` per rod (6.3), (k, d)."""
        return v - kin.unit * np.einsum("ij,ij->i", kin.unit, v)[:, None]

    def accelerations(self, x: np.ndarray, u: np.ndarray, kin: Kinematics | None = None
                      ) -> np.ndarray:
        r""":math:`\ddot{\mathbf q}` of (6.10) at the state x under the inputs u (n_q,).

        ``kin`` is :meth:`kinematics` of x when the caller has it already.
        """
        kin = self.kinematics(x) if kin is None else kin
        return self._accelerations(kin, self.generalized_forces(kin, u))

    def _accelerations(self, kin: Kinematics, FQt: np.ndarray) -> np.ndarray:
        k = self.n_rods
        FR, FB = FQt[:k], FQt[k:]
        B = kin.Qt[k:]
        f_J = (self._f / self._J)[:, None]
        rho = FR - f_J * self._project(kin, FB) + (kin.w2 * self._f)[:, None] * B
        r2 = self._solve_translation(kin, rho)
        b2 = self._project(kin, FB - self._f[:, None] * r2) / self._J[:, None] \
            - kin.w2[:, None] * B
        return np.asarray(self._LT @ np.concatenate([r2.ravel(), b2.ravel()]))

    def rod_forces(self, x: np.ndarray, u: np.ndarray, kin: Kinematics | None = None
                   ) -> np.ndarray:
        r"""The rod forces: the multipliers :math:`\lambda_j` of :math:`\|\mathbf b_j\| = 1`, (k,).

        The constraint (5.6) that (6.4) eliminates acts on :math:`\mathbf b` as
        :math:`-\lambda\mathbf b` in :math:`f\ddot{\mathbf r} + J\ddot{\mathbf b} =
        \mathbf f_{\mathbf b} - \lambda\mathbf b`, so (with
        :math:`\mathbf b^T\ddot{\mathbf b} = -\|\dot{\mathbf b}\|^2` for a unit b)

        .. math:: \lambda = \frac{\mathbf b^T(\mathbf f_{\mathbf b} - f\ddot{\mathbf r})
                  + J\|\dot{\mathbf b}\|^2}{\|\mathbf b\|^2}

        (N m): :math:`\lambda/\ell` is the rod's axial force, tension positive
        (negative in compression): the "rod force (Lagrange multiplier)" of
        Figs. 6.4-6.6.
        """
        kin = self.kinematics(x) if kin is None else kin
        k = self.n_rods
        FQt = self.generalized_forces(kin, u)
        qdd = self._accelerations(kin, FQt)
        r2 = np.asarray(self._L @ qdd).reshape(2, k, self.dim)[0]
        B, Bd = kin.Qt[k:], kin.Qdt[k:]
        work = np.einsum("ij,ij->i", B, FQt[k:] - self._f[:, None] * r2)
        return (work + self._J * np.einsum("ij,ij->i", Bd, Bd)) / kin.bb

    def rhs(self, x: np.ndarray, u: np.ndarray, kin: Kinematics | None = None) -> np.ndarray:
        r"""The state derivative :math:`(\dot{\mathbf q}, \ddot{\mathbf q})` of (6.10) under u."""
        nq = self.n_coordinates
        out = np.empty(2 * nq)
        out[:nq] = x[nq:]
        out[nq:] = self.accelerations(x, u, kin)
        return out

    def mass_transpose_solve(self, kin: Kinematics, w: np.ndarray
                             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r""":math:`\mathbf a = \mathbf M(\mathbf q)^{-T}\mathbf w` (6.21), and its full forms.

        Block by block, :math:`\mathbf a_{\mathbf b} = \mathbf w_{\mathbf b}` and
        :math:`(m\mathbf I - f^2J^{-1}\mathbf E^T\mathbf P\mathbf E)\mathbf a_{\mathbf z} =
        \mathbf w_{\mathbf z} - fJ^{-1}\mathbf E^T\mathbf P\mathbf w_{\mathbf b}`.

        Returns
        -------
        a : numpy.ndarray, shape (n_q,)
        Ea_z, a_b : numpy.ndarray, shape (k, d)
            :math:`\mathbf E_j\mathbf a_{\mathbf z_j}` and :math:`\mathbf a_{\mathbf b_j}`.
        """
        k, d = self.n_rods, self.dim
        w_r, w_b = np.asarray(self._L @ w).reshape(2, k, d)
        rho = w_r - (self._f / self._J)[:, None] * self._project(kin, w_b)
        Ea_z = self._solve_translation(kin, rho)
        a = np.asarray(self._LT @ np.concatenate([Ea_z.ravel(), w_b.ravel()]))
        return a, Ea_z, w_b

    def input_transpose(self, kin: Kinematics, Ea_z: np.ndarray, a_b: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
        r""":math:`\mathbf f = \mathbf B^T\boldsymbol\Phi\mathbf H^T\mathbf a` (6.20) and
        :math:`\mathbf H^T\mathbf a` in full coordinates (2k, d).

        :math:`\mathbf H^T\mathbf a = (\mathbf a_{\mathbf z}, J^{-1}\mathbf P(\mathbf a_{\mathbf b}
        - f\mathbf E\mathbf a_{\mathbf z}))` per rod; :math:`\boldsymbol\Phi` maps it to node
        vectors, and :math:`f_i = \mathbf s_i^T(\mathbf C_{S_i}\otimes\mathbf I)
        \boldsymbol\Phi\mathbf H^T\mathbf a`.
        """
        h_b = self._project(kin, a_b - self._f[:, None] * Ea_z) / self._J[:, None]
        Ht = np.concatenate([Ea_z, h_b])
        f = np.einsum("ij,ij->i", kin.St, self._CP @ Ht)
        return f, Ht

    def drift_power(self, kin: Kinematics, Ea_z: np.ndarray, a_b: np.ndarray,
                    Ht: np.ndarray) -> float:
        r""":math:`\mathbf a^T(\mathbf g + \mathbf H\boldsymbol\Phi^T\mathbf w)`: the input-free
        part of :math:`\mathbf a^T\mathbf M\ddot{\mathbf q}` in (6.19)."""
        k = self.n_rods
        B = kin.Qt[k:]
        ag = float(np.sum(kin.w2 * (self._f * np.einsum("ij,ij->i", Ea_z, B)
                                    - np.einsum("ij,ij->i", a_b, B))))
        return ag + float(np.sum(Ht * self.external))

    # ------------------------------------------------------ the book's matrices
    def B(self, q: Any) -> np.ndarray:
        r"""The dense :math:`\mathbf B(\mathbf q)` of (6.9), (d n, M), node-major rows."""
        q = self._configuration(q)
        n = np.asarray(self.model.Phi @ q + self.model.y)
        Cs = self._Cs.toarray()
        d = self.dim
        eye = np.eye(d)
        return np.column_stack([np.kron(np.outer(c, c), eye) @ n for c in Cs])

    def mass_matrix(self, q: Any) -> np.ndarray:
        r"""The block-diagonal :math:`\mathbf M(\mathbf q)` of (6.5), (n_q, n_q)."""
        return self._blocks(q, None, "M")

    def input_gain(self, q: Any) -> np.ndarray:
        r"""The block-diagonal :math:`\mathbf H(\mathbf q)` of (6.5), (n_q, n_q)."""
        return self._blocks(q, None, "H")

    def drift(self, q: Any, qdot: Any) -> np.ndarray:
        r""":math:`\mathbf g(\mathbf q, \dot{\mathbf q})` of (6.5), (n_q,)."""
        return self._blocks(q, self._configuration(qdot), "g")

    def external_coordinate_forces(self) -> np.ndarray:
        r""":math:`\boldsymbol\Phi^T\mathbf w`: the loads and gravity on q, (n_q,)."""
        return np.asarray(self._LT @ self.external.ravel())

    def _configuration(self, q: Any) -> np.ndarray:
        a = np.asarray(q, dtype=float).reshape(-1)
        if a.shape != (self.n_coordinates,):
            raise ControlError(f"q has {a.size} entries; the model has n_q = "
                               f"{self.n_coordinates} coordinates")
        return a

    def _blocks(self, q: Any, qd: np.ndarray | None, which: str) -> np.ndarray:
        q = self._configuration(q)
        nq, d = self.n_coordinates, self.dim
        out = np.zeros(nq) if which == "g" else np.zeros((nq, nq))
        for j, (zc, bc) in enumerate(self.rod_columns):
            b = q[bc]
            E = self.E[j]
            P = np.eye(d) - np.outer(b, b) / (b @ b)
            m, f, J = self._m[j], self._f[j], self._J[j]
            cols = np.concatenate([zc, bc])
            nz = zc.size
            if which == "M":
                block = np.zeros((nz + d, nz + d))
                block[:nz, :nz] = m * np.eye(nz) - f * f / J * E.T @ P @ E
                block[nz:, :nz] = f / J * P @ E
                block[nz:, nz:] = np.eye(d)
                out[np.ix_(cols, cols)] = block
            elif which == "H":
                block = np.zeros((nz + d, nz + d))
                block[:nz, :nz] = np.eye(nz)
                block[:nz, nz:] = -f / J * E.T @ P
                block[nz:, nz:] = P / J
                out[np.ix_(cols, cols)] = block
            else:
                assert qd is not None
                bd = qd[bc]
                w2 = (bd @ bd) / (b @ b)
                out[zc] = f * w2 * E.T @ b
                out[bc] = -w2 * b
        return out

    # ------------------------------------------------------------ building
    def _external_forces(self) -> np.ndarray:
        r"""Loads and gravity as generalized forces (2k, d): the model's forces with its string
        forces added back, :math:`\mathbf F_{\mathbf Q} + \mathbf S\boldsymbol\Gamma\mathbf C_S
        \boldsymbol\Psi` (5.21), at the structure's own state (they are constant)."""
        model = self.model
        x = model.initial_state()
        kin = self.kinematics(x)
        length = np.sqrt(np.einsum("ij,ij->i", kin.St, kin.St))
        gamma = np.asarray(model.string_tensions(x)) / length
        FQ = np.asarray(model.generalized_forces(x)).T          # (2k, d), no point masses
        return FQ + self._CPT @ (gamma[:, None] * kin.St)


def _configuration_map(model: RodModel) -> tuple[sp.csr_matrix, np.ndarray]:
    r"""The affine map :math:`\operatorname{vec}([\mathbf R\ \mathbf B]^T) = \mathbf L\mathbf q +
    \mathbf q_0` of the model, sampled column by column from ``rod_coordinates``.

    The rod model keeps this map private; sampling its public, affine
    :meth:`~tenseg.dynamics.RodModel.rod_coordinates` gives it exactly (the
    entries are 0, 1 and those of the orthonormal :math:`\mathbf E_j`).
    """
    nq, n_state = model.n_coordinates, model.n_state
    x = np.zeros(n_state)

    def full(x: np.ndarray) -> np.ndarray:
        R, B = model.rod_coordinates(x)
        return np.concatenate([R.T.ravel(), B.T.ravel()])

    base = full(x)
    cols = []
    for i in range(nq):  # once per controller build
        x[i] = 1.0
        cols.append(full(x) - base)
        x[i] = 0.0
    L = np.column_stack(cols) if cols else np.zeros((base.size, 0))
    L[np.abs(L) < 1e-15] = 0.0
    k, d = model.n_rods, model.dim
    return sp.csr_matrix(L), base[: k * d].reshape(k, d)


def _rod_blocks(L: sp.csr_matrix, k: int, d: int, nq: int
                ) -> tuple[tuple[tuple[np.ndarray, np.ndarray], ...], tuple[np.ndarray, ...]]:
    """Per rod the positions of z_j and b_j in q and E_j, read from the map L (checked)."""
    dense = L.toarray()
    columns, Es = [], []
    seen = np.zeros(nq, dtype=bool)
    for j in range(k):
        r_rows = dense[j * d:(j + 1) * d]
        b_rows = dense[k * d + j * d: k * d + (j + 1) * d]
        zc = np.flatnonzero(np.any(r_rows != 0, axis=0))
        bc = np.flatnonzero(np.any(b_rows != 0, axis=0))
        E = r_rows[:, zc]
        if (bc.size != d or not np.array_equal(b_rows[:, bc], np.eye(d))
                or not np.allclose(E.T @ E, np.eye(zc.size), atol=1e-12)
                or np.any(r_rows[:, bc]) or seen[zc].any() or seen[bc].any()):
            raise ControlError(f"rod {j}: the model's coordinates are not (z_j, b_j) with "
                               "r = D^+ r_bar + E z, E orthonormal (6.1)-(6.2)")
        seen[zc] = seen[bc] = True
        columns.append((zc, bc))
        Es.append(E)
    if not seen.all():
        raise ControlError("the model has coordinates that belong to no rod")
    return tuple(columns), tuple(Es)
