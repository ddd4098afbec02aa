r"""The elastic problem of large displacements: member law, residual, tangent, energy.

Member k (bars first) of axial rigidity :math:`EA_k` and rest length :math:`l^0_k`
carries, at the length :math:`l_k = \|\mathbf m_k\|`, the force
:math:`t_k = EA_k(l_k - l^0_k)/l^0_k` (the linear law of Sec. 2.3 with
:math:`\kappa_k = EA_k/l^0_k`), so the force density is (2.6)

.. math:: \sigma_k = \kappa_k\,(1 - l^0_k/l_k),

and a string shorter than its rest length is *slack*: :math:`\sigma_k = 0`
(Sec. 2.3).  Bars are either elastic (the same law, in tension or compression)
or *rigid*: then :math:`l_k` stays at the bar's length :math:`L_k` and
:math:`\sigma_k` is an unknown of the problem, the multiplier of the constraint
:math:`c_k = \tfrac12(\|\mathbf m_k\|^2 - L_k^2) = 0` (the rods of Chapter 5).
:math:`EA_k = \kappa_k l^0_k` is kept when a rest length is actuated, so
:math:`\kappa_k = EA_k/l^0_k` follows the new rest length (as in TsgFEM and
MusclePy).

*Residual.*  With the loads :math:`\mathbf W` at load factor t, the out-of-balance
force on the free coordinates (Sec. 2.6) is

.. math:: \mathbf g = \mathbf T^T\operatorname{vec}(t\mathbf W - \mathbf N\mathbf C^T
          \boldsymbol\Sigma\mathbf C)

(:math:`\mathbf T` the free basis of the supports).  Its derivative is minus the
tangent stiffness of Sec. 2.5, :math:`\mathbf K = \sum_k \mathbf d_k\mathbf d_k^T
\otimes\mathbf L_k`, :math:`\mathbf L_k = \sigma_k(\mathbf I - \mathbf u_k\mathbf u_k^T)
+ \kappa_k\mathbf u_k\mathbf u_k^T` (material plus geometric part; a slack string
adds nothing, a rigid bar :math:`\sigma_k\mathbf I`, its multiplier's share).

*Energy.*  :math:`\Pi = \sum_{k\ \mathrm{taut,\ elastic}} \tfrac12\kappa_k(l_k - l^0_k)^2
- t\,\mathbf w^T(\mathbf n - \mathbf n_0)`; :math:`\mathbf g = -\partial\Pi/\partial\mathbf z`.

*Rigid motions.*  When the supports leave rigid motions :math:`\mathbf B_R` (of the
initial configuration), the displacement is held orthogonal to them,
:math:`\mathbf B_R^T\mathbf z = \mathbf 0`, and the part :math:`\mathbf B_R^T\mathbf g` of the
residual is carried by the constraint (it is zero when the loads stay
self-equilibrated); the first Newton step is then the saddle-point system of
:func:`~tenseg.statics.displacement.static_displacements`.

*The Newton system* on :math:`(\Delta\mathbf z, \delta\boldsymbol\sigma_b, \boldsymbol\mu)`:

.. math::

    \begin{bmatrix}\mathbf K & \mathbf A_b & \mathbf B_R\\ \mathbf A_b^T & \mathbf 0 &
    \mathbf 0\\ \mathbf B_R^T & \mathbf 0 & \mathbf 0\end{bmatrix}
    \begin{bmatrix}\Delta\mathbf z\\ \delta\boldsymbol\sigma_b\\ \boldsymbol\mu\end{bmatrix}
    = \begin{bmatrix}\mathbf g\\ -\mathbf c\\ \mathbf 0\end{bmatrix},

with :math:`\mathbf A_b` the columns of the equilibrium matrix of the rigid bars
(:math:`\mathbf d_k\otimes\mathbf m_k`, the gradient of :math:`c_k`), factored by
SuperLU.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

from ..errors import SolverError, StructureError
from ..kernels import (
    StiffnessPattern,
    assemble_blocks,
    internal_forces,
    member_lengths,
    member_vectors,
    stiffness_blocks,
    stiffness_pattern,
)
from ..resolved import ResolvedStructure
from ..structure import Structure, as_structure
from .displacement import _loads as checked_loads
from .displacement import _resultant_message
from .rigid import rigid_motions

__all__ = ["ElasticModel", "Evaluation", "elastic_model", "relative_residual"]

# Amplification ||K|| ||dz|| / ||g|| beyond which the tangent counts as singular.
_MAX_AMPLIFICATION = 1e13


def relative_residual(r: ResolvedStructure, sigma: np.ndarray, W: np.ndarray) -> float:
    """Largest out-of-balance force at a free coordinate over the largest member force or
    load (0 when both vanish): the relative equilibrium residual of the form-finding and
    nonlinear results, the measure of :class:`~tenseg.statics.StabilityResult`."""
    from .stability_check import _equilibrium_residual

    return _equilibrium_residual(r, sigma, W)


@dataclass(eq=False)
class Evaluation:
    """The member law at one configuration (see :meth:`ElasticModel.evaluate`)."""

    z: np.ndarray  # free coordinates of the displacement
    t: float  # load factor
    nodes: np.ndarray  # (d, n)
    lengths: np.ndarray  # (m,)
    directions: np.ndarray  # (d, m)
    rest_length: np.ndarray  # (m,), the current (actuated) rest lengths
    sigma: np.ndarray  # (m,) force densities
    kappa: np.ndarray  # (m,) tangent axial stiffness (0 slack, 0 rigid)
    slack: np.ndarray  # (m,) bool
    g: np.ndarray  # free residual (along the rigid motions projected out)
    c: np.ndarray  # rigid bar constraints (m_b,) or (0,)
    energy: float
    residual: float  # relative residual (and constraint) measure
    rigid_load: float  # |B_R^T g| over the force scale


class ElasticModel:
    """The elastic problem of one structure under one load case (module notes).

    Built by :func:`elastic_model`; holds the initial configuration, the rest
    lengths (start and target of an actuation), the axial rigidities, the loads
    and the constraint data.  :meth:`evaluate` gives the member law at a
    configuration, :meth:`tangent` the stiffness, :meth:`solve` the Newton system.
    """

    def __init__(self, structure: Structure, W: np.ndarray, l0_start: np.ndarray,
                 l0_end: np.ndarray, EA: np.ndarray, rigid: np.ndarray) -> None:
        r = structure.resolved()
        self.structure = structure
        self.r, self.W, self.EA, self.rigid = r, W, EA, rigid
        self.l0_start, self.l0_end = l0_start, l0_end
        self.topology = r.topology
        self.n_free = r.n_free
        self.w = r.topology.restrict(W)
        self.BR = rigid_motions(r)
        self.rigid_index = np.flatnonzero(rigid)
        self._pattern = None if r.has_rollers else stiffness_pattern(
            r.members, r.n_nodes, r.dim, r.free_dofs if r.supports.any() else None)
        self._full: StiffnessPattern | None = None
        self.sigma_rigid0 = np.where(np.isfinite(r.force_density), r.force_density,
                                     0.0)[self.rigid_index]

    # ------------------------------------------------------------------ the law
    def rest_lengths(self, t: float) -> np.ndarray:
        """The rest lengths at load factor t (linear between start and end)."""
        return self.l0_start + t * (self.l0_end - self.l0_start)

    def evaluate(self, z: np.ndarray, t: float, sigma_rigid: np.ndarray | None = None
                 ) -> Evaluation:
        """The member law, residual and energy at the free displacement ``z``."""
        r = self.r
        N = r.nodes + self.topology.expand(z)
        M = member_vectors(N, r.members)
        ell = member_lengths(M)
        if np.any(ell <= 0) or not np.all(np.isfinite(ell)):
            raise SolverError(f"a member reached zero length at load factor {t:.6g}: the "
                              "structure collapsed (the load is beyond what it can carry)")
        l0 = self.rest_lengths(t)
        kappa = self.EA / l0
        sigma = kappa * (1.0 - l0 / ell)
        slack = ~r.is_bar & (sigma < 0)
        sigma[slack] = 0.0
        kappa = np.where(slack, 0.0, kappa)
        c = np.zeros(0)
        if self.rigid_index.size:
            sr = self.sigma_rigid0 if sigma_rigid is None else sigma_rigid
            sigma[self.rigid_index] = sr
            kappa[self.rigid_index] = 0.0
            c = 0.5 * (ell[self.rigid_index] ** 2 - l0[self.rigid_index] ** 2)
        elastic = ~slack & ~self.rigid
        energy = 0.5 * float(np.sum(kappa[elastic] * (ell[elastic] - l0[elastic]) ** 2))
        energy -= t * float(self.w @ z)
        F = internal_forces(N, r.members, sigma)  # -N C^T Sigma C
        g = self.topology.restrict(t * self.W + F)
        rigid_part = self.BR.T @ g if self.BR.shape[1] else np.zeros(0)
        if rigid_part.size:
            g = g - self.BR @ rigid_part
        scale = max(float(np.abs(sigma * ell).max(initial=0.0)),
                    float(np.abs(t * self.w).max(initial=0.0)), 1e-300)
        res = float(np.abs(g).max(initial=0.0)) / scale
        if c.size:
            res = max(res, float(np.abs(c / l0[self.rigid_index] ** 2).max()))
        return Evaluation(z=z, t=t, nodes=N, lengths=ell, directions=M / ell, rest_length=l0,
                          sigma=sigma, kappa=kappa, slack=slack, g=g, c=c, energy=energy,
                          residual=res, rigid_load=float(np.abs(rigid_part).max(initial=0.0))
                          / scale)

    # -------------------------------------------------------------- the tangent
    def tangent(self, ev: Evaluation) -> sp.csr_matrix:
        """The tangent stiffness K on the free coordinates (module notes)."""
        L = stiffness_blocks(ev.directions, ev.sigma, ev.kappa - ev.sigma)
        if self.rigid_index.size:
            # a rigid bar: sigma I (its axial stiffness is the constraint's)
            L[self.rigid_index] = stiffness_blocks(
                ev.directions[:, self.rigid_index], ev.sigma[self.rigid_index],
                np.zeros(self.rigid_index.size))
        if self._pattern is not None:
            return assemble_blocks(self._pattern, L)
        if self._full is None:
            self._full = stiffness_pattern(self.r.members, self.r.n_nodes, self.r.dim)
        return self.topology.restrict_matrix(assemble_blocks(self._full, L))

    def constraint_columns(self, ev: Evaluation) -> sp.csc_matrix:
        """[A_b, B_R] on the free coordinates: the rigid bars' gradients, the rigid motions."""
        cols = []
        if self.rigid_index.size:
            r = self.r
            mem = r.members[self.rigid_index]
            V = ev.directions[:, self.rigid_index] * ev.lengths[self.rigid_index]
            k = np.arange(self.rigid_index.size)
            rows, vals = [], []
            for c in range(r.dim):
                for node, sign in ((mem[:, 1], 1.0), (mem[:, 0], -1.0)):
                    rows.append(r.dim * node + c)
                    vals.append(sign * V[c])
            A = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows),
                                                      np.tile(k, 2 * r.dim))),
                              shape=(r.dim * r.n_nodes, k.size))
            cols.append(self.topology.restrict_rows(A))
        if self.BR.shape[1]:
            cols.append(sp.csr_matrix(self.BR))
        return sp.hstack(cols, format="csc") if cols else sp.csc_matrix((self.n_free, 0))

    def factor(self, ev: Evaluation) -> tuple[Any, sp.csc_matrix, float]:
        """SuperLU of the Newton system's matrix at ``ev``, its constraints, and ||K||."""
        K = self.tangent(ev)
        G = self.constraint_columns(ev)
        A = K.tocsc() if G.shape[1] == 0 else sp.bmat([[K, G], [G.T, None]], format="csc")
        scale = float(abs(K).sum(axis=1).max()) if K.shape[0] else 0.0
        try:
            lu = spla.splu(A)
        except RuntimeError:
            raise SolverError(self.singular_message(ev)) from None
        return lu, G, scale

    @staticmethod
    def determinant_sign(lu: Any) -> int:
        r"""The sign of the determinant of the factored Newton matrix (+1 or -1).

        From SuperLU's :math:`\mathbf P_r\mathbf A\mathbf P_c = \mathbf L\mathbf U` (L with
        a unit diagonal): the signs of U's diagonal and the parities of the two
        permutations.  It changes where an eigenvalue of the (reduced) tangent
        crosses zero: a limit or bifurcation point between two states.
        """
        neg = int(np.count_nonzero(lu.U.diagonal() < 0))
        return -1 if (neg + _parity(lu.perm_r) + _parity(lu.perm_c)) % 2 else 1

    def rounding_floor(self, ev: Evaluation) -> float:
        r"""The relative residual that the rounding of the coordinates alone leaves at ``ev``.

        A member's length is known to :math:`\varepsilon\max|x|` (a difference of
        coordinates of that size), so its force to :math:`\kappa\varepsilon\max|x|`
        with :math:`\kappa = EA/l_0`; over the force scale of the residual, the floor
        below which no iteration can go (stiff members, little prestress, coordinates far
        from the origin).  Rigid bars add the rounding of their length constraint,
        :math:`\varepsilon\max|x|/l_0`.
        """
        eps = float(np.finfo(float).eps)
        X = float(np.abs(ev.nodes).max(initial=0.0))
        scale = max(float(np.abs(ev.sigma * ev.lengths).max(initial=0.0)),
                    float(np.abs(ev.t * self.w).max(initial=0.0)), 1e-300)
        floor = eps * X * float(np.abs(ev.kappa).max(initial=0.0)) / scale
        if self.rigid_index.size:
            floor = max(floor, eps * X / float(ev.rest_length[self.rigid_index].min()))
        return floor

    def singular_message(self, ev: Evaluation) -> str:
        """The message for a singular tangent: a mechanism under this load."""
        slack = int(np.count_nonzero(ev.slack))
        strings = int(np.count_nonzero(~self.r.is_bar))
        if strings and slack == strings:
            return (f"every string is slack at load factor {ev.t:.6g}: the bars alone are a "
                    "mechanism and carry no load; add prestress (shorter rest lengths) or "
                    "reduce the load")
        why = f" ({slack} strings slack)" if slack else ""
        return (f"the tangent stiffness is singular at load factor {ev.t:.6g}{why}: the "
                "structure is a mechanism under this load; add prestress, members or supports "
                "(tenseg.statics.stability names the mode)")

    def solve(self, lu: Any, G: sp.csc_matrix, scale: float, rhs: np.ndarray,
              c: np.ndarray, ev: Evaluation) -> tuple[np.ndarray, np.ndarray]:
        """(dz, d sigma_rigid) of the Newton system with right-hand side ``rhs``, ``-c``."""
        nb = self.rigid_index.size
        b = rhs if G.shape[1] == 0 else np.concatenate([rhs, -c, np.zeros(G.shape[1] - nb)])
        x = lu.solve(b)
        dz = x[:self.n_free]
        norm = float(np.linalg.norm(b))
        if not np.all(np.isfinite(x)) or (norm > 0 and scale * np.linalg.norm(dz)
                                          > _MAX_AMPLIFICATION * norm):
            raise SolverError(self.singular_message(ev))
        return dz, x[self.n_free:self.n_free + nb]

    def load_derivative(self, ev: Evaluation) -> tuple[np.ndarray, np.ndarray]:
        """(dg/dt, dc/dt) at ``ev``: the load and the actuation of the rest lengths."""
        dl0 = self.l0_end - self.l0_start
        r = self.r
        dsig = np.where(ev.slack | self.rigid, 0.0, -self.EA / ev.rest_length ** 2 * dl0)
        dF = internal_forces(ev.nodes, r.members, dsig)
        dg = self.topology.restrict(self.W + dF)
        if self.BR.shape[1]:
            dg = dg - self.BR @ (self.BR.T @ dg)
        dc = -(ev.rest_length * dl0)[self.rigid_index]
        return dg, dc


