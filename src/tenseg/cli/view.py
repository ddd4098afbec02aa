r"""``tenseg view``: the interactive HTML view from the command line.

::

    tenseg view TARGET [--PARAM VALUE ...] [-o FILE.html] [--modes K]
                       [--simulate [--t T] [--dt DT] [--perturb EPS] [--seed S] [--gravity]
                        [--damping C] [--magnify M]] [--simulation RUN.npz]
                       [--color-by kind|force|force-density] [--title TEXT]
                       [--material M] [--bar-radius R] [--string-radius R]
                       [--prestress-level F] [--stiffness KAPPA]

TARGET is a structure file or a built-in generator (its parameters follow as
``--PARAM VALUE``, as for ``tenseg analyze``).  The page shows the structure
in 3-D with member forces on hover (:func:`tenseg.view.write_view`);
``--modes K`` animates its K lowest elastic modes, ``--simulate`` a Chapter 5
simulation (:func:`tenseg.dynamics.simulate`, RK4 with the rods kept at unit
length by projection after each step) with the options and defaults of
``tenseg simulate`` (``--t 1``, ``--perturb 1e-4``, ...), its motion drawn
larger (``--magnify``, by default so that it shows as a tenth of the size),
``--simulation`` a run saved by ``tenseg simulate -o run.npz``.  Member data
the structure does not give come from the member model every command shares
(:mod:`tenseg.member_model`).  The default output is
``<name>.html`` in the current folder.  Errors are one line ``error: ...`` on
stderr with exit status 2.
"""

from __future__ import annotations

import math
import os
import re
from typing import TYPE_CHECKING, Any, NamedTuple

import click

from ..errors import StructureError, TensegError
from ..validation import check_int, check_real
from .options import (
    COLOR_BY,
    COMMAND_BYTES_PER_MEMBER,
    EXTRA,
    PROGRESS_MEMBERS,
    OneLineCommand,
    is_number,
    member_model,
    member_options,
    parse_number,
    progress_stages,
    resolve_target,
)

if TYPE_CHECKING:
    from ..dynamics import SimulationResult
    from ..member_model import MemberModel
    from ..structure import Structure

__all__ = ["COLOR_CHOICES", "run_view", "view_command"]

#: ``--color-by`` values (those of ``tenseg draw``) and the ``color_by`` of
#: :func:`tenseg.view.structure_figure`.
COLOR_CHOICES: dict[str, str | None] = COLOR_BY

#: Most RK4 steps ``--simulate`` runs (the view keeps at most 200 frames of them).
MAX_VIEW_STEPS = 2_000_000

#: Memory of an animation frame per point drawn (bytes): plotly's validated traces and the
#: page's JSON, measured with --modes 1, 12 and 50 on a 200-stage tower (about 200).
BYTES_PER_FRAME_POINT = 250.0


def default_output(label: str) -> str:
    """``<name>.html`` from a target label: ``"prism --p 5"`` gives ``prism_p5.html``."""
    base = os.path.splitext(label)[0] if os.path.splitext(label)[1] in (
        ".json", ".yaml", ".yml", ".mat") else label
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", base.replace("--", "")).strip("_.") or "structure"
    return stem + ".html"


class _Settings(NamedTuple):
    """The view's options, checked: the modes to animate and the simulation to run."""

    modes: int | None
    t: float
    dt: float
    perturb: float
    seed: int
    damping: float
    magnify: float | None


