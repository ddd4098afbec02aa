r"""The state an analysis reports on: signs, load case and the response to the loads.

Facts, not words (the words are :mod:`tenseg.report.text`):

- :func:`sign_check`: which members break the tensegrity sign conditions
  (strings :math:`\sigma_k \ge 0`, bars :math:`\sigma_k \le 0`) or carry nothing;
- :func:`load_case`: whether the force densities carry the loads (``"carried"``),
  are a self-stress the loads come on top of (``"increment"``), or neither
  (``"unbalanced"``), by the equilibrium residual (2.3);
- :func:`loaded_response`: the member forces, the support reactions and the
  linearised response :math:`\mathbf K\mathbf h = \mathbf w` (Sec. 2.5.4) of that
  state;
- :func:`internal_mechanisms`: the internal mechanisms, those of isolated nodes
  counted apart.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import TensegError
from ..geometry import isolated_nodes
from ..statics.displacement import static_displacements
from ..statics.equilibrium import free_dof_residual, support_reactions
from ..structure import Structure

if TYPE_CHECKING:
    from ..statics.displacement import DisplacementResult
    from ..statics.selfstress import SelfStressResult

__all__ = ["EQUILIBRIUM_RTOL", "SIGN_RTOL", "LoadCase", "LoadedResponse", "SignCheck",
           "applied_loads", "internal_mechanisms", "load_case", "loaded_response",
           "overstressed_strings", "sign_check"]

#: A member force below this times the largest member force counts as zero (slack).
SIGN_RTOL = 1e-9

#: Force densities out of balance by more than this times the largest force are no equilibrium.
EQUILIBRIUM_RTOL = 1e-8


@dataclass(frozen=True)
class SignCheck:
    """The members that break the sign conditions, or carry nothing (labels).

    ``status`` is ``"none"`` (no force densities), ``"strict"`` (strings pull,
    bars push), ``"slack"`` (no sign wrong, some member carries nothing) or
    ``"violated"`` (strings pushing or bars pulling).
    """

    status: str
    pushed: tuple[str, ...] = ()
    pulled: tuple[str, ...] = ()
    slack: tuple[str, ...] = ()
    idle: tuple[str, ...] = ()


def sign_check(structure: Structure, sigma: np.ndarray | None) -> SignCheck:
    """Do the force densities satisfy the tensegrity sign conditions? (DESIGN sign conventions)."""
    if sigma is None:
        return SignCheck("none")
    force = sigma * structure.lengths
    tol = SIGN_RTOL * float(np.abs(force).max(initial=0.0))
    bar = structure.is_bar
    label = structure.member_label

    def named(which: np.ndarray) -> tuple[str, ...]:
        return tuple(label(int(k)) for k in np.flatnonzero(which))

    pushed, pulled = named(~bar & (force < -tol)), named(bar & (force > tol))
    slack, idle = named(~bar & (np.abs(force) <= tol)), named(bar & (np.abs(force) <= tol))
    status = "violated" if pushed or pulled else "slack" if slack or idle else "strict"
    return SignCheck(status, pushed, pulled, slack, idle)


def overstressed_strings(structure: Structure, sigma: np.ndarray | None,
                         kappa: np.ndarray) -> tuple[str, ...]:
    """Strings whose force density reaches their stiffness: no positive rest length (2.7)."""
    if sigma is None:
        return ()
    over = np.flatnonzero(~structure.is_bar & (sigma >= kappa))
    return tuple(structure.member_label(int(k)) for k in over)


def applied_loads(structure: Structure) -> tuple[np.ndarray, bool]:
    """The loads W (d, n), zero without any, and whether any is not zero."""
    loads = None if structure.loads is None else np.asarray(structure.loads, dtype=float)
    loaded = loads is not None and bool(np.any(loads))
    W = np.zeros((structure.dim, structure.n_nodes)) if loads is None else loads
    return W, loaded


@dataclass(frozen=True)
class LoadCase:
    """Which state is analysed: the loads carried by the force densities, or added to them.

    ``case`` is ``"none"`` (unloaded), ``"carried"``, ``"increment"`` or
    ``"unbalanced"``; ``residual`` the largest unbalanced force (N) of that
    state and ``relative`` it over the largest member force or load.
    """

    case: str
    residual: float
    relative: float
    loads: np.ndarray
    loaded: bool

    @property
    def in_equilibrium(self) -> bool:
        return self.relative <= EQUILIBRIUM_RTOL

    @property
    def balanced_loads(self) -> np.ndarray:
        """The loads the force densities are meant to balance (zero for a self-stress)."""
        # 0 * W, not zeros: the reactions keep the signs of zero they always had
        return self.loads if self.case in ("carried", "unbalanced") else 0 * self.loads

    @property
    def carried_loads(self) -> np.ndarray:
        """The loads the supports react to in the prestressed state."""
        return self.loads if self.case == "carried" else 0 * self.loads


def _relative_residual(structure: Structure, sigma: np.ndarray, W: np.ndarray
                       ) -> tuple[float, float]:
    r = free_dof_residual(structure, sigma, loads=W)
    worst = float(np.abs(r).max(initial=0.0))
    scale = max(float(np.abs(sigma * structure.lengths).max(initial=0.0)),
                float(np.abs(W).max(initial=0.0)))
    return worst, (worst / scale if scale > 0 else 0.0)


def load_case(structure: Structure, sigma: np.ndarray, W: np.ndarray, loaded: bool) -> LoadCase:
    """The load case of force densities ``sigma`` (zeros without prestress) under loads ``W``."""
    worst_with, rel_with = _relative_residual(structure, sigma, W)
    if not loaded:
        return LoadCase("none", worst_with, rel_with, W, loaded)
    worst_without, rel_without = _relative_residual(structure, sigma, 0 * W)
    if rel_with <= EQUILIBRIUM_RTOL:
        return LoadCase("carried", worst_with, rel_with, W, loaded)
    if rel_without <= EQUILIBRIUM_RTOL:
        return LoadCase("increment", worst_without, rel_without, W, loaded)
    return LoadCase("unbalanced", worst_with, rel_with, W, loaded)


def internal_mechanisms(structure: Structure, ss: SelfStressResult) -> tuple[int, int]:
    """Internal mechanisms without those of isolated nodes, and the number of isolated nodes."""
    lonely = isolated_nodes(structure)
    lonely_dofs = (int(np.count_nonzero(~structure.supports[:, lonely])) if not structure.rollers
                   else structure.dim * lonely.size)
    return max(int(ss.n_internal_mechanisms) - lonely_dofs, 0), int(lonely.size)


@dataclass(frozen=True)
class LoadedResponse:
    """Member forces (N), support reactions (N) and displacements of the state analysed.

    ``displacement`` is ``None`` unloaded or where the linear response cannot
    be solved (``error`` then says why); ``pushing`` names the strings that
    would push in the linearised response to loads on a self-stress.
    """

    force: np.ndarray
    reactions: np.ndarray | None
    displacement: DisplacementResult | None = None
    error: str | None = None
    pushing: tuple[str, ...] = ()


def _reactions(structure: Structure, sigma: np.ndarray, case: LoadCase) -> np.ndarray | None:
    if not structure.topology.n_fixed:
        return None
    try:
        return support_reactions(structure, sigma, loads=case.carried_loads, rtol=None)
    except TensegError:  # pragma: no cover - rtol=None does not check
        return None


def loaded_response(structure: Structure, sigma: np.ndarray, kappa: np.ndarray,
                    case: LoadCase) -> LoadedResponse:
    """The forces and reactions of the prestress, plus the response to loads on top of it.

    Loads the force densities carry (``"carried"``) leave the forces
    :math:`\\sigma_k\\ell_k`; loads on a self-stress add the linearised force
    changes :math:`\\kappa_k\\,\\delta\\ell_k` and reactions (Sec. 2.5.4).
    """
    force = sigma * structure.lengths
    reactions = _reactions(structure, sigma, case)
    if not case.loaded:
        return LoadedResponse(force, reactions)
    try:
        disp = static_displacements(structure, loads=case.loads, force_density=sigma,
                                    stiffness=kappa)
    except TensegError as exc:
        return LoadedResponse(force, reactions, error=str(exc))
    if case.case == "carried":
        return LoadedResponse(force, reactions, disp)
    force = force + np.asarray(disp.member_force_changes)
    if reactions is not None:
        reactions = reactions + np.asarray(disp.reactions)
    tol = SIGN_RTOL * float(np.abs(force).max(initial=0.0))
    pushing = np.flatnonzero(~structure.is_bar & (force < -tol))
    return LoadedResponse(force, reactions, disp,
                          pushing=tuple(structure.member_label(int(k)) for k in pushing))
