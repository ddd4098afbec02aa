"""The results of the nonlinear statics (:mod:`tenseg.statics.nonlinear`): states and paths."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..results import Result, finite_or_null
from ..structure import Structure

__all__ = ["NonlinearPath", "NonlinearState"]


@dataclass(frozen=True, eq=False)
class NonlinearState(Result):
    r"""One converged equilibrium of the elastic structure on a load path.

    Attributes
    ----------
    load_factor : float
        t: the loads are t W and the rest lengths :math:`l^0 + t\,\Delta l^0`.
    nodes, displacements : numpy.ndarray, shape (d, n)
        The equilibrium nodes and their displacement from the start (m).
    force_density : numpy.ndarray, shape (m,)
        :math:`\sigma_k` (N/m, tension positive; 0 for a slack string).
    member_forces, lengths, rest_length : numpy.ndarray, shape (m,)
        :math:`\sigma_k l_k` (N), :math:`l_k` and :math:`l^0_k` (m).
    slack_members : numpy.ndarray of int
        The strings shorter than their rest length (member indices, bars first).
    residual : float
        Relative equilibrium residual (largest out-of-balance force at a free
        coordinate over the largest member force or load; the rigid bars'
        length errors over their lengths squared, when larger).
    iterations : int
        Newton iterations of this state.
    energy : float
        Total potential :math:`\Pi` (J): the strain energy less the work of the
        loads from the start.
    lowest_eigenvalue : float
        The lowest eigenvalue of the tangent stiffness on the elastic
        displacements (N/m): of :math:`\mathbf K_E` (Sec. 2.5.2), or of K
        reduced to the displacements that keep rigid bars' lengths; ``nan``
        when not computed.
    verdict : str
        The stability verdict of :func:`tenseg.statics.stability` at this state
        (``"not computed"`` when skipped).
    structure : Structure
        The state as a structure: nodes, force densities, tangent stiffnesses
        and the loads t W.
    """

    load_factor: float
    nodes: np.ndarray
    displacements: np.ndarray
    force_density: np.ndarray
    member_forces: np.ndarray
    lengths: np.ndarray
    rest_length: np.ndarray
    slack_members: np.ndarray
    residual: float
    iterations: int
    energy: float
    lowest_eigenvalue: float
    verdict: str
    structure: Structure = field(repr=False)

    @property
    def max_displacement(self) -> float:
        """The largest nodal displacement (m)."""
        return float(np.linalg.norm(self.displacements, axis=0).max(initial=0.0))

    def _export(self) -> dict[str, Any]:
        return {
            "load_factor": self.load_factor, "nodes": self.nodes,
            "displacements": self.displacements, "force_density": self.force_density,
            "member_forces": self.member_forces, "lengths": self.lengths,
            "rest_length": self.rest_length, "slack_members": self.slack_members,
            "residual": self.residual, "iterations": self.iterations, "energy": self.energy,
            "lowest_eigenvalue": finite_or_null(self.lowest_eigenvalue, "not computed"),
            "verdict": self.verdict, "max_displacement": self.max_displacement,
        }


@dataclass(frozen=True, eq=False)
class NonlinearPath(Result):
    """The equilibrium path of :func:`tenseg.statics.nonlinear_statics`.

    Attributes
    ----------
    states : tuple of NonlinearState
        The converged states in order, the start (load factor 0) first.
    converged : bool
        Whether the path reached load factor 1 (the full load and actuation).
    reason : str
        Why it stopped ("reached the full load", or what failed).
    method : str
        ``"newton"`` (load control) or ``"arc-length"``.
    limit_point : bool
        Whether the path passed (arc length) or met (load control) a limit
        point: the load factor stopped increasing.
    limit_load_factor : float
        The largest load factor on the path before the limit point (``nan``
        without one).
    iterations : int
        Newton iterations over the whole path.
    structure : Structure
        The structure at the start.
    notes : tuple of str
    """

    states: tuple[NonlinearState, ...]
    converged: bool
    reason: str
    method: str
    limit_point: bool
    limit_load_factor: float
    iterations: int
    structure: Structure = field(repr=False)
    notes: tuple[str, ...] = ()

    @property
    def final(self) -> NonlinearState:
        """The last converged state."""
        return self.states[-1]

    @property
    def load_factor(self) -> float:
        """The load factor of the last converged state (1 when the full load was reached)."""
        return self.final.load_factor

    @property
    def load_factors(self) -> np.ndarray:
        """The load factor of every state."""
        return np.array([st.load_factor for st in self.states])

    @property
    def max_displacements(self) -> np.ndarray:
        """The largest nodal displacement of every state (m)."""
        return np.array([st.max_displacement for st in self.states])

    @property
    def energies(self) -> np.ndarray:
        """The total potential of every state (J)."""
        return np.array([st.energy for st in self.states])

    def _export(self) -> dict[str, Any]:
        f = self.final
        return {
            "converged": self.converged, "reason": self.reason, "method": self.method,
            "iterations": self.iterations, "residual": f.residual,
            "load_factor": f.load_factor, "limit_point": self.limit_point,
            # None without a limit point (no number is missing: there is none)
            "limit_load_factor": self.limit_load_factor if self.limit_point else None,
            "max_displacement": f.max_displacement,
            "slack_members": f.slack_members, "verdict": f.verdict,
            "lowest_eigenvalue": finite_or_null(f.lowest_eigenvalue, "not computed"),
            "path": {"load_factors": self.load_factors,
                     "max_displacements": self.max_displacements,
                     "energies": self.energies},
            "final": f, "notes": list(self.notes),
        }
