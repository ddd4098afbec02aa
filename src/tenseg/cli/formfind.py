"""``tenseg formfind``: the equilibrium shape of a topology (force density method, AFDM, DR).

::

    tenseg formfind TARGET [--method fdm|afdm|dr] [--shape reference|canonical]
                           [--tol T] [--max-iterations N] [-o shape.json] [--json]
                           [MEMBER OPTIONS] [--PARAM VALUE ...]

TARGET is a structure file or a built-in name; its force densities (fdm), its
member groups by name (afdm) or its rest lengths and stiffnesses (dr, the member
model filling what is missing) give the shape.  Prints the residual, the
iterations, the self-stress count and the stability verdict of the found shape;
``--json`` prints one strict-JSON object with ``converged``, ``iterations``,
``residual``, ``self_stress_count``, ``verdict`` (and ``method``, ``reason``,
``deficiency``, ``notes``).  ``-o`` writes the found shape as a structure file
(atomically: an earlier file is replaced only by a complete one).

A run that finds no shape is one line ``error: ...`` and exit status 2, naming
the cause, and writes nothing: force densities whose matrix has the wrong rank
(fdm), an iteration that did not reach ``--tol`` (afdm, dr: its reason, the
stall of AFDM included), a relaxed state in which every string is slack (dr).
"""

from __future__ import annotations

from typing import Any

import click
import numpy as np

from ..errors import ConvergenceError, TensegError
from .options import (
    check_structure_suffix,
    echo_json,
    fail,
    percent_progress,
    target_and_members,
    target_command,
)

__all__ = ["formfind_command"]

#: The default iterations of each iterative method (AFDM iterations, DR time steps).
MAX_ITERATIONS = {"afdm": 500, "dr": 200_000}


def _verdicts(structure: Any, members: Any) -> tuple[int, str]:
    """The self-stress count and the stability verdict of ``tenseg analyze``."""
    from ..report import analyze

    d = analyze(structure, name="shape", members=members).to_dict()
    return int(d["self_stress_count"]), str(d["verdict"])


def _find(structure: Any, members: Any, method: str, shape: str, tol: float,
          max_iterations: int | None) -> Any:
    from ..formfind import force_density_method
    from ..formfind.afdm import adaptive_force_density
    from ..formfind.relaxation import dynamic_relaxation

    its = MAX_ITERATIONS.get(method, 1) if max_iterations is None else max_iterations
    if method == "fdm":
        return force_density_method(structure, shape=shape)
    if method == "afdm":
        return adaptive_force_density(structure, shape=shape, tol=tol, max_iterations=its)
    return dynamic_relaxation(members.apply(structure).structure, tol=tol, max_iterations=its)


def _check_found(res: Any, label: str) -> None:
    """Refuse a run that found no shape (module notes), naming the cause."""
    if not res.converged:
        raise ConvergenceError(f"formfind {label} ({res.method}) did not converge: "
                               f"{res.reason}")
    s = res.structure
    strings = ~np.asarray(s.is_bar)
    q = np.asarray(res.force_density, dtype=float)
    if res.method == "dr" and strings.any() and not np.any(q[strings] > 0):
        raise ConvergenceError(
            f"formfind {label} (dr): every string is slack in the relaxed state (no string "
            "pulls): the rest lengths hold no prestress, so there is no tensegrity shape; "
            "give shorter rest lengths (or force densities) for the strings")
    if not (np.isfinite(res.residual) and np.all(np.isfinite(s.nodes))):
        raise ConvergenceError(f"formfind {label} ({res.method}): the shape is not finite "
                               f"({res.reason})")


@target_command("formfind")
@click.option("--method", type=click.Choice(["fdm", "afdm", "dr"]), default="fdm",
              show_default=True, help="Force density method, its adaptive form (Zhang and "
                                      "Ohsaki), or dynamic relaxation.")
@click.option("--shape", type=click.Choice(["reference", "canonical"]), default="reference",
              show_default=True, help="Free-standing shapes: the affine fit of the target's "
                                      "nodes, or the whitened normal form.")
@click.option("--tol", type=click.FloatRange(0, 1, min_open=True, max_open=True),
              default=1e-10, show_default=True,
              help="Relative equilibrium residual to reach (afdm, dr), in (0, 1).")
@click.option("--max-iterations", type=click.IntRange(1, 10_000_000), default=None,
              help="Iterations (afdm, default 500) or time steps (dr, default 200000).")
@click.option("-o", "--output", default=None, metavar="FILE",
              help="Write the found shape as a structure file.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def formfind_command(ctx: click.Context, /, target: str, method: str, shape: str, tol: float,
                     max_iterations: int | None, output: str | None, as_json: bool,
                     **values: Any) -> None:
    """Find the equilibrium shape of TARGET (a file or a built-in name).

    \b
    Examples:
      tenseg formfind prism --p 6 --method afdm --shape canonical --json
      tenseg formfind sphere --struts 30 -o sphere.json
      tenseg formfind net.json --method dr
    """
    try:
        if output is not None:
            check_structure_suffix(output)
        structure, label, members = target_and_members(target, ctx, values)
        with percent_progress(f"formfind {label}", quiet=as_json):
            res = _find(structure, members, method, shape, tol, max_iterations)
        _check_found(res, label)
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
    click.echo(f"formfind {label} ({method}): converged after {res.iterations} iteration(s): "
               f"{res.reason}")
    click.echo(f"relative equilibrium residual {res.residual:.3g}; self-stress states {count}; "
               f"verdict {verdict}")
    for note in res.notes:
        click.echo(f"note: {note}")
    if output is not None:
        click.echo(f"wrote {output}", err=True)
