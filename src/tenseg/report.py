"""The analysis report behind ``tenseg analyze``.

:func:`analyze` runs the Chapter 2 pipeline on one structure: counts and
class, the rank of the equilibrium matrix with its self-stress states and
mechanisms (Maxwell–Calladine), a strictly feasible prestress (or why there
is none), and the stability verdict with the lowest elastic eigenvalues of
the stiffness matrix.  Force densities and stiffnesses the structure carries
are used as given; missing force densities are computed by the prestress LP,
and missing stiffnesses are taken as 1 N/m with the force densities (and the
loads with them) scaled to a largest |sigma| of 0.1 N/m.  The report says which it did.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .results import Null, Result
from .statics.equilibrium import equilibrium_residual
from .statics.prestress import prestress
from .statics.selfstress import self_stress
from .statics.stability import stability
from .structure import Structure

__all__ = ["AnalysisReport", "analyze"]

#: Without given stiffnesses, the force densities (given or computed) are
#: scaled so that the largest |force density| is this fraction of the unit
#: stiffness, loads with them: every rest length then stays positive
#: (kappa > sigma, eq. 2.7) and the equilibrium is unchanged.
PRESTRESS_LEVEL = 0.1


@dataclass(frozen=True, eq=False)
class AnalysisReport(Result):
    """What ``tenseg analyze`` prints: numbers, verdicts and how they were obtained.

    ``to_dict()`` / ``to_json()`` give strict JSON (the ``--json`` output): a
    prestress margin that does not exist (the loads cannot be carried) is
    ``null``, with the prestress status and message under ``null_reasons``.
    ``.plot(ax=None)`` draws the force densities used
    (:func:`tenseg.plot.plot_report`).
    """

    name: str
    dim: int
    nodes: int
    bars: int
    strings: int
    class_k: int
    fixed_coordinates: int
    rank: int
    self_stress: int
    mechanisms: int
    rigid_modes: int
    internal_mechanisms: int
    prestress_feasible: bool
    prestress_margin: float | None
    prestress_message: str
    prestress_status: str
    force_density: tuple[float, ...] | None
    force_density_source: str
    stiffness_source: str
    equilibrium_residual: float | None
    lowest_elastic_eigenvalues: tuple[float, ...]
    stable: bool | None
    verdict: str
    notes: tuple[str, ...] = field(default_factory=tuple)

    def _export(self) -> dict[str, Any]:
        data = {name: getattr(self, name) for name in self.__dataclass_fields__}
        margin = self.prestress_margin
        if margin is not None and not math.isfinite(margin):
            # -inf is the LP's way of saying that no force densities carry the loads
            data["prestress_margin"] = Null(f"{self.prestress_status}: {self.prestress_message}")
        return data

    def to_text(self, *, max_members: int = 24) -> str:
        """A readable multi-line summary."""
        lines = [f"tenseg analysis: {self.name}", ""]
        lines.append(f"  dimension           {self.dim}")
        lines.append(f"  nodes               {self.nodes}")
        lines.append(f"  bars, strings       {self.bars}, {self.strings}")
        lines.append(f"  class k             {self.class_k}")
        if self.fixed_coordinates:
            lines.append(f"  fixed coordinates   {self.fixed_coordinates}")
        lines.append("")
        lines.append("Equilibrium matrix (Sec. 2.4)")
        lines.append(f"  rank                {self.rank}")
        lines.append(f"  self-stress states  {self.self_stress}")
        lines.append(f"  mechanisms          {self.mechanisms} "
                     f"({self.rigid_modes} rigid, {self.internal_mechanisms} internal)")
        lines.append("")
        lines.append("Prestress (LP, Secs. 2.4 and 2.6)")
        if self.prestress_feasible:
            lines.append(f"  feasible: strings in tension, bars in compression "
                         f"(margin {self.prestress_margin:.4g})")
        else:
            lines.append(f"  no strictly feasible prestress: {self.prestress_message}")
        lines.append(f"  force densities used: {self.force_density_source}")
        if self.force_density is not None:
            fd = np.asarray(self.force_density)
            shown = ", ".join(f"{v:.4g}" for v in fd[:max_members])
            more = f", ... ({len(fd)} in all)" if len(fd) > max_members else ""
            lines.append(f"  sigma (N/m)         [{shown}{more}]")
        if self.equilibrium_residual is not None:
            lines.append(f"  equilibrium residual {self.equilibrium_residual:.3g} N")
        lines.append("")
        lines.append("Stiffness (Sec. 2.5)")
        lines.append(f"  stiffness           {self.stiffness_source}")
        lines.append(f"  verdict             {self.verdict}")
        if self.lowest_elastic_eigenvalues:
            ev = ", ".join(f"{v:.6g}" for v in self.lowest_elastic_eigenvalues)
            lines.append(f"  lowest elastic eigenvalues  {ev}")
        if self.notes:
            lines.append("")
            lines.append("Notes")
            lines.extend(f"  - {n}" for n in self.notes)
        return "\n".join(lines)


def analyze(structure: Structure, *, name: str = "structure", n_modes: int = 6) -> AnalysisReport:
    """Run the Chapter 2 analysis of a structure.

    Parameters
    ----------
    structure : Structure
    name : str
        Label for the report.
    n_modes : int
        How many of the lowest elastic eigenvalues to report.

    Returns
    -------
    AnalysisReport
    """
    notes: list[str] = []
    ss = self_stress(structure, bases=False)
    loads = structure.loads
    ps = prestress(structure, loads=loads)

    unloaded = loads is None or not np.any(loads)
    props = structure.member_properties
    if structure.force_density is not None:
        sigma = np.asarray(structure.force_density, dtype=float)
        fd_source = "as given in the structure"
    elif props.known("force_density"):
        sigma = props.force_density
        fd_source = ("from the rest lengths and stiffnesses by the elastic law (2.6): "
                     + props.sources["force_density"])
    elif ps.feasible:
        sigma = ps.force_density
        fd_source = ("computed by the prestress LP" if unloaded
                     else "computed by the prestress LP for the given loads")
    else:
        sigma = None
        fd_source = "none: no feasible prestress, analysed without prestress"

    if structure.stiffness is not None:
        kappa = np.asarray(structure.stiffness, dtype=float)
        k_source = "as given in the structure"
    elif props.known("stiffness"):
        kappa = props.stiffness
        k_source = f"from the materials and sections: {props.sources['stiffness']}"
    else:
        kappa = np.ones(structure.n_members)
        k_source = "unit axial stiffness 1 N/m for every member (none given)"
        peak = 0.0 if sigma is None else float(np.abs(sigma).max())
        # A self-stress may be scaled freely; against unit stiffness it is brought
        # to a level where every rest length stays positive (2.7).
        if sigma is not None and peak > 0:
            # Equilibrium is linear in (sigma, W): scaling both keeps it.
            factor = PRESTRESS_LEVEL / peak
            sigma = sigma * factor
            fd_source += (f", scaled by {factor:.4g} so that the largest |sigma| is "
                          f"{PRESTRESS_LEVEL} N/m against the unit stiffness")
            if loads is not None and not unloaded:
                loads = loads * factor
                fd_source += " (the loads by the same factor)"

    residual = None
    sigma_eval = np.zeros(structure.n_members) if sigma is None else sigma
    res = equilibrium_residual(structure, sigma_eval, loads=loads)
    residual = float(np.abs(structure.restrict(res)).max(initial=0.0))
    scale = float(np.abs(sigma_eval * structure.lengths).max()) if sigma is not None else 0.0
    if sigma is not None and residual > 1e-8 * max(scale, 1.0):
        notes.append(f"the force densities are not in equilibrium: residual {residual:.3g} N "
                     f"against member forces up to {scale:.3g} N")
    if sigma is not None:
        bad = np.flatnonzero(~structure.is_bar & (sigma < 0))
        if bad.size:
            notes.append(f"{len(bad)} string(s) would have to push, e.g. "
                         f"{structure.member_label(int(bad[0]))}")

    if sigma is not None:
        over = np.flatnonzero(~structure.is_bar & (sigma >= kappa))
        if over.size:
            notes.append(f"{len(over)} string(s) have force density >= stiffness, e.g. "
                         f"{structure.member_label(int(over[0]))}: their rest lengths would be "
                         "zero or negative (2.7) and K loses their axial stiffness; give "
                         "stiffnesses or less prestress")
    st = stability(structure, k=n_modes, force_density=sigma_eval, stiffness=kappa,
                   loads=np.zeros_like(structure.nodes) if loads is None else loads)
    notes.extend(st.notes)
    if ss.n_internal_mechanisms and sigma is None:
        notes.append("the structure has internal mechanisms and no prestress to stiffen them")
    return AnalysisReport(
        name=name,
        dim=structure.dim,
        nodes=structure.n_nodes,
        bars=structure.n_bars,
        strings=structure.n_strings,
        class_k=structure.class_k,
        fixed_coordinates=int(structure.topology.n_fixed),
        rank=int(ss.rank),
        self_stress=int(ss.n_self_stress),
        mechanisms=int(ss.n_mechanisms),
        rigid_modes=int(ss.n_rigid_modes),
        internal_mechanisms=int(ss.n_internal_mechanisms),
        prestress_feasible=bool(ps.feasible),
        prestress_margin=None if ps.margin is None else float(ps.margin),
        prestress_message=str(ps.message),
        prestress_status=str(ps.status),
        force_density=None if sigma is None else tuple(float(v) for v in sigma),
        force_density_source=fd_source,
        stiffness_source=k_source,
        equilibrium_residual=residual,
        lowest_elastic_eigenvalues=tuple(float(v) for v in st.lowest_elastic_eigenvalues),
        stable=bool(st.stable),
        verdict=str(st.verdict),
        notes=tuple(notes),
    )
