"""The report in words: sources, sign check, displacements, notes and the verdict.

Every sentence of :class:`~tenseg.report.AnalysisReport` is written here, from
the facts of :mod:`tenseg.report.choice` and :mod:`tenseg.report.state` and
the results of the statics; nothing here computes a number of the analysis.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..results import format_number as _fmt
from .choice import DEFAULT_STIFFNESS_RATIO, ForceDensityChoice, StiffnessChoice
from .state import LoadCase, LoadedResponse, SignCheck

if TYPE_CHECKING:
    from ..statics.selfstress import SelfStressResult
    from ..statics.stability_check import StabilityResult

__all__ = ["LP_NOT_RUN", "displacement_message", "force_density_source", "names", "notes",
           "sign_message", "stiffness_source", "verdict"]


def names(labels: tuple[str, ...] | list[str], limit: int = 6) -> str:
    """The first ``limit`` labels, and how many more."""
    shown = ", ".join(labels[:limit])
    return shown + (f" and {len(labels) - limit} more" if len(labels) > limit else "")


#: The prestress message of an analysis of the structure's own force densities.
LP_NOT_RUN = ("not run: the structure's own force densities are analysed (the prestress LP "
              "runs with --prestress lp, or analyze(prestress='lp'))")


def force_density_source(fd: ForceDensityChoice, loaded: bool, scale: float = 1.0) -> str:
    """Where the force densities analysed come from; ``scale`` of a member model's level."""
    text = {
        "structure": "as given in the structure",
        "elastic law": "from the rest lengths and stiffnesses by the elastic law (2.6): "
                       + fd.law,
        "lp": "computed by the prestress LP" + (" for the given loads" if loaded else ""),
        "none": "none: the prestress LP found no feasible prestress, analysed without "
                "prestress",
    }[fd.origin]
    if scale != 1.0:
        text += f"; scaled by {_fmt(scale, 6)} to the prestress level"
    return text


def stiffness_source(c: StiffnessChoice) -> str:
    """Where the stiffnesses analysed come from."""
    base = {"given": "as given in the structure",
            "materials": f"from the materials and sections: {c.materials}", "": ""}[c.base]
    if c.default is not None:
        how = (f"{DEFAULT_STIFFNESS_RATIO:g} x the largest |sigma|" if c.peak > 0
               else "1 N/m, no prestress")
        where = "every member" if c.every else f"the {c.filled} member(s) without one"
        return (f"none given: {_fmt(c.default)} N/m ({how}) for {where}, so that every rest "
                "length stays positive (2.7); give the stiffness (--stiffness) for real "
                "displacements and eigenvalues")
    if c.option is not None:
        what = f"{_fmt(c.option)} N/m (stiffness option)"
        if c.every:
            return f"{what} for every member"
        return f"{base}; {what} for the {c.filled} member(s) without one"
    return base


def sign_message(s: SignCheck) -> str:
    """The sign check in words, naming the members."""
    if s.status == "none":
        return "no force densities: the structure is analysed unstressed"
    if s.status == "strict":
        return "every string in tension, every bar in compression"
    parts = []
    if s.pushed:
        parts.append(f"{len(s.pushed)} string(s) push ({names(s.pushed)}): a string cannot "
                     "push, so this is not a tensegrity prestress")
    if s.pulled:
        parts.append(f"{len(s.pulled)} bar(s) pull ({names(s.pulled)}): bars of a tensegrity "
                     "are in compression")
    if s.slack:
        parts.append(f"{len(s.slack)} string(s) slack, sigma = 0 ({names(s.slack)})")
    if s.idle:
        parts.append(f"{len(s.idle)} bar(s) unloaded, sigma = 0 ({names(s.idle)})")
    if s.status == "slack":
        return "no string pushes and no bar pulls; " + "; ".join(parts)
    return "; ".join(parts)


def displacement_message(case: LoadCase, response: LoadedResponse) -> str:
    """How the displacements were obtained, or why there are none."""
    if not case.loaded:
        return "no loads"
    if response.error is not None:
        message = f"not computed: {response.error}"
    elif case.case == "carried":
        message = ("the force densities already carry the loads (the nodes are the loaded "
                   "equilibrium): the displacements are the linearised response K h = w to a "
                   "further load W (Sec. 2.5.4)")
    else:
        message = "the loads on the prestressed structure: the linearised response K h = w " \
            "(Sec. 2.5.4)"
    if case.case == "unbalanced":
        message = ("the force densities neither carry the loads nor form a self-stress: no "
                   "loaded state to report; " + message)
    return message


def verdict(signs: SignCheck, case: LoadCase, st: StabilityResult) -> str:
    """The overall verdict: equilibrium first, then the sign conditions, then the stiffness."""
    if not case.in_equilibrium:
        what = "with the loads" if case.case == "unbalanced" else ""
        text = (f"not an equilibrium: the force densities leave {case.residual:.3g} N "
                f"unbalanced {what} (relative {case.relative:.3g}); the stiffness test alone "
                f"says {st.verdict}")
        text = " ".join(text.split())
    elif signs.pushed:
        text = (f"not a tensegrity prestress: {len(signs.pushed)} string(s) push "
                f"({names(signs.pushed)}); the stiffness test alone says {st.verdict}")
    elif st.verdict == "unresolved":
        text = st.explanation
    else:
        text = str(st.verdict)
    if signs.pulled and not signs.pushed and case.in_equilibrium:
        text += f" (but {len(signs.pulled)} bar(s) in tension: {names(signs.pulled)})"
    return text


def notes(*, fd: ForceDensityChoice, stiffness: StiffnessChoice, overstressed: tuple[str, ...],
          st: StabilityResult, ss: SelfStressResult, case: LoadCase,
          response: LoadedResponse) -> tuple[str, ...]:
    """Everything else worth knowing, in the order the analysis meets it."""
    out = []
    if fd.ignored_given:
        out.append("the structure's own force densities are not used: the prestress LP's are "
                   "(prestress 'lp')")
    if stiffness.unused_option is not None:
        out.append(f"the stiffness {_fmt(stiffness.unused_option)} N/m is not used: every "
                   "member has its own")
    if overstressed:
        out.append(f"{len(overstressed)} string(s) have force density >= stiffness, e.g. "
                   f"{overstressed[0]}: their rest lengths would be zero or negative (2.7); "
                   "give larger stiffnesses or less prestress")
    # the report's own verdict says whether the state is an equilibrium
    out.extend(n for n in st.notes if "equilibrium" not in n)
    if ss.n_internal_mechanisms and fd.sigma is None:
        out.append("the structure has internal mechanisms and no prestress to stiffen them")
    if response.pushing:
        out.append(f"under the loads {len(response.pushing)} string(s) would push in the "
                   f"linearised response ({names(response.pushing)}): they go slack, and the "
                   "linear response no longer holds")
    if not case.in_equilibrium:
        out.append(f"the force densities are not in equilibrium: residual {case.residual:.3g} N "
                   f"against member forces up to "
                   f"{float(np.abs(response.force).max(initial=0)):.3g} N")
    return tuple(out)