def run_view(target: str, args: list[str], *, output: str | None = None,
             modes: str | None = None, simulate: bool = False, t: str | None = None,
             dt: str | None = None, perturb: str | None = None, seed: str | None = None,
             gravity: bool = False, damping: str | None = None, magnify: str | None = None,
             simulation: str | None = None, color_by: str = "force",
             title: str | None = None, members: MemberModel | None = None,
             assumed: list[str] | None = None) -> str:
    """Build TARGET, write its view and return the path written (the work of ``tenseg view``).

    Options arrive as text (as typed) and are checked here, so that a bad
    one is a :class:`~tenseg.errors.StructureError` naming it.  ``members``
    is the member model (default
    :data:`~tenseg.member_model.DEFAULT_MEMBERS`, as every command); what it
    assumed is appended to ``assumed`` when given.

    Raises
    ------
    MissingDependencyError
        plotly is not installed (the ``view`` extra).
    StructureError
        A bad option or target; a simulation of a structure the rod model cannot take.
    FileFormatError
        ``--simulation`` names a missing file or one that is not a saved run.
    OutputError
        The output cannot be written.
    """
    from .._optional import require
    from ..member_model import DEFAULT_MEMBERS
    from ..view.interactive import write_view

    # before a simulation that can take a while
    require("plotly.graph_objects", "view", "tenseg view")
    if color_by not in COLOR_CHOICES:
        raise StructureError(f"--color-by must be one of {', '.join(COLOR_CHOICES)}; "
                             f"got {color_by!r}")
    if simulate and args and is_number(args[0]):
        raise StructureError(f"--simulate takes no value; give the simulated time as --t "
                             f"{args[0]} (as tenseg simulate does)")
    settings = _settings(modes, t, dt, perturb, seed, damping, magnify)
    _check_simulation_options(settings, simulate, simulation,
                              (t, dt, perturb, seed, damping, magnify) != (None,) * 6
                              or gravity)
    structure, label = resolve_target(target, args)
    if settings.modes is not None:
        _check_mode_frames(structure, settings.modes)
    stages = ["members", *(["simulate"] if simulate else []), "page"]
    # a bar where the work takes a second or more: a simulation, or thousands of members
    long = simulate or structure.n_members >= PROGRESS_MEMBERS
    with progress_stages(f"view {label}", stages, enabled=None if long else False) as stage:
        stage("members")
        # the members every command assumes: the hover forces are those of tenseg analyze
        done = (DEFAULT_MEMBERS if members is None else members).apply(structure)
        structure = done.structure
        if assumed is not None:
            assumed.extend(done.notes)
        run = None
        if simulation is not None:
            from ..dynamics.result import load_simulation

            run = load_simulation(simulation)
        elif simulate:
            stage("simulate")
            run = _simulated(structure, settings, gravity)
        stage("page")
        path = output if output is not None else default_output(label)
        write_view(structure, path, modes=settings.modes, simulation=run,
                   title=title or label, color_by=COLOR_CHOICES[color_by],
                   magnify=settings.magnify)
    return path


def _settings(modes: str | None, t: str | None, dt: str | None, perturb: str | None,
              seed: str | None, damping: str | None, magnify: str | None) -> _Settings:
    """The options as numbers, each checked (defaults those of ``tenseg simulate``)."""
    from .simulate import DEFAULT_PERTURB, DEFAULT_T

    k = parse_number("--modes", int, modes)
    if k is not None:
        k = check_int("--modes", k, 1, "number of lowest elastic modes to animate",
                      maximum=50)
    span = check_real("--t", parse_number("--t", float, t) if t is not None else DEFAULT_T,
                      low=0.0, low_open=True, hint="simulated time, s")
    step = check_real("--dt", parse_number("--dt", float, dt) if dt is not None else 1e-4,
                      low=0.0, low_open=True, hint="RK4 time step, s")
    eps = check_real("--perturb", parse_number("--perturb", float, perturb)
                     if perturb is not None else DEFAULT_PERTURB, low=0.0,
                     hint="relative size of the initial displacement")
    s = check_int("--seed", parse_number("--seed", int, seed) if seed is not None else 0, 0,
                  "seed of --perturb")
    c = check_real("--damping", parse_number("--damping", float, damping)
                   if damping is not None else 0.0, low=0.0, hint="string damping, N s/m")
    mag = None if magnify is None else check_real(
        "--magnify", parse_number("--magnify", float, magnify), low=0.0, low_open=True,
        hint="factor of the drawn motion")
    return _Settings(k, span, step, eps, s, c, mag)


def _check_simulation_options(settings: _Settings, simulate: bool, simulation: str | None,
                              simulated: bool) -> None:
    """``--simulate`` with its options and a bounded number of steps, or none of them."""
    if not simulate and simulated:
        raise StructureError("--t, --dt, --perturb, --seed, --damping, --magnify and --gravity "
                             "set up a simulation: give --simulate as well")
    if simulate and simulation is not None:
        raise StructureError("give either --simulate (run a simulation) or --simulation "
                             "FILE (show a saved one), not both")
    span, step = settings.t, settings.dt
    if simulate and not span / step <= MAX_VIEW_STEPS:
        raise StructureError(f"--t {span:g} with --dt {step:g} is {span / step:.3g} steps, "
                             f"more than {MAX_VIEW_STEPS:,}: give a larger --dt or a shorter "
                             "--t")


