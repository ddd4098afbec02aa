"""Figures of result objects (matplotlib, imported only when drawing).

Every result's ``.plot(...)`` calls :func:`plot_result`, which picks the
function for its class; each function can also be called directly.  All of
them take an optional matplotlib ``ax`` (a new figure is made without one) and
return the axes they drew on.

============================  ====================================================
result                        figure
============================  ====================================================
``SelfStressResult``          :func:`plot_self_stress`: singular values, or a mechanism
``PrestressResult``           :func:`plot_prestress`: force density of each member
``StabilityResult``           :func:`plot_stability`: an elastic mode on the structure
``ModesResult``               :func:`plot_modes`: spectrum, or a mode on the structure
``DisplacementResult``        :func:`plot_displacements`: displaced shape
``CondensationResult``        :func:`plot_condensation`: entries of ``K_e``
``VolumeResult``              :func:`plot_volume`: volume of each member
``Class1Partition``           :func:`plot_class1_partition`: pattern of ``[C_s1 C_s2]``
``Class1Residuals``           :func:`plot_class1_residuals`: residual at each bar end
``VibrationResult``           :func:`plot_vibration`: frequencies, or a mode shape
``AnalysisReport``            :func:`plot_report`: force densities and the verdict
``ComplexityCurve``           :func:`plot_complexity`: mu_n over n, the optimum marked
``DesignResult``              :func:`plot_design`: its complexity curve
``SizingResult``              :func:`plot_sizing`: mass of each member
``MemberForces``              :func:`plot_member_forces`: force of each member
``DesignCheck``               :func:`plot_design_check`: closed form and numerical mass
``MichellGeometry``           :func:`plot_michell_geometry`: nodes, spirals and conjugates
``MichellForces``             :func:`plot_michell_forces`: the truss coloured by force
``MichellSigns``              :func:`plot_michell_signs`: sign of every member force
``MichellOptimum``            :func:`plot_michell_optimum`: J'_q* over q and its limit
``SimulationRun``             :func:`plot_simulation_run`: energies at the start and the end
``SimulationResult``          :func:`tenseg.plot.dynamics.plot_simulation`: energy, nodes, ...
``FormFindingResult``         :func:`tenseg.plot.formfind.plot_form_finding`: the found shape
``NonlinearState``            :func:`tenseg.plot.formfind.plot_nonlinear_state`: one state
``NonlinearPath``             :func:`tenseg.plot.formfind.plot_nonlinear_path`: load-displacement
``BatchResult``               :func:`plot_batch`: each copy's largest motion over its parameter
============================  ====================================================

Mode and displacement figures (:func:`tenseg.plot.modes.draw_mode`) draw the
undeformed structure faintly, the displaced one on top, and state the
magnification in the legend.  The dispatch goes by type
(:func:`functools.singledispatch`, as scikit-fem draws its meshes): this module
imports the result classes, below it in the layers, so that a renamed class
fails at import.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import singledispatch
from typing import Any

import numpy as np

from .._colors import BAR_COLOR, STRING_COLOR
from ..control.rest_length import RestLengths
from ..control.result import ControlResult
from ..control.sequence import ControlSequence
from ..design.michell import MichellForces, MichellGeometry, MichellOptimum, MichellSigns
from ..design.result import DesignResult
from ..design.sizing import SizingResult
from ..design.verification import DesignCheck
from ..dynamics.batch import BatchResult
from ..dynamics.result import SimulationResult
from ..dynamics.run import SimulationRun
from ..errors import StructureError
from ..formfind.result import FormFindingResult
from ..formulas.complexity import ComplexityCurve
from ..geometry import GeometryWarning
from ..report import AnalysisReport
from ..statics.class1 import Class1Partition, Class1Residuals
from ..statics.condensation import CondensationResult
from ..statics.displacement import DisplacementResult
from ..statics.feasibility import PrestressResult
from ..statics.forces import MemberForces
from ..statics.modal import ModesResult
from ..statics.nonlinear_result import NonlinearPath, NonlinearState
from ..statics.selfstress import SelfStressResult
from ..statics.stability_check import StabilityResult
from ..statics.vibration import VibrationResult
from ..statics.volume import VolumeResult
from ..structure import Structure
from .control import plot_control_result
from .dynamics import plot_simulation
from .formfind import plot_form_finding, plot_nonlinear_path, plot_nonlinear_state
from .modes import draw_mode
from .structure import draw, draw_displacement

__all__ = [
    "has_plot",
    "plot_batch",
    "plot_class1_partition",
    "plot_class1_residuals",
    "plot_complexity",
    "plot_condensation",
    "plot_design",
    "plot_design_check",
    "plot_displacements",
    "plot_member_forces",
    "plot_michell_forces",
    "plot_michell_geometry",
    "plot_michell_optimum",
    "plot_michell_signs",
    "plot_modes",
    "plot_prestress",
    "plot_report",
    "plot_result",
    "plot_self_stress",
    "plot_simulation_run",
    "plot_sizing",
    "plot_stability",
    "plot_vibration",
    "plot_volume",
    "result_projection",
]


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    from .._optional import require

    # lazily: tenseg itself never needs matplotlib
    plt = require("matplotlib.pyplot", "plot", "tenseg.plot")

    _, ax = plt.subplots(figsize=(6.4, 4.2))
    return ax


def _no_data(ax: Any, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes)
    ax.set_xticks([])
    ax.set_yticks([])


def _integer_ticks(ax: Any) -> None:
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))


def _member_bars(ax: Any, values: np.ndarray, is_bar: np.ndarray, ylabel: str) -> None:
    """One bar per member, bars in the bar colour and strings in the string colour."""
    idx = np.arange(values.size)
    ax.bar(idx[is_bar], values[is_bar], color=BAR_COLOR, label="bars")
    ax.bar(idx[~is_bar], values[~is_bar], color=STRING_COLOR, label="strings")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("member (bars first)")
    ax.set_ylabel(ylabel)
    ax.legend()


def plot_self_stress(result: SelfStressResult, ax: Any = None, *, mechanism: int | None = None,
                     structure: Structure | None = None, scale: float | None = None) -> Any:
    r"""Singular values against the rank tolerance, or a mechanism drawn on the structure.

    Without ``mechanism``: the singular values of the normalised equilibrium
    matrix (log scale), those at or below the tolerance (the null space)
    as crosses, the others as dots, the tolerance dashed.

    With ``mechanism=j`` and the ``structure`` the result came from: the
    structure displaced along the j-th basis vector of the mechanisms
    (:math:`\mathbf A^T\mathbf u = \mathbf 0`, Sec. 2.4), scale stated.

    Raises
    ------
    StructureError
        For ``mechanism`` without ``structure``, a structure of another size,
        a result computed with ``bases=False``, or an index out of range.
    """
    if mechanism is not None:
        if structure is None:
            raise StructureError("a mechanism is drawn on its structure: pass "
                                 "plot(mechanism=j, structure=s) with the structure given to "
                                 "self_stress")
        if result.mechanisms is None:
            raise StructureError("this result has no mechanism basis (computed with "
                                 "bases=False); call self_stress(s) to draw a mechanism")
        if structure.n_free != result.mechanisms.shape[0]:
            raise StructureError(f"the structure has {structure.n_free} free coordinates, the "
                                 f"mechanisms {result.mechanisms.shape[0]}: pass the structure "
                                 "given to self_stress")
        k = result.mechanisms.shape[1]
        if not isinstance(mechanism, int | np.integer) or not -k <= int(mechanism) < k:
            raise StructureError(f"mechanism index {mechanism!r} out of range; the result has "
                                 f"{k} mechanisms")
        j = int(mechanism)
        return draw_mode(structure, result.mechanisms[:, j], ax, scale=scale,
                         title=f"mechanism {j} of {k} ({result.n_rigid_modes} rigid)")
    ax = _axes(ax)
    s = np.asarray(result.singular_values, dtype=float)
    sv = np.maximum(s, np.finfo(float).tiny)  # exact zeros must show on a log axis
    zero = s <= result.tolerance
    idx = np.arange(sv.size)
    ax.semilogy(idx[~zero], sv[~zero], ".", label="nonzero")
    ax.semilogy(idx[zero], sv[zero], "x", label="zero (null space)")
    ax.axhline(max(result.tolerance, np.finfo(float).tiny), color="k", ls="--", lw=0.8,
               label="tolerance")
    ax.set_xlabel("index (ascending)")
    ax.set_ylabel("singular value of the normalised equilibrium matrix")
    ax.set_title(f"{result.method}: rank {result.rank}, s = {result.n_self_stress}, "
                 f"k = {result.n_mechanisms}")
    ax.legend()
    return ax


def plot_prestress(result: PrestressResult, ax: Any = None) -> Any:
    """Force density of every member, bars (dark red) then strings (blue), N/m.

    Without an LP solution (status ``"infeasible"``/``"solver_failed"``) the
    axes say so instead.
    """
    ax = _axes(ax)
    x = np.asarray(result.force_density, dtype=float)
    if np.all(np.isfinite(x)):
        _member_bars(ax, x, np.asarray(result.is_bar, dtype=bool),
                     "force density sigma (N/m, tension > 0)")
        ax.set_title(f"{result.status}: margin {result.margin:.3g}")
    else:
        _no_data(ax, "no force densities: the LP has no solution")
        ax.set_title(f"{result.status}")
    return ax


def plot_stability(result: StabilityResult, i: int = 0, *, ax: Any = None,
                   scale: float | None = None) -> Any:
    """The structure displaced along its ``i``-th lowest elastic mode (``draw_mode``)."""
    H = result.mode_shape(i)
    xi = float(result.lowest_elastic_eigenvalues[i])
    return draw_mode(result.structure, H, ax, scale=scale,
                     title=f"{result.verdict}: elastic mode {i}, xi = {xi:.4g}")


def plot_modes(result: ModesResult, i: int | None = None, *, ax: Any = None,
               scale: float | None = None) -> Any:
    """The spectrum (``i=None``) or the structure displaced along mode ``i``.

    Raises
    ------
    StructureError
        For ``i`` given when the modes came from a bare matrix (no structure to draw).
    """
    if i is None:
        ax = _axes(ax)
        ax.plot(np.arange(len(result)), result.eigenvalues, "o", label="eigenvalue")
        ax.axhline(0.0, color="k", lw=0.6)
        _integer_ticks(ax)
        ax.set_xlabel("mode (ascending)")
        ax.set_ylabel("eigenvalue of K (N/m)")
        ax.set_title(f"{len(result)} modes ({result.method})")
        return ax
    if result.structure is None:
        raise StructureError("these modes came from a matrix, not a structure: there is no "
                             "shape to draw; plot() without a mode index shows the spectrum")
    return draw_mode(result.structure, result.shape(i), ax, scale=scale,
                     title=f"mode {i}: xi = {float(result.eigenvalues[i]):.4g}")


def plot_displacements(result: DisplacementResult, *, ax: Any = None,
                       scale: float | None = None) -> Any:
    """The structure faintly and its displaced shape on top (see ``draw_displacement``)."""
    peak = float(np.abs(result.displacements).max(initial=0.0))
    return draw_displacement(result.structure, result.displacements, ax, scale=scale,
                             title=f"static displacements (largest {peak:.3g} m)")


def plot_geometry_warning(warning: Any, ax: Any = None) -> Any:
    """The structure faintly, with the nodes and members a geometry warning names marked.

    ``warning`` is a :class:`tenseg.geometry.GeometryWarning` from
    :func:`tenseg.geometry_warnings` (it carries its structure).
    """
    structure = warning.structure
    if structure is None:
        raise TypeError("this GeometryWarning carries no structure; take it from "
                        "tenseg.geometry_warnings(structure) to draw it")
    ax = draw(structure, ax, title=f"{warning.kind}", alpha=0.25, show_loads=False,
              legend=False)
    N = structure.nodes
    if warning.members:
        pairs = structure.members[list(warning.members)]
        for i, j in pairs:
            ax.plot(*N[:, [i, j]], color="#d62728", linewidth=3.5, zorder=5)
    if warning.nodes:
        idx = list(warning.nodes)
        ax.plot(*N[:, idx], linestyle="none", marker="o", markersize=9, markerfacecolor="none",
                markeredgecolor="#d62728", markeredgewidth=2, zorder=6)
    return ax


def plot_condensation(result: CondensationResult, ax: Any = None) -> Any:
    """The entries of the condensed stiffness ``K_e`` as an image with a colour bar (N/m)."""
    ax = _axes(ax)
    K = np.asarray(result.K_e, dtype=float)
    peak = float(np.abs(K).max(initial=0.0)) or 1.0
    im = ax.imshow(K, cmap="RdBu_r", vmin=-peak, vmax=peak, interpolation="nearest")
    ax.figure.colorbar(im, ax=ax, label="N/m")
    ax.set_xlabel("external coordinate")
    ax.set_ylabel("external coordinate")
    ax.set_title(f"condensed stiffness K_e ({K.shape[0]} x {K.shape[1]}, {result.method})")
    return ax


def plot_volume(result: VolumeResult, ax: Any = None) -> Any:
    """Volume of every member sized to yield (m^3), bars then strings."""
    ax = _axes(ax)
    _member_bars(ax, np.asarray(result.member_volumes, dtype=float),
                 np.asarray(result.is_bar, dtype=bool), "member volume (m^3)")
    ax.set_title(f"V = {result.volume:.4g} m^3 (bars {result.bar_volume:.4g}, "
                 f"strings {result.string_volume:.4g})")
    return ax


def plot_class1_partition(result: Class1Partition, ax: Any = None) -> Any:
    """Sparsity pattern of ``[C_s1 C_s2]``: strings against bar start and end nodes."""
    import scipy.sparse as sp

    ax = _axes(ax)
    C = sp.hstack([result.C_s1, result.C_s2]).tocsr()
    ax.spy(C, markersize=4, aspect="auto")
    mb = result.C_s1.shape[1]
    ax.axvline(mb - 0.5, color="k", lw=0.8)
    ax.set_xlabel(f"bar start nodes (0..{mb - 1}) | bar end nodes ({mb}..{2 * mb - 1})")
    ax.set_ylabel("string")
    ax.set_title("class-1 string connectivity [C_S1 C_S2]")
    return ax


def plot_class1_residuals(result: Class1Residuals, ax: Any = None) -> Any:
    """Norm of the two class-1 equilibrium residuals at every bar (N), log scale."""
    ax = _axes(ax)
    start = np.linalg.norm(result.start, axis=0)
    end = np.linalg.norm(result.end, axis=0)
    idx = np.arange(start.size)
    tiny = np.finfo(float).tiny  # exact zeros must show on a log axis
    ax.semilogy(idx, np.maximum(start, tiny), "o", label="start node")
    ax.semilogy(idx, np.maximum(end, tiny), "x", label="end node")
    _integer_ticks(ax)
    ax.set_xlabel("bar")
    ax.set_ylabel("|residual| (N)")
    ax.set_title(f"class-1 equilibrium residuals (largest entry {result.max_abs:.3g} N)")
    ax.legend()
    return ax


def plot_vibration(result: VibrationResult, i: int | None = None, *, ax: Any = None,
                   scale: float | None = None) -> Any:
    """Natural frequencies (``i=None``, Hz, negative for negative omega^2) or mode ``i``'s shape.

    ``result`` is a ``VibrationResult`` (:func:`tenseg.statics.vibration.natural_frequencies`).
    """
    if i is None:
        ax = _axes(ax)
        ax.plot(np.arange(len(result.frequencies)), result.frequencies, "o", label="frequency")
        ax.axhline(0.0, color="k", lw=0.6)
        _integer_ticks(ax)
        ax.set_xlabel("mode (ascending)")
        ax.set_ylabel("natural frequency f (Hz)")
        ax.set_title(f"{len(result.frequencies)} natural frequencies ({result.mass} mass)")
        return ax
    return draw_mode(result.structure, result.shape(i), ax, scale=scale,
                     title=f"mode {i}: f = {float(result.frequencies[i]):.4g} Hz")


def plot_report(report: AnalysisReport, ax: Any = None) -> Any:
    """The force densities the analysis used, bars then strings, titled with the verdict."""
    ax = _axes(ax)
    if report.force_density is not None:
        x = np.asarray(report.force_density, dtype=float)
        _member_bars(ax, x, np.arange(x.size) < report.bars,
                     "force density sigma (N/m, tension > 0)")
    else:
        _no_data(ax, "no force densities: analysed without prestress")
    # The LP's margin belongs to its own normalisation, not to the (scaled) densities drawn.
    prestress = ("prestress LP not run" if report.prestress_feasible is None else
                 "feasible prestress" if report.prestress_feasible else
                 "no strictly feasible prestress")
    ax.set_title(f"{report.name}: {report.verdict}, {prestress}")
    return ax


def plot_complexity(curve: ComplexityCurve, ax: Any = None, *, label: str | None = None,
                    marker: str = "o", color: Any = None) -> Any:
    """Mass ratio mu_n over the complexity n; the optimum as a square, the limit dashed.

    Several curves can share one axes (pass ``ax`` and ``label``), as in the
    book's Figs. 3.8 and 3.16.
    """
    ax = _axes(ax)
    (line,) = ax.plot(curve.n, curve.mass_ratio, marker=marker, ms=3, lw=1.2, color=color,
                      label=label or f"mu_n {curve.formula}".strip())
    ax.plot([curve.optimal_n], [curve.optimal_mass_ratio], "s", ms=8, mfc="none",
            color=line.get_color(),
            label=f"optimum n* = {curve.optimal_n}, mu = {curve.optimal_mass_ratio:.4g}")
    if curve.limit_n is not None and curve.limit_n < int(curve.n[-1]):
        ax.axvline(curve.limit_n + 0.5, ls="--", color=line.get_color(), lw=0.8,
                   label=f"limit n <= {curve.limit_n}" + (
                       f" ({curve.limit_reason.split(':')[0][:40]})" if curve.limit_reason
                       else ""))
    _integer_ticks(ax)
    ax.set_xlabel("complexity n")
    ax.set_ylabel("mass ratio mu_n")
    ax.legend(fontsize=8)
    return ax


def plot_design(result: DesignResult, ax: Any = None) -> Any:
    """The design's complexity curve, titled with the family and the chosen n."""
    if result.curve is None:
        ax = _axes(ax)
        _no_data(ax, f"{result.family}: mass ratio {result.mass_ratio:.4g} (no complexity curve)")
        return ax
    ax = plot_complexity(result.curve, ax)
    if result.n is not None and result.n != result.curve.optimal_n:
        ax.plot([result.n], [result.mass_ratio], "D", color="k", label=f"chosen n = {result.n}")
        ax.legend(fontsize=8)
    ax.set_title(f"{result.family}: mu_n {result.curve.formula}")
    return ax


