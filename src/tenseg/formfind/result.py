"""The result of a form-finding run (:mod:`tenseg.formfind`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..results import Result
from ..statics.nonlinear_model import relative_residual
from ..structure import Structure

__all__ = ["FormFindingResult", "relative_residual"]


@dataclass(frozen=True, eq=False)
class FormFindingResult(Result):
    r"""A shape found by the force density method, its adaptive form or dynamic relaxation.

    Attributes
    ----------
    structure : Structure
        The found shape: the nodes, the members and supports of the input, and
        the force densities that hold it in equilibrium (N/m).
    method : str
        ``"fdm"``, ``"afdm"`` or ``"dr"``.
    converged : bool
        Whether the stopping test was met (always True for the direct FDM).
    iterations : int
        Iterations made (1 for the direct FDM; time steps for dynamic relaxation).
    residual : float
        Relative equilibrium residual of the found shape: the largest
        out-of-balance force at a free coordinate over the largest member force
        or load (:func:`~tenseg.statics.nonlinear_model.relative_residual`).
    reason : str
        Why the run stopped.
    history : numpy.ndarray
        The residual after every iteration (every kinetic-energy peak for
        dynamic relaxation).
    force_density : numpy.ndarray, shape (m,)
        The force densities of the shape (N/m, tension positive, bars first).
    deficiency : int
        Rank deficiency of the force density matrix (free-standing shapes; -1
        with fixed nodes, where it does not apply).
    eigenvalues : numpy.ndarray
        The eigenvalues of the force density matrix nearest zero (N/m).
    notes : tuple of str
        Remarks (a shape not unique up to an affine map, a sign pattern changed).

    ``.plot(ax=None)`` draws the found shape and the convergence history
    (:func:`tenseg.plot.formfind.plot_form_finding`).
    """

    structure: Structure = field(repr=False)
    method: str
    converged: bool
    iterations: int
    residual: float
    reason: str
    history: np.ndarray = field(repr=False)
    force_density: np.ndarray = field(repr=False)
    deficiency: int = -1
    eigenvalues: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    notes: tuple[str, ...] = ()

    def _export(self) -> dict[str, Any]:
        return {
            "method": self.method, "converged": self.converged, "iterations": self.iterations,
            "residual": self.residual, "reason": self.reason, "history": self.history,
            "force_density": self.force_density, "deficiency": self.deficiency,
            "eigenvalues": self.eigenvalues, "nodes": self.structure.nodes,
            "notes": list(self.notes),
        }
