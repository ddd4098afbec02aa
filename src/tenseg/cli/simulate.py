r"""The logic of ``tenseg simulate`` (Chapter 5 dynamics from the command line).

::

    tenseg simulate TARGET [--t 1] [--dt 1e-4] [--gravity] [--damping C] [--perturb 1e-4]
                           [--seed S] [--adaptive] [--save-every K] [--json] [-o run.npz]
                           [--max-steps N] [--max-wall S] [--material M] [--bar-radius R]
                           [--string-radius R] [--prestress-level F] [--stiffness KAPPA]
                           [--core auto|compiled|numpy] [--copies N]
                           [--prestress-levels A,B,...] [--damping-levels C,D,...]
                           [--PARAM VALUE ...]

TARGET is a structure file or a built-in generator (its parameters follow as
``--PARAM VALUE``, as for ``tenseg analyze``).  The structure becomes a rod
model (:func:`tenseg.dynamics.rod_model`: each bar a rigid rod in the
coordinates :math:`q = (r, b)`, :math:`\|b\| = 1`, strings that pull only when
longer than their rest length (5.18)); its motion over ``[0, t]`` is
integrated by fixed-step RK4 (or DOP853 with ``--adaptive``) from the
structure's configuration displaced by a reproducible random amount of
relative size ``--perturb`` (default 1e-4; 0 starts at rest in it).  Member
data the structure does not give come from the member model that every
command shares (:mod:`tenseg.member_model`: steel, bars of 10 mm, strings of
1 mm, the prestress at 30 % of yield in the most stressed string), so that
the strings stay taut under the default perturbation.  The summary gives what
was assumed, the largest motion of a node, the energies (kinetic, string
potential, gravity) at the start and the end and their drift, the largest
:math:`|\|b_j\| - 1|`, and the number of times a string went slack.

``--core`` picks the implementation of RK4: ``compiled`` the numba loop of
:class:`~tenseg.dynamics.CompiledRK4` (the ``fast`` extra; the same trajectory to
rounding), ``numpy`` the reference, ``auto`` (default) the compiled one for RK4 runs
whose numpy work is estimated above a second
(:func:`tenseg.dynamics.fast.choose_core`).  Where numba is missing the numpy path
runs and the summary says so once.  ``--copies N`` (or a list of
``--prestress-levels`` or ``--damping-levels``) runs a batch
(:func:`tenseg.dynamics.simulate_batch`): copy k starts from the displacement of
seed ``--seed`` + k, takes the k-th level, and the summary is a table of the copies.

:func:`run_simulate` checks the options, builds the structure and its
integrator, runs :func:`tenseg.dynamics.run.simulation_run` (the model, the
integration and the summary, a :class:`~tenseg.dynamics.run.SimulationRun`) and
prints the summary through ``echo``; :data:`simulate_command` is the click command
that calls it (registered as ``tenseg simulate`` by :mod:`tenseg.cli`).  Every bad input raises a
:class:`~tenseg.errors.TensegError` whose message is one line naming the
option, its value and what is admissible; the command prints it and exits
with status 2.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import IO, TYPE_CHECKING, Any, NamedTuple

import click

from ..dynamics import STANDARD_GRAVITY
from ..dynamics.run import SimulationRun, simulation_run, structure_size
from ..errors import StructureError, TensegError
from ..validation import check_int, check_real
from .options import (
    EXTRA,
    OneLineCommand,
    fail,
    is_number,
    member_model,
    member_options,
    parse_number,
    resolve_target,
)

if TYPE_CHECKING:
    from ..dynamics import RK4, Adaptive, BatchResult
    from ..member_model import MemberModel
    from ..structure import Structure

# SimulationRun is tenseg.dynamics.run's, named here too (what tenseg simulate returns);
# STANDARD_GRAVITY is the rod model's, the gravity of --gravity.
__all__ = ["DEFAULT_DT", "DEFAULT_PERTURB", "DEFAULT_T", "LEVEL_OPTIONS", "SIMULATE_OPTIONS",
           "STANDARD_GRAVITY", "SimulationRun", "run_simulate", "simulate_command"]

#: The options of ``tenseg simulate``: (flag, keyword of run_simulate, kind, help).
SIMULATE_OPTIONS: tuple[tuple[str, str, type, str], ...] = (
    ("--t", "t", float, "simulated time (s), > 0 [default 1]"),
    ("--dt", "dt", float, "time step of RK4 (s), > 0 [default 1e-4]; with --adaptive the "
                          "largest step (default: none)"),
    ("--damping", "damping", float, "linear string damping c (N s/m), active while a string "
                                    "is taut, >= 0 [default 0]"),
    ("--perturb", "perturb", float, "displace every node by a random amount of relative size "
                                    "EPS, >= 0 [default 1e-4; 0: start at rest in the given "
                                    "configuration]"),
    ("--seed", "seed", int, "seed of the --perturb displacement, >= 0 [default 0]"),
    ("--save-every", "save_every", int, "keep every K-th step, >= 1 [default: about 1000 "
                                        "states in all]"),
    ("--max-steps", "max_steps", int, "step bound, >= 1 [default 100,000,000 with RK4, "
                                      "1,000,000 with --adaptive]: a run that needs more is "
                                      "refused or stopped"),
    ("--max-wall", "max_wall", float, "wall-clock guard (s), > 0 [default 3600]: the run "
                                      "stops past it, or once its pace projects past it"),
    ("--copies", "copies", int, "run a batch of N copies, >= 1 (copy k: seed --seed + k, "
                                "the k-th of the levels); with a list of levels, its length"),
)

#: The batch options that take a comma-separated list of numbers: (flag, keyword, help).
LEVEL_OPTIONS: tuple[tuple[str, str, str], ...] = (
    ("--prestress-levels", "prestress_levels", "a batch whose copies scale the string "
                                               "prestress by A, B, ... (>= 0; 1: the "
                                               "structure's own), one value for every copy "
                                               "or one per copy"),
    ("--damping-levels", "damping_levels", "a batch whose copies have string damping C, D, "
                                           "... (N s/m, >= 0), one value for every copy or "
                                           "one per copy"),
)

#: Simulated time (s) of ``tenseg simulate`` without ``--t``.
DEFAULT_T = 1.0

#: Relative size of the initial displacement without ``--perturb``: small enough that the
#: strings of the default member model (prestrain about 1e-3) stay taut, large enough to see.
DEFAULT_PERTURB = 1e-4

#: RK4's step (s) of ``tenseg simulate`` without ``--dt``.
DEFAULT_DT = 1e-4

#: Most RK4 steps one command runs (a typo such as --dt 1e-9 would run for days);
#: ``--max-steps`` changes it.  The adaptive bound is :data:`.integrate.ADAPTIVE_MAX_STEPS`.
MAX_STEPS = 100_000_000

#: Wall-clock guard of one command (s); ``--max-wall`` changes it.
MAX_WALL_S = 3600.0

#: Largest displacement ``--perturb`` times the structure's size may ask for (m, relative to
#: a size of at least 1): beyond it the squared coordinates overflow.
MAX_DISPLACEMENT = 1e150


# --------------------------------------------------------------------------- progress
class _Progress:
    """The progress bar of a run on stderr: drawn only on a terminal and after ~1 s.

    ``force``: True draws it whatever stderr is; False never; None (default)
    on a terminal, once the run has lasted ``delay`` seconds (short runs stay
    quiet).  On a terminal it is a :mod:`rich` bar (fraction, elapsed and
    remaining time) that disappears when the run ends, as the other tenseg
    commands draw theirs; forced onto a file or pipe (a log) it is one plain
    line rewritten with carriage returns and ended with a newline.
    """

    def __init__(self, label: str, force: bool | None = None, delay: float = 1.0,
                 stream: IO[str] | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = self.tty if force is None else force
        self.delay = 0.0 if force else delay
        self.label = label
        self.start = time.perf_counter()
        self.drawn = False
        self.last = -1
        self.bar: Any = None
        self.task: Any = None

    def _rich(self) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            Progress,
            TaskProgressColumn,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.bar = Progress(TextColumn(f"simulating {self.label}"), BarColumn(),
                            TaskProgressColumn(), TimeElapsedColumn(), TimeRemainingColumn(),
                            console=Console(file=self.stream, force_terminal=True),
                            transient=True)
        self.task = self.bar.add_task("run", total=100)
        self.bar.start()

    def __call__(self, fraction: float) -> None:
        if not self.enabled:
            return
        if time.perf_counter() - self.start < self.delay and fraction < 1.0:
            return
        pct = int(100 * min(max(float(fraction), 0.0), 1.0))
        if pct == self.last:
            return
        self.last = pct
        self.drawn = True
        if self.tty:
            if self.bar is None:
                self._rich()
            self.bar.update(self.task, completed=pct, refresh=pct == 100)
            return
        bar = "#" * (pct * 30 // 100)
        self.stream.write(f"\rsimulating {self.label} [{bar:<30}] {pct:3d}%")
        self.stream.flush()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
        elif self.drawn:
            self.stream.write("\n")
            self.stream.flush()


# --------------------------------------------------------------------------- the work
class _Settings(NamedTuple):
    """The options of a run, checked (None: the default, which depends on the integrator)."""

    t: float
    dt: float | None
    damping: float
    perturb: float
    seed: int
    save_every: int | None
    max_steps: int | None
    max_wall: float
    core: str = "auto"


class _Batch(NamedTuple):
    """The batch options, checked: the copies and the per-copy levels (None: not given)."""

    copies: int
    prestress: tuple[float, ...] | None
    dampings: tuple[float, ...] | None


def run_simulate(target: str, args: Sequence[str] = (), *, t: float | str = DEFAULT_T,
                 dt: float | str | None = None, gravity: bool = False,
                 damping: float | str = 0.0, perturb: float | str = DEFAULT_PERTURB,
                 seed: int | str = 0, members: MemberModel | None = None,
                 adaptive: bool = False, save_every: int | str | None = None,
                 max_steps: int | str | None = None, max_wall: float | str | None = None,
                 as_json: bool = False, output: str | None = None,
                 progress: bool | None = None, core: str = "auto",
                 copies: int | str | None = None, prestress_levels: str | None = None,
                 damping_levels: str | None = None,
                 echo: Callable[..., Any] = click.echo) -> SimulationRun | BatchResult:
    r"""Simulate TARGET and print the summary: the work of ``tenseg simulate``.

    Parameters
    ----------
    target : str
        A structure file, or the name of a built-in generator
        (:func:`tenseg.cli.resolve_target`).
    args : sequence of str
        The generator's parameters, ``["--n", "10"]``.
    t : float
        Simulated time (s), > 0 (default :data:`DEFAULT_T`, 1 s).
    dt : float, optional
        RK4 time step (s), > 0 (default 1e-4).  With ``adaptive`` the largest
        step of the adaptive integrator (default: unlimited).
    gravity : bool
        Add gravity :math:`g` = 9.80665 m/s^2 along the last axis, downwards
        (:data:`STANDARD_GRAVITY`).
    damping : float
        Linear string damping c >= 0 (N s/m), active only while a string is taut.
    perturb : float
        Relative size eps >= 0 of a reproducible random displacement of every
        node (rod lengths kept; default :data:`DEFAULT_PERTURB`); 0 starts in
        the structure's configuration.
    seed : int
        Seed of that displacement, >= 0.
    members : MemberModel, optional
        The member model for the member data the structure does not give
        (default :data:`tenseg.member_model.DEFAULT_MEMBERS`, as every command).
    adaptive : bool
        Integrate with :class:`~tenseg.dynamics.Adaptive` (scipy's DOP853,
        rtol 1e-9, atol 1e-12) instead of fixed-step RK4.
    save_every : int, optional
        Keep every k-th step (default: about 1000 states in all).
    max_steps : int, optional
        Step bound (default :data:`MAX_STEPS` with RK4,
        :data:`~tenseg.dynamics.integrate.ADAPTIVE_MAX_STEPS` adaptive): a run
        that needs more is refused before it starts (RK4, or an adaptive one
        with ``dt``) or stopped (:class:`~tenseg.dynamics.Adaptive`).
    max_wall : float, optional
        Wall-clock guard (s, default :data:`MAX_WALL_S`): the run stops past
        it, or as soon as its pace so far projects past it.
    as_json : bool
        Print one strict-JSON object instead of the text summary.
    output : str, optional
        Write the whole result (``.npz``, :meth:`SimulationResult.save`).
    progress : bool, optional
        Progress bar on stderr: None (default) on a terminal for runs longer
        than about 1 s.
    core, copies, prestress_levels, damping_levels : optional
        ``--core`` (auto, compiled or numpy), ``--copies`` and the comma-separated
        per-copy levels of a batch (:func:`tenseg.dynamics.simulate_batch`).
    echo : callable
        Prints a line (``click.echo``); ``echo(text, err=True)`` for messages.

    Returns
    -------
    SimulationRun or BatchResult
        What was printed (a batch: its :class:`~tenseg.dynamics.BatchResult`).

    Raises
    ------
    StructureError
        For a bad option value (naming it, its value and the admissible
        range), a target that is neither a file nor a generator, or a
        structure the rod model cannot take (no bars, a bar of zero length or
        mass, class k > 1 ...).
    SolverError
        When the integration blows up (e.g. "dt = 0.1 is too large").
    """
    settings = _settings(t, dt, damping, perturb, seed, save_every, max_steps,
                         max_wall)._replace(core=_core(core, adaptive))
    batch = _batch_settings(copies, prestress_levels, damping_levels, adaptive)
    _check_extra_args(target, args)
    structure, label, assumed = _structure(target, args, members)
    _check_perturb(settings.perturb, structure)
    if batch is not None:
        return _run_batch(structure, label, settings, batch, gravity=gravity,
                          as_json=as_json, output=output, progress=progress, echo=echo)
    integrator, every = _integrator(settings, adaptive, structure)
    _check_saved_memory(structure, label, integrator, settings.t, every)
    with _progress(label, progress) as bar:
        run = simulation_run(structure, settings.t, integrator, label=label, gravity=gravity,
                             damping=settings.damping, perturb=settings.perturb,
                             seed=settings.seed, save_every=every, progress=bar,
                             assumed=assumed, output=output)
    echo(run.to_json() if as_json else run.to_text())
    if output is not None:
        echo(f"wrote {label}: {run.saved} states of {run.steps} steps to {output}", err=True)
    return run


@contextmanager
def _progress(label: str, force: bool | None) -> Iterator[_Progress]:
    """The progress bar of a run, closed when it ends."""
    bar = _Progress(label, force=force)
    try:
        yield bar
    finally:
        bar.close()


def _settings(t: float | str, dt: float | str | None, damping: float | str,
              perturb: float | str, seed: int | str, save_every: int | str | None,
              max_steps: int | str | None, max_wall: float | str | None) -> _Settings:
    """Each option as a number in its range, or a one-line error naming it."""
    t = check_real("--t", parse_number("--t", float, t), low=0.0, low_open=True,
                   hint="simulated time, s")
    dt = parse_number("--dt", float, dt)
    if dt is not None:
        dt = check_real("--dt", dt, low=0.0, low_open=True, hint="time step, s")
    damping = check_real("--damping", parse_number("--damping", float, damping), low=0.0,
                         hint="linear string damping, N s/m")
    perturb = check_real("--perturb", parse_number("--perturb", float, perturb), low=0.0,
                         hint="relative size of the initial displacement")
    seed = check_int("--seed", parse_number("--seed", int, seed), 0, "seed of --perturb")
    save_every = parse_number("--save-every", int, save_every)
    if save_every is not None:
        save_every = check_int("--save-every", save_every, 1, "keep every K-th step")
    max_steps = parse_number("--max-steps", int, max_steps)
    if max_steps is not None:
        max_steps = check_int("--max-steps", max_steps, 1, "the step bound")
    max_wall = parse_number("--max-wall", float, max_wall)
    wall_guard = MAX_WALL_S if max_wall is None else check_real(
        "--max-wall", max_wall, low=0.0, low_open=True, hint="the wall-clock guard, s")
    return _Settings(t, dt, damping, perturb, seed, save_every, max_steps, wall_guard)


def _core(core: str, adaptive: bool) -> str:
    """``--core`` checked: one of auto, compiled, numpy; compiled runs RK4 only."""
    from ..dynamics.fast import CORES

    if core not in CORES:
        raise StructureError(f"--core {core!r} is not a core; give --core auto, compiled or "
                             "numpy")
    if core == "compiled" and adaptive:
        raise StructureError("--core compiled runs fixed-step RK4 only, not --adaptive: drop "
                             "--adaptive (and give --dt), or give --core auto or numpy")
    return core


def _levels(flag: str, text: str | None, hint: str) -> tuple[float, ...] | None:
    """A comma-separated list of numbers >= 0 (None: not given)."""
    if text is None:
        return None
    items = [item.strip() for item in str(text).split(",")]
    if not items or any(not item for item in items):
        raise StructureError(f"{flag} {text!r} must be numbers separated by commas, like "
                             f"{flag} 0.5,1,2 ({hint})")
    return tuple(check_real(flag, parse_number(flag, float, item), low=0.0, hint=hint)
                 for item in items)


def _batch_settings(copies: int | str | None, prestress_levels: str | None,
                    damping_levels: str | None, adaptive: bool) -> _Batch | None:
    """The batch asked for (None: a single run), its copies agreeing with the levels."""
    pre = _levels("--prestress-levels", prestress_levels, "prestress levels, >= 0")
    damp = _levels("--damping-levels", damping_levels, "string damping, N s/m, >= 0")
    n = parse_number("--copies", int, copies)
    if n is None and pre is None and damp is None:
        return None
    if adaptive:
        raise StructureError("a batch (--copies, --prestress-levels, --damping-levels) runs "
                             "fixed-step RK4: drop --adaptive (and give --dt)")
    lengths = {len(v) for v in (pre, damp) if v is not None and len(v) > 1}
    if n is not None:
        n = check_int("--copies", n, 1, "copies in the batch")
    if len(lengths) > 1:
        raise StructureError(f"--prestress-levels gives {len(pre or ())} values and "
                             f"--damping-levels {len(damp or ())}: give them one value each "
                             "for every copy, or as many as the copies")
    if n is None:
        n = lengths.pop() if lengths else 1
    elif lengths and lengths != {n}:
        flag = "--prestress-levels" if pre is not None and len(pre) > 1 else "--damping-levels"
        raise StructureError(f"{flag} gives {lengths.pop()} values for --copies {n}: give one "
                             "value for every copy, or one per copy")
    return _Batch(n, pre, damp)


def _run_batch(structure: Structure, label: str, settings: _Settings, batch: _Batch, *,
               gravity: bool, as_json: bool, output: str | None, progress: bool | None,
               echo: Callable[..., Any]) -> BatchResult:
    """The batch of copies: bounded in steps and memory, run, printed."""
    from ..dynamics.run import simulation_batch

    dt, steps = _rk4_steps(settings, batch.copies)
    every = settings.save_every or max(1, steps // 1000)
    with _progress(label, progress) as bar:
        result = simulation_batch(
            structure, settings.t, dt, copies=batch.copies, label=label, gravity=gravity,
            damping=settings.damping, prestress=batch.prestress, dampings=batch.dampings,
            perturb=settings.perturb, seed=settings.seed, save_every=every,
            max_wall_s=settings.max_wall, core=settings.core, progress=bar, output=output)
    echo(result.to_json() if as_json else result.to_text())
    if output is not None:
        echo(f"wrote {label}: a batch of {result.copies} copies, {result.times.size} states "
             f"each, to {output}", err=True)
    return result


def _check_saved_memory(structure: Structure, label: str, integrator: RK4 | Adaptive,
                        t: float, every: int) -> None:
    """Refuse an RK4 run whose saved states would exceed the memory limit."""
    from ..dynamics.run import saved_state_bytes
    from ..resources import check_memory

    dt = getattr(integrator, "dt", None)
    if dt is None:
        return  # adaptive: its steps are bounded by --max-steps, not known before
    saved = math.ceil(t / dt - 1e-9) // every + 2
    check_memory(saved * saved_state_bytes(structure),
                 f"{label}: {saved:,} saved states (--save-every {every})",
                 "give a larger --save-every or a shorter --t")


def _check_extra_args(target: str, args: Sequence[str]) -> None:
    """Name the simulate options when an argument is neither theirs nor the generator's."""
    from ..topologies import GENERATORS as gens

    known = ", ".join([flag for flag, *_ in SIMULATE_OPTIONS] + [f for f, *_ in LEVEL_OPTIONS])
    known += ", --core, --gravity, --adaptive, --json, -o"
    params = {p.cli for p in gens[target].params} if target in gens else set()
    for tok in args:
        if tok.startswith("-") and not tok.startswith("--") and not is_number(tok):
            raise StructureError(f"simulate: unknown option {tok!r}; options: {known}")
        if tok.startswith("--") and tok[2:].partition("=")[0] not in params:
            where = (f"; {target}'s parameters: "
                     f"{', '.join('--' + p for p in sorted(params)) or 'none'}"
                     if target in gens else "")
            raise StructureError(f"simulate: unknown option {tok!r}; options: {known}{where}")


