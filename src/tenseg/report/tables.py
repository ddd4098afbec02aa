"""The report as rich tables and aligned text: what ``tenseg analyze`` prints.

:func:`renderables` turns an :class:`~tenseg.report.AnalysisReport` into
:mod:`rich` headings, key-value grids and the member and node tables (with
borders and colour for a terminal, plain aligned columns otherwise);
:func:`plain_text` prints them without colour, for a pipe.  rich is imported
only here, when a report is printed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..results import format_number as _fmt
from .state import SIGN_RTOL

if TYPE_CHECKING:
    from .result import AnalysisReport

__all__ = ["plain_text", "renderables"]

_AXES = "xyz"


def plain_text(report: AnalysisReport, *, max_members: int = 24, max_nodes: int = 24) -> str:
    """The report as plain text (aligned tables, no colour): what a pipe receives."""
    import io

    from rich.console import Console

    buffer = io.StringIO()
    console = Console(file=buffer, width=100, force_terminal=False, no_color=True,
                      highlight=False, emoji=False, markup=False)
    for part in renderables(report, fancy=False, max_members=max_members, max_nodes=max_nodes):
        console.print(part)
    return "\n".join(line.rstrip() for line in buffer.getvalue().splitlines())


def _table(fancy: bool, *columns: str, right: tuple[int, ...] = ()) -> Any:
    from rich import box
    from rich.table import Table

    table = Table(box=box.SIMPLE_HEAD if fancy else None, show_header=True,
                  header_style="bold" if fancy else "", pad_edge=False,
                  padding=(0, 1) if fancy else (0, 2, 0, 0))
    for k, col in enumerate(columns):
        table.add_column(col, justify="right" if k in right else "left", no_wrap=True)
    return table


def _pairs(rows: list[tuple[str, str]], fancy: bool, style: str = "cyan") -> Any:
    from rich.table import Table

    table = Table.grid(padding=(0, 2))
    table.add_column(style=style if fancy else "", no_wrap=True)
    table.add_column(overflow="fold")
    for key, value in rows:
        table.add_row("  " + key, value)
    return table


def _escape(text: str) -> str:
    from rich.markup import escape

    return escape(text)


def _heading(text: str, fancy: bool) -> Any:
    from rich.text import Text

    return Text("\n" + text, style="bold" if fancy else "")


def _member_state(report: AnalysisReport, k: int, x: float, tol: float) -> str:
    bar = k < report.bars
    if abs(x) <= tol:
        return "unloaded" if bar else "slack"
    if bar:
        return "compression" if x < 0 else "TENSION (bar pulls)"
    return "tension" if x > 0 else "PUSHES (string)"


def _member_rows(report: AnalysisReport, fancy: bool, limit: int) -> list[Any]:
    m = report.bars + report.strings
    if report.force_density is None and report.member_forces is None:
        return []
    sigma = np.zeros(m) if report.force_density is None else np.asarray(report.force_density)
    prestress_force = sigma * np.asarray(report.member_lengths)
    force = (prestress_force if report.member_forces is None
             else np.asarray(report.member_forces))
    loaded_forces = report.load_case == "increment" and report.displacements is not None
    columns = ["member", "sigma (N/m)", "force (N)", "kappa (N/m)", "state"]
    if loaded_forces:
        columns[2] = "prestress force (N)"
        columns.insert(3, "loaded force (N)")
    table = _table(fancy, *columns, right=tuple(range(1, len(columns) - 1)))
    tol = SIGN_RTOL * float(np.abs(prestress_force).max(initial=0.0))
    shown = range(min(m, limit))
    for k in shown:
        row = [report.member_labels[k] if report.member_labels else str(k), _fmt(sigma[k]),
               _fmt(prestress_force[k])]
        if loaded_forces:
            row.append(_fmt(force[k]))
        row += [_fmt(report.stiffness[k]), _member_state(report, k, prestress_force[k], tol)]
        table.add_row(*row)
    out: list[Any] = [table]
    if m > limit:
        from rich.text import Text

        out.append(Text(f"  ... {m - limit} more members ({m} in all; --json lists every one)"))
    return out


def _clean(values: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    """Entries below 1e-12 of the largest (of ``scale``) set to zero, for printing.

    What a sparse solve leaves at the rounding level (1e-19 next to 0.3) is not a number
    worth printing.
    """
    peak = float(np.abs(values if scale is None else scale).max(initial=0.0))
    return np.where(np.abs(values) <= 1e-12 * peak, 0.0, values)


def _node_rows(report: AnalysisReport, fancy: bool, limit: int) -> list[Any]:
    H, R = report.displacements, report.reactions
    if H is None and R is None:
        return []
    d, n = report.dim, report.nodes
    cols = ["node"]
    if H is not None:
        cols += [f"h_{a} (m)" for a in _AXES[:d]] + ["|h| (m)"]
    if R is not None:
        cols += [f"R_{a} (N)" for a in _AXES[:d]]
    table = _table(fancy, *cols, right=tuple(range(1, len(cols))))
    norms = np.zeros(n) if H is None else np.linalg.norm(H, axis=0)
    supported = (np.zeros(n, dtype=bool) if R is None
                 else np.asarray(np.any(R != 0, axis=0)))
    if n <= limit:
        order = np.arange(n)
    else:  # the nodes that move most, then those with a reaction
        pick = np.argsort(-norms, kind="stable")[:limit]
        order = np.unique(np.concatenate([pick, np.flatnonzero(supported)[:limit]]))
    # entries at the rounding level of the largest one print as 0, not as 1e-19 noise
    Hs = None if H is None else _clean(np.asarray(H))
    Rs = None if R is None else _clean(np.asarray(R))
    for i in order:
        row = [report.node_labels[i] if report.node_labels else str(i)]
        if Hs is not None:
            row += [_fmt(v) for v in Hs[:, i]] + [_fmt(norms[i])]
        if Rs is not None:
            row += [_fmt(v) if supported[i] else "" for v in Rs[:, i]]
        table.add_row(*row)
    out: list[Any] = [table]
    if n > len(order):
        from rich.text import Text

        out.append(Text(f"  ... {n - len(order)} more nodes ({n} in all; --json lists every "
                        "one)"))
    return out


def renderables(report: AnalysisReport, *, fancy: bool = True, max_members: int = 24,
                max_nodes: int = 24) -> list[Any]:
    """The report as :mod:`rich` renderables (:meth:`AnalysisReport.renderables`).

    In order: the sizes, what was assumed, the warnings, the equilibrium
    matrix, the prestress, the stiffness and the verdict, the loads (or the
    support reactions), the members and the notes.
    """
    from rich.text import Text

    r = report
    out: list[Any] = [Text(f"tenseg analysis: {r.name}", style="bold" if fancy else "")]
    out += _sizes(r, fancy)
    out += _matrix(r, fancy)
    out += _prestress(r, fancy)
    out += _stiffness(r, fancy)
    out += _loads(r, fancy, max_nodes)
    members = _member_rows(r, fancy, max_members)
    if members:
        out.append(_heading("Members (sigma as used; force = sigma l, tension positive)", fancy))
        out.extend(members)
    if r.notes:
        out.append(_heading("Notes", fancy))
        out.extend(Text(f"  - {n}") for n in r.notes)
    return out


def _sizes(r: AnalysisReport, fancy: bool) -> list[Any]:
    """Dimension, counts and class; what the member model assumed; the geometry warnings."""
    from rich.text import Text

    rows = [("dimension", str(r.dim)), ("nodes", str(r.nodes)),
            ("bars, strings", f"{r.bars}, {r.strings}"), ("class k", str(r.class_k))]
    if r.fixed_coordinates:
        rows.append(("fixed coordinates", str(r.fixed_coordinates)))
    out: list[Any] = [_pairs(rows, fancy)]
    if r.assumed:
        out.append(_heading("Assumed (member data the structure does not give)", fancy))
        out.extend(Text(f"  - {n}") for n in r.assumed)
    if r.warnings:
        out.append(_heading("Warnings", fancy))
        out.append(_pairs([("!", w.message) for w in r.warnings], fancy, style="yellow"))
    return out


def _matrix(r: AnalysisReport, fancy: bool) -> list[Any]:
    """Rank, self-stress states and mechanisms (Sec. 2.4)."""
    split = f"{r.rigid_mode_count} rigid, {r.internal_mechanism_count} internal"
    if r.isolated_node_count:
        lonely = r.mechanism_count - r.rigid_mode_count - r.internal_mechanism_count
        split += f", {lonely} of {r.isolated_node_count} isolated node(s)"
    return [_heading("Equilibrium matrix (Sec. 2.4)", fancy),
            _pairs([("rank", str(r.rank)), ("self-stress states", str(r.self_stress_count)),
                    ("mechanisms", f"{r.mechanism_count} ({split})")], fancy)]


def _prestress(r: AnalysisReport, fancy: bool) -> list[Any]:
    """The prestress LP, the force densities used, their sign check and residual."""
    if r.prestress_feasible is None:
        lp = r.prestress_message
    elif r.prestress_feasible:
        lp = f"feasible (margin {_fmt(r.prestress_margin or 0.0)})"
    else:
        lp = f"no strictly feasible prestress: {r.prestress_message}"
    rows = [("prestress LP" + (" (for the loads)" if r.loads is not None else ""), lp),
            ("force densities used", r.force_density_source)]
    if r.force_density is not None:
        sign = {"strict": "ok", "slack": "ok with slack", "violated": "VIOLATED"}[r.sign_status]
        rows.append(("sign check", f"{sign}: {r.sign_message}"))
    rows.append(("equilibrium residual", f"{_fmt(r.equilibrium_residual, 3)} N"))
    return [_heading("Prestress (Secs. 2.4 and 2.6)", fancy), _pairs(rows, fancy)]


def _stiffness(r: AnalysisReport, fancy: bool) -> list[Any]:
    """The stiffnesses used, the lowest elastic eigenvalues, their resolution, the verdict."""
    rows = [("stiffness", r.stiffness_source), ("stiffness test", r.stiffness_verdict)]
    if r.lowest_elastic_eigenvalues:
        rows.append(("lowest elastic eigenvalues",
                     ", ".join(_fmt(v, 6) for v in r.lowest_elastic_eigenvalues) + " N/m"))
    if r.stiffness_margin is not None and r.stiffness_rounding_level is not None:
        bound = ("no lower bound" if r.stiffness_error_bound is None
                 else f"error bound {_fmt(r.stiffness_error_bound, 3)} N/m")
        rows.append(("resolution", f"margin {_fmt(r.stiffness_margin, 4)} ({bound}, rounding "
                                   f"level {_fmt(r.stiffness_rounding_level, 3)} N/m)"))
    rows.append(("verdict", f"[bold {'green' if r.stable else 'red'}]{_escape(r.verdict)}[/]"
                 if fancy else r.verdict))
    return [_heading("Stiffness (Sec. 2.5)", fancy), _pairs(rows, fancy)]


_LOAD_CASES = {"carried": "carried by the force densities",
               "increment": "applied to the prestressed structure",
               "unbalanced": "not balanced by the force densities"}


def _loads(r: AnalysisReport, fancy: bool, max_nodes: int) -> list[Any]:
    """The loads, their case, displacements and reactions; without loads the reactions alone."""
    if r.loads is None:
        if r.reactions is not None and np.any(np.asarray(r.reactions)):
            return [_heading("Support reactions", fancy), *_node_rows(r, fancy, max_nodes)]
        return []
    total = np.asarray(r.loads).sum(axis=1)
    rows = [("total load", "(" + ", ".join(_fmt(v) for v in total) + ") N"),
            ("load case", _LOAD_CASES[r.load_case]),
            ("displacements", r.displacement_message)]
    if r.max_displacement is not None:
        rows.append(("largest displacement",
                     f"{_fmt(r.max_displacement)} m at {r.max_displacement_node}"))
    if r.reactions is not None:
        net = _clean(np.asarray(r.reactions).sum(axis=1), np.asarray(r.reactions))
        rows.append(("total reaction", "(" + ", ".join(_fmt(v) for v in net) + ") N"))
    return [_heading("Loads (Secs. 2.5.4 and 2.6)", fancy), _pairs(rows, fancy),
            *_node_rows(r, fancy, max_nodes)]
