"""``tenseg formfind``: the equilibrium shape of a topology (force density method, AFDM, DR).

::

    tenseg formfind TARGET [--method fdm|afdm|dr] [--shape reference|canonical]
                           [--tol T] [-o shape.json] [--json] [--PARAM VALUE ...]

TARGET is a structure file or a built-in name; its force densities (fdm), its
member groups by name (afdm) or its rest lengths and stiffnesses (dr, the member
model filling what is missing) give the shape.  Prints the residual, the
iterations, the self-stress count and the stability verdict of the found shape;
``--json`` prints one strict-JSON object with ``converged``, ``iterations``,
``residual``, ``self_stress_count``, ``verdict`` (and ``method``, ``reason``,
``deficiency``, ``notes``).
"""

from __future__ import annotations

from typing import Any

import click

from ..errors import TensegError
from .options import (
    EXTRA,
    OneLineCommand,
    echo_json,
    fail,
    member_model,
    member_options,
    progress_stages,
    resolve_target,
)

__all__ = ["formfind_command"]

_PERCENT = [f"{k}%" for k in range(101)]


def _verdicts(structure: Any, members: Any) -> tuple[int, str]:
    """The self-stress count and the stability verdict of ``tenseg analyze``."""
    from ..report import analyze

    d = analyze(structure, name="shape", members=members).to_dict()
    return int(d["self_stress_count"]), str(d["verdict"])


@click.command("formfind", cls=OneLineCommand, context_settings=EXTRA)
@click.argument("target")
@click.option("--method", type=click.Choice(["fdm", "afdm", "dr"]), default="fdm",
              show_default=True, help="Force density method, its adaptive form (Zhang and "
                                      "Ohsaki), or dynamic relaxation.")
@click.option("--shape", type=click.Choice(["reference", "canonical"]), default="reference",
              show_default=True, help="Free-standing shapes: the affine fit of the target's "
                                      "nodes, or the whitened normal form.")
@click.option("--tol", type=float, default=1e-10, show_default=True,
              help="Relative equilibrium residual to reach (afdm, dr).")
@click.option("-o", "--output", default=None, metavar="FILE",
              help="Write the found shape as a structure file.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@member_options
@click.pass_context
def formfind_command(ctx: click.Context, /, target: str, method: str, shape: str, tol: float,
                     output: str | None, as_json: bool, **values: Any) -> None:
    """Find the equilibrium shape of TARGET (a file or a built-in name).

    \b
    Examples:
      tenseg formfind prism --p 6 --method afdm --shape canonical --json
      tenseg formfind sphere --struts 30 -o sphere.json
      tenseg formfind net.json --method dr
    """
    from ..formfind import force_density_method
    from ..formfind.afdm import adaptive_force_density
    from ..formfind.relaxation import dynamic_relaxation

    try:
        members = member_model(values)
        structure, label = resolve_target(target, ctx.args)
        with progress_stages(f"formfind {label}", _PERCENT,
                             enabled=False if as_json else None) as stage:
            from .._progress import reporting

            with reporting(stage):
                if method == "fdm":
                    res = force_density_method(structure, shape=shape)
                elif method == "afdm":
                    res = adaptive_force_density(structure, shape=shape, tol=tol)
                else:
                    res = dynamic_relaxation(members.apply(structure).structure, tol=tol)
        count, verdict = _verdicts(res.structure, members)
        if output is not None:
            from ..io import save

            save(res.structure, output)
    except TensegError as exc:
        fail(exc)
    data = {"converged": res.converged, "iterations": res.iterations,
            "residual": res.residual, "self_stress_count": count, "verdict": verdict,
            "method": res.method, "reason": res.reason, "deficiency": res.deficiency,
            "notes": list(res.notes)}
    if as_json:
        echo_json(data)
        return
    click.echo(f"formfind {label} ({method}): {'converged' if res.converged else 'NOT converged'}"
               f" after {res.iterations} iteration(s): {res.reason}")
    click.echo(f"relative equilibrium residual {res.residual:.3g}; self-stress states {count}; "
               f"verdict {verdict}")
    for note in res.notes:
        click.echo(f"note: {note}")
    if output is not None:
        click.echo(f"wrote {output}", err=True)
