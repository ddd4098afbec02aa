r"""An independent formulation of class-1 rod dynamics, for cross-checking tenseg.dynamics.

Written from first principles, not from Chapter 5's rod coordinates: the
unknowns are the free coordinates of the *nodes* (the bar ends and any other
unsupported node), the bars are rigid through one Lagrange multiplier each,
and the equations are solved as one saddle-point (KKT) system at every call.

Coordinates.  With the free basis :math:`\mathbf T` of the supports
(orthonormal, ``d n x n_f``; built here by ``Structure.expand`` of unit
vectors), the nodes are :math:`\operatorname{vec}\mathbf N = \operatorname{vec}
\mathbf N_0 + \mathbf T\mathbf z`, so the supports hold exactly.

Mass.  A uniform bar of mass m between nodes a and b moves its point
:math:`\mu` with velocity :math:`(1-\mu)\mathbf v_a + \mu\mathbf v_b`, so its
kinetic energy is :math:`\tfrac m2\int_0^1\|(1-\mu)\mathbf v_a + \mu\mathbf
v_b\|^2 d\mu = \tfrac m6(\|\mathbf v_a\|^2 + \mathbf v_a^T\mathbf v_b +
\|\mathbf v_b\|^2)`: the consistent mass block :math:`\tfrac m6
\begin{bmatrix}2&1\\1&2\end{bmatrix}\otimes\mathbf I_d`.  Summed over bars and
projected, :math:`\mathbf M_z = \mathbf T^T\mathbf M\mathbf T` (constant).  A
point mass :math:`m_i` at node i (a node on no bar) adds :math:`m_i\mathbf I_d` to
the node's diagonal block; a bar whose two nodes are fixed has no free coordinate
and is left out.

Constraints.  :math:`c_k = \|\mathbf n_b - \mathbf n_a\|^2 - \ell_k^2 = 0`;
twice differentiated, :math:`\mathbf G\ddot{\mathbf z} = -2\|\mathbf v_b -
\mathbf v_a\|^2` with :math:`\mathbf G` the Jacobian of :math:`\mathbf c` times
:math:`\mathbf T`.

Forces.  A taut string from a to b of stiffness :math:`\kappa` and rest length
:math:`l_0` pulls a towards b with :math:`\kappa(l - l_0) + c\,\dot l` (the
damping term only while taut, never pushing), gravity puts
:math:`\tfrac m2\mathbf g` on each end of a uniform bar (its potential
:math:`-m\mathbf g^T(\mathbf n_a + \mathbf n_b)/2` is linear) and
:math:`m_i\mathbf g` on a point mass, and the
structure's loads act on their nodes; :math:`\mathbf f_z = \mathbf T^T\mathbf f`.

Equations.

.. math:: \begin{bmatrix}\mathbf M_z & \mathbf G^T\\ \mathbf G & \mathbf 0\end{bmatrix}
          \begin{bmatrix}\ddot{\mathbf z}\\ -\boldsymbol\lambda\end{bmatrix} =
          \begin{bmatrix}\mathbf f_z\\ -2\|\Delta\mathbf v\|^2\end{bmatrix}.

The class implements the methods :func:`tenseg.dynamics.simulate` needs, so
it can also be simulated by it.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from scipy.integrate import solve_ivp

from tenseg import Structure


class NodalEnergy(NamedTuple):
    kinetic: float
    strings: float
    gravity: float
    total: float


class NodalModel:
    """Node coordinates with Lagrange multipliers for the bar lengths (see the module notes).

    Parameters
    ----------
    structure : Structure
        Bars (uniform rigid rods, masses from ``member_properties``) and
        strings (stiffness and rest length from ``member_properties``).
        Every free direction of a node not on a bar needs a point mass.
    gravity : array_like (d,), optional
    damping : float
        Linear string damping c (N s/m), active only while the string is taut.
    point_masses : array_like (n,), optional
        Masses (kg) at the nodes, added to the bars' (default none).
    """

    def __init__(self, structure: Structure, *, gravity: Any = None, damping: float = 0.0,
                 point_masses: Any = None):
        s = structure
        self.structure = s
        d, n = s.nodes.shape
        nb = s.n_bars
        self.dim, self.n = d, n
        props = s.member_properties
        members = np.asarray(s.members)
        self.strings = members[nb:]
        self.point_masses = (np.zeros(n) if point_masses is None
                             else np.asarray(point_masses, dtype=float).reshape(n))
        self.kappa = np.asarray(props.stiffness[nb:], dtype=float)
        self.l0 = np.asarray(props.rest_length[nb:], dtype=float)
        for name, arr in (("mass", props.mass[:nb]), ("stiffness", self.kappa),
                          ("rest length", self.l0)):
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"the reference needs every {name}")
        self.g = np.zeros(d) if gravity is None else np.asarray(gravity, dtype=float)
        self.c = float(damping)
        self.N0 = np.array(s.nodes, dtype=float)
        loads = getattr(s, "loads", None)
        self.W = np.zeros((d, n)) if loads is None else np.array(loads, dtype=float)
        # free basis T: vec(N) (column-major, node by node) = vec(N0) + T z
        nf = s.n_free
        T = np.empty((d * n, nf))
        for j in range(nf):
            e = np.zeros(nf)
            e[j] = 1.0
            T[:, j] = np.asarray(s.expand(e)).reshape(-1, order="F")
        self.T = T
        # a bar with both nodes fixed cannot move: no constraint row (it would be zero)
        moves = np.abs(T).reshape(n, d, nf).sum(axis=(1, 2)) > 0
        keep = moves[members[:nb, 0]] | moves[members[:nb, 1]]
        self.bars = members[:nb][keep]
        self.lengths = np.asarray(s.bar_lengths, dtype=float)[keep]
        self.masses = np.asarray(props.mass[:nb], dtype=float)[keep]
        self.nf = nf
        self.n_state = 2 * nf
        M = np.zeros((d * n, d * n))
        block = np.array([[2.0, 1.0], [1.0, 2.0]])
        for (a, b), m in zip(self.bars, self.masses, strict=True):
            for p, i in enumerate((a, b)):
                for q, j in enumerate((a, b)):
                    M[i * d:(i + 1) * d, j * d:(j + 1) * d] += m / 6 * block[p, q] * np.eye(d)
        M += np.diag(np.repeat(self.point_masses, d))
        self.Mz = T.T @ M @ T
        if np.linalg.matrix_rank(self.Mz) < nf:
            raise ValueError("a free node carries no mass: fix every node that is on no bar or "
                             "give it a point mass")
        # gravity: m/2 g on each bar end
        Fg = np.zeros((d, n))
        np.add.at(Fg.T, self.bars[:, 0], 0.5 * self.masses[:, None] * self.g)
        np.add.at(Fg.T, self.bars[:, 1], 0.5 * self.masses[:, None] * self.g)
        Fg += self.g[:, None] * self.point_masses
        self.F_ext = Fg + self.W

    # ---------------------------------------------------------------- maps
    def nodes(self, x: np.ndarray) -> np.ndarray:
        return self.N0 + (self.T @ x[:self.nf]).reshape(self.dim, self.n, order="F")

    def node_velocities(self, x: np.ndarray) -> np.ndarray:
        return (self.T @ x[self.nf:]).reshape(self.dim, self.n, order="F")

    def state_from(self, nodes: Any, velocities: Any = None) -> np.ndarray:
        """The state of given node positions (d, n) and velocities (d, n)."""
        dz = self.T.T @ (np.asarray(nodes, dtype=float) - self.N0).reshape(-1, order="F")
        v = np.zeros((self.dim, self.n)) if velocities is None else np.asarray(velocities)
        return np.concatenate([dz, self.T.T @ v.reshape(-1, order="F")])

    def initial_state(self) -> np.ndarray:
        return np.zeros(self.n_state)

    def _constraints(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """c(z) (k,) and its Jacobian G (k, n_f)."""
        d = self.dim
        N = self.N0 + (self.T @ z).reshape(d, self.n, order="F")
        a, b = self.bars[:, 0], self.bars[:, 1]
        D = N[:, b] - N[:, a]
        k = len(self.bars)
        Gfull = np.zeros((k, d * self.n))
        for j in range(k):
            Gfull[j, b[j] * d:(b[j] + 1) * d] += 2 * D[:, j]
            Gfull[j, a[j] * d:(a[j] + 1) * d] -= 2 * D[:, j]
        return (D * D).sum(axis=0) - self.lengths ** 2, Gfull @ self.T

    def perturbed_state(self, eps: float, *, seed: int = 0, speed: float = 0.0) -> np.ndarray:
        """Nodes moved by random amounts of relative size eps, put back on the bar lengths
        (Gauss-Newton on c(z) = 0), and random velocities of size ``speed`` (m/s) made
        consistent with rigid bars (G zdot = 0, the M-orthogonal projection)."""
        rng = np.random.default_rng(seed)
        scale = float(np.ptp(self.N0, axis=1).max())
        z = eps * scale * rng.standard_normal(self.nf)
        for _ in range(50):
            c, G = self._constraints(z)
            if np.max(np.abs(c)) < 1e-15 * scale ** 2:
                break
            z = z - G.T @ np.linalg.solve(G @ G.T, c)
        _, G = self._constraints(z)
        v = speed * rng.standard_normal(self.nf)
        Minv_Gt = np.linalg.solve(self.Mz, G.T)
        v = v - Minv_Gt @ np.linalg.solve(G @ Minv_Gt, G @ v)
        return np.concatenate([z, v])

    # ---------------------------------------------------------------- forces
    def _strings(self, N: np.ndarray, V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, b = self.strings[:, 0], self.strings[:, 1]
        S = N[:, b] - N[:, a]
        length = np.sqrt((S * S).sum(axis=0))
        rate = ((V[:, b] - V[:, a]) * S).sum(axis=0) / length
        taut = length >= self.l0
        t = np.where(taut, self.kappa * (length - self.l0) + self.c * rate, 0.0)
        return np.maximum(t, 0.0), S / length

    def string_tensions(self, x: np.ndarray) -> np.ndarray:
        return self._strings(self.nodes(x), self.node_velocities(x))[0]

    def slack(self, x: np.ndarray) -> np.ndarray:
        N = self.nodes(x)
        S = N[:, self.strings[:, 1]] - N[:, self.strings[:, 0]]
        return np.sqrt((S * S).sum(axis=0)) < self.l0

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        nf = self.nf
        N, V = self.nodes(x), self.node_velocities(x)
        tension, u = self._strings(N, V)
        F = self.F_ext.copy()
        np.add.at(F.T, self.strings[:, 0], (tension * u).T)   # a is pulled towards b
        np.add.at(F.T, self.strings[:, 1], -(tension * u).T)
        fz = self.T.T @ F.reshape(-1, order="F")
        a, b = self.bars[:, 0], self.bars[:, 1]
        k = len(self.bars)
        _, G = self._constraints(x[:nf])
        dV = V[:, b] - V[:, a]
        K = np.block([[self.Mz, G.T], [G, np.zeros((k, k))]])
        rhs = np.concatenate([fz, -2 * (dV * dV).sum(axis=0)])
        zdd = np.linalg.solve(K, rhs)[:nf]
        return np.concatenate([x[nf:], zdd])

    # ---------------------------------------------------------------- diagnostics
    def energy(self, x: np.ndarray) -> NodalEnergy:
        zd = x[self.nf:]
        kinetic = 0.5 * float(zd @ self.Mz @ zd)
        N = self.nodes(x)
        S = N[:, self.strings[:, 1]] - N[:, self.strings[:, 0]]
        stretch = np.maximum(np.sqrt((S * S).sum(axis=0)) - self.l0, 0.0)
        strings = 0.5 * float(np.sum(self.kappa * stretch ** 2))
        mid = 0.5 * (N[:, self.bars[:, 0]] + N[:, self.bars[:, 1]])
        # the potential of gravity and of the (constant) loads W: -g.(m r_c) - sum W . N
        gravity = (-float(np.sum(self.masses * (self.g @ mid)))
                   - float(self.point_masses @ (self.g @ N)) - float(np.sum(self.W * N)))
        return NodalEnergy(kinetic, strings, gravity, kinetic + strings + gravity)

    def unit_error(self, x: np.ndarray) -> float:
        if not len(self.bars):
            return 0.0
        N = self.nodes(x)
        D = N[:, self.bars[:, 1]] - N[:, self.bars[:, 0]]
        return float(np.max(np.abs(np.sqrt((D * D).sum(axis=0)) / self.lengths - 1.0)))

    def project(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError("the reference is integrated without projection")

    def rod_coordinates(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        N = self.nodes(x)
        a, b = self.bars[:, 0], self.bars[:, 1]
        return 0.5 * (N[:, a] + N[:, b]), (N[:, b] - N[:, a]) / self.lengths

    # ---------------------------------------------------------------- integration
    def solve(self, t_end: float, x0: np.ndarray, *, t_eval: Any = None, rtol: float = 1e-12,
              atol: float = 1e-13) -> Any:
        """``solve_ivp`` (DOP853) of the reference equations; raises if it fails."""
        sol = solve_ivp(self.rhs, (0.0, t_end), x0, method="DOP853", rtol=rtol, atol=atol,
                        t_eval=t_eval)
        if not sol.success:
            raise RuntimeError(sol.message)
        return sol
