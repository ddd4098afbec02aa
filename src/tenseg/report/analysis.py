r"""The Chapter 2 analysis of one structure: :func:`analyze`, a composition of results.

The self-stress states, the prestress LP, the stability test with its modes
and the displacements are computed once each (:class:`AnalysisResults`); the
choices of :mod:`tenseg.report.choice` and the facts of
:mod:`tenseg.report.state` fill the report's fields, the sentences come from
:mod:`tenseg.report.text`.  The rules are in the notes of :mod:`tenseg.report`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from ..geometry import GeometryWarning, geometry_warnings
from ..statics.feasibility import prestress as run_prestress
from ..statics.selfstress import self_stress
from ..statics.stability_check import stability
from ..structure import Structure, as_structure
from . import text
from .choice import (
    ForceDensityChoice,
    MemberData,
    StiffnessChoice,
    apply_members,
    check_stiffness_option,
    choose_force_density,
    choose_stiffness,
    lp_wanted,
    model_stiffness,
)
from .result import AnalysisReport, AnalysisResults
from .state import (
    LoadCase,
    LoadedResponse,
    applied_loads,
    internal_mechanisms,
    load_case,
    loaded_response,
    overstressed_strings,
    sign_check,
)

if TYPE_CHECKING:
    from ..member_model import MemberModel

__all__ = ["analyze"]


def analyze(structure: Structure, *, name: str = "structure", n_modes: int = 6,
            prestress: str | None = None, stiffness: float | None = None,
            members: MemberModel | None = None,
            progress: Callable[[str], None] | None = None) -> AnalysisReport:
    r"""Run the Chapter 2 analysis of a structure (see the notes of :mod:`tenseg.report`).

    Parameters
    ----------
    structure : Structure
    name : str
        Label for the report.
    n_modes : int
        How many of the lowest elastic eigenvalues to report.
    prestress : {"given", "lp"}, optional
        Whose force densities to analyse: the structure's own (``"given"``,
        the default when it has some) or the prestress LP's (``"lp"``, the
        default otherwise).  The LP runs only for ``"lp"``: with the
        structure's own force densities the report's prestress fields say it
        was not run (``prestress_status == "not_run"``, no verdict, no margin).
    stiffness : float, optional
        Axial stiffness :math:`\kappa` (N/m, (2.6)) for every member without
        one.
    members : MemberModel, optional
        The member model for the data the structure does not give (materials,
        sections, the prestress level; :mod:`tenseg.member_model`), as every
        command uses it (:data:`~tenseg.member_model.DEFAULT_MEMBERS`).  It is
        applied to the force densities chosen by ``prestress``; the report's
        ``assumed`` says what it filled in.  Without it (the default) the
        structure is analysed with its own data only, and the stiffness rule
        above.
    progress : callable, optional
        Called with the name of each stage as it starts (the command line
        shows them as a progress bar): ``"geometry"``, ``"self-stress"``,
        ``"prestress"`` (when the LP runs), ``"stiffness"``, ``"modes"``,
        ``"stability"`` and ``"loads"``.

    Returns
    -------
    AnalysisReport

    Raises
    ------
    StructureError
        ``prestress="given"`` for a structure without force densities, an
        unknown ``prestress``, or a stiffness that is not a positive number.
    """
    as_structure(structure)
    stiffness = check_stiffness_option(stiffness)
    stage = progress if progress is not None else (lambda what: None)
    stage("geometry")
    warnings = geometry_warnings(structure)
    stage("self-stress")
    ss = self_stress(structure, bases=False)
    W, loaded = applied_loads(structure)
    ps = None
    if lp_wanted(structure, prestress):  # asked for, or no force densities of its own
        stage("prestress")
        ps = run_prestress(structure, loads=W)
    fd = choose_force_density(structure, prestress, ps)
    model = apply_members(structure, members, fd.sigma)
    analysed, sigma = model.structure, model.force_density
    kappa = model_stiffness(choose_stiffness(analysed, stiffness, sigma), members,
                            model.own_stiffness)
    sigma_eval = np.zeros(analysed.n_members) if sigma is None else sigma
    case = load_case(analysed, sigma_eval, W, loaded)
    st = stability(analysed, k=n_modes, force_density=sigma_eval, stiffness=kappa.kappa,
                   loads=case.balanced_loads, progress=stage)
    stage("loads")
    response = loaded_response(analysed, sigma_eval, kappa.kappa, case)
    results = AnalysisResults(analysed, ss, ps, st, response.displacement)
    return _report(name, results, fd, model, kappa, case, response, warnings)


def _finite(value: float) -> float | None:
    """A finite float, else None (the report's numbers are strict JSON)."""
    return float(value) if math.isfinite(value) else None


def _largest(s: Structure, H: np.ndarray | None) -> tuple[float | None, str | None]:
    """The largest nodal displacement and its node (None without displacements)."""
    if H is None:
        return None, None
    norms = np.linalg.norm(H, axis=0)
    i = int(np.argmax(norms)) if norms.size else 0
    return (float(norms[i]) if norms.size else 0.0), s.topology.node_label(i)


def _report(name: str, results: AnalysisResults, fd: ForceDensityChoice, model: MemberData,
            kappa: StiffnessChoice, case: LoadCase, response: LoadedResponse,
            warnings: tuple[GeometryWarning, ...]) -> AnalysisReport:
    """The report of the results: their numbers, and the words of :mod:`tenseg.report.text`."""
    s, ss, ps, st = results.structure, results.self_stress, results.prestress, results.stability
    sigma = model.force_density
    signs = sign_check(s, sigma)
    internal, lonely = internal_mechanisms(s, ss)
    disp = response.displacement
    H = None if disp is None else np.array(disp.displacements)
    largest, node = _largest(s, H)
    label = s.topology.node_label
    return AnalysisReport(
        name=name, dim=s.dim, nodes=s.n_nodes, bars=s.n_bars, strings=s.n_strings,
        class_k=s.class_k, fixed_coordinates=int(s.topology.n_fixed),
        rank=int(ss.rank), self_stress_count=int(ss.n_self_stress),
        mechanism_count=int(ss.n_mechanisms), rigid_mode_count=int(ss.n_rigid_modes),
        internal_mechanism_count=internal, isolated_node_count=lonely,
        prestress_feasible=None if ps is None else bool(ps.feasible),
        prestress_margin=None if ps is None else float(ps.margin),
        prestress_message=text.LP_NOT_RUN if ps is None else str(ps.message),
        prestress_status="not_run" if ps is None else str(ps.status),
        prestress_used=fd.used,
        force_density=None if sigma is None else tuple(float(v) for v in sigma),
        force_density_source=text.force_density_source(fd, case.loaded, model.scale),
        sign_status=signs.status, sign_message=text.sign_message(signs),
        compressed_strings=signs.pushed, tensioned_bars=signs.pulled,
        slack_strings=signs.slack, unloaded_bars=signs.idle,
        stiffness=tuple(float(v) for v in kappa.kappa), stiffness_used=kappa.used,
        stiffness_source=text.stiffness_source(kappa),
        equilibrium_residual=float(case.residual),
        lowest_elastic_eigenvalues=tuple(float(v) for v in st.lowest_elastic_eigenvalues),
        stiffness_verdict=str(st.verdict), stiffness_margin=_finite(st.margin),
        stiffness_error_bound=_finite(st.error_bound),
        stiffness_rounding_level=_finite(st.rounding_level),
        stiffness_explanation=st.explanation,
        stable=bool(st.stable) and case.in_equilibrium and not signs.pushed,
        verdict=text.verdict(signs, case, st), load_case=case.case,
        loads=case.loads if case.loaded else None,
        member_forces=(tuple(float(v) for v in response.force)
                       if (sigma is not None or case.loaded) else None),
        displacements=H, max_displacement=largest, max_displacement_node=node,
        displacement_message=text.displacement_message(case, response),
        reactions=response.reactions, warnings=warnings,
        notes=text.notes(fd=fd, stiffness=kappa,
                         overstressed=overstressed_strings(s, sigma, kappa.kappa), st=st, ss=ss,
                         case=case, response=response),
        assumed=model.assumed,
        member_labels=tuple(s.member_label(k) for k in range(s.n_members)),
        node_labels=tuple(label(i) for i in range(s.n_nodes)),
        member_lengths=tuple(float(v) for v in s.lengths), results=results)