def plot_sizing(result: SizingResult, ax: Any = None) -> Any:
    """Mass of every member (bars first), titled with the total."""
    ax = _axes(ax)
    _member_bars(ax, np.asarray(result.mass), np.asarray(result.is_bar), "member mass (kg)")
    ax.set_title(f"total {result.total_mass:.4g} kg: bars {result.bar_mass:.4g} kg, strings "
                 f"{result.string_mass:.4g} kg")
    return ax


def plot_member_forces(result: MemberForces, ax: Any = None) -> Any:
    """Force of every member of the load case (bars first, tension positive)."""
    ax = _axes(ax)
    _member_bars(ax, np.asarray(result.force), np.asarray(result.is_bar),
                 "member force (N, tension > 0)")
    ax.set_title(f"{result.n_unknown} forces from equilibrium, residual {result.residual:.2g}")
    return ax


def plot_design_check(check: DesignCheck, ax: Any = None) -> Any:
    """The closed-form and the numerical mass side by side, titled with their difference."""
    ax = _axes(ax)
    ax.bar([0, 1], [check.closed_form, check.numerical], color=[BAR_COLOR, STRING_COLOR])
    ax.set_xticks([0, 1], ["closed form", "built, solved, sized"])
    ax.set_ylabel(check.quantity)
    ax.set_title(f"{check.family}: relative difference {check.relative_difference:.2e} "
                 f"({'agrees' if check.agrees else 'differs'})")
    return ax


