r"""The rod model of a class-1 tensegrity structure (Secs. 5.2-5.4): maps, forces, equations.

Every bar of the :class:`~tenseg.Structure` is a rigid rod :math:`j` with the
configuration :math:`(\mathbf r_j, \mathbf b_j)`, :math:`\|\mathbf b_j\| = 1`; the
bar from node :math:`s_j` to node :math:`e_j` (length :math:`\ell_j`) has
:math:`\mathbf b_j = (\mathbf n_{e_j} - \mathbf n_{s_j})/\ell_j` (5.6) and the
reference point :math:`\mathbf r_j = \mathbf v(\sigma_j)` (5.9), so its nodes are

.. math:: \mathbf n_{s_j} = \mathbf r_j - \sigma_j\ell_j\mathbf b_j,\qquad
          \mathbf n_{e_j} = \mathbf r_j + (1 - \sigma_j)\ell_j\mathbf b_j .

Configuration maps (5.17), (5.33): with :math:`\mathbf Q = [\mathbf R\ \mathbf B]
\in\mathbb R^{d\times 2k}`,

.. math:: \mathbf N = \mathbf Q\boldsymbol\Psi^T + \mathbf Y,\qquad
          \boldsymbol\Psi\in\mathbb R^{n\times 2k}\ \text{(ERRATA 24)},

where row i of :math:`\boldsymbol\Psi` holds 1 in the column of the rod of node i
and :math:`\eta_i` in the column of its :math:`\mathbf b`, and the columns of
:math:`\mathbf Y` are the fixed nodes on no rod.

Beyond the book, a node on no rod that is not fixed in every direction is a
*point mass* :math:`\mathbf p` (a column of :math:`\mathbf P`, after the rods:
:math:`\mathbf Q = [\mathbf R\ \mathbf B\ \mathbf P] \in\mathbb R^{d\times(2k + p)}`,
and row i of :math:`\boldsymbol\Psi` holds 1 in its column, so (5.17) still
holds).  Its mass :math:`m_p` is half the mass of every string that meets it
(the lumped node masses of :func:`tenseg.members.lumped_node_masses`; the
structure's string masses, else the defaults); :math:`\mathbf M` gains
:math:`m_p` and :math:`\boldsymbol\Xi` a 0, so :math:`m_p\ddot{\mathbf p} =
\mathbf f_{\mathbf p}`.  A supported point mass keeps its free directions,
:math:`\mathbf p = \mathbf D^\dagger\bar{\mathbf r} + \mathbf E\mathbf z` as for a rod,
:math:`m_p\ddot{\mathbf z} = \mathbf E^T\mathbf f_{\mathbf p}`.  A node on no rod
without mass is an error if free and held fixed (in :math:`\mathbf Y`) if partly
supported; a bar whose two nodes are fixed in every direction is held still:
its nodes join :math:`\mathbf Y` and it is no rod (``model.rod_bars`` lists the
bars that are rods).  A rod with a supported node
is *constrained* (Sec. 5.4.1): its reference point is that node
(:math:`\sigma = 0` or 1), the supported directions give the orthonormal rows
of :math:`\mathbf D` and :math:`\mathbf D\mathbf r = \bar{\mathbf r}` (5.45),
:math:`\mathbf D^\dagger = \mathbf D^T`, :math:`\mathbf E` is an orthonormal basis
of the free directions (for axis supports the free axes, as in Example 5.8),
and :math:`\mathbf r = \mathbf D^\dagger\bar{\mathbf r} + \mathbf E\mathbf z`
(5.46) with :math:`\mathbf q_j = (\mathbf z_j, \mathbf b_j)` (5.47), or
:math:`\mathbf q_j = \mathbf b_j` for a fixed point (5.48); a rod with supports at
both nodes (not both fixed) is an error.  Stacking the rods (then the point masses)
gives :math:`\mathbf n = \boldsymbol\Phi\mathbf q + \mathbf y` (5.42) with
(book line 3682)

.. math:: \boldsymbol\Phi = (\boldsymbol\Psi\otimes\mathbf I)\,
          \operatorname{blkdiag}\begin{bmatrix}\mathbf E_j & \mathbf 0\\ \mathbf 0 & \mathbf I
          \end{bmatrix},\qquad
          \mathbf y = \operatorname{vec}\mathbf Y + (\boldsymbol\Psi\otimes\mathbf I)
          \begin{pmatrix}\mathbf D_j^\dagger\bar{\mathbf r}_j\\ \mathbf 0\end{pmatrix}.

Forces (5.18)-(5.21): string i, :math:`\mathbf s_i = \mathbf N\mathbf C_S^T\mathbf e_i`,
carries :math:`\gamma_i = \max\{0, \kappa_i(\|\mathbf s_i\| - l^0_i)/\|\mathbf s_i\|\}`
(5.20) (beyond the book, a linear damper :math:`c\,\dot\ell_i` adds to the tension
of a taut string, which never pushes), the nodal forces are
:math:`\mathbf F = -\mathbf N\mathbf C_S^T\boldsymbol\Gamma\mathbf C_S` (5.19), and
the generalized forces are (Theorem 5.1, (5.43))

.. math:: \mathbf F_{\mathbf Q} = [\mathbf W - (\mathbf Q\boldsymbol\Psi^T + \mathbf Y)
          \mathbf C_S^T\boldsymbol\Gamma\mathbf C_S]\boldsymbol\Psi,\qquad
          \mathbf f_{\mathbf q} = \boldsymbol\Phi^T\mathbf w - \boldsymbol\Phi^T
          (\mathbf C_S^T\boldsymbol\Gamma\mathbf C_S\otimes\mathbf I)(\boldsymbol\Phi\mathbf q
          + \mathbf y),

plus gravity :math:`\mathbf g` on the rods,
:math:`\mathbf f_{\mathbf r_j} \mathrel{+}= m_j\mathbf g`,
:math:`\mathbf f_{\mathbf b_j} \mathrel{+}= f_j\mathbf g` (the gradient of
:math:`-\mathbf g^T(m_j\mathbf r_j + f_j\mathbf b_j)`), and on the point masses,
:math:`\mathbf f_{\mathbf p} \mathrel{+}= m_p\mathbf g`.

Equations of motion: ``formulation="free"`` is Theorem 5.1 (book line 3560),
:math:`(\ddot{\mathbf Q} + \mathbf Q\boldsymbol\Xi)\mathbf M = \mathbf F_{\mathbf Q}`
with :math:`\mathbf M = \operatorname{diag}(m_j, J_j)` (5.38) and
:math:`\xi_j = \|\dot{\mathbf b}_j\|^2/\|\mathbf b_j\|^2 + J_j^{-1}\mathbf b_j^T
\mathbf f_{\mathbf b_j}/\|\mathbf b_j\|^2` (5.40), every :math:`\mathbf r_j` at its
centre of mass; the state is :math:`\mathbf x = (\operatorname{vec}\mathbf Q,
\operatorname{vec}\dot{\mathbf Q})`.  ``formulation="constrained"`` is
(5.49)-(5.51) for every rod, :math:`\mathbf M_j(\mathbf q_j)\ddot{\mathbf q}_j + \mathbf g_j
= \mathbf H_j(\mathbf q_j)\mathbf f_{\mathbf q_j}`, with the state
:math:`\mathbf x = (\mathbf q, \dot{\mathbf q})`, :math:`\mathbf q = (\mathbf q_1, \dots,
\mathbf q_k)`.  It is solved in closed form per rod, vectorised: with
:math:`\mathbf u = \mathbf b/\|\mathbf b\|`, :math:`\omega^2 = \|\dot{\mathbf b}\|^2/
\|\mathbf b\|^2`, :math:`\boldsymbol\Pi = \mathbf E\mathbf E^T`, :math:`\alpha = m - f^2/J`,
:math:`\beta = f^2/J`, the first block row of (5.49)-(5.50) is
:math:`\mathbf E^T\boldsymbol\Theta\mathbf E\,\ddot{\mathbf z} = \mathbf E^T\boldsymbol\rho`
with :math:`\boldsymbol\Theta = \alpha\mathbf I + \beta\mathbf u\mathbf u^T`
(book line 3880) and :math:`\boldsymbol\rho = \mathbf f_{\mathbf r} - fJ^{-1}\mathbf P
\mathbf f_{\mathbf b} + \omega^2 f\mathbf b`, so by Sherman-Morrison

.. math:: \ddot{\mathbf r} = \mathbf E\ddot{\mathbf z} = \alpha^{-1}\Big(\boldsymbol\Pi
          \boldsymbol\rho - \frac{\beta\,(\boldsymbol\Pi\mathbf u)^T\boldsymbol\rho}
          {\alpha + \beta\|\boldsymbol\Pi\mathbf u\|^2}\,\boldsymbol\Pi\mathbf u\Big),\qquad
          \ddot{\mathbf b} = J^{-1}\mathbf P(\mathbf b)(\mathbf f_{\mathbf b} - f\ddot{\mathbf r})
          - \omega^2\mathbf b,

which needs :math:`\alpha > 0`, i.e. :math:`\mathbf J\succ 0` (Lemma 5.1).  A free rod
in this formulation has :math:`\mathbf E = \mathbf I` and any :math:`\sigma`; with
:math:`\sigma = 1/2` both formulations give the same motion.

Everything in :meth:`RodModel.rhs` is vectorised over rods and strings: string
vectors are one sparse product :math:`\mathbf S^T = (\mathbf C_S\boldsymbol\Psi)
\mathbf Q^T + \mathbf C_S\mathbf Y^T`, generalized forces one more,
:math:`\mathbf F_{\mathbf Q}^T = \boldsymbol\Psi^T\mathbf W^T - (\mathbf C_S\boldsymbol\Psi)^T
\boldsymbol\Gamma\mathbf S^T`, with every index array and sparse matrix built once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import StructureError
from ..io.problems import counted
from ..materials import STEEL
from ..members import lumped_node_masses
from ..structure import Structure, as_structure
from ..validation import check_choice, check_int, check_real
from .rod import RodInertia

__all__ = [
    "DEFAULT_BAR_RADIUS",
    "DEFAULT_STRING_RADIUS",
    "STANDARD_GRAVITY",
    "Energy",
    "RodConstraint",
    "RodModel",
    "rod_model",
]

#: Radius (m) of the solid steel bars that ``defaults="steel"`` gives bars without a mass.
DEFAULT_BAR_RADIUS = 0.01
#: Radius (m) of the solid steel strings that ``defaults="steel"`` gives strings without
#: a stiffness.
DEFAULT_STRING_RADIUS = 0.001
#: Standard gravity (m/s^2) used by ``gravity=True``.
STANDARD_GRAVITY = 9.80665

_FORMULATIONS = ("auto", "free", "constrained")
_DEFAULTS = ("steel", "unit", "none")
_PRESTRESS = ("auto", "none")
_AXES = "xyz"


class Energy(NamedTuple):
    r"""Mechanical energy of a state (J).

    Attributes
    ----------
    kinetic : float
        :math:`\sum_j \tfrac12(m_j\|\dot{\mathbf r}_j\|^2 + 2f_j\dot{\mathbf r}_j^T\dot{\mathbf b}_j
        + J_j\|\dot{\mathbf b}_j\|^2)` (5.10), plus
        :math:`\sum_p \tfrac12 m_p\|\dot{\mathbf p}\|^2` of the point masses.
    strings : float
        :math:`\sum_i \tfrac12\kappa_i(\|\mathbf s_i\| - l^0_i)^2` over the taut strings.
    gravity : float
        Potential of the constant external forces: gravity,
        :math:`-\sum_j\mathbf g^T(m_j\mathbf r_j + f_j\mathbf b_j) - \sum_p m_p\mathbf g^T
        \mathbf p` (bars held still and fixed nodes left out: constants), and the
        structure's loads, :math:`-\operatorname{tr}(\mathbf W^T\mathbf N)`.
    total : float
        The sum, conserved by undamped motion.
    """

    kinetic: float
    strings: float
    gravity: float
    total: float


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


@dataclass(frozen=True, eq=False)
class _Core:
    """Arrays precomputed once per model for the right-hand side (not part of the API)."""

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
    # the stretches of the most recent string evaluation, for last_slack() (integrators
    # read it after the first stage of a step instead of evaluating the strings again)
    last: dict[str, np.ndarray] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class RodModel:
    r"""The equations of motion of a class-1 structure of rigid rods and elastic strings.

    Build it with :func:`rod_model`; see the module notes for the coordinates,
    the maps and the two formulations.  Not a result but a model (like
    :class:`~tenseg.Structure`): the integrators of
    :mod:`tenseg.dynamics.integrate` call :meth:`rhs`, :meth:`nodes`, ... on it.

    Attributes
    ----------
    structure : Structure
        The source structure with the member data actually used (stiffness,
        rest length and mass of every member; force densities follow from them
        by (2.6)).
    formulation : {"free", "constrained"}
        Theorem 5.1, or (5.49)-(5.51).
    dim, n_rods, n_state : int
        d, k (the moving rods: a bar fixed at both ends is no rod), and the
        length of the state :math:`\mathbf x = (\mathbf q, \dot{\mathbf q})`.
    masses, lengths, sigma : numpy.ndarray, shape (k,)
        Rod masses (kg), lengths (m) and reference points :math:`\sigma_j`.
    gravity : numpy.ndarray, shape (d,)
        Gravitational acceleration (m/s^2), zeros without gravity.
    damping : float
        Linear string damping c (N s/m per string, taut strings only).
    notes : tuple of str
        The defaults and assumptions applied (printed by the CLI summary).
    rod_bars : numpy.ndarray of int, shape (k,)
        The bar of every rod (all bars but those fixed at both ends).
    point_nodes : numpy.ndarray of int, shape (p,)
        The nodes that are point masses (on no rod, not fixed), in the order of
        the columns of :math:`\mathbf P`.
    point_masses : numpy.ndarray, shape (p,)
        Their masses :math:`m_p` (kg): half the mass of every string that meets
        the node.
    """

    structure: Structure
    formulation: str
    dim: int
    n_rods: int
    n_state: int
    masses: np.ndarray
    lengths: np.ndarray
    sigma: np.ndarray
    gravity: np.ndarray
    damping: float
    notes: tuple[str, ...]
    rod_bars: np.ndarray = field(repr=False)
    point_nodes: np.ndarray = field(repr=False)
    point_masses: np.ndarray = field(repr=False)
    constraints: tuple[RodConstraint, ...] = field(repr=False)
    Psi: sp.csr_matrix = field(repr=False)
    Y: np.ndarray = field(repr=False)
    _core: _Core = field(repr=False)

    # ------------------------------------------------------------------ data
    @property
    def n_coordinates(self) -> int:
        """Length of q (the configuration): d (2 k + p) (free), or the sum over the rods of
        (d - c_j) + d plus the sum over the point masses of d - c_p (constrained)."""
        return self._core.nq

    @property
    def n_points(self) -> int:
        """p, the number of point masses."""
        return self._core.p

    @property
    def f(self) -> np.ndarray:
        r"""First mass moments :math:`f_j(\sigma_j)` (kg m), shape (k,)."""
        return self._core.f.copy()

    @property
    def J(self) -> np.ndarray:
        r"""Second mass moments :math:`J_j(\sigma_j)` (kg m^2), shape (k,)."""
        return self._core.J.copy()

    def inertia(self, j: int) -> RodInertia:
        """The moments (m, f, J) of rod ``j``."""
        j = check_int("j", j, 0, "a rod index", maximum=self.n_rods - 1)
        c = self._core
        return RodInertia(float(c.m[j]), float(c.f[j]), float(c.J[j]))

    @property
    def M(self) -> np.ndarray:
        r"""The constant mass matrix :math:`\operatorname{diag}(m_1..m_k, J_1..J_k,
        m_{p_1}..m_{p_p})` (5.38), point masses last (the columns of :math:`\mathbf P`)."""
        c = self._core
        return np.diag(np.concatenate([c.m, c.J, c.mp]))

    @property
    def C_s(self) -> sp.csr_matrix:
        r"""String connectivity :math:`\mathbf C_S` (m_s x n), row -1 at the start node."""
        return self.structure.C_s

    @property
    def Phi(self) -> sp.csr_matrix:
        r""":math:`\boldsymbol\Phi` of (5.42), sparse (d n x n_q), node-major rows."""
        c = self._core
        kron = sp.kron(self.Psi, sp.identity(c.d), format="csr")
        if c.H is None:
            return kron
        return (kron @ c.H).tocsr()

    @property
    def y(self) -> np.ndarray:
        r""":math:`\mathbf y` of (5.42), shape (d n,): :math:`\mathbf n = \boldsymbol\Phi\mathbf q
        + \mathbf y`."""
        c = self._core
        Q0 = c.q0.reshape(c.nc, c.d)
        return np.asarray((self.Psi @ Q0).T + self.Y).ravel(order="F")

    @property
    def masses_total(self) -> float:
        """Total rod mass (kg); the point masses are in :attr:`point_masses`."""
        return float(self.masses.sum())

    # ----------------------------------------------------------- state maps
    def _check_state(self, x: Any) -> np.ndarray:
        a = np.asarray(x, dtype=float)
        if a.shape != (self.n_state,):
            raise StructureError(f"state x has shape {a.shape}; expected ({self.n_state},): "
                                 "x = (q, qdot) of this model (model.initial_state())")
        return a

    def _Q(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Q^T, Qdot^T), each (2k + p, d): rows r_1..r_k, b_1..b_k, p_1..p_p."""
        c = self._core
        nq = c.nq
        if c.H is None:
            return x[:nq].reshape(c.nc, c.d), x[nq:].reshape(c.nc, c.d)
        return ((c.H @ x[:nq] + c.q0).reshape(c.nc, c.d),
                (c.H @ x[nq:]).reshape(c.nc, c.d))

    def rod_coordinates(self, x: Any) -> tuple[np.ndarray, np.ndarray]:
        r"""The rod coordinates :math:`\mathbf R, \mathbf B`, each (d, k) (5.34) (rods only)."""
        Qt, _ = self._Q(self._check_state(x))
        k = self.n_rods
        return Qt[:k].T.copy(), Qt[k:2 * k].T.copy()

    def rod_velocities(self, x: Any) -> tuple[np.ndarray, np.ndarray]:
        r""":math:`\dot{\mathbf R}, \dot{\mathbf B}`, each (d, k)."""
        _, Qd = self._Q(self._check_state(x))
        k = self.n_rods
        return Qd[:k].T.copy(), Qd[k:2 * k].T.copy()

    def point_coordinates(self, x: Any) -> tuple[np.ndarray, np.ndarray]:
        r"""The point masses :math:`\mathbf P` and their velocities :math:`\dot{\mathbf P}`,
        each (d, p)."""
        Qt, Qd = self._Q(self._check_state(x))
        k2 = 2 * self.n_rods
        return Qt[k2:].T.copy(), Qd[k2:].T.copy()

    def nodes(self, x: Any) -> np.ndarray:
        r"""Node matrix :math:`\mathbf N = \mathbf Q\boldsymbol\Psi^T + \mathbf Y` (5.17), (d, n).
        """
        Qt, _ = self._Q(self._check_state(x))
        return np.asarray((self.Psi @ Qt).T + self.Y)

    def node_velocities(self, x: Any) -> np.ndarray:
        r""":math:`\dot{\mathbf N} = \dot{\mathbf Q}\boldsymbol\Psi^T`, (d, n)."""
        _, Qd = self._Q(self._check_state(x))
        return np.asarray((self.Psi @ Qd).T)

    def _strings(self, x: np.ndarray, rates: bool
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(S (d, m_s), lengths, stretches, tensions >= 0) of the state x (validated)."""
        c = self._core
        nq = c.nq
        s = c.K @ x[:nq]
        if c.s0 is not None:
            s += c.s0
        S = s.reshape(c.d, c.m_s)
        length = np.sqrt(np.einsum("ij,ij->j", S, S))
        stretch = length - c.l0
        c.last["stretch"] = stretch
        tension = c.kappa * stretch
        if rates and self.damping:
            # c ldot, ldot = s . sdot / ||s||; the damper acts only on a taut string
            Sd = (c.K @ x[nq:]).reshape(c.d, c.m_s)
            tension += self.damping * np.einsum("ij,ij->j", S, Sd) / length
            tension *= stretch > 0
        np.maximum(tension, 0.0, out=tension)
        return S, length, stretch, tension

    def string_tensions(self, x: Any) -> np.ndarray:
        r"""String forces :math:`\gamma_i\|\mathbf s_i\|` (N), >= 0, 0 when slack (5.18)-(5.20)."""
        return self._strings(self._check_state(x), True)[3]

    def string_lengths(self, x: Any) -> np.ndarray:
        r""":math:`\|\mathbf s_i\|` (m), shape (m_s,)."""
        return self._strings(self._check_state(x), False)[1]

    def slack(self, x: Any) -> np.ndarray:
        r"""True for the strings shorter than their rest length, :math:`\|\mathbf s_i\| < l^0_i`."""
        return np.asarray(self._strings(self._check_state(x), False)[2] < 0.0)

    def last_slack(self) -> np.ndarray | None:
        """Slack flags of the state of the most recent :meth:`rhs` (or string) evaluation.

        For integrators: after the first stage of a step this is :meth:`slack` of
        the step's start state, without evaluating the strings again.  None before
        the first evaluation.
        """
        stretch = self._core.last.get("stretch")
        return None if stretch is None else stretch < 0.0

    def generalized_forces(self, x: Any) -> np.ndarray:
        r""":math:`\mathbf F_{\mathbf Q} = [\mathbf F_{\mathbf R}\ \mathbf F_{\mathbf B}\
        \mathbf F_{\mathbf P}]` (5.21), (5.35) with loads, gravity and damping, shape
        (d, 2k + p); :math:`\mathbf F_{\mathbf P}` are the forces on the point masses."""
        FQ = self._forces(self._check_state(x))
        return FQ.reshape(self._core.nc, self.dim).T.copy()

    def coordinate_forces(self, x: Any) -> np.ndarray:
        r"""The generalized forces :math:`\mathbf f_{\mathbf q}` on q, shape (n_q,) (5.43).

        :math:`\mathbf f_{\mathbf q} = \boldsymbol\Phi^T(\mathbf w + \mathbf f)`
        (book line 3871): :math:`\operatorname{vec}\mathbf F_{\mathbf Q}` for the free
        formulation, :math:`(\mathbf E_j^T\mathbf f_{\mathbf r_j}, \mathbf f_{\mathbf b_j})`
        per rod for the constrained one (gravity included).
        """
        FQ = self._forces(self._check_state(x))
        c = self._core
        return FQ if c.HT is None else np.asarray(c.HT @ FQ)

    def _forces(self, x: np.ndarray) -> np.ndarray:
        """F_Q^T (2k + p, d) row-major, flat."""
        c = self._core
        S, length, _, tension = self._strings(x, True)
        S *= tension / length  # S is a fresh array: Gamma S in place
        return c.FQ0 - c.KT @ S.ravel()

    # ----------------------------------------------------------------- rhs
    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        r"""The state derivative :math:`\dot{\mathbf x} = (\dot{\mathbf q}, \ddot{\mathbf q})`.

        ``t`` is unused (the model is autonomous); it is there for the
        integrators' ``f(t, x)`` signature.  Free: (5.37) with (5.40);
        constrained: (5.49)-(5.51) solved per rod (module notes); a point mass
        has :math:`\ddot{\mathbf p} = \mathbf f_{\mathbf p}/m_p` (restricted to its free
        directions).
        """
        c = self._core
        if x.shape != (self.n_state,):
            x = self._check_state(x)
        nq = c.nq
        k = c.k
        FQ = self._forces(x).reshape(c.nc, c.d)
        FR, FB = FQ[:k], FQ[k:2 * k]
        B, Bd = x[c.b_idx], x[c.b_idx + nq]
        bb = np.einsum("ij,ij->i", B, B)
        w2 = np.einsum("ij,ij->i", Bd, Bd) / bb
        out = np.empty(self.n_state)
        out[:nq] = x[nq:]
        if c.H is None:
            # Theorem 5.1: R'' = F_R / m, B'' = F_B / J - B Xi
            xi = w2 + np.einsum("ij,ij->i", B, FB) * c.inv_J[:, 0] / bb
            acc = out[nq:].reshape(c.nc, c.d)
            np.multiply(FR, c.inv_m, out=acc[:k])
            np.multiply(FB, c.inv_J, out=acc[k:2 * k])
            acc[k:2 * k] -= xi[:, None] * B
            if c.p:  # point masses: the columns of P with Xi = 0
                np.multiply(FQ[2 * k:], c.inv_mp, out=acc[2 * k:])
            return out
        acc = self._constrained_acc(B, bb, w2, FR, FB)
        if c.p:  # H^T keeps the free directions: z'' = E^T f_p / m_p
            np.multiply(FQ[2 * k:], c.inv_mp, out=acc[2 * k:])
        out[nq:] = c.HT @ acc.ravel()  # type: ignore[operator]  # HT is set with H
        return out

    def _constrained_acc(self, B: np.ndarray, bb: np.ndarray, w2: np.ndarray,
                         FR: np.ndarray, FB: np.ndarray) -> np.ndarray:
        c = self._core
        k = c.k
        u = B / np.sqrt(bb)[:, None]
        Pfb = FB - u * np.einsum("ij,ij->i", u, FB)[:, None]
        rho = FR - c.f_over_J * Pfb + (w2 * c.f)[:, None] * B
        if c.Pi is None:
            Pr, Pu = rho, u
        elif c.Pi_diag is not None:  # axis supports: E E^T keeps the free axes
            Pr, Pu = rho * c.Pi_diag, u * c.Pi_diag
        else:
            Pr = np.einsum("kij,kj->ki", c.Pi, rho)
            Pu = np.einsum("kij,kj->ki", c.Pi, u)
        coef = c.beta * np.einsum("ij,ij->i", Pu, rho) / (
            c.alpha + c.beta * np.einsum("ij,ij->i", Pu, Pu))
        acc = np.empty((c.nc, c.d))
        r2 = acc[:k]
        np.subtract(Pr, coef[:, None] * Pu, out=r2)
        r2 /= c.alpha[:, None]
        g = FB - c.f[:, None] * r2
        g -= u * np.einsum("ij,ij->i", u, g)[:, None]
        acc[k:2 * k] = g * c.inv_J - w2[:, None] * B
        return acc

    # -------------------------------------------------------------- energy
    def energy(self, x: Any) -> Energy:
        """Kinetic, string and external-force potential energy (J); see :class:`Energy`."""
        x = self._check_state(x)
        c = self._core
        Qt, Qd = self._Q(x)
        k = c.k
        Rd, Bd, Pd = Qd[:k], Qd[k:2 * k], Qd[2 * k:]
        kin = 0.5 * float(c.m @ np.einsum("ij,ij->i", Rd, Rd)
                          + 2.0 * c.f @ np.einsum("ij,ij->i", Rd, Bd)
                          + c.J @ np.einsum("ij,ij->i", Bd, Bd)
                          + c.mp @ np.einsum("ij,ij->i", Pd, Pd))
        stretch = np.maximum(self._strings(x, False)[2], 0.0)
        pot = 0.5 * float(c.kappa @ stretch ** 2)
        grav = -float(c.gravity @ (c.m @ Qt[:k] + c.f @ Qt[k:2 * k] + c.mp @ Qt[2 * k:]))
        if c.W.any():
            N = (self.Psi @ Qt).T + self.Y
            grav -= float(np.sum(c.W * N))
        return Energy(kin, pot, grav, kin + pot + grav)

    # ---------------------------------------------------------- constraint
    def unit_error(self, x: Any) -> float:
        r""":math:`\max_j |\,\|\mathbf b_j\| - 1|`: the drift of the rod-length constraint."""
        x = self._check_state(x)
        if not self.n_rods:  # point masses only: nothing to drift
            return 0.0
        b = x[self._core.b_idx]
        return float(np.max(np.abs(np.sqrt(np.einsum("ij,ij->i", b, b)) - 1.0)))

    def project(self, x: Any) -> np.ndarray:
        r"""A copy of x with :math:`\mathbf b_j \leftarrow \mathbf b_j/\|\mathbf b_j\|` and
        :math:`\dot{\mathbf b}_j \leftarrow \mathbf P(\mathbf b_j)\dot{\mathbf b}_j`
        (5.25, 5.27); point masses untouched."""
        out = self._check_state(x).copy()
        c = self._core
        bi, bdi = c.b_idx, c.b_idx + c.nq
        b = out[bi]
        b /= np.sqrt(np.einsum("ij,ij->i", b, b))[:, None]
        bd = out[bdi]
        bd -= b * np.einsum("ij,ij->i", b, bd)[:, None]
        out[bi] = b
        out[bdi] = bd
        return out

    # ---------------------------------------------------------------- states
    def initial_state(self, nodes: Any = None, velocities: Any = None) -> np.ndarray:
        r"""The state :math:`\mathbf x_0 = (\mathbf q, \dot{\mathbf q})` of given node positions.

        Parameters
        ----------
        nodes : array_like (d, n), optional
            Node positions; default the structure's.  Every rod must keep its
            length (rigid rods) and every constrained node its constraint.
        velocities : array_like (d, n), optional
            Node velocities consistent with rigid rods
            (:math:`(\dot{\mathbf n}_e - \dot{\mathbf n}_s)^T(\mathbf n_e - \mathbf n_s) = 0`)
            and the supports; default zero.

        The point masses take their nodes' positions and velocities; the fixed
        nodes (the columns of :math:`\mathbf Y`) stay where the structure has them.
        """
        s = self.structure
        N = s.nodes if nodes is None else self._node_array("nodes", nodes)
        bars = s.bars[self.rod_bars]
        pts = self.point_nodes
        ns, ne = N[:, bars[:, 0]], N[:, bars[:, 1]]
        diff = ne - ns
        length = np.sqrt(np.einsum("ij,ij->j", diff, diff))
        bad = np.flatnonzero(np.abs(length - self.lengths) > 1e-6 * self.lengths)
        if bad.size:
            j = int(bad[0])
            raise StructureError(
                f"{s.member_label(int(self.rod_bars[j]))} is {length[j]:.9g} m long in the "
                "given nodes but the rod "
                f"is {self.lengths[j]:.9g} m: rods are rigid; give nodes that keep every bar "
                "length")
        B = diff / length
        R = ns + self.sigma * self.lengths * B
        Qt = np.vstack([R.T, B.T, N[:, pts].T])
        if velocities is None:
            Qd = np.zeros_like(Qt)
        else:
            V = self._node_array("velocities", velocities)
            vs, ve = V[:, bars[:, 0]], V[:, bars[:, 1]]
            Bd = (ve - vs) / self.lengths
            stretch = np.einsum("ij,ij->j", B, Bd)
            scale = np.sqrt(np.einsum("ij,ij->j", Bd, Bd)) + 1e-12
            bad = np.flatnonzero(np.abs(stretch) > 1e-8 * scale)
            if bad.size:
                j = int(bad[0])
                raise StructureError(
                    f"velocities stretch {s.member_label(int(self.rod_bars[j]))} (b . bdot = "
                    f"{stretch[j]:.3g} 1/s): node velocities must keep every rod length "
                    "(rigid rods)")
            Qd = np.vstack([(vs + self.sigma * (ve - vs)).T, Bd.T, V[:, pts].T])
        return self._pack(Qt, Qd, check=True)

    def _node_array(self, name: str, value: Any) -> np.ndarray:
        d, n = self.dim, self.structure.n_nodes
        try:
            a = np.array(value, dtype=float)
        except (TypeError, ValueError):
            raise StructureError(f"{name} must be a numeric array of shape ({d}, {n})") from None
        if a.shape != (d, n) or not np.all(np.isfinite(a)):
            raise StructureError(f"{name} must be a finite array of shape ({d}, {n}), one column "
                                 f"per node; got shape {a.shape}")
        return a

    def _pack(self, Qt: np.ndarray, Qd: np.ndarray, *, check: bool) -> np.ndarray:
        c = self._core
        nq = c.nq
        x = np.empty(self.n_state)
        if c.H is None:
            x[:nq] = Qt.ravel()
            x[nq:] = Qd.ravel()
            return x
        assert c.HT is not None
        full = Qt.ravel() - c.q0
        x[:nq] = c.HT @ full
        x[nq:] = c.HT @ Qd.ravel()
        if check:
            # the configuration must lie on every constraint: H H^T full = full (the rows of
            # the b_j are the identity; those of r_j and of the point masses are checked)
            back = c.H @ x[:nq] - full
            vback = c.H @ x[nq:] - Qd.ravel()
            err = np.abs(back).reshape(c.nc, c.d).max(axis=1)
            verr = np.abs(vback).reshape(c.nc, c.d).max(axis=1)
            size = max(float(self.lengths.max()) if c.k else 0.0,
                       float(c.p_scale.max()) if c.p else 0.0, 1.0)
            bad = np.flatnonzero(err > 1e-9 * size)
            vbad = np.flatnonzero(verr > 1e-9 * (np.abs(Qd).max() + 1.0))
            if bad.size or vbad.size:
                j = int(bad[0] if bad.size else vbad[0])
                what = "position" if bad.size else "velocity"
                if j < c.k:
                    con = self.constraints[j]
                    where = (f"node {con.node} (on "
                             f"{self.structure.member_label(int(self.rod_bars[j]))})")
                else:
                    node = int(self.point_nodes[j - 2 * c.k])
                    where = f"point mass {self.structure.topology.node_label(node)}"
                raise StructureError(
                    f"the {what} of {where} violates its support D r = r_bar by "
                    f"{max(err[j], verr[j]):.3g}: give nodes and velocities that keep the "
                    "supports")
        return x

    def perturbed_state(self, eps: float, *, seed: int = 0) -> np.ndarray:
        r"""The structure's state with every rod displaced at random by a relative amount eps.

        :math:`\mathbf r_j \leftarrow \mathbf r_j
        + \epsilon\ell_j\boldsymbol\Pi_j\boldsymbol\zeta_j`
        (only along the free directions of a constrained rod) and
        :math:`\mathbf b_j \leftarrow (\mathbf b_j + \epsilon\boldsymbol\zeta'_j)/\|\cdot\|`, with
        :math:`\boldsymbol\zeta, \boldsymbol\zeta'` standard normal from
        ``numpy.random.default_rng(seed)``; so every node moves by about
        :math:`\epsilon\ell_j` and every rod keeps its length.  A point mass moves by
        :math:`\epsilon\bar\ell_p\boldsymbol\zeta''_p` along its free directions, with
        :math:`\bar\ell_p` the mean length of its strings (drawn after the rods' numbers, so
        the rods move as without point masses).  Velocities zero.

        Raises
        ------
        StructureError
            For eps < 0, or so large that :math:`\epsilon\ell_j` exceeds 1e150 m
            (the squared coordinates would overflow).
        """
        eps = check_real("eps", eps, low=0.0, hint="relative size of the perturbation")
        seed = check_int("seed", seed, 0, "random seed")
        c = self._core
        scale = max(float(np.max(self.lengths, initial=0.0)),
                    float(np.max(c.p_scale, initial=0.0)) if c.p else 0.0, 1.0)
        if eps * scale > 1e150:  # the squared coordinates would overflow
            raise StructureError(f"eps = {eps:g} is out of range: it displaces the rods by about "
                                 f"{eps * scale:.3g} m; give eps <= {1e150 / scale:.3g}")
        rng = np.random.default_rng(seed)
        x0 = self.initial_state()
        Qt, _ = self._Q(x0)
        Qt = Qt.copy()
        k, d = c.k, c.d
        zr = rng.standard_normal((k, d))
        zb = rng.standard_normal((k, d))
        if c.Pi is not None:
            zr = np.einsum("kij,kj->ki", c.Pi, zr)
        Qt[:k] += eps * self.lengths[:, None] * zr
        B = Qt[k:2 * k] + eps * zb
        Qt[k:2 * k] = B / np.linalg.norm(B, axis=1)[:, None]
        if c.p:
            # (the constrained formulation's H^T in _pack keeps only the free directions)
            Qt[2 * k:] += eps * c.p_scale[:, None] * rng.standard_normal((c.p, d))
        return self._pack(Qt, np.zeros_like(Qt), check=False)

    def __repr__(self) -> str:
        s = self.structure
        points = f", point masses={self.n_points}" if self.n_points else ""
        return (f"RodModel({self.formulation}, dim={self.dim}, rods={self.n_rods}{points}, "
                f"strings={s.n_strings}, n_state={self.n_state})")


# ======================================================================== building
def _label(structure: Structure, j: int) -> str:
    return structure.member_label(j)


def _gravity_vector(gravity: Any, d: int) -> np.ndarray:
    if gravity is None or gravity is False:
        return np.zeros(d)
    if gravity is True:
        gravity = STANDARD_GRAVITY
    if np.ndim(gravity) == 0:
        g = check_real("gravity", gravity, low=0.0,
                       hint="magnitude in m/s^2, pointing along -z (-y in the plane)")
        v = np.zeros(d)
        v[-1] = -g
        return v
    try:
        v = np.array(gravity, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise StructureError(f"gravity must be None, a magnitude or a vector of {d} numbers; "
                             f"got {gravity!r}") from None
    if v.shape != (d,) or not np.all(np.isfinite(v)):
        raise StructureError(f"gravity = {gravity!r} must be a finite vector of {d} numbers "
                             f"(m/s^2) in this {d}-D structure")
    return v


def _member_data(s: Structure, defaults: str, notes: list[str], still: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Structure]:
    """(bar masses (k,), string stiffness, string rest lengths, string masses, structure).

    ``still`` marks the bars fixed at both ends (no rods: their mass is never used).  The
    string masses are the given ones (or rho A l), else the defaults (steel wires of
    DEFAULT_STRING_RADIUS, or 1 kg), NaN under ``defaults="none"``: only point masses use
    them.
    """
    k, m = s.n_bars, s.n_members
    props = s.member_properties
    length = s.lengths
    sigma = props.force_density
    kappa = props.stiffness.copy()
    l0 = props.rest_length.copy()
    mass = props.mass.copy()
    E = np.where(np.isfinite(props.youngs_modulus), props.youngs_modulus, STEEL.youngs_modulus)
    rho = np.where(np.isfinite(props.density), props.density, STEEL.density)
    radius = np.where(np.arange(m) < k, DEFAULT_BAR_RADIUS, DEFAULT_STRING_RADIUS)
    area = np.where(np.isfinite(props.area), props.area, np.pi * radius ** 2)
    bar = np.arange(m) < k

    def fail(name: str, j: int, how: str) -> StructureError:
        return StructureError(f"{name} of {_label(s, j)} is unknown; {how}, or build the model "
                              "with defaults='steel' or 'unit'")

    # bar masses: the rods' masses
    miss = bar & ~np.isfinite(mass)
    if miss.any():
        if defaults == "none":
            raise fail("mass", int(np.flatnonzero(miss)[0]), "give masses (with_mass)")
        if defaults == "steel":
            mass[miss] = (rho * area * length)[miss]
            notes.append(f"{int(miss.sum())} of {k} bars had no mass: steel rods (rho = "
                         f"{STEEL.density:g} kg/m^3) of radius {DEFAULT_BAR_RADIUS * 1e3:g} mm "
                         "where no section was given, mass rho A l")
        else:
            mass[miss] = 1.0
            notes.append(f"{int(miss.sum())} of {k} bars had no mass: 1 kg each")
    zero = np.flatnonzero(bar & ~(mass > 0) & ~np.r_[still, np.zeros(m - k, dtype=bool)])
    if zero.size:
        j = int(zero[0])
        raise StructureError(f"mass of {_label(s, j)} is {mass[j]:g} kg: a rod needs a mass > 0 "
                             "(its kinetic matrix (5.11) must be positive definite)")
    # string stiffness and rest length
    miss = ~bar & ~np.isfinite(kappa)
    if miss.any():
        if defaults == "none":
            raise fail("stiffness", int(np.flatnonzero(miss)[0]),
                       "give stiffnesses (with_stiffness)")
        if defaults == "steel":
            EA = E * area
            with np.errstate(invalid="ignore", divide="ignore"):
                guess = np.where(np.isfinite(l0), EA / l0,
                                 np.where(np.isfinite(sigma), EA / length + sigma, EA / length))
            kappa[miss] = guess[miss]
            notes.append(f"{int(miss.sum())} of {m - k} strings had no stiffness: steel "
                         f"(E = {STEEL.youngs_modulus:g} Pa) of radius "
                         f"{DEFAULT_STRING_RADIUS * 1e3:g} mm where no section was given, "
                         "kappa = E A / l0")
        else:
            kappa[miss] = 1.0
            notes.append(f"{int(miss.sum())} of {m - k} strings had no stiffness: 1 N/m each")
    miss = ~bar & ~np.isfinite(l0)
    if miss.any():
        with_sigma = miss & np.isfinite(sigma)
        l0[with_sigma] = (length * (1.0 - sigma / kappa))[with_sigma]
        l0[miss & ~with_sigma] = length[miss & ~with_sigma]
        if with_sigma.any():
            notes.append(f"{int(with_sigma.sum())} strings: rest length l0 = l (1 - gamma/kappa) "
                         "(2.7) from the structure's force densities")
        if (miss & ~with_sigma).any():
            notes.append(f"{int((miss & ~with_sigma).sum())} strings without force density or "
                         "rest length: unstressed, l0 = l")
    bad = np.flatnonzero(~bar & ~(l0 > 0))
    if bad.size:
        j = int(bad[0])
        raise StructureError(
            f"rest length of {_label(s, j)} would be {l0[j]:.6g} m: its stiffness "
            f"{kappa[j]:.6g} N/m does not exceed its force density {sigma[j]:.6g} N/m (2.7); "
            "give a stiffer string (with_stiffness) or less prestress")
    bad = np.flatnonzero(~bar & ~(kappa > 0))
    if bad.size:
        j = int(bad[0])
        raise StructureError(f"stiffness of {_label(s, j)} is {kappa[j]:.6g} N/m; strings need "
                             "a positive stiffness")
    strings_mass = np.where(np.isfinite(mass[k:]), mass[k:], 0.0)
    if np.any(strings_mass > 0):
        notes.append(f"string masses ({float(strings_mass.sum()):.6g} kg) ignored except at "
                     "point masses: strings are massless (assumption b of Chapter 5)")
    # what a point mass would get from each string (used only at nodes on no rod)
    point_share = mass[k:].copy()
    if defaults == "steel":
        point_share = np.where(np.isfinite(point_share), point_share, (rho * area * length)[k:])
    elif defaults == "unit":
        point_share = np.where(np.isfinite(point_share), point_share, 1.0)
    # bars are rigid: keep what the structure says where known, else unstressed at l
    with np.errstate(invalid="ignore", divide="ignore"):
        kb = np.where(np.isfinite(kappa[:k]) & (kappa[:k] > 0), kappa[:k],
                      (E * area / length)[:k])
        lb = np.where(np.isfinite(l0[:k]) & (l0[:k] > 0), l0[:k],
                      np.where(np.isfinite(sigma[:k]), length[:k] * (1.0 - sigma[:k] / kb),
                               length[:k]))
    lb = np.where(lb > 0, lb, length[:k])
    used = s.replace(stiffness=np.concatenate([kb, kappa[k:]]),
                     rest_length=np.concatenate([lb, l0[k:]]),
                     mass=np.concatenate([mass[:k], strings_mass]), force_density=None)
    return mass[:k].copy(), kappa[k:].copy(), l0[k:].copy(), point_share, used


def _fixed_directions(s: Structure) -> dict[int, np.ndarray]:
    """Orthonormal fixed directions (rows) of every supported node."""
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


def _complement(D: np.ndarray, d: int) -> np.ndarray:
    """Orthonormal basis E (d, d - c) of the null space of D; free axes for axis supports."""
    if D.shape[0] == 0:
        return np.eye(d)
    if all(np.count_nonzero(row) == 1 for row in D):
        fixed = {int(np.flatnonzero(row)[0]) for row in D}
        return np.eye(d)[:, [c for c in range(d) if c not in fixed]]
    _, _, Vt = np.linalg.svd(D)
    return np.ascontiguousarray(Vt[D.shape[0]:].T)


def _reference(reference: Any, k: int) -> np.ndarray | None:
    """Per-rod sigma of the free rods (None: the centre of mass)."""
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


def _with_statics_prestress(s: Structure, notes: list[str]) -> Structure:
    """The structure with the LP prestress of the statics, or unchanged with a note why not."""
    from ..statics.feasibility import prestress as lp

    result = lp(s)
    if not result.feasible:
        notes.append("no force densities or rest lengths given, and the statics finds no "
                     f"admissible prestress ({result.status}): strings unstressed, l0 = l")
        return s
    notes.append("no force densities or rest lengths given: the prestress of tenseg.prestress "
                 "(LP, largest |force density| 1 N/m, with the structure's loads and "
                 "supports) sets the rest lengths, (2.7)")
    return s.with_force_density(result.force_density)


def _class_k_message(s: Structure, per_node: np.ndarray) -> str:
    """Why the rod model refuses a class-k structure (k > 1), naming where the bars meet.

    The class-1 snelson-tower is suggested only for what it replaces: a 3-D
    class-2 tower of stacked prisms, whose bars join end to end in chains of
    equal length (no bar loops).
    """
    i = int(np.argmax(per_node))
    k = int(per_node[i])
    text = (f"the structure is class {k}: {k} bars meet at {s.topology.node_label(i)}, but the "
            "rod model of Chapter 5 takes class-1 structures only (no two bars at a node)")
    if s.dim == 3 and k == 2:
        from scipy.sparse.csgraph import connected_components

        used = np.unique(s.bars)
        index = np.full(s.n_nodes, -1, dtype=np.intp)
        index[used] = np.arange(used.size)
        pairs = index[s.bars]
        graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                              shape=(used.size, used.size))
        count, labels = connected_components(graph, directed=False)
        sizes = np.bincount(labels)
        if s.n_bars == used.size - count and np.all(sizes == sizes[0]):  # equal chains
            text += ("; for a tower of stacked prisms, simulate the class-1 snelson-tower "
                     "instead (tenseg simulate snelson-tower)")
    return text


def rod_model(structure: Structure, *, formulation: str = "auto", gravity: Any = None,
              damping: float = 0.0, reference: Any = "center",
              defaults: str = "steel", prestress: str = "auto") -> RodModel:
    r"""Build the rod model of a class-1 structure (Theorem 5.1 and (5.49)-(5.51)).

    Parameters
    ----------
    structure : Structure
        Class 1 (no two bars at a node).  Bars are rods of uniform mass (the
        structure's masses, or materials and sections, else the defaults);
        strings are massless linear springs with the structure's stiffness and
        rest length (from its elastic law: given values, E A / l0,
        l0 = l (1 - gamma/kappa) from its force densities (2.7)), slack when short.
        A supported node on a rod constrains the rod (axis supports and
        rollers); a bar with both nodes fixed (every direction) is held still;
        a node on no rod is fixed if fixed in every direction, otherwise a
        point mass of half the mass of each string that meets it (the
        structure's string masses, else the defaults), moving in its free
        directions; without mass it is an error if unsupported and held fixed
        (with a note) if partly supported.
    formulation : {"auto", "free", "constrained"}
        ``"free"``: Theorem 5.1 (every rod and point mass free, r at the centre
        of mass); ``"constrained"``: (5.49)-(5.51) for every rod; ``"auto"``:
        ``"free"`` when no rod or point mass is supported and ``reference`` is
        the centre, otherwise ``"constrained"``.
    gravity : None, bool, float or array_like (d,)
        Gravitational acceleration: a vector (m/s^2), a magnitude along -z
        (-y in the plane), or True for 9.80665 m/s^2 down.
    damping : float
        Linear string damping c >= 0 (N s/m): a taut string's tension gains
        :math:`c\,\dot\ell` (never below zero).
    reference : "center", "start", "end", float or array_like (bars,)
        :math:`\sigma` of the reference point of the free rods, one per bar
        (constrained rods use their supported node; bars held still ignore it).
    defaults : {"steel", "unit", "none"}
        Data for members that have none: ``"steel"``: bars are solid steel rods
        of radius :data:`DEFAULT_BAR_RADIUS` (mass :math:`\rho A\ell`) and strings
        steel wires of radius :data:`DEFAULT_STRING_RADIUS`
        (:math:`\kappa = EA/l^0`, and mass :math:`\rho A\ell` at point masses);
        ``"unit"``: 1 kg and 1 N/m (and 1 kg per string at point masses);
        ``"none"``: an error.  What was applied is in ``notes``.
    prestress : {"auto", "none"}
        Where the structure has neither force densities nor rest lengths:
        ``"auto"`` takes the prestress the statics finds
        (:func:`tenseg.prestress`, the LP of Sec. 2.6 with the structure's
        loads and supports, largest :math:`|\sigma|` = 1 N/m) and the rest
        lengths that give it, (2.7); ``"none"`` leaves the strings unstressed
        (:math:`l^0 = \ell`).  Without an admissible prestress the strings stay
        unstressed and ``notes`` says why.

    Returns
    -------
    RodModel

    Raises
    ------
    StructureError
        Nothing that moves (no rod, no point mass); a class-2 structure; an
        unsupported node on no rod without mass; a rod with supports at both
        nodes (unless both are fixed); a zero-mass bar; a partly supported point
        mass with ``formulation="free"``; bad options.
    """
    s = as_structure(structure)
    formulation = check_choice("formulation", formulation, _FORMULATIONS)
    defaults = check_choice("defaults", defaults, _DEFAULTS)
    prestress = check_choice("prestress", prestress, _PRESTRESS)
    early_notes: list[str] = []
    if (prestress == "auto" and s.n_strings and s.force_density is None
            and s.rest_length is None and s.class_k == 1):
        s = _with_statics_prestress(s, early_notes)
    damping = check_real("damping", damping, low=0.0, hint="string damping, N s/m")
    d, n, nb = s.dim, s.n_nodes, s.n_bars
    per_node = s.bars_per_node
    if s.class_k > 1:
        raise StructureError(_class_k_message(s, per_node))
    grav = _gravity_vector(gravity, d)
    notes: list[str] = early_notes
    fixed = _fixed_directions(s)
    all_bars = s.bars
    full = np.array([i in fixed and fixed[i].shape[0] == d for i in range(n)], dtype=bool)
    # a bar fixed at both ends cannot move: its nodes join Y and it is no rod
    still = full[all_bars[:, 0]] & full[all_bars[:, 1]]
    masses_all, kappa, l0, share, used = _member_data(s, defaults, notes, still)
    rod_bars = np.flatnonzero(~still)
    k = int(rod_bars.size)
    if still.any():
        notes.append(f"{int(still.sum())} bars fixed at both ends (e.g. "
                     f"{_label(s, int(np.flatnonzero(still)[0]))}) are held still: their nodes "
                     "are fixed (in Y) and they are no rods")
    bars = all_bars[rod_bars]
    masses = masses_all[rod_bars]
    lengths = s.bar_lengths[rod_bars].copy()
    rod_of = np.full(n, -1, dtype=np.intp)
    rod_of[bars[:, 0]] = np.arange(k)
    rod_of[bars[:, 1]] = np.arange(k)
    # nodes on no rod: fixed (Y), or point masses of half the mass of their strings
    str_ = s.strings
    known = np.isfinite(share)
    node_mass = lumped_node_masses(s, np.r_[np.zeros(nb), np.where(known, share, 0.0)])
    unknown = np.zeros(n, dtype=bool)
    unknown[str_[~known].ravel()] = True
    supported = np.zeros(n, dtype=bool)
    supported[list(fixed)] = True
    off = (rod_of < 0) & ~full                     # on no rod, not fixed in every direction
    massive = (node_mass > 0) & ~unknown
    loose = np.flatnonzero(off & ~supported & ~massive)
    if loose.size:
        i = int(loose[0])
        if unknown[i]:
            j = nb + int(np.flatnonzero(~known & (str_ == i).any(axis=1))[0])
            raise StructureError(
                f"mass of {_label(s, j)} is unknown, and {s.topology.node_label(i)} is on no "
                "rod and has no support, so it is a point mass of half the mass of its strings: "
                "give masses (with_mass), or build the model with defaults='steel' or 'unit'")
        raise StructureError(
            f"{s.topology.node_label(i)} is on no rod and has no support, and it carries no "
            f"mass (point mass m_p = {node_mass[i]:g} kg: half the mass of each string that "
            "meets it, and these are massless): give it a support (it is then fixed), give its "
            f"strings a mass (with_mass), or put it on a bar ({loose.size} such nodes)")
    held = np.flatnonzero(off & ~massive)
    if held.size:
        notes.append(f"{held.size} nodes on no rod are only partly supported and carry no mass "
                     f"(e.g. {s.topology.node_label(int(held[0]))}): they are held fixed")
    pts = np.flatnonzero(off & massive)
    p = int(pts.size)
    mp = node_mass[pts].copy()
    if p:
        at = np.isin(str_, pts).any(axis=1)
        own = at & np.isfinite(s.member_properties.mass[nb:])
        what = ("" if own.all() or not at.any() else
                f"; {int((at & ~own).sum())} of their strings had no mass: " +
                ("steel wires of radius "
                 f"{DEFAULT_STRING_RADIUS * 1e3:g} mm, rho A l" if defaults == "steel"
                 else "1 kg each"))
        notes.append(f"{p} nodes on no rod are point masses (e.g. "
                     f"{s.topology.node_label(int(pts[0]))}, {mp[0]:.6g} kg): half the mass "
                     f"of each string that meets them, {float(mp.sum()):.6g} kg in all{what}")
        if (at & ~own).any():
            sm = used.member_properties.mass.copy()
            sm[nb:][at & ~own] = share[at & ~own]
            used = used.replace(mass=sm)
    if k == 0 and p == 0:
        raise StructureError(
            "the structure has no bars (or only bars fixed at both ends) and no point masses: "
            "nothing moves; the rod model needs a bar that is free to move (each bar is a rigid "
            "rod, Chapter 5) or an unsupported node with a mass")
    p_fixed = [fixed.get(int(i), np.zeros((0, d))) for i in pts]
    p_E = [_complement(D, d) for D in p_fixed]
    p_free = np.array([E.shape[1] for E in p_E], dtype=np.intp)
    ynodes = np.flatnonzero((rod_of < 0) & ~np.isin(np.arange(n), pts))
    # constrained rods
    sup_s = np.array([int(i) in fixed for i in bars[:, 0]], dtype=bool)
    sup_e = np.array([int(i) in fixed for i in bars[:, 1]], dtype=bool)
    both = np.flatnonzero(sup_s & sup_e)
    if both.size:
        j = int(rod_bars[both[0]])
        raise StructureError(
            f"{_label(s, j)} has supports at both nodes {all_bars[j].tolist()}: a rod may be "
            "constrained at one node only (Sec. 5.4.1); fix both nodes in every direction (the "
            "bar is then held still), or support one end and hold the other with strings")
    sigma_free = _reference(reference, nb)
    if sigma_free is not None:
        sigma_free = sigma_free[rod_bars]
    constrained = sup_s | sup_e
    if formulation == "auto":
        formulation = ("free" if not constrained.any() and np.all(p_free == d)
                       and sigma_free is None else "constrained")
    if formulation == "free":
        if constrained.any():
            j = int(rod_bars[np.flatnonzero(constrained)[0]])
            raise StructureError(
                f"formulation='free' (Theorem 5.1) needs free rods, but {_label(s, j)} has a "
                "supported node; use formulation='constrained' or 'auto'")
        if np.any(p_free < d):
            i = int(pts[np.flatnonzero(p_free < d)[0]])
            raise StructureError(
                f"formulation='free' (Theorem 5.1) needs free point masses, but "
                f"{s.topology.node_label(i)} (a point mass) is partly supported; use "
                "formulation='constrained' or 'auto'")
        if sigma_free is not None and not np.all(sigma_free == 0.5):
            raise StructureError("formulation='free' (Theorem 5.1) puts r at the centre of mass: "
                                 "reference must be 'center'")
    sigma = np.full(k, 0.5) if sigma_free is None else sigma_free.copy()
    sigma[sup_s] = 0.0
    sigma[sup_e] = 1.0
    # mass moments of the uniform rods (Example 5.1)
    m = masses
    f = 0.5 * m * lengths * (1.0 - 2.0 * sigma)
    J = m * lengths ** 2 * (1.0 - 3.0 * sigma + 3.0 * sigma ** 2) / 3.0
    # configuration map (5.17), Q = [R B P]: eta of the start and end nodes, 1 at a point mass
    nc = 2 * k + p
    eta_s = -sigma * lengths
    eta_e = (1.0 - sigma) * lengths
    rows = np.concatenate([bars[:, 0], bars[:, 1], bars[:, 0], bars[:, 1], pts])
    cols = np.concatenate([np.arange(k), np.arange(k), k + np.arange(k), k + np.arange(k),
                           2 * k + np.arange(p)])
    vals = np.concatenate([np.ones(2 * k), eta_s, eta_e, np.ones(p)])
    Psi = sp.csr_matrix((vals, (rows, cols)), shape=(n, nc))
    Y = np.zeros((d, n))
    Y[:, ynodes] = s.nodes[:, ynodes]
    # constraints (5.45)-(5.48)
    cons: list[RodConstraint] = []
    for j in range(k):
        node = int(bars[j, 0]) if sup_s[j] else int(bars[j, 1]) if sup_e[j] else None
        D = fixed[node] if node is not None else np.zeros((0, d))
        rbar = D @ s.nodes[:, node] if node is not None else np.zeros(0)
        cons.append(RodConstraint(int(rod_bars[j]), node, D, rbar, D.T.copy(),
                                  _complement(D, d)))
    if formulation == "free":
        H = HT = None
        q0 = np.zeros(nc * d)
        nq = nc * d
        b_idx = (k * d + np.arange(k * d)).reshape(k, d)
        Pi = None
    else:
        pr = np.array([c.E.shape[1] for c in cons], dtype=np.intp)
        start = np.concatenate([[0], np.cumsum(pr + d)])[:k].astype(np.intp)
        nq_rods = int((pr + d).sum())
        p_start = nq_rods + np.concatenate([[0], np.cumsum(p_free)])[:p].astype(np.intp)
        nq = nq_rods + int(p_free.sum())
        # H: vec(Q^T) rows (r_j: j d + c, b_j: k d + j d + c, p_i: 2 k d + i d + c) from q
        # (z_j then b_j per rod, then z_i per point mass)
        hr, hc, hv = [], [], []
        blocks = [(j * d, int(start[j]), con.E) for j, con in enumerate(cons)]
        blocks += [((2 * k + i) * d, int(p_start[i]), p_E[i]) for i in range(p)]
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
        HT = H.T.tocsr()
        q0 = np.zeros(nc * d)
        if k:
            q0[: k * d] = np.concatenate([con.D_pinv @ con.r_bar for con in cons])
        for i, D in enumerate(p_fixed):  # D^+ r_bar of a partly supported point mass
            q0[(2 * k + i) * d:(2 * k + i + 1) * d] = D.T @ (D @ s.nodes[:, pts[i]])
        Pi = np.stack([con.E @ con.E.T for con in cons]) if k else None
        if np.all(pr == d):
            Pi = None
    Pi_diag = None
    if Pi is not None:
        diag = np.einsum("kii->ki", Pi)
        if np.array_equal(Pi, diag[:, :, None] * np.eye(d)):
            Pi_diag = diag.copy()
    # string maps and constant forces
    Cs = s.C_s
    A1 = (Cs @ Psi).tocoo()
    m_s = Cs.shape[0]
    # K_full: vec(Q^T) (row-major (2k + p, d)) -> S (d, m_s) row-major, C_S Psi on every axis
    ax = np.arange(d)[:, None]
    K_full = sp.csr_matrix(
        (np.tile(A1.data, d), ((ax * m_s + A1.row).ravel(), (A1.col * d + ax).ravel())),
        shape=(d * m_s, nc * d))
    K_full.eliminate_zeros()
    s0 = np.asarray(Cs @ Y.T).T.ravel() + K_full @ q0
    K = K_full if H is None else (K_full @ H).tocsr()
    W = np.zeros((d, n)) if s.loads is None else np.array(s.loads, dtype=float)
    FQ0m = np.asarray(Psi.T @ W.T)
    FQ0m[:k] += m[:, None] * grav
    FQ0m[k:2 * k] += f[:, None] * grav
    FQ0m[2 * k:] += mp[:, None] * grav
    FQ0 = FQ0m.ravel()
    if (W[:, ynodes] != 0).any():
        notes.append("loads on fixed nodes (on no rod) are carried by their supports")
    if damping:
        notes.append(f"linear string damping c = {damping:g} N s/m on taut strings (beyond the "
                     "book)")
    if grav.any():
        notes.append(f"gravity {grav.tolist()} m/s^2 on the rods"
                     + (" and point masses" if p else "") + " (beyond the book)")
    # the size of a point mass's neighbourhood: the mean length of its strings
    at_node = np.bincount(str_.ravel(), weights=np.repeat(s.lengths[nb:], 2), minlength=n)
    count = np.bincount(str_.ravel(), minlength=n)
    p_scale = at_node[pts] / np.maximum(count[pts], 1)
    core = _Core(
        d=d, k=k, p=p, nc=nc, nq=nq, H=H, HT=HT, q0=q0, b_idx=b_idx, m_s=m_s, K=K,
        KT=K_full.T.tocsr(), s0=s0 if s0.any() else None, kappa=kappa, l0=l0, FQ0=FQ0, m=m,
        f=f, J=J, inv_m=(1.0 / m)[:, None], inv_J=(1.0 / J)[:, None],
        f_over_J=(f / J)[:, None], alpha=m - f * f / J, beta=f * f / J, mp=mp,
        inv_mp=(1.0 / mp)[:, None], p_scale=p_scale, Pi=Pi, Pi_diag=Pi_diag, W=W,
        gravity=grav)
    if np.any(core.alpha <= 1e-12 * m):  # cannot happen for uniform rods (Example 5.1)
        j = int(rod_bars[np.flatnonzero(core.alpha <= 1e-12 * m)[0]])
        raise StructureError(f"the kinetic matrix of {_label(s, j)} is singular (Lemma 5.1)")
    for arr in (masses, lengths, sigma, grav, rod_bars, pts, mp):
        arr.flags.writeable = False
    return RodModel(
        structure=used, formulation=formulation, dim=d, n_rods=k, n_state=2 * nq,
        masses=masses, lengths=lengths, sigma=sigma, gravity=grav, damping=damping,
        notes=tuple(notes), rod_bars=rod_bars, point_nodes=pts, point_masses=mp,
        constraints=tuple(cons), Psi=Psi, Y=Y, _core=core)