def _structure(target: str, args: Sequence[str], members: MemberModel | None
               ) -> tuple[Structure, str, tuple[str, ...]]:
    """The structure to simulate, its label and what the member model assumed for it."""
    from ..member_model import DEFAULT_MEMBERS

    structure, label = resolve_target(target, args)
    if structure.n_bars == 0:
        raise StructureError(f"{label} has no bars: tenseg simulate moves rigid rods (the bars) "
                             "under the string forces; give a structure with at least one bar")
    model_of_members = DEFAULT_MEMBERS if members is None else members
    assumed = model_of_members.apply(structure) if structure.class_k == 1 else None
    if assumed is None:
        return structure, label, ()
    return assumed.structure, label, assumed.notes


def _check_perturb(perturb: float, structure: Structure) -> None:
    """Refuse a displacement whose squared coordinates would overflow."""
    size = structure_size(structure)
    if perturb * max(size, 1.0) > MAX_DISPLACEMENT:
        raise StructureError(f"--perturb {perturb:g} is out of range: times the structure's "
                             f"size ({size:.3g} m) it displaces the nodes by more than "
                             f"{MAX_DISPLACEMENT:g} m, where the arithmetic overflows; give "
                             f"--perturb <= {MAX_DISPLACEMENT / max(size, 1.0):.3g}")


