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

The model is built in named stages, each a module of its own:
:mod:`~tenseg.dynamics.classify` (rod ends, point masses and fixed nodes; the
class-1 check), :mod:`~tenseg.dynamics.constraints` (the fixed directions,
:math:`\mathbf D`, :math:`\mathbf E` and :math:`\mathbf H` of (5.45)-(5.48)),
:mod:`~tenseg.dynamics.maps` (:math:`\boldsymbol\Psi`, :math:`\mathbf Y` of (5.17)
and the string map of (5.18)), :mod:`~tenseg.dynamics.forces` (stiffness, rest
length and mass of the members, prestress, gravity, the constant part of (5.21));
:mod:`~tenseg.dynamics.equations` evaluates the right-hand side.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import StructureError
from ..structure import Structure, as_structure
from ..validation import check_choice, check_int, check_real
from .classify import NodeRoles, check_class_1, classify, held_still
from .constraints import Constraints, RodConstraint, constrain, coordinate_map, fixed_directions
from .equations import Equations, Evaluation
from .forces import DEFAULT_BAR_RADIUS as DEFAULT_BAR_RADIUS
from .forces import DEFAULT_STRING_RADIUS as DEFAULT_STRING_RADIUS
from .forces import STANDARD_GRAVITY as STANDARD_GRAVITY
from .forces import (
    MemberData,
    constant_forces,
    force_notes,
    gravity_vector,
    member_data,
    with_statics_prestress,
)
from .maps import node_map, point_scale, string_map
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

