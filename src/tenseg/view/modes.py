r"""The modes the interactive view animates, and the numbers they are of.

A count of modes animates the lowest elastic modes of :math:`\mathbf K_E`
(Sec. 2.5.2): those of the stability test of an analysis report
(:func:`tenseg.report.analyze`, :attr:`AnalysisResults.stability
<tenseg.report.AnalysisResults.stability>`), the structure analysed once when
no report is given; a :class:`~tenseg.statics.modal.ModesResult` or
:class:`~tenseg.statics.stability_check.StabilityResult` animates its own.
Each is scaled so that its largest nodal displacement is
:data:`MODE_AMPLITUDE` of the structure's size.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import StructureError
from ..structure import Structure

if TYPE_CHECKING:
    from ..report import AnalysisReport

__all__ = ["MODE_AMPLITUDE", "AnimatedMode", "animated_modes", "extent", "lowest_modes",
           "modal_inputs", "scaled_modes"]

#: Largest nodal displacement of an animated mode, as a fraction of the structure's size
#: (the same as :func:`tenseg.plot.draw_displacement`).
MODE_AMPLITUDE = 0.15


def extent(N: np.ndarray) -> float:
    """The size of nodes (d, n): their largest extent along an axis (1 for a single point)."""
    return float(np.ptp(N, axis=1).max()) or 1.0


def modal_inputs(structure: Structure, report: AnalysisReport | None = None
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """Force densities, stiffnesses and loads for the modes of a structure, and their source.

    The numbers :func:`tenseg.report.analyze` (``tenseg analyze``) uses: the
    structure's own force densities (given, or by the elastic law (2.6) from
    its rest lengths), else those of the prestress LP (Sec. 2.6); its
    stiffnesses (given, or E A / l0), else a default well above the
    prestress so that every rest length stays positive (2.7).  The loads are
    those the force densities balance (zero for a self-stress).

    Parameters
    ----------
    structure : Structure
    report : AnalysisReport, optional
        The analysis of this structure whose numbers to take; analysed when
        not given.

    Returns
    -------
    sigma, kappa : numpy.ndarray, shape (m,)
    loads : numpy.ndarray, shape (d, n)
    description : str
    """
    if report is None:
        from ..report import analyze

        report = analyze(structure, n_modes=1)
    m = structure.n_members
    sigma = np.zeros(m) if report.force_density is None else \
        np.asarray(report.force_density, dtype=float)
    kappa = np.asarray(report.stiffness, dtype=float)
    carried = report.load_case == "carried" and structure.loads is not None
    loads = np.array(structure.loads) if carried else np.zeros_like(structure.nodes)
    what = (f"force densities: {report.prestress_used}, stiffness: {report.stiffness_used}, "
            "as tenseg analyze")
    return sigma, kappa, loads, what


def lowest_modes(structure: Structure, count: int, report: AnalysisReport | None
                 ) -> tuple[Any, str]:
    """The stability test with at least ``count`` lowest elastic modes, and its numbers' source.

    The report's own where it has as many modes; the structure is analysed
    once, for ``count`` modes, without a report; a report of fewer modes is
    tested again with its numbers.
    """
    from ..statics.stability_check import stability

    fresh = report is None
    if report is None:
        from ..report import analyze

        report = analyze(structure, n_modes=count)  # its stability test has these modes
    given = None if report.results is None else report.results.stability
    if given is not None and not fresh and given.lowest_elastic_eigenvalues.size < count:
        given = None  # a report of fewer modes: tested again, with its numbers, for more
    sigma, kappa, loads, what = modal_inputs(structure, report)
    if given is None:
        given = stability(structure, k=count, force_density=sigma, stiffness=kappa,
                          loads=loads)
    return given, what


@dataclass(frozen=True)
class AnimatedMode:
    """A mode as animated: its label and its shape at the displayed amplitude."""

    label: str
    shape: np.ndarray  # (d, n), scaled to its displayed amplitude


def animated_modes(structure: Structure, modes: Any, report: AnalysisReport | None = None
                   ) -> tuple[list[AnimatedMode], str]:
    """The modes to animate: (label, scaled displacement) and a line saying where they came from."""
    from ..statics.modal import ModesResult
    from ..statics.stability_check import StabilityResult

    if isinstance(modes, bool) or not isinstance(modes, int | np.integer | ModesResult
                                                 | StabilityResult):
        raise StructureError(f"modes must be a number of modes, a ModesResult or a "
                             f"StabilityResult; got {type(modes).__name__}")
    count = None
    if isinstance(modes, int | np.integer):
        if modes < 1:
            raise StructureError(f"modes = {modes} must be at least 1 (the number of lowest "
                                 "elastic modes to animate)")
        count = int(modes)
        modes, what = lowest_modes(structure, count, report)
        where = f"lowest elastic modes of K_E ({what})"
    else:
        where = "given modes"
    if isinstance(modes, StabilityResult):
        values = np.asarray(modes.lowest_elastic_eigenvalues)[:count]
        shapes = [modes.mode_shape(i) for i in range(values.size)]
        labels = [f"mode {i + 1}: ξ = {v:.4g} N/m" for i, v in enumerate(values)]
    else:
        values = np.asarray(modes.eigenvalues)
        shapes = [modes.shape(i) for i in range(values.size)]
        if modes.frequencies is not None:
            labels = [f"mode {i + 1}: f = {v:.4g} Hz" for i, v in enumerate(modes.frequencies)]
        else:
            labels = [f"mode {i + 1}: ξ = {v:.4g} N/m" for i, v in enumerate(values)]
    return scaled_modes(structure, labels, shapes), where


def scaled_modes(structure: Structure, labels: list[str], shapes: list[Any]) -> list[AnimatedMode]:
    """Each mode scaled so that its largest nodal displacement is MODE_AMPLITUDE of the size."""
    span = extent(structure.nodes)
    out = []
    for label, H in zip(labels, shapes, strict=True):
        H = np.asarray(H, dtype=float)
        if H.shape != structure.nodes.shape:
            raise StructureError(f"the modes have node shape {H.shape}, the structure "
                                 f"{structure.nodes.shape}: give modes of this structure")
        peak = float(np.abs(H).max())
        out.append(AnimatedMode(label, H * (MODE_AMPLITUDE * span / peak if peak > 0 else 0.0)))
    if not out:
        raise StructureError("there are no modes to animate")
    return out
