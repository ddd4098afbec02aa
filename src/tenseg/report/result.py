"""The analysis report: what ``tenseg analyze`` prints, and the results it is made of.

:class:`AnalysisReport` holds the numbers and verdicts of one analysis
(:func:`tenseg.report.analyze`) as plain fields, the ``--json`` output; the
results they come from, each computed once, ride along as
:class:`AnalysisResults` (``report.results``), so that the report page and the
view draw them instead of computing them again.  The text and the tables are
:mod:`tenseg.report.tables`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..geometry import GeometryWarning
from ..results import Null, Result

if TYPE_CHECKING:
    from ..statics.displacement import DisplacementResult
    from ..statics.feasibility import PrestressResult
    from ..statics.selfstress import SelfStressResult
    from ..statics.stability_check import StabilityResult
    from ..structure import Structure

__all__ = ["AnalysisReport", "AnalysisResults"]


@dataclass(frozen=True, eq=False)
class AnalysisResults:
    r"""The results an analysis is made of, each computed once.

    Not part of the report's JSON: the report's fields are read off these
    (and the force densities and stiffnesses it chose).

    Attributes
    ----------
    structure : Structure
        The structure analysed: the one given, completed by the member model
        where :func:`~tenseg.report.analyze` was given one.
    self_stress : SelfStressResult
        Rank, self-stress states and mechanisms of the equilibrium matrix
        (Sec. 2.4; counts only, ``bases=False``).
    prestress : PrestressResult or None
        The prestress LP for the loads (Secs. 2.4 and 2.6); ``None`` when it
        was not run (the structure's own force densities are analysed).
    stability : StabilityResult
        The stability test of the state analysed with its lowest elastic modes
        (Sec. 2.5.3): ``stability.mode_shape(0)`` is the lowest mode.
    displacements : DisplacementResult or None
        The linearised response :math:`\mathbf K\mathbf h = \mathbf w` to the loads
        (Sec. 2.5.4); ``None`` when unloaded or not solvable.
    """

    structure: Structure = field(repr=False)
    self_stress: SelfStressResult
    prestress: PrestressResult | None
    stability: StabilityResult
    displacements: DisplacementResult | None = None


@dataclass(frozen=True, eq=False)
class AnalysisReport(Result):
    """What ``tenseg analyze`` prints: numbers, verdicts and how they were obtained.

    ``to_dict()`` / ``to_json()`` give strict JSON (the ``--json`` output): a
    prestress margin that does not exist (the loads cannot be carried) is
    ``null``, with the prestress status and message under ``null_reasons``.
    ``.plot(ax=None)`` draws the force densities used
    (:func:`tenseg.plot.plot_report`).

    Attributes
    ----------
    name : str
        The label (file name, or the built-in name with its parameters).
    dim, nodes, bars, strings, class_k, fixed_coordinates : int
        Sizes; ``class_k`` the largest number of bars at a node.
    rank, self_stress_count, mechanism_count : int
        Rank r of the equilibrium matrix, s = m - r and the mechanisms
        (free coordinates - r), Sec. 2.4.
    rigid_mode_count, internal_mechanism_count, isolated_node_count : int
        The mechanisms split into rigid motions the supports leave free,
        internal mechanisms, and the free coordinates of isolated nodes (no
        member: counted apart, see ``warnings``); ``isolated_node_count`` is the
        number of such nodes.
    prestress_feasible, prestress_margin, prestress_message, prestress_status
        The prestress LP (is there a strictly feasible prestress?), whether or
        not its force densities are used.  The LP runs when its force densities
        are asked for (``prestress="lp"``) or the structure has none of its own;
        otherwise ``prestress_status`` is ``"not_run"``, ``prestress_feasible``
        and ``prestress_margin`` are ``None`` (JSON ``null``, the reason under
        ``null_reasons``) and the message says how to run it.
    prestress_used : str
        ``"given"`` (the structure's own), ``"lp"`` or ``"none"`` (no
        prestress: analysed unstressed).
    force_density : tuple of float or None
        The force densities used (N/m), exactly as given or computed.
    force_density_source : str
        Where they come from, in words.
    sign_status : str
        Sign check of ``force_density``: ``"strict"`` (strings pull, bars
        push), ``"slack"`` (no sign wrong, some strings slack or bars
        unloaded), ``"violated"`` (strings pushing or bars pulling) or
        ``"none"``.
    sign_message : str
        The sign check in words, naming the members.
    compressed_strings, tensioned_bars, slack_strings, unloaded_bars : tuple of str
        The members of each kind (labels).
    stiffness : tuple of float
        The member stiffnesses kappa used (N/m).
    stiffness_used : str
        ``"given"``, ``"materials"``, ``"option"`` (the ``stiffness`` argument,
        ``--stiffness``), ``"given and option"`` or ``"default"``.
    stiffness_source : str
        The same in words.
    equilibrium_residual : float
        Largest unbalanced force at a free coordinate (N) of the state analysed.
    lowest_elastic_eigenvalues : tuple of float
        Of :math:`\\mathbf K_E` (N/m), ascending.
    stiffness_verdict : str
        The test of :math:`\\mathbf K_E` alone: ``"stable"``, ``"infinitesimal
        mechanism"``, ``"unresolved"`` (the smallest eigenvalue lies within its
        error bound of the rounding level: not stable, not known to be a
        mechanism) or ``"unstable"`` (:func:`tenseg.statics.stability`).
    stiffness_margin : float or None
        The smallest elastic eigenvalue over what the computation resolves
        (error bound plus rounding level, :attr:`StabilityResult.margin
        <tenseg.statics.stability_check.StabilityResult.margin>`): above 1
        stable, below -1 unstable.
    stiffness_error_bound, stiffness_rounding_level : float or None
        The numbers behind it (N/m): the smallest elastic eigenvalue lies in
        ``[lowest - error_bound, lowest]``, and within ``rounding_level`` of 0
        it counts as zero.
    stiffness_explanation : str
        The stiffness test in one sentence, with those numbers.
    stable : bool
        A stable tensegrity equilibrium: in equilibrium, no string pushing,
        :math:`\\mathbf K_E \\succ 0` resolved (False for ``"unresolved"``).
    verdict : str
        The overall verdict in words.
    load_case : str
        ``"none"``, ``"carried"`` (the force densities balance the loads),
        ``"increment"`` (the loads come on top of a self-stress) or
        ``"unbalanced"`` (neither).
    loads : numpy.ndarray, shape (d, n), or None
        The loads W (N), ``None`` when unloaded.
    member_forces : tuple of float or None
        Member forces (N, tension positive) in the loaded state (the
        prestress alone when unloaded).
    displacements : numpy.ndarray, shape (d, n), or None
        Nodal displacements (m) under the loads, :math:`\\mathbf K\\mathbf h =
        \\mathbf w`; ``None`` when unloaded or not solvable (see
        ``displacement_message``).
    max_displacement : float or None
        Largest nodal displacement :math:`\\|\\mathbf h_i\\|` (m).
    max_displacement_node : str or None
        The node that moves most.
    displacement_message : str
        How the displacements were obtained, or why there are none.
    reactions : numpy.ndarray, shape (d, n), or None
        Support reactions (N) of the loaded state, ``None`` without supports.
    warnings : tuple of GeometryWarning
        Geometry that looks wrong (:func:`tenseg.geometry_warnings`).
    notes : tuple of str
        Everything else worth knowing.
    assumed : tuple of str
        What the member model (:class:`tenseg.member_model.MemberModel`, the
        ``members`` argument of :func:`analyze`) assumed for member data the
        structure does not give; empty without one.
    member_labels, node_labels : tuple of str
        ``"bar 0 ('b0')"``, ``"node 3"``: how the report names members and nodes.
    member_lengths : tuple of float
        Member lengths (m), bars first.
    results : AnalysisResults or None
        The results the report is made of (self-stress, prestress, stability
        with its modes, displacements), for the report page and the view; not
        in ``to_dict()``.  ``None`` for a report made without them.
    """

    name: str
    dim: int
    nodes: int
    bars: int
    strings: int
    class_k: int
    fixed_coordinates: int
    rank: int
    self_stress_count: int
    mechanism_count: int
    rigid_mode_count: int
    internal_mechanism_count: int
    isolated_node_count: int
    prestress_feasible: bool | None
    prestress_margin: float | None
    prestress_message: str
    prestress_status: str
    prestress_used: str
    force_density: tuple[float, ...] | None
    force_density_source: str
    sign_status: str
    sign_message: str
    compressed_strings: tuple[str, ...]
    tensioned_bars: tuple[str, ...]
    slack_strings: tuple[str, ...]
    unloaded_bars: tuple[str, ...]
    stiffness: tuple[float, ...]
    stiffness_used: str
    stiffness_source: str
    equilibrium_residual: float
    lowest_elastic_eigenvalues: tuple[float, ...]
    stiffness_verdict: str
    stable: bool
    verdict: str
    load_case: str
    loads: np.ndarray | None
    member_forces: tuple[float, ...] | None
    displacements: np.ndarray | None
    max_displacement: float | None
    max_displacement_node: str | None
    displacement_message: str
    reactions: np.ndarray | None
    warnings: tuple[GeometryWarning, ...] = field(default_factory=tuple)
    notes: tuple[str, ...] = field(default_factory=tuple)
    assumed: tuple[str, ...] = field(default_factory=tuple)
    member_labels: tuple[str, ...] = field(default_factory=tuple, repr=False)
    node_labels: tuple[str, ...] = field(default_factory=tuple, repr=False)
    member_lengths: tuple[float, ...] = field(default_factory=tuple, repr=False)
    stiffness_margin: float | None = None
    stiffness_error_bound: float | None = None
    stiffness_rounding_level: float | None = None
    stiffness_explanation: str = ""
    results: AnalysisResults | None = field(default=None, repr=False)

    def _export(self) -> dict[str, Any]:
        # the results are the report's sources, not its data (each has its own JSON)
        data = {name: getattr(self, name) for name in self.__dataclass_fields__
                if name != "results"}
        margin = self.prestress_margin
        why = Null(self.prestress_message if self.prestress_status == "not_run" else
                   f"{self.prestress_status}: {self.prestress_message}")
        if margin is not None and not math.isfinite(margin):
            # -inf is the LP's way of saying that no force densities carry the loads
            data["prestress_margin"] = why
        if self.prestress_feasible is None:  # the LP was not run: no verdict, no margin
            data["prestress_feasible"] = data["prestress_margin"] = why
        return data

    def to_text(self, *, max_members: int = 24, max_nodes: int = 24) -> str:
        """The report as plain text (aligned tables, no colour): what a pipe receives."""
        from .tables import plain_text

        return plain_text(self, max_members=max_members, max_nodes=max_nodes)

    def renderables(self, *, fancy: bool = True, max_members: int = 24,
                    max_nodes: int = 24) -> list[Any]:
        """The report as :mod:`rich` renderables: headings, key-value and member tables.

        ``fancy`` draws table borders and colours (a terminal); otherwise the
        tables are plain aligned columns (:meth:`to_text`).
        """
        from .tables import renderables

        return renderables(self, fancy=fancy, max_members=max_members, max_nodes=max_nodes)
