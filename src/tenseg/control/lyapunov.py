r"""The Lyapunov function (6.12)-(6.14) and the quantities of Theorem 6.1 (6.19)-(6.21).

For rod j with configuration :math:`\mathbf q_j = (\mathbf z_j, \mathbf b_j)` and the
target :math:`\mathbf q_d`, :math:`\mathbf e_z = \mathbf z - \mathbf z_d`,
:math:`\mathbf e_b = \mathbf b - \mathbf b_d` (6.11) and (6.12)-(6.13)

.. math:: V = \sum_j \tfrac12\begin{pmatrix}\mathbf e_z\\ \dot{\mathbf z}\end{pmatrix}^T
          \begin{bmatrix}\mathbf X_z & \mathbf Y_z\\ \mathbf Y_z^T & \mathbf Z_z\end{bmatrix}
          \begin{pmatrix}\mathbf e_z\\ \dot{\mathbf z}\end{pmatrix}
          + \tfrac12\begin{pmatrix}\mathbf e_b\\ \dot{\mathbf b}\end{pmatrix}^T
          \begin{bmatrix}\mathbf X_b & \mathbf Y_b\\ \mathbf Y_b^T & \mathbf Z_b\end{bmatrix}
          \begin{pmatrix}\mathbf e_b\\ \dot{\mathbf b}\end{pmatrix},

with :math:`\mathbf Q_z \succ 0`, :math:`\mathbf Q_b \succ 0` (6.14) for every rod
(the combined function :math:`V = \sum_j V_j` of book line 4087).  Along
(6.10), :math:`\dot V = \beta - \mathbf f^T\mathbf u` with (6.19)-(6.21)

.. math:: \gamma = \begin{pmatrix}\mathbf X^T\mathbf e + \mathbf Y^T\dot{\mathbf q}
          \end{pmatrix}^T\dot{\mathbf q},\quad
          \mathbf a = \mathbf M^{-T}(\mathbf Z^T\dot{\mathbf q} + \mathbf Y^T\mathbf e),\quad
          \beta = \gamma + \mathbf a^T(\mathbf g + \mathbf H\boldsymbol\Phi^T\mathbf w),\quad
          \mathbf f = \mathbf B^T\boldsymbol\Phi\mathbf H^T\mathbf a,

where :math:`\mathbf X, \mathbf Y, \mathbf Z` are the block-diagonal assemblies over
all coordinates and :math:`\mathbf w` the constant loads and gravity (none in the
book).  X and Z must be symmetric: (6.21) is the derivative of (6.13) only then.
The weights are given per kind of block: a number (times the identity), a
d x d matrix (for a z block, of a rod constrained to :math:`\mathbf r = \mathbf D^\dagger
\bar{\mathbf r} + \mathbf E\mathbf z`, it weighs the full translation:
:math:`\mathbf E^T\mathbf X\mathbf E`), or one of those per rod.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from .affine import AffineDynamics, Kinematics, operator
from .errors import ControlError

__all__ = ["LyapunovDesign", "LyapunovTerms", "LyapunovWeights"]

#: Relative tolerance of the symmetry of X and Z.
_SYMMETRY_RTOL = 1e-12


@dataclass(frozen=True)
class LyapunovWeights:
    r"""The weights :math:`\mathbf X, \mathbf Y, \mathbf Z` of (6.13), for the b and z blocks.

    The defaults are the book's choice for both examples (Example 6.1:
    :math:`\mathbf X_b = \mathbf Y_b = \mathbf I`, :math:`\mathbf Z_b = \tfrac32\mathbf I`;
    Example 6.2 also :math:`\mathbf X_r = \mathbf I`, :math:`\mathbf Z_r = \tfrac32\mathbf I`
    and, not given by the book, :math:`\mathbf Y_r = \mathbf I`, ERRATA 27).  Each is a
    number, a d x d matrix, or a sequence with one of those per rod.
    """

    X_b: Any = 1.0
    Y_b: Any = 1.0
    Z_b: Any = 1.5
    X_z: Any = 1.0
    Y_z: Any = 1.0
    Z_z: Any = 1.5


class LyapunovTerms(NamedTuple):
    r"""V and the quantities of Theorem 6.1 at one state.

    Attributes
    ----------
    V : float
        (6.12).
    gamma : float
        :math:`\gamma(\mathbf q, \dot{\mathbf q})` of (6.21) (not the margin of Lemma 6.2).
    a : numpy.ndarray, shape (n_q,)
        :math:`\mathbf a(\mathbf q, \dot{\mathbf q})` of (6.21).
    beta : float
        (6.19), with the loads and gravity.
    f : numpy.ndarray, shape (M,)
        (6.20).
    """

    V: float
    gamma: float
    a: np.ndarray
    beta: float
    f: np.ndarray


class LyapunovDesign:
    r"""V of (6.12) about a target, with the weights checked, and Theorem 6.1's quantities.

    Parameters
    ----------
    dynamics : AffineDynamics
    target : array_like (n_q,)
        The target configuration :math:`\mathbf q_d` (the rest state's q).
    weights : LyapunovWeights, optional

    Raises
    ------
    ControlError
        A weight of the wrong shape, X or Z not symmetric, or a block
        :math:`\mathbf Q_z`, :math:`\mathbf Q_b` of (6.14) that is not positive
        definite (naming the rod, the block and its smallest eigenvalue).
    """

    def __init__(self, dynamics: AffineDynamics, target: Any,
                 weights: LyapunovWeights | None = None) -> None:
        self.dynamics = dynamics
        self.weights = LyapunovWeights() if weights is None else weights
        if not isinstance(self.weights, LyapunovWeights):
            raise ControlError(f"weights must be LyapunovWeights(...); got "
                               f"{type(self.weights).__name__}")
        nq = dynamics.n_coordinates
        q_d = np.asarray(target, dtype=float).reshape(-1)
        if q_d.shape != (nq,) or not np.all(np.isfinite(q_d)):
            raise ControlError(f"the target q_d must be {nq} finite numbers (the model's "
                               f"configuration); got {q_d.size}")
        self.target = q_d
        self.X, self.Y, self.Z = _assemble(dynamics, self.weights)
        # e -> (X e, Y^T e) and qdot -> (Y qdot, Z qdot, Y^T qdot) in one product each
        # (X and Z are symmetric, checked)
        self._on_e = operator(sp.vstack([self.X, self.Y.T]))
        self._on_qd = operator(sp.vstack([self.Y, self.Z, self.Y.T]))

    def value(self, x: np.ndarray) -> float:
        """V(q, qdot) of (6.12)."""
        nq = self.dynamics.n_coordinates
        e, qd = x[:nq] - self.target, x[nq:]
        return float(0.5 * e @ (self.X @ e) + e @ (self.Y @ qd) + 0.5 * qd @ (self.Z @ qd))

    def terms(self, x: np.ndarray, kin: Kinematics | None = None) -> LyapunovTerms:
        """V and :math:`\\gamma, \\mathbf a, \\beta, \\mathbf f` of (6.19)-(6.21) at x."""
        dyn = self.dynamics
        nq = dyn.n_coordinates
        kin = dyn.kinematics(x) if kin is None else kin
        e, qd = x[:nq] - self.target, x[nq:]
        on_e, on_qd = self._on_e @ e, self._on_qd @ qd
        Xe, YTe = on_e[:nq], on_e[nq:]
        Yqd, Zqd, YTqd = on_qd[:nq], on_qd[nq:2 * nq], on_qd[2 * nq:]
        V = float(0.5 * e @ Xe + e @ Yqd + 0.5 * qd @ Zqd)
        gamma = float((Xe + YTqd) @ qd)
        a, Ea_z, a_b = dyn.mass_transpose_solve(kin, Zqd + YTe)
        f, Ht = dyn.input_transpose(kin, Ea_z, a_b)
        beta = gamma + dyn.drift_power(kin, Ea_z, a_b, Ht)
        return LyapunovTerms(V, gamma, a, beta, f)


def _assemble(dyn: AffineDynamics, w: LyapunovWeights
              ) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
    """The block-diagonal X, Y, Z over q, each rod's Q_z and Q_b checked (6.14)."""
    nq, d = dyn.n_coordinates, dyn.dim
    mats = {name: np.zeros((nq, nq)) for name in "XYZ"}
    for j, (zc, bc) in enumerate(dyn.rod_columns):
        for block, cols, E in (("z", zc, dyn.E[j]), ("b", bc, np.eye(d))):
            if cols.size == 0:
                continue
            parts = {name: _block(getattr(w, f"{name}_{block}"), f"{name}_{block}", j,
                                  dyn.n_rods, E) for name in "XYZ"}
            _check_block(parts, block, j, dyn)
            for name in "XYZ":
                mats[name][np.ix_(cols, cols)] = parts[name]
    return (sp.csr_matrix(mats["X"]), sp.csr_matrix(mats["Y"]), sp.csr_matrix(mats["Z"]))


def _block(spec: Any, name: str, j: int, k: int, E: np.ndarray) -> np.ndarray:
    """One rod's block of a weight: a number, a d x d matrix (projected on E), or per rod."""
    d, n = E.shape
    if isinstance(spec, list | tuple) and _per_rod(spec):
        if len(spec) != k:
            raise ControlError(f"{name} has {len(spec)} entries; give one per rod ({k}), one "
                               "number or one matrix")
        spec = spec[j]
    try:
        a = np.array(spec, dtype=float)
    except (TypeError, ValueError):
        raise ControlError(f"{name} must be a number or a matrix; got {spec!r}") from None
    if not np.all(np.isfinite(a)):
        raise ControlError(f"{name} of rod {j} is not finite")
    if a.ndim == 0:
        return float(a) * np.eye(n)
    if a.shape == (n, n) and n != d:
        return a
    if a.shape == (d, d):
        return E.T @ a @ E
    raise ControlError(f"{name} of rod {j} has shape {a.shape}; expected a number, {d} x {d}"
                       + (f" or {n} x {n}" if n != d else ""))


def _per_rod(spec: list[Any] | tuple[Any, ...]) -> bool:
    """A sequence is one entry per rod unless it reads as one matrix (2-D)."""
    try:
        return np.asarray(spec, dtype=float).ndim != 2
    except (TypeError, ValueError):  # ragged: matrices of different sizes, one per rod
        return True


def _check_block(parts: dict[str, np.ndarray], block: str, j: int, dyn: AffineDynamics) -> None:
    label = dyn.model.structure.member_label(int(dyn.model.rod_bars[j]))
    for name in "XZ":
        A = parts[name]
        if np.abs(A - A.T).max(initial=0.0) > _SYMMETRY_RTOL * max(np.abs(A).max(), 1e-300):
            raise ControlError(f"{name}_{block} of rod {j} ({label}) is not symmetric: (6.21) is "
                               "the derivative of (6.13) only for symmetric X and Z")
    Q = np.block([[parts["X"], parts["Y"]], [parts["Y"].T, parts["Z"]]])
    low = float(np.linalg.eigvalsh(Q).min())
    if not low > 1e-12 * np.abs(Q).max():
        raise ControlError(
            f"Q_{block} = [[X_{block}, Y_{block}], [Y_{block}^T, Z_{block}]] of rod {j} "
            f"({label}) is not positive definite (smallest eigenvalue {low:.3g}): (6.14) needs "
            f"Z_{block} > 0 and X_{block} - Y_{block} Z_{block}^-1 Y_{block}^T > 0")
