"""``tenseg solve``: nonlinear statics under loads and actuated rest lengths.

::

    tenseg solve TARGET [--load NODE:FX,FY[,FZ] ...] [--rest-length MEMBER:L0 ...]
                        [--fix NODE ...] [--steps K] [--method newton|arc-length]
                        [--rigid-bars] [--json]

By default the loads and rest lengths stored in the file; ``--load`` adds a load
(N) on a node (0-based index), ``--rest-length`` sets the rest length (m) that a
member (0-based, bars first) reaches at the end of the path.  Missing member data
come from the member model of ``tenseg analyze``.  Prints the residual, the
iterations, the largest displacement, the slack members and the verdict;
``--json`` prints one strict-JSON object with ``converged``, ``iterations``,
``residual``, ``self_stress_count``, ``verdict``, ``load_factor``,
``max_displacement``, ``slack_members``, ``limit_point`` (and ``reason``,
``limit_load_factor``, ``lowest_eigenvalue``).

A path that does not reach the full load is one line ``error: ...`` and exit
status 2 naming the cause: a mechanism under the load (a singular tangent at
the start), every string slack (the bars alone a mechanism), rest lengths no
shorter than the strings, a limit point under load control (``--method
arc-length`` follows the path through it), or the step that failed.  A path
past a limit point that reaches the full load (arc length) exits 0 with
``limit_point`` true.  Hostile sizes are refused before the work: the memory
of the command (:data:`~tenseg.cli.options.COMMAND_BYTES_PER_MEMBER`) and the
load steps times the members (:data:`MAX_STEP_MEMBERS`).
"""

from __future__ import annotations

from typing import Any

import click
import numpy as np

from ..errors import ConvergenceError, StructureError, TensegError
from .options import (
    check_range,
    echo_json,
    fail,
    percent_progress,
    target_and_members,
    target_command,
)

__all__ = ["solve_command"]


def _loads(structure: Any, specs: tuple[str, ...]) -> np.ndarray | None:
    W = None if structure.loads is None else np.array(structure.loads, dtype=float)
    for spec in specs:
        try:
            node, comps = spec.split(":")
            i = int(node)
            f = [float(c) for c in comps.split(",")]
        except ValueError:
            raise StructureError(f"--load {spec!r}: write NODE:FX,FY[,FZ] (a 0-based node "
                                 "index, the force in N)") from None
        if not 0 <= i < structure.n_nodes or len(f) != structure.dim:
            raise StructureError(f"--load {spec!r}: node must be 0..{structure.n_nodes - 1} "
                                 f"and the force have {structure.dim} components")
        for c in f:
            check_range(f"--load {spec!r}:", c)
        W = np.zeros(structure.nodes.shape) if W is None else W
        W[:, i] += f
    return W


def _rest(structure: Any, specs: tuple[str, ...]) -> np.ndarray | None:
    if not specs:
        return None
    l0 = np.array(structure.resolved().rest_length, dtype=float)
    for spec in specs:
        try:
            key, value = spec.split(":")
            k, v = int(key), float(value)
        except ValueError:
            raise StructureError(f"--rest-length {spec!r}: write MEMBER:L0 (a 0-based member "
                                 "index, bars first, the rest length in m)") from None
        if not 0 <= k < structure.n_members or not v > 0:
            raise StructureError(f"--rest-length {spec!r}: member must be "
                                 f"0..{structure.n_members - 1} and L0 positive")
        check_range(f"--rest-length {spec!r}:", v)
        l0[k] = v
    return l0


#: The most load steps times members of one path (the arc-length method's path takes at
#: most 1000 steps whatever --steps): each step factors the tangent a few times, some
#: 2-5 microseconds a member, so 2e8 are some minutes.
MAX_STEP_MEMBERS = 2e8