def _rk4_steps(settings: _Settings, copies: int = 1) -> tuple[float, int]:
    """(dt, steps) of a fixed-step run of the options (dt :data:`DEFAULT_DT` unless given);
    a run (or ``copies`` of it) of more than ``--max-steps`` is refused before it starts."""
    t = settings.t
    dt = DEFAULT_DT if settings.dt is None else settings.dt
    bound = MAX_STEPS if settings.max_steps is None else settings.max_steps
    work = copies * (t / dt)
    if not work <= bound:
        if copies == 1:
            raise StructureError(f"--t {t:g} with --dt {dt:g} is {work:.3g} steps, more than "
                                 f"--max-steps {bound:,}: give a larger --dt, a shorter --t or "
                                 "a larger --max-steps")
        raise StructureError(f"--copies {copies:,} of --t {t:g} with --dt {dt:g} is "
                             f"{work:.3g} copy-steps, more than --max-steps {bound:,}: give "
                             "fewer --copies, a larger --dt, a shorter --t or a larger "
                             "--max-steps")
    return dt, math.ceil(t / dt - 1e-9)


def _integrator(settings: _Settings, adaptive: bool,
                structure: Structure | None = None) -> tuple[RK4 | Adaptive, int]:
    """The integrator of the options and the steps kept (about 1000 states by default).

    A run that needs more than ``--max-steps`` is refused before it starts.  RK4 is
    :class:`~tenseg.dynamics.CompiledRK4` where ``--core`` asks for it, or ``auto``
    finds the run long enough (:func:`~tenseg.dynamics.fast.choose_core`).
    """
    from ..dynamics import RK4, Adaptive, CompiledRK4
    from ..dynamics.fast import choose_core
    from ..dynamics.integrate import ADAPTIVE_MAX_STEPS

    t, dt = settings.t, settings.dt
    integrator: RK4 | Adaptive
    if adaptive:
        bound = ADAPTIVE_MAX_STEPS if settings.max_steps is None else settings.max_steps
        if dt is not None and not t / dt <= bound:
            raise StructureError(f"--t {t:g} with --adaptive --dt {dt:g} (the largest step) is at "
                                 f"least {t / dt:.3g} steps, more than --max-steps {bound:,}: "
                                 "give a larger --dt, a shorter --t or a larger --max-steps")
        integrator = Adaptive(max_step=math.inf if dt is None else dt, max_steps=bound,
                              max_wall_s=settings.max_wall)
        steps_estimate = None
    else:
        dt, steps_estimate = _rk4_steps(settings)
        members = 0 if structure is None else int(structure.n_members)
        kind = CompiledRK4 if choose_core(settings.core, steps_estimate,
                                          members) == "compiled" else RK4
        integrator = kind(dt, max_wall_s=settings.max_wall)
    every = settings.save_every
    return integrator, max(1, (steps_estimate or 1000) // 1000) if every is None else every


# --------------------------------------------------------------------------- the command
def _simulate(ctx: click.Context, /, target: str, gravity: bool, adaptive: bool, as_json: bool,
              output: str | None, progress: bool | None, core: str, **values: Any) -> None:
    """Simulate the motion of TARGET (a file or a built-in name): Chapter 5 dynamics.

    Each bar is a rigid rod, each string a spring that cannot push (5.18).
    The summary gives the energies at the start and the end, their drift,
    the largest | ||b|| - 1 | and the slack events; --json prints it as one
    object, -o saves the whole run (.npz).

    \b
    Examples:
      tenseg simulate prism --t 1 --perturb 1e-3
      tenseg simulate ball --t 2 --damping 0.5 --perturb 0.01 --json
      tenseg simulate snelson-tower --n 10 --t 0.5 -o tower.npz
      tenseg simulate prism --t 0.1 --copies 8 --perturb 1e-3
      tenseg simulate prism --t 0.1 --prestress-levels 0.5,1,2 --json
    """
    given = {k: v for k, v in values.items() if v is not None}
    try:
        given["members"] = member_model(given)
        run_simulate(target, ctx.args, gravity=gravity, adaptive=adaptive, as_json=as_json,
                     output=output, progress=progress, core=core, **given)
    except TensegError as exc:
        fail(exc)


_callback: Any = member_options(click.pass_context(_simulate))
for _flag, _dest, _kind, _help in reversed(SIMULATE_OPTIONS):
    # values arrive as text and are converted in run_simulate, so a bad one is one line
    _callback = click.option(_flag, _dest, type=str, default=None,
                             metavar="INT" if _kind is int else "FLOAT", help=_help)(_callback)
for _flag, _dest, _help in reversed(LEVEL_OPTIONS):
    _callback = click.option(_flag, _dest, type=str, default=None, metavar="LIST",
                             help=_help)(_callback)
# text, checked in run_simulate: a bad value is one line naming the option and the fix
_callback = click.option("--core", "core", type=str, default="auto", metavar="CORE",
                         help="auto, compiled or numpy: the implementation of RK4 [default "
                              "auto: compiled (numba, the fast extra) for RK4 runs of more "
                              "than about a second of numpy work]")(_callback)
_callback = click.option("--gravity", is_flag=True,
                         help="gravity 9.80665 m/s^2 down the last axis")(_callback)
_callback = click.option("--adaptive", is_flag=True,
                         help="adaptive DOP853 (rtol 1e-9) instead of RK4; bounded by "
                              "--max-steps and --max-wall, and stopped when its step "
                              "underflows against t")(_callback)
_callback = click.option("--json", "as_json", is_flag=True,
                         help="print one JSON object")(_callback)
# a plain path: the atomic writer refuses a directory with one line naming it
_callback = click.option("-o", "--output", type=click.Path(), default=None,
                         help="write the whole run to this .npz file")(_callback)
_callback = click.option("--progress/--no-progress", default=None,
                         help="progress bar on stderr [default: on a terminal, runs > 1 s]"
                         )(_callback)
_callback = click.argument("target")(_callback)

#: ``tenseg simulate``: register with ``main.add_command(simulate_command, "simulate")``.
simulate_command: click.Command = click.command(
    "simulate", cls=OneLineCommand, context_settings=EXTRA)(_callback)