def _segments(nodes: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    return np.stack([nodes[:, pairs[:, 0]].T, nodes[:, pairs[:, 1]].T], axis=1)


def plot_michell_geometry(geometry: MichellGeometry, ax: Any = None) -> Any:
    """The Michell topology: spirals and conjugates, foundation nodes marked (Fig. 4.3)."""
    from matplotlib.collections import LineCollection

    ax = _axes(ax)
    N = np.asarray(geometry.nodes)
    ax.add_collection(LineCollection(list(_segments(N, np.asarray(geometry.spiral))),
                                     colors=BAR_COLOR,
                                     lw=1.2, label="spirals m_ik"))
    ax.add_collection(LineCollection(list(_segments(N, np.asarray(geometry.conjugate))),
                                     colors=STRING_COLOR, lw=1.2, label="conjugates"))
    found = np.asarray(geometry.foundation)
    ax.plot(N[0], N[1], "k.", ms=4)
    ax.plot(N[0, found], N[1, found], "^", color="green", ms=7, label="foundation")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_title(f"Michell topology of order {geometry.q}: phi = "
                 f"{np.degrees(geometry.phi):.4g} deg, beta = {np.degrees(geometry.beta):.4g} deg")
    ax.legend(fontsize=8)
    return ax


def plot_michell_forces(forces: MichellForces, ax: Any = None) -> Any:
    """Member forces, tension positive, bars (compressed) and strings (generator order)."""
    ax = _axes(ax)
    # member_force is in the generator's order, is_bar in the natural one
    is_bar = np.asarray(forces.is_bar)[np.asarray(forces.order)]
    _member_bars(ax, np.asarray(forces.member_force), is_bar, "member force (N, tension > 0)")
    ax.set_title(f"Michell order {forces.q}: {int(np.count_nonzero(forces.is_bar))} bars, "
                 f"{int(np.count_nonzero(~np.asarray(forces.is_bar)))} strings")
    return ax


def plot_michell_signs(signs: MichellSigns, ax: Any = None) -> Any:
    """Sign of f_ik (spirals, left) and t_ik (conjugates, right) over the index triangle."""
    ax = _axes(ax)
    q = signs.q
    grid = np.full((q, 2 * q + 1), np.nan)
    grid[:, :q] = np.sign(np.asarray(signs.spiral, dtype=float))
    grid[:, q + 1:] = np.sign(np.asarray(signs.conjugate, dtype=float))
    ax.imshow(grid, cmap="coolwarm_r", vmin=-1, vmax=1)
    ax.set_xticks([(q - 1) / 2, q + 1 + (q - 1) / 2], ["spirals f_ik", "conjugates t_ik"])
    ax.set_ylabel("i")
    verdict = (f"unidirectional, {signs.compressed} compressed" if signs.theorem_applies
               else f"signs mix ({len(signs.changed)} members change sign)")
    ax.set_title(f"theta = {np.degrees(signs.theta):.4g} deg: {verdict} (blue: compression)",
                 fontsize=9)
    return ax


def plot_michell_optimum(optimum: MichellOptimum, ax: Any = None) -> Any:
    """J'_q* = q (rho^(-1/q) - rho^(1/q)) over q, this q marked, the limit 2 ln(1/rho) dashed."""
    ax = _axes(ax)
    q = np.arange(1, max(2 * optimum.q, 12) + 1)
    rho = optimum.rho
    cost = q * (rho ** (-1.0 / q) - rho ** (1.0 / q))
    ax.plot(q, cost, "o-", ms=3, label="J'_q*")
    ax.plot([optimum.q], [optimum.J_prime], "s", ms=9, mfc="none", label=f"q = {optimum.q}")
    ax.axhline(optimum.J_prime_limit, ls="--", color="k", lw=0.8, label="limit 2 ln(1/rho)")
    _integer_ticks(ax)
    ax.set_xlabel("order q")
    ax.set_ylabel("optimal cost J'_q*")
    ax.set_title(f"rho = {rho:.4g}: phi* = {np.degrees(optimum.phi):.4g} deg, beta* = "
                 f"{np.degrees(optimum.beta):.4g} deg")
    ax.legend(fontsize=8)
    return ax


def plot_simulation_run(run: SimulationRun, ax: Any = None) -> Any:
    """The energy terms at the start and the end of a ``tenseg simulate`` run (J).

    ``run`` is a :class:`tenseg.dynamics.run.SimulationRun`, what
    :func:`tenseg.dynamics.simulation_run` returns.
    """
    ax = _axes(ax)
    keys = list(run.energy_parts_initial)
    x = np.arange(len(keys))
    ax.bar(x - 0.2, [run.energy_parts_initial[k] for k in keys], 0.4, label="initial")
    ax.bar(x + 0.2, [run.energy_parts_final.get(k, 0.0) for k in keys], 0.4, label="final")
    ax.set_xticks(x, keys)
    ax.set_ylabel("energy (J)")
    ax.set_title(f"{run.label}: {run.steps} steps, max | ||b|| - 1 | = {run.max_unit_error:.2g}")
    ax.legend()
    return ax


def plot_batch(batch: BatchResult, ax: Any = None) -> Any:
    """The largest node motion of every copy of a batch (m), over the first parameter that
    varies (else the copy index); failed copies marked with a cross."""
    ax = _axes(ax)
    keys = [k for k, v in batch.parameters.items() if np.ndim(v) == 1 and k != "perturb_seed"]
    x = np.asarray(batch.parameters[keys[0]]) if keys else np.arange(batch.copies)
    ok = batch.failed_step == 0
    ax.plot(x[ok], batch.max_motion[ok], "o", ms=4, label="copies")
    if not ok.all():
        ax.plot(x[~ok], batch.max_motion[~ok], "x", color="red", ms=7, label="failed")
    ax.set_xlabel(keys[0] if keys else "copy")
    ax.set_ylabel("largest node motion (m)")
    ax.set_title(f"{batch.copies} copies, {batch.steps} steps: "
                 f"{batch.rod_steps_per_s:.3g} rod-steps/s ({batch.integrator})")
    ax.legend(fontsize=8)
    return ax


@singledispatch
def plot_result(result: Any, *args: Any, **kwargs: Any) -> Any:
    """Draw any tenseg result with the function for its class; returns the axes.

    The function is found by the result's type (:func:`functools.singledispatch`,
    the classes registered below; a subclass gets its base's figure).

    Raises
    ------
    TypeError
        For an object that is not a tenseg result with a figure.
    """
    raise TypeError(f"no figure for {type(result).__name__}; tenseg draws "
                    f"{', '.join(sorted(_drawn()))}")


#: Result class -> figure.  The classes themselves, imported above: a class renamed or
#: moved fails at the import of tenseg.plot, not by losing its figure.
_FIGURES: tuple[tuple[type, Callable[..., Any]], ...] = (
    (SelfStressResult, plot_self_stress),
    (PrestressResult, plot_prestress),
    (StabilityResult, plot_stability),
    (ModesResult, plot_modes),
    (DisplacementResult, plot_displacements),
    (CondensationResult, plot_condensation),
    (VolumeResult, plot_volume),
    (Class1Partition, plot_class1_partition),
    (Class1Residuals, plot_class1_residuals),
    (VibrationResult, plot_vibration),
    (AnalysisReport, plot_report),
    (ComplexityCurve, plot_complexity),
    (DesignResult, plot_design),
    (SizingResult, plot_sizing),
    (MemberForces, plot_member_forces),
    (DesignCheck, plot_design_check),
    (MichellGeometry, plot_michell_geometry),
    (MichellForces, plot_michell_forces),
    (MichellSigns, plot_michell_signs),
    (MichellOptimum, plot_michell_optimum),
    (SimulationResult, plot_simulation),
    (SimulationRun, plot_simulation_run),
    (ControlResult, plot_control_result),
    (ControlSequence, plot_control_result),
    (RestLengths, plot_control_result),
    (BatchResult, plot_batch),
    (GeometryWarning, plot_geometry_warning),
    (FormFindingResult, plot_form_finding),
    (NonlinearState, plot_nonlinear_state),
    (NonlinearPath, plot_nonlinear_path),
)
for _cls, _plotter in _FIGURES:
    plot_result.register(_cls, _plotter)
del _cls, _plotter

def _drawn() -> list[str]:
    """The names of the classes with a figure."""
    return [c.__name__ for c in plot_result.registry if c is not object]


def has_plot(result: Any) -> bool:
    """Whether :func:`plot_result` has a figure for ``result``."""
    return plot_result.dispatch(type(result)) is not plot_result.registry[object]


# Results whose default figure (no arguments) draws their structure.
_DRAWS_STRUCTURE = (StabilityResult, DisplacementResult, GeometryWarning, FormFindingResult,
                    NonlinearState)


def result_projection(result: Any) -> str | None:
    """The axes projection :func:`plot_result` needs for ``result``'s default figure.

    ``"3d"`` when that figure draws a spatial structure, otherwise ``None``
    (plain 2-D axes), so a caller can make the axes itself (as the notebook
    view does, without pyplot).
    """
    structure = getattr(result, "structure", None) if isinstance(result, _DRAWS_STRUCTURE) else None
    if structure is not None:
        return "3d" if structure.dim == 3 else None
    return None