_FORMULATIONS = ("auto", "free", "constrained")
_DEFAULTS = ("steel", "unit", "none")
_PRESTRESS = ("auto", "none")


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
    _core: Equations = field(repr=False)

    # ------------------------------------------------------------------ data
    @property
    def equations(self) -> Equations:
        """The precomputed arrays of the right-hand side (:class:`Equations`, frozen): what
        the numpy reference evaluates and :mod:`tenseg.dynamics.packed` packs for the
        compiled core."""
        return self._core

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
        return self._core.check_state(x)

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

    def string_tensions(self, x: Any) -> np.ndarray:
        r"""String forces :math:`\gamma_i\|\mathbf s_i\|` (N), >= 0, 0 when slack (5.18)-(5.20)."""
        return self._core.strings(self._check_state(x), True)[3]

    def string_lengths(self, x: Any) -> np.ndarray:
        r""":math:`\|\mathbf s_i\|` (m), shape (m_s,)."""
        return self._core.strings(self._check_state(x), False)[1]

    def slack(self, x: Any) -> np.ndarray:
        r"""True for the strings shorter than their rest length, :math:`\|\mathbf s_i\| < l^0_i`."""
        return np.asarray(self._core.strings(self._check_state(x), False)[2] < 0.0)

    def evaluation(self) -> Evaluation:
        """A right-hand side for one run, which keeps what its last evaluation found.

        Integrators step its ``rhs`` (the same numbers as :meth:`rhs`) and read its
        ``last_slack()``, the slack flags of the state of the last evaluation: after
        the first stage of a step, those of the step's start state, without
        evaluating the strings again.  The model itself keeps nothing of an evaluation.
        """
        return Evaluation(self, self._core)

    def generalized_forces(self, x: Any) -> np.ndarray:
        r""":math:`\mathbf F_{\mathbf Q} = [\mathbf F_{\mathbf R}\ \mathbf F_{\mathbf B}\
        \mathbf F_{\mathbf P}]` (5.21), (5.35) with loads, gravity and damping, shape
        (d, 2k + p); :math:`\mathbf F_{\mathbf P}` are the forces on the point masses."""
        FQ = self._core.forces(self._check_state(x))
        return FQ.reshape(self._core.nc, self.dim).T.copy()

    def coordinate_forces(self, x: Any) -> np.ndarray:
        r"""The generalized forces :math:`\mathbf f_{\mathbf q}` on q, shape (n_q,) (5.43).

        :math:`\mathbf f_{\mathbf q} = \boldsymbol\Phi^T(\mathbf w + \mathbf f)`
        (book line 3871): :math:`\operatorname{vec}\mathbf F_{\mathbf Q}` for the free
        formulation, :math:`(\mathbf E_j^T\mathbf f_{\mathbf r_j}, \mathbf f_{\mathbf b_j})`
        per rod for the constrained one (gravity included).
        """
        FQ = self._core.forces(self._check_state(x))
        c = self._core
        return FQ if c.HT is None else np.asarray(c.HT @ FQ)

    # ----------------------------------------------------------------- rhs
    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        r"""The state derivative :math:`\dot{\mathbf x} = (\dot{\mathbf q}, \ddot{\mathbf q})`.

        ``t`` is unused (the model is autonomous); it is there for the
        integrators' ``f(t, x)`` signature.  Free: (5.37) with (5.40);
        constrained: (5.49)-(5.51) solved per rod (module notes); a point mass
        has :math:`\ddot{\mathbf p} = \mathbf f_{\mathbf p}/m_p` (restricted to its free
        directions).
        """
        return self._core.rhs(x)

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
        stretch = np.maximum(self._core.strings(x, False)[2], 0.0)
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
def _assemble(s: Structure, used: Structure, roles: NodeRoles, con: Constraints,
              data: MemberData, grav: np.ndarray, damping: float,
              notes: list[str]) -> RodModel:
    r"""The map and forces stages, and the model: :math:`\boldsymbol\Psi`, :math:`\mathbf Y`
    (5.17), :math:`\mathbf H` (5.42), the string map (5.18), the mass moments of the
    uniform rods (Example 5.1) and the constant generalized forces (5.21).

    Raises
    ------
    StructureError
        A rod whose kinetic matrix is singular (Lemma 5.1; not for uniform rods).
    """
    d, rod_bars, pts, mp = s.dim, roles.rod_bars, roles.points, roles.point_masses
    k, p = int(rod_bars.size), int(pts.size)
    masses = data.bar_mass[rod_bars]
    lengths = s.bar_lengths[rod_bars].copy()
    sigma = con.sigma
    # mass moments of the uniform rods (Example 5.1)
    m = masses
    f = 0.5 * m * lengths * (1.0 - 2.0 * sigma)
    J = m * lengths ** 2 * (1.0 - 3.0 * sigma + 3.0 * sigma ** 2) / 3.0
    Psi, Y = node_map(s, roles, sigma, lengths)
    coords = coordinate_map(con, pts, s.nodes, d)
    smap = string_map(s.C_s, Psi, Y, coords)
    W = np.zeros((d, s.n_nodes)) if s.loads is None else np.array(s.loads, dtype=float)
    FQ0 = constant_forces(Psi, W, m, f, mp, grav)
    force_notes(W, roles.fixed_nodes, damping, grav, p, notes)
    core = Equations(
        d=d, k=k, p=p, nc=2 * k + p, nq=coords.nq, H=coords.H, HT=coords.HT, q0=coords.q0,
        b_idx=coords.b_idx, m_s=s.C_s.shape[0], K=smap.K, KT=smap.KT, s0=smap.s0,
        kappa=data.kappa, l0=data.l0, damping=damping, FQ0=FQ0, m=m, f=f, J=J,
        inv_m=(1.0 / m)[:, None], inv_J=(1.0 / J)[:, None], f_over_J=(f / J)[:, None],
        alpha=m - f * f / J, beta=f * f / J, mp=mp, inv_mp=(1.0 / mp)[:, None],
        p_scale=point_scale(s, pts), Pi=coords.Pi, Pi_diag=coords.Pi_diag, W=W, gravity=grav)
    if np.any(core.alpha <= 1e-12 * m):  # cannot happen for uniform rods (Example 5.1)
        j = int(rod_bars[np.flatnonzero(core.alpha <= 1e-12 * m)[0]])
        raise StructureError(f"the kinetic matrix of {s.member_label(j)} is singular "
                             "(Lemma 5.1)")
    for arr in (masses, lengths, sigma, grav, rod_bars, pts, mp):
        arr.flags.writeable = False
    return RodModel(
        structure=used, formulation=con.formulation, dim=d, n_rods=k, n_state=2 * coords.nq,
        masses=masses, lengths=lengths, sigma=sigma, gravity=grav, damping=damping,
        notes=tuple(notes), rod_bars=rod_bars, point_nodes=pts, point_masses=mp,
        constraints=con.rods, Psi=Psi, Y=Y, _core=core)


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
    notes: list[str] = []
    if prestress == "auto":
        s = with_statics_prestress(s, notes)
    damping = check_real("damping", damping, low=0.0, hint="string damping, N s/m")
    check_class_1(s)
    grav = gravity_vector(gravity, s.dim)
    # forces and classify: the member data, then the rods, point masses and fixed nodes
    fixed = fixed_directions(s)
    full, still = held_still(s, fixed)
    # the member data from the structure's resolved arrays (built once, shared with statics)
    res = s.resolved()
    props = res.properties
    data = member_data(props, res.lengths, res.n_bars, still, defaults, res.member_label, notes)
    used = s.replace(stiffness=data.stiffness, rest_length=data.rest_length, mass=data.mass,
                     force_density=None)
    roles = classify(s, fixed, full, still, data, props.mass, defaults, notes)
    if roles.defaulted.any():  # the point masses' strings take the default masses
        sm = used.resolved().mass.copy()
        sm[s.n_bars:][roles.defaulted] = data.point_share[roles.defaulted]
        used = used.replace(mass=sm)
    # constrain: the supports of the rods and point masses, (5.45)-(5.48)
    con = constrain(s, roles, fixed, formulation, reference)
    return _assemble(s, used, roles, con, data, grav, damping, notes)