def _parity(perm: np.ndarray) -> int:
    """0 for an even permutation, 1 for an odd one (n minus the number of cycles).

    The cycles are the weakly connected components of the graph i -> perm[i]
    (SciPy's csgraph, linear in n; a Python loop over the nodes cost a fifth of a
    SuperLU factorisation of a 10^4-member tower: benchmarks/bench_formfind.py).
    """
    perm = np.asarray(perm, dtype=np.intp)
    n = perm.size
    if n == 0:
        return 0
    graph = sp.csr_matrix((np.ones(n, dtype=np.int8), (np.arange(n), perm)), shape=(n, n))
    cycles, _ = connected_components(graph, directed=True, connection="weak")
    return int(n - cycles) % 2


def _rest_and_rigidity(r: ResolvedStructure, rest_length: Any, rigid: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(l0 at the start, l0 at the end, EA) with one clear message for what is missing.

    A rigid bar needs neither: its length is its rest length, its EA is not used."""
    kappa = np.where(rigid, 1.0, r.stiffness)
    l0 = np.where(rigid, r.lengths, r.rest_length)
    bad = np.flatnonzero(~np.isfinite(kappa) | ~np.isfinite(l0))
    if bad.size:
        k = int(bad[0])
        what = "stiffness" if not np.isfinite(kappa[k]) else "rest length"
        raise StructureError(
            f"{r.member_label(k)} has no {what}: the elastic problem needs the stiffness and "
            "the rest length of every member; give stiffnesses (with_stiffness, or materials "
            "and sections) and rest lengths or force densities (2.7)")
    bad = np.flatnonzero((l0 <= 0) | (kappa <= 0))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{r.member_label(k)} has rest length {l0[k]:.6g} m and stiffness "
                             f"{kappa[k]:.6g} N/m: both must be positive for the elastic law "
                             "(a force density at or above the stiffness gives l0 <= 0, (2.7))")
    EA = kappa * l0
    if rest_length is None:
        return l0, l0.copy(), EA
    target = np.asarray(rest_length, dtype=float).ravel()
    if target.shape != l0.shape or not np.all(np.isfinite(target)) or np.any(target <= 0):
        raise StructureError(f"rest_length must give one positive finite length (m) per member "
                             f"({l0.size}, bars first)")
    return l0, target, EA


def elastic_model(structure: Structure, *, loads: Any = None, rest_length: Any = None,
                  rigid_bars: bool = False) -> ElasticModel:
    """The elastic problem of ``structure`` (module notes).

    Parameters
    ----------
    structure : Structure
        With stiffnesses and rest lengths (given, or by the elastic law from the
        force densities (2.7)); its nodes are the start of the path.
    loads : array_like, shape (d, n), optional
        The full load W (N) reached at load factor 1; default the structure's,
        else none.
    rest_length : array_like, shape (m,), optional
        The rest lengths reached at load factor 1 (actuation); default unchanged.
    rigid_bars : bool
        Bars keep their lengths (rigid rods) instead of following the law.

    Raises
    ------
    StructureError
        Missing stiffness or rest length, bad loads, loads doing work on a free
        rigid motion.
    """
    s = as_structure(structure)
    r = s.resolved()
    W = np.zeros((r.dim, r.n_nodes)) if loads is None and r.loads is None else \
        checked_loads(r, loads)
    rigid = r.is_bar.copy() if rigid_bars else np.zeros(r.n_members, dtype=bool)
    l0, l1, EA = _rest_and_rigidity(r, rest_length, rigid)
    if rigid_bars and rest_length is not None:
        # a rigid bar whose rest length is not actuated keeps its length
        same = np.isclose(l1, r.rest_length, rtol=0.0, atol=0.0) | ~np.isfinite(r.rest_length)
        l1 = np.where(rigid & same, r.lengths, l1)
    model = ElasticModel(s, W, l0, l1, EA, rigid)
    BR = model.BR
    w = model.w
    if BR.shape[1] and float(np.linalg.norm(BR.T @ w)) > 1e-10 * max(
            float(np.linalg.norm(w)), 1e-300):
        raise StructureError(_resultant_message(r.nodes, r.topology.expand(w), BR.shape[1]))
    return model