def _simulated(structure: Structure, settings: _Settings, gravity: bool) -> SimulationResult:
    """The run ``--simulate`` animates: RK4, about 200 frames, the rods kept at unit length."""
    from ..dynamics import RK4, rod_model, simulate
    from .simulate import MAX_WALL_S

    model = rod_model(structure, gravity=True if gravity else None, damping=settings.damping)
    x0 = (model.perturbed_state(settings.perturb, seed=settings.seed) if settings.perturb > 0
          else model.initial_state())
    steps = math.ceil(settings.t / settings.dt - 1e-9)
    # projected onto ||b_j|| = 1 after every step (5.27): a long playback must not
    # stop on the slow drift of the rod lengths, which tenseg simulate reports instead;
    # the wall-clock guard of tenseg simulate: a run whose pace projects past it
    # stops at once, in one line
    return simulate(model, (0.0, settings.t), x0,
                    integrator=RK4(settings.dt, max_wall_s=MAX_WALL_S),
                    save_every=max(1, steps // 200), project=True)


def _check_mode_frames(structure: Any, modes: int) -> None:
    """Refuse, before any mode is computed, a page of mode frames beyond the memory limit."""
    from ..resources import check_memory
    from ..view.interactive import frame_points, mode_frame_count

    frames = modes * mode_frame_count(structure, modes)
    points = frame_points(structure)
    check_memory(COMMAND_BYTES_PER_MEMBER["view"][0] * structure.n_members
                 + BYTES_PER_FRAME_POINT * frames * points,
                 f"view --modes {modes} of {structure.n_members:,} members ({frames:,} frames "
                 f"of {points:,} points)", "give fewer --modes")


@click.command("view", cls=OneLineCommand, context_settings=EXTRA)
@click.argument("target")
@click.option("-o", "--output", type=click.Path(), default=None,
              help="HTML file to write [default: <name>.html].")
@click.option("--modes", default=None, metavar="K",
              help="Animate the K lowest elastic modes (1 to 50).")
@click.option("--simulate", is_flag=True,
              help="Animate a simulation (Chapter 5, RK4), as tenseg simulate runs it "
                   "(at most 2,000,000 steps and simulate's wall-clock guard of 3600 s).")
@click.option("--t", default=None, metavar="FLOAT",
              help="Simulated time of --simulate (s) [default 1].")
@click.option("--dt", default=None, metavar="FLOAT", help="RK4 step of --simulate (s) "
              "[default 1e-4].")
@click.option("--perturb", default=None, metavar="FLOAT",
              help="Initial displacement of --simulate, relative to the size [default 1e-4].")
@click.option("--magnify", default=None, metavar="FLOAT",
              help="Draw the simulated motion this many times larger [default: so that it "
                   "shows as a tenth of the size].")
@click.option("--seed", default=None, metavar="INT", help="Seed of --perturb [default 0].")
@click.option("--gravity", is_flag=True, help="Gravity 9.80665 m/s^2 down in --simulate.")
@click.option("--damping", default=None, metavar="FLOAT",
              help="Linear string damping of --simulate (N s/m) [default 0].")
@click.option("--simulation", default=None, metavar="RUN.npz",
              help="Animate a run saved by tenseg simulate -o RUN.npz.")
@click.option("--color-by", default="force", show_default=True,
              metavar="[kind|force|force-density]",
              help="Colour members by kind (bars dark red, strings blue), by force sigma l (N) "
                   "or by force density sigma (N/m), with a colour bar (as tenseg draw).")
@click.option("--title", default=None, help="Title of the page [default: the target].")
@member_options
@click.pass_context
def view_command(ctx: click.Context, /, target: str, **options: Any) -> None:
    """Write an interactive 3-D view of TARGET (a file or a built-in name) as one HTML file.

    Member forces show on hover; --modes animates the lowest elastic modes,
    --simulate a simulation.  The file opens in a browser without a network.

    \b
    Examples:
      tenseg view prism
      tenseg view prism --p 5 --modes 4 -o prism5.html
      tenseg view class1-prism --simulate --t 2
    """
    assumed: list[str] = []
    try:
        options["members"] = member_model(options)
        path = run_view(target, list(ctx.args), assumed=assumed, **options)
    except TensegError as exc:
        click.echo(f"error: {exc}", err=True)
        ctx.exit(2)
    for note in assumed:
        click.echo(f"assumed: {note}", err=True)
    click.echo(f"wrote {path}", err=True)
