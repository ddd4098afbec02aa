"""``tenseg analyze``: the statics of Chapter 2 on a structure, as text, rich tables or JSON.

::

    tenseg analyze TARGET [--json] [--modes K] [--prestress given|lp] [--report FILE.html]
                          [MEMBER OPTIONS] [--PARAM VALUE ...]

The analysis is :func:`tenseg.report.analyze` (one :class:`~tenseg.report.AnalysisReport`);
this command resolves the target, runs it under a progress bar and prints the report
(its rich tables on a terminal, its text otherwise, strict JSON with ``--json``), and
writes its HTML page with ``--report`` (:func:`tenseg.view.page.write_report`).
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any

import click

from ..errors import TensegError
from .options import (
    PROGRESS_MEMBERS,
    echo_json,
    fail,
    progress_stages,
    target_and_members,
    target_command,
)

if TYPE_CHECKING:
    from ..report import AnalysisReport

__all__ = ["ANALYZE_STAGES", "analyze_command"]

#: The stages of the analysis that its progress bar shows.
ANALYZE_STAGES = ("geometry", "self-stress", "prestress", "stiffness", "modes", "stability",
                  "loads")


@target_command("analyze")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object (no progress bar).")
@click.option("--modes", default=6, show_default=True, type=click.IntRange(1, 200),
              help="How many of the lowest elastic eigenvalues (N/m) to report.")
@click.option("--prestress", type=click.Choice(["given", "lp"]), default=None,
              help="Force densities to analyse: the structure's own (given; the default when "
                   "it has some) or the prestress LP's (lp; the default otherwise).")
@click.option("--report", "report_path", type=click.Path(), default=None, metavar="FILE.html",
              help="Also write the analysis as one HTML page, with the structure in the "
                   "interactive 3-D view of tenseg view (forces on hover, the lowest mode "
                   "animated; needs tenseg[view], else a still picture).")
def analyze_command(ctx: click.Context, /, target: str, as_json: bool, modes: int,
                    prestress: str | None, report_path: str | None, **values: Any) -> None:
    """Analyse TARGET (a file or a built-in name) with the statics of Chapter 2.

    Prints the counts (rank, self-stress states, mechanisms), the prestress
    and the sign check of the force densities used, the stability verdict
    with the lowest elastic eigenvalues, and for a loaded structure the
    displacements (m), support reactions (N) and member forces (N).  Geometry
    that looks wrong (coincident or isolated nodes, separate parts, bars
    passing through each other) is listed under Warnings.

    Member data the structure does not give come from one member model, the
    same in analyze, simulate, export and view: steel, solid bars of 10 mm,
    strings of 1 mm, the force densities scaled so that the most stressed
    string is at 30 % of its yield strength.  The report lists what it assumed
    (Assumed); the options below change it.

    \b
    Examples:
      tenseg analyze prism --p 5
      tenseg analyze tbar --stiffness 1e4
      tenseg analyze structure.json --prestress lp --json
      tenseg analyze prism --report prism.html
    """
    from ..report import analyze as run

    try:
        if report_path is not None:  # before the analysis, which can take a while
            from .._optional import require

            require("matplotlib", "plot", "tenseg analyze --report")
        structure, label, members = target_and_members(target, ctx, values)
        # a bar only where the analysis can take a while, and never in --json output
        quick = structure.n_members < PROGRESS_MEMBERS
        with progress_stages(f"analyze {label}", ANALYZE_STAGES,
                             enabled=False if (as_json or quick) else None) as stage:
            report = run(structure, name=label, n_modes=modes, prestress=prestress,
                         members=members, progress=stage)
    except TensegError as exc:
        fail(exc)
    _print_report(report, as_json)
    if report_path is not None:
        try:
            from ..view.page import write_report

            write_report(structure, report, report_path,
                         target=target if os.path.exists(target) else None)
        except TensegError as exc:
            fail(exc)
        click.echo(f"wrote {report_path}", err=True)


def _print_report(report: AnalysisReport, as_json: bool) -> None:
    """The report as strict JSON, as rich tables on a terminal, or as plain text."""
    if as_json:
        echo_json(report)  # strict JSON: NaN and infinity become null
    elif _stdout_is_terminal():
        from rich.console import Console

        console = Console(highlight=False)
        for part in report.renderables(fancy=True):
            console.print(part)
    else:
        click.echo(report.to_text())


def _stdout_is_terminal() -> bool:
    return bool(getattr(sys.stdout, "isatty", lambda: False)())