def check_solve_work(structure: Any, steps: int, method: str) -> None:
    """Refuse a path of more than :data:`MAX_STEP_MEMBERS` step-members, before it runs."""
    from ..errors import ResourceLimitError

    work = float(max(structure.n_members, 1)) * (min(steps, 1000) if method == "arc-length"
                                                 else steps)
    if work > MAX_STEP_MEMBERS:
        most = max(int(MAX_STEP_MEMBERS // max(structure.n_members, 1)), 1)
        raise ResourceLimitError(
            f"a path of {steps:,} load steps on {structure.n_members:,} members is "
            f"{work:.3g} step-members, more than the limit of {MAX_STEP_MEMBERS:.3g}: give "
            f"fewer steps (--steps {most:,} at most)", estimate=work, limit=MAX_STEP_MEMBERS)


#: The Newton iterations of one path times (members + 200): an iteration factors the
#: tangent some five times (the step, its determinant, the crossing checks), some
#: milliseconds on a hundred members, so a path that halves its steps for ever stops within
#: some seconds; a path of ordinary steps keeps 25 iterations a step whatever its size.
MAX_PATH_WORK = 2.5e5


def path_budget(structure: Any, steps: int) -> int:
    """The Newton iterations a path may spend (:data:`MAX_PATH_WORK`; the arc-length path
    takes a tenth of it in steps, from 100 to 1000)."""
    return max(25 * steps, int(MAX_PATH_WORK // (structure.n_members + 200)))


def _check_path(path: Any, label: str, l0: np.ndarray | None) -> None:
    """Refuse a path that did not reach the full load, naming the cause: every string
    slack, a limit point, or the step that failed (its reason)."""
    if path.converged:
        return
    f = path.final
    strings = np.flatnonzero(~np.asarray(path.structure.is_bar))
    at = f"the last equilibrium is at load factor {f.load_factor:.6g}"
    if strings.size and np.isin(strings, f.slack_members).all():
        raise ConvergenceError(
            f"solve {label}: every string is slack at load factor {f.load_factor:.6g}: the "
            "bars alone are a mechanism and carry no more load; give shorter rest lengths "
            f"(more prestress) or a smaller load ({path.reason})")
    if l0 is not None and strings.size and np.all(l0[strings] >= f.lengths[strings]):
        raise ConvergenceError(
            f"solve {label}: the rest lengths asked for are no shorter than the strings "
            f"(every string would be slack at the end of the path): {at}; give rest lengths "
            f"below the strings' lengths ({path.reason})")
    if "max_path_iterations" in path.reason:
        raise ConvergenceError(
            f"solve {label}: the path needs more Newton iterations than the command line "
            f"gives it (25 a load step, or {MAX_PATH_WORK:.3g} over the members + 200): {at}; "
            "give more --steps (a smaller load step) or a smaller load or actuation "
            f"({path.reason})")
    if path.limit_point:
        raise ConvergenceError(
            f"solve {label}: the load passes a limit point at load factor "
            f"{path.limit_load_factor:.6g}; the structure carries no more under load "
            f"control: reduce the load, or follow the path with --method arc-length "
            f"({path.reason})")
    raise ConvergenceError(f"solve {label} did not converge: {path.reason}; {at}")


@target_command("solve")
@click.option("--load", "load_specs", multiple=True, metavar="NODE:FX,FY,FZ",
              help="Add a load (N) on a node (0-based); repeat for more.")
@click.option("--rest-length", "rest_specs", multiple=True, metavar="MEMBER:L0",
              help="The rest length (m) a member (0-based, bars first) reaches; repeat.")
@click.option("--fix", "fix", multiple=True, type=int, metavar="NODE",
              help="Hold a node (0-based) in every direction; repeat for more.")
@click.option("--steps", type=click.IntRange(1, 10000), default=10, show_default=True,
              help="Load steps (or the first arc length as 1/steps of the path).")
@click.option("--method", type=click.Choice(["newton", "arc-length"]), default="newton",
              show_default=True, help="Load control, or arc length through limit points.")
@click.option("--rigid-bars", is_flag=True, help="Bars keep their lengths (rigid rods).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def solve_command(ctx: click.Context, /, target: str, load_specs: tuple[str, ...],
                  rest_specs: tuple[str, ...], fix: tuple[int, ...], steps: int, method: str,
                  rigid_bars: bool,
                  as_json: bool, **values: Any) -> None:
    """Solve the nonlinear statics of TARGET (a file or a built-in name).

    \b
    Examples:
      tenseg solve prism --fix 0 --fix 1 --fix 2 --load 3:0,0,-10 --json
      tenseg solve structure.json --steps 20 --method arc-length
      tenseg solve prism --fix 0 --fix 1 --fix 2 --rest-length 9:1.1
    """
    from ..statics import self_stress
    from ..statics.nonlinear import nonlinear_statics

    try:
        structure, label, members = target_and_members(target, ctx, values)
        if fix:
            bad = [i for i in fix if not 0 <= i < structure.n_nodes]
            if bad:
                raise StructureError(f"--fix {bad[0]}: nodes are 0..{structure.n_nodes - 1}")
            mask = np.array(structure.supports, dtype=bool)
            mask[:, list(fix)] = True
            structure = structure.with_supports(mask)
        s = members.apply(structure).structure
        W = _loads(s, load_specs)
        l0 = _rest(s, rest_specs)
        check_solve_work(s, steps, method)
        with percent_progress(f"solve {label}", quiet=as_json):
            budget = path_budget(s, steps)
            path = nonlinear_statics(s, loads=W, rest_length=l0, steps=steps, method=method,
                                     rigid_bars=rigid_bars, max_path_iterations=budget,
                                     max_steps=min(1000, max(100, budget // 10)))
        _check_path(path, label, l0)
        count = self_stress(path.final.structure, bases=False).n_self_stress
    except TensegError as exc:
        fail(exc)
    d = path.to_dict()
    data = {k: d[k] for k in ("converged", "iterations", "residual", "verdict", "load_factor",
                              "max_displacement", "slack_members", "limit_point",
                              "limit_load_factor", "lowest_eigenvalue", "reason")}
    data["self_stress_count"] = int(count)
    if as_json:
        echo_json(data)
        return
    f = path.final
    click.echo(f"solve {label} ({method}): {path.reason}; load factor {f.load_factor:.6g}, "
               f"{path.iterations} Newton iterations")
    click.echo(f"relative residual {f.residual:.3g}; largest displacement "
               f"{f.max_displacement:.6g} m; slack members {f.slack_members.tolist() or 'none'}")
    click.echo(f"lowest tangent eigenvalue {f.lowest_eigenvalue:.6g} N/m: {f.verdict}"
               + ("; a limit point on the path" if path.limit_point else ""))
