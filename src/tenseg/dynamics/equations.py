r"""The right-hand side of the rod model: arrays built once, evaluated vectorised.

:class:`Equations` holds every index array and sparse matrix of a
:class:`~tenseg.dynamics.model.RodModel` and evaluates, for a state
:math:`\mathbf x = (\mathbf q, \dot{\mathbf q})`, the strings (5.18)-(5.20), the
generalized forces (5.21), (5.43) and the accelerations of Theorem 5.1 (5.37),
(5.40) or of (5.49)-(5.51) solved per rod in closed form (the module notes of
:mod:`tenseg.dynamics.model` give the formulas).  It is frozen: nothing of an
evaluation stays in it.  :class:`Evaluation` is the right-hand side of one run,
which keeps what its last evaluation found (the string stretches, so that an
integrator reads the slack flags of a step's start state from the step's first
stage instead of evaluating the strings again).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..errors import StructureError

__all__ = ["Equations", "Evaluation"]


@dataclass(frozen=True, eq=False)
class Equations:
    """The arrays of the right-hand side of a rod model, precomputed once, and its evaluation."""

    d: int
    k: int
    p: int                         # point masses
    nc: int                        # columns of Q = [R B P]: 2 k + p
    nq: int
    H: sp.csr_matrix | None        # vec(Q^T) = H q + q0 (None: the free formulation, H = I)
    HT: sp.csr_matrix | None
    q0: np.ndarray                 # ((2 k + p) d,)
    b_idx: np.ndarray              # (k, d) positions of b_j in q
    m_s: int
    K: sp.csr_matrix               # q -> vec of S (d, m_s) row-major: (C_S Psi) on every axis
    KT: sp.csr_matrix              # vec of Gamma S (d, m_s) -> F_Q^T (2k + p, d) row-major
    s0: np.ndarray | None          # the constant part of S (fixed nodes, q0), (d m_s,)
    kappa: np.ndarray              # (m_s,)
    l0: np.ndarray                 # (m_s,)
    damping: float                 # linear string damping c (N s/m), taut strings only
    FQ0: np.ndarray                # constant generalized forces F_Q^T (2k d,): loads, gravity
    m: np.ndarray
    f: np.ndarray
    J: np.ndarray
    inv_m: np.ndarray              # (k, 1)
    inv_J: np.ndarray              # (k, 1)
    f_over_J: np.ndarray           # (k, 1)
    alpha: np.ndarray              # m - f^2/J, (k,)
    beta: np.ndarray               # f^2/J, (k,)
    mp: np.ndarray                 # point masses (p,)
    inv_mp: np.ndarray             # (p, 1)
    p_scale: np.ndarray            # (p,) mean length of the strings at each point mass
    Pi: np.ndarray | None          # E E^T per rod, (k, d, d); None when every rod is free
    Pi_diag: np.ndarray | None     # its diagonal (k, d) when every E E^T is diagonal (axes)
    W: np.ndarray                  # loads (d, n)
    gravity: np.ndarray

    @property
    def n_state(self) -> int:
        """2 n_q: the length of x = (q, qdot)."""
        return 2 * self.nq

    def check_state(self, x: Any) -> np.ndarray:
        """x as a float array of shape (n_state,); a StructureError otherwise."""
        a = np.asarray(x, dtype=float)
        if a.shape != (self.n_state,):
            raise StructureError(f"state x has shape {a.shape}; expected ({self.n_state},): "
                                 "x = (q, qdot) of this model (model.initial_state())")
        return a

    def strings(self, x: np.ndarray, rates: bool, keep: Evaluation | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(S (d, m_s), lengths, stretches, tensions >= 0) of the state x, (5.18)-(5.20).

        ``keep`` (the evaluation of a run) gains the stretches.
        """
        nq = self.nq
        s = self.K @ x[:nq]
        if self.s0 is not None:
            s += self.s0
        S = s.reshape(self.d, self.m_s)
        length = np.sqrt(np.einsum("ij,ij->j", S, S))
        stretch = length - self.l0
        if keep is not None:
            keep.stretch = stretch
        tension = self.kappa * stretch
        if rates and self.damping:
            # c ldot, ldot = s . sdot / ||s||; the damper acts only on a taut string
            Sd = (self.K @ x[nq:]).reshape(self.d, self.m_s)
            tension += self.damping * np.einsum("ij,ij->j", S, Sd) / length
            tension *= stretch > 0
        np.maximum(tension, 0.0, out=tension)
        return S, length, stretch, tension

    def forces(self, x: np.ndarray, keep: Evaluation | None = None) -> np.ndarray:
        r""":math:`\mathbf F_{\mathbf Q}^T` (2k + p, d) row-major, flat (5.21) with loads and
        gravity."""
        S, length, _, tension = self.strings(x, True, keep)
        S *= tension / length  # S is a fresh array: Gamma S in place
        return self.FQ0 - self.KT @ S.ravel()

    def rhs(self, x: np.ndarray, keep: Evaluation | None = None) -> np.ndarray:
        r"""The state derivative :math:`\dot{\mathbf x} = (\dot{\mathbf q}, \ddot{\mathbf q})`.

        Free: (5.37) with (5.40); constrained: (5.49)-(5.51) solved per rod; a point
        mass has :math:`\ddot{\mathbf p} = \mathbf f_{\mathbf p}/m_p` (restricted to its free
        directions).
        """
        if x.shape != (self.n_state,):
            x = self.check_state(x)
        nq = self.nq
        k = self.k
        FQ = self.forces(x, keep).reshape(self.nc, self.d)
        FR, FB = FQ[:k], FQ[k:2 * k]
        B, Bd = x[self.b_idx], x[self.b_idx + nq]
        bb = np.einsum("ij,ij->i", B, B)
        w2 = np.einsum("ij,ij->i", Bd, Bd) / bb
        out = np.empty(self.n_state)
        out[:nq] = x[nq:]
        if self.H is None:
            # Theorem 5.1: R'' = F_R / m, B'' = F_B / J - B Xi
            xi = w2 + np.einsum("ij,ij->i", B, FB) * self.inv_J[:, 0] / bb
            acc = out[nq:].reshape(self.nc, self.d)
            np.multiply(FR, self.inv_m, out=acc[:k])
            np.multiply(FB, self.inv_J, out=acc[k:2 * k])
            acc[k:2 * k] -= xi[:, None] * B
            if self.p:  # point masses: the columns of P with Xi = 0
                np.multiply(FQ[2 * k:], self.inv_mp, out=acc[2 * k:])
            return out
        acc = self._constrained_acc(B, bb, w2, FR, FB)
        if self.p:  # H^T keeps the free directions: z'' = E^T f_p / m_p
            np.multiply(FQ[2 * k:], self.inv_mp, out=acc[2 * k:])
        out[nq:] = self.HT @ acc.ravel()  # type: ignore[operator]  # HT is set with H
        return out

    def _constrained_acc(self, B: np.ndarray, bb: np.ndarray, w2: np.ndarray,
                         FR: np.ndarray, FB: np.ndarray) -> np.ndarray:
        """The accelerations (2k + p, d) of (5.49)-(5.51), by Sherman-Morrison per rod."""
        k = self.k
        u = B / np.sqrt(bb)[:, None]
        Pfb = FB - u * np.einsum("ij,ij->i", u, FB)[:, None]
        rho = FR - self.f_over_J * Pfb + (w2 * self.f)[:, None] * B
        if self.Pi is None:
            Pr, Pu = rho, u
        elif self.Pi_diag is not None:  # axis supports: E E^T keeps the free axes
            Pr, Pu = rho * self.Pi_diag, u * self.Pi_diag
        else:
            Pr = np.einsum("kij,kj->ki", self.Pi, rho)
            Pu = np.einsum("kij,kj->ki", self.Pi, u)
        coef = self.beta * np.einsum("ij,ij->i", Pu, rho) / (
            self.alpha + self.beta * np.einsum("ij,ij->i", Pu, Pu))
        acc = np.empty((self.nc, self.d))
        r2 = acc[:k]
        np.subtract(Pr, coef[:, None] * Pu, out=r2)
        r2 /= self.alpha[:, None]
        g = FB - self.f[:, None] * r2
        g -= u * np.einsum("ij,ij->i", u, g)[:, None]
        acc[k:2 * k] = g * self.inv_J - w2[:, None] * B
        return acc


class Evaluation:
    r"""The right-hand side of one run of a model, keeping what its last evaluation found.

    Made by :meth:`tenseg.dynamics.model.RodModel.evaluation` for each run of an
    integrator, which steps :meth:`rhs` and reads :meth:`last_slack`; the model
    itself stays unchanged by its evaluations.

    Attributes
    ----------
    model : object
        The model evaluated (an integrator uses the evaluation only for it).
    stretch : numpy.ndarray or None
        :math:`\|\mathbf s_i\| - l^0_i` of the most recent evaluation; None before one.
    """

    __slots__ = ("_equations", "model", "stretch")

    def __init__(self, model: object, equations: Equations) -> None:
        self.model = model
        self._equations = equations
        self.stretch: np.ndarray | None = None

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        """The model's right-hand side f(t, x) (autonomous: ``t`` is unused)."""
        return self._equations.rhs(x, self)

    def last_slack(self) -> np.ndarray | None:
        """Slack flags of the state of the most recent :meth:`rhs`; None before the first.

        After the first stage of a step this is the slack of the step's start state.
        """
        stretch = self.stretch
        return None if stretch is None else stretch < 0.0
