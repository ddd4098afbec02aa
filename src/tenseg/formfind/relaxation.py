r"""Dynamic relaxation with kinetic damping: the elastic equilibrium by pseudo-dynamics.

The structure of :mod:`tenseg.statics.nonlinear_model` (rest lengths, EA, slack
strings, elastic or rigid bars, loads, actuated rest lengths, supports) is moved by
the out-of-balance force :math:`\mathbf g` with fictitious masses, by the leapfrog
scheme with unit time step (A. S. Day, "An introduction to dynamic relaxation",
The Engineer 219 (1965); M. R. Barnes, "Form finding and analysis of tension
structures by dynamic relaxation", Int. J. Space Struct. 14 (1999) 89-104):

.. math:: \mathbf v \leftarrow \mathbf v + \mathbf M^{-1}\mathbf g(\mathbf z), \qquad
          \mathbf z \leftarrow \mathbf z + \mathbf v,

with the mass of each node half the largest absolute row sum of the tangent
stiffness over its coordinates (then :math:`\lambda_{\max}(\mathbf M^{-1}\mathbf K) \le 2 < 4` by
Gershgorin's theorem, the stability limit of the scheme).  *Kinetic damping*:
when the kinetic energy :math:`\sum m v^2` falls, its peak has just been passed;
the coordinates go back to the estimate of the peak,
:math:`\mathbf z - \tfrac32\mathbf v + \tfrac12\mathbf M^{-1}\mathbf g`, the velocities
are zeroed and the masses recomputed there.  It stops when the relative
residual is below ``tol``.

*Rigid bars* (class 1 only, each bar's nodes free or held in every direction)
are kept at their lengths by projection after every step (SHAKE): the two ends
move along the bar, inversely to their masses, and the relative velocity along it
is removed; the bar force densities are then those that balance the rest,
:math:`\sigma_k = \mathbf a_k^T\mathbf g_0/\mathbf a_k^T\mathbf a_k` (the columns
:math:`\mathbf a_k` of distinct bars do not overlap).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._progress import stage
from ..errors import StructureError
from ..statics.nonlinear_model import ElasticModel, Evaluation, elastic_model
from ..structure import Structure, as_structure
from ..validation import check_int, check_rtol
from .result import FormFindingResult

__all__ = ["MAX_MEMBER_STEPS", "STALL_PEAKS", "STEP_OVERHEAD", "check_relaxation_work",
           "dynamic_relaxation"]


class _Rigid:
    """The projection of class-1 rigid bars onto their lengths (module notes)."""

    def __init__(self, model: ElasticModel, mass: np.ndarray) -> None:
        r = model.r
        if r.has_rollers:
            raise StructureError("dynamic relaxation with rigid bars takes axis supports only")
        if int(r.topology.bars_per_node.max(initial=0)) > 1:
            raise StructureError("dynamic relaxation keeps rigid bars by projection, which "
                                 "needs a class-1 structure (no two bars at a node)")
        mem = r.members[model.rigid_index]
        sup = r.supports
        for end in (0, 1):
            part = sup[:, mem[:, end]]
            if np.any(part.any(axis=0) & ~part.all(axis=0)):
                raise StructureError("a rigid bar's node must be free or held in every "
                                     "direction for dynamic relaxation")
        self.model, self.mem = model, mem
        self.fixed = np.asarray(sup[:, mem].all(axis=0), dtype=bool)  # (m_b, 2)
        self.L = model.l0_end[model.rigid_index]
        self.update(mass)

    def update(self, mass: np.ndarray) -> None:
        """Node masses (n,) from the coordinate masses (free coordinates)."""
        full = self.model.topology.expand(mass)
        m = full.max(axis=0)
        m = np.where(m > 0, m, 1.0)
        wi = np.where(self.fixed[:, 0], 0.0, 1.0 / m[self.mem[:, 0]])
        wj = np.where(self.fixed[:, 1], 0.0, 1.0 / m[self.mem[:, 1]])
        tot = wi + wj
        self.wi, self.wj = wi / tot, wj / tot

    def project(self, z: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        topo, r = self.model.topology, self.model.r
        N = r.nodes + topo.expand(z)
        V = topo.expand(v)
        i, j = self.mem[:, 0], self.mem[:, 1]
        b = N[:, j] - N[:, i]
        ell = np.sqrt(np.einsum("ij,ij->j", b, b))
        u = b / ell
        corr = (ell - self.L) * u
        N[:, i] += self.wi * corr
        N[:, j] -= self.wj * corr
        rel = np.einsum("ij,ij->j", V[:, j] - V[:, i], u) * u
        V[:, i] += self.wi * rel
        V[:, j] -= self.wj * rel
        return topo.restrict(N - r.nodes), topo.restrict(V)

    def fit(self, z: np.ndarray, t: float) -> Evaluation:
        """The evaluation with the bar force densities that balance the rest."""
        ev0 = self.model.evaluate(z, t, np.zeros(self.mem.shape[0]))
        A = self.model.constraint_columns(ev0)[:, :self.mem.shape[0]]
        sig = (A.T @ ev0.g) / np.asarray(A.multiply(A).sum(axis=0)).ravel()
        return self.model.evaluate(z, t, sig)


def _masses(model: ElasticModel, ev: Evaluation) -> np.ndarray:
    """Half the largest absolute row sum of K over each node's coordinates: one mass per
    node, the same in every direction (a rigid bar's projection needs isotropic masses)."""
    K = model.tangent(ev)
    row = 0.5 * np.asarray(abs(K).sum(axis=1)).ravel()
    topo = model.topology
    node = topo.expand(row).max(axis=0)
    m = topo.restrict(np.broadcast_to(node, (model.r.dim, node.size)))
    return np.where(m > 0, m, max(float(m.max(initial=0.0)), 1e-300))


#: The most member-steps one dynamic relaxation may take: time steps times (members +
#: :data:`STEP_OVERHEAD`), a step costing some microseconds a member besides its fixed cost
#: of about a thousand members', so 4e9 are some minutes (the default 200,000 time steps on
#: 2 10^4 members).
MAX_MEMBER_STEPS = 4e9
#: The fixed cost of a time step, in members.
STEP_OVERHEAD = 1000
#: A run stops, stalled, when this many kinetic-energy peaks in a row have not brought the
#: residual below 0.9 of its best before them (it sits at the rounding of the structure).
STALL_PEAKS = 200


class _Stall:
    """Whether the last :data:`STALL_PEAKS` residuals of the peaks gained nothing on the
    best before them: the best before the window is kept as the window slides (a scan of
    the whole history at every peak would grow as the square of the peaks)."""

    def __init__(self) -> None:
        self.best_before = math.inf

    def __call__(self, history: list[float]) -> bool:
        if len(history) <= STALL_PEAKS:
            return False
        self.best_before = min(self.best_before, history[-STALL_PEAKS - 1])
        return min(history[-STALL_PEAKS:]) > 0.9 * self.best_before


def check_relaxation_work(members: int, steps: int) -> None:
    """Refuse a relaxation of more than :data:`MAX_MEMBER_STEPS` member-steps, before it runs.

    Raises
    ------
    ResourceLimitError
        Naming the members, the time steps and the remedy.
    """
    from ..errors import ResourceLimitError

    work = float(max(members, 0) + STEP_OVERHEAD) * float(steps)
    if work > MAX_MEMBER_STEPS:
        raise ResourceLimitError(
            f"dynamic relaxation of {members:,} members for up to {steps:,} time steps is "
            f"{work:.3g} member-steps, more than the limit of {MAX_MEMBER_STEPS:.3g}: give "
            f"fewer time steps (max_iterations, --max-iterations "
            f"{max(int(MAX_MEMBER_STEPS // (max(members, 0) + STEP_OVERHEAD)), 1):,} at most) "
            "or use the Newton method (tenseg solve, nonlinear_statics)", estimate=work,
            limit=MAX_MEMBER_STEPS)


def dynamic_relaxation(structure: Structure, *, loads: Any = None, rest_length: Any = None,
                       rigid_bars: bool = False, tol: float = 1e-10,
                       max_iterations: int = 200_000) -> FormFindingResult:
    """The elastic equilibrium under the full loads and rest lengths by dynamic relaxation.

    Parameters as for :func:`tenseg.statics.nonlinear_statics` (the state at load
    factor 1 is sought directly, with no load steps).

    Returns
    -------
    FormFindingResult
        ``method="dr"``; ``iterations`` the time steps; ``history`` the relative
        residual at every kinetic-energy peak; ``structure`` the equilibrium (nodes,
        force densities, the loads).
    """
    s = as_structure(structure)
    max_iterations = check_int("max_iterations", max_iterations, 1, "time steps")
    tol = check_rtol(tol, name="tol")
    check_relaxation_work(s.n_members, max_iterations)
    model = elastic_model(s, loads=loads, rest_length=rest_length, rigid_bars=rigid_bars)
    z, v = np.zeros(model.n_free), np.zeros(model.n_free)
    sr = np.zeros(model.rigid_index.size)
    ev = model.evaluate(z, 1.0, sr)
    mass = _masses(model, ev)
    rigid = _Rigid(model, mass) if model.rigid_index.size else None
    if rigid is not None:
        z, v = rigid.project(z, v)
        ev = model.evaluate(z, 1.0, sr)
    check = rigid.fit(z, 1.0) if rigid is not None else ev
    history, ke_prev, converged, reason, it = [check.residual], 0.0, False, "", 0
    stalled = _Stall()
    if check.residual <= tol:  # at rest already (no force moves a node: no peak would come)
        converged, reason = True, f"relative residual {check.residual:.3g} <= {tol:.3g} at rest"
    for it in range(1, 0 if converged else max_iterations + 1):
        a = ev.g / mass
        v = v + a
        z = z + v
        if rigid is not None:
            z, v = rigid.project(z, v)
        ev = model.evaluate(z, 1.0, sr)
        ke = float(mass @ (v * v))
        if ke < ke_prev:  # the peak has been passed: back to it, at rest
            z = z - 1.5 * v + 0.5 * ev.g / mass
            v[:] = 0.0
            if rigid is not None:
                z, v = rigid.project(z, v)
            ev = model.evaluate(z, 1.0, sr)
            mass = _masses(model, ev)
            if rigid is not None:
                rigid.update(mass)
            ke = 0.0
            check = rigid.fit(z, 1.0) if rigid is not None else ev
            history.append(check.residual)
            gained = np.log(history[0] / max(check.residual, tol))
            stage(f"{min(100, int(100 * gained / max(np.log(history[0] / tol), 1e-300)))}%")
            if check.residual <= tol:
                converged, reason = True, f"relative residual {check.residual:.3g} <= {tol:.3g}"
                break
            if stalled(history):
                reason = (f"stalled at relative residual {min(history):.3g} after {it} time "
                          f"steps: no gain in the last {STALL_PEAKS} kinetic-energy peaks "
                          f"(the rounding of this structure), above the tolerance {tol:.3g}")
                break
        ke_prev = ke
    if not converged and not reason:
        reason = (f"did not reach the tolerance {tol:.3g} in {max_iterations} time steps "
                  f"(relative residual {history[-1]:.3g})")
    final = rigid.fit(z, 1.0) if rigid is not None else ev
    st = s.replace(nodes=final.nodes, force_density=final.sigma, rest_length=None,
                   stiffness=None, loads=model.W if np.abs(model.W).max(initial=0) else None)
    return FormFindingResult(structure=st, method="dr", converged=converged, iterations=it,
                             residual=float(final.residual), reason=reason,
                             history=np.array(history), force_density=final.sigma)
