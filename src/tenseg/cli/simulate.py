r"""The logic of ``tenseg simulate`` (Chapter 5 dynamics from the command line).

::

    tenseg simulate TARGET [--t 1] [--dt 1e-4] [--gravity] [--damping C] [--perturb 1e-4]
                           [--seed S] [--adaptive] [--save-every K] [--json] [-o run.npz]
                           [--max-steps N] [--max-wall S] [--material M] [--bar-radius R]
                           [--string-radius R] [--prestress-level F] [--stiffness KAPPA]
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

:func:`run_simulate` does the work and prints the summary through ``echo``;
:data:`simulate_command` is the click command that calls it (registered as
``tenseg simulate`` by :mod:`tenseg.cli`).  Every bad input raises a
:class:`~tenseg.errors.TensegError` whose message is one line naming the
option, its value and what is admissible; the command prints it and exits
with status 2.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import IO, TYPE_CHECKING, Any

import click
import numpy as np

from ..errors import StructureError, TensegError
from ..results import Result, strict_data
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
    from ..member_model import MemberModel

__all__ = ["DEFAULT_PERTURB", "DEFAULT_T", "SIMULATE_OPTIONS", "STANDARD_GRAVITY", "SimulationRun",
           "run_simulate",
           "simulate_command"]

#: Gravitational acceleration of ``--gravity`` (m/s^2), along the last axis, downwards.
STANDARD_GRAVITY = 9.80665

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
)

#: Simulated time (s) of ``tenseg simulate`` without ``--t``.
DEFAULT_T = 1.0

#: Relative size of the initial displacement without ``--perturb``: small enough that the
#: strings of the default member model (prestrain about 1e-3) stay taut, large enough to see.
DEFAULT_PERTURB = 1e-4

#: Most RK4 steps one command runs (a typo such as --dt 1e-9 would run for days);
#: ``--max-steps`` changes it.  The adaptive bound is :data:`.integrate.ADAPTIVE_MAX_STEPS`.
MAX_STEPS = 100_000_000

#: Wall-clock guard of one command (s); ``--max-wall`` changes it.
MAX_WALL_S = 3600.0

#: Largest displacement ``--perturb`` times the structure's size may ask for (m, relative to
#: a size of at least 1): beyond it the squared coordinates overflow.
MAX_DISPLACEMENT = 1e150


# --------------------------------------------------------------------------- the summary
@dataclass(frozen=True, eq=False)
class SimulationRun(Result):
    r"""What ``tenseg simulate`` reports: the run's settings, cost, energies and checks.

    Attributes
    ----------
    label : str
        The structure (file name, or generator with its parameters).
    dim, nodes, rods, strings : int
        Dimension and counts of the structure.
    formulation : str
        ``"free"`` (Theorem 5.1, :math:`(\ddot Q + Q \Xi) M = F_Q`, (5.37)) or
        ``"constrained"`` (:math:`M(q)\ddot q + g = H f_q`, (5.49)-(5.51)).
    n_state : int
        Length of the state :math:`x = (q, \dot q)`.
    integrator : str
        As the simulation names it (``"RK4(dt=0.0001)"``, ``"DOP853"`` ...).
    t_end : float
        Simulated time (s).
    dt : float or None
        RK4 step (s); the largest step of an adaptive run, or None.
    steps : int
        Integrator steps taken.
    saved : int
        States kept in the result (``save_every``).
    wall_s : float
        Wall time of the integration (s), without building the model.
    steps_per_s, simulated_per_wall_s : float
        ``steps / wall_s`` and ``t_end / wall_s``.
    perturb : float
        Relative size of the initial displacement (0: none).
    seed : int
    gravity : tuple of float
        The gravity vector used (zeros without ``--gravity``).
    damping : float
        Linear string damping (N s/m).
    energy_initial, energy_final : float
        Total energy T + V_strings + V_gravity at the start and the end (J).
    energy_parts_initial, energy_parts_final : dict
        ``{"kinetic": T, "strings": V_s, "gravity": V_g}`` (J).
    energy_change : float
        ``energy_final - energy_initial`` (J).  Zero up to the integration
        error when there is no damping (the strings are conservative, slack
        or not); negative with damping (dissipation, not an error).
    energy_drift : float
        :meth:`SimulationResult.energy_drift`: the largest
        :math:`|E(t) - E(0)|` over the run relative to the energy in motion
        (kinetic + string + gravity exchanged).
    max_unit_error : float
        Largest :math:`\max_j |\|b_j\| - 1|` over the saved states: how far
        the integration left the rod-length constraint (5.6).
    slack_events : int
        Number of taut-to-slack switches of any string over the saved states.
    slack_final : int
        Strings slack at the end.
    tension_final_min, tension_final_max : float
        Smallest and largest string tension at the end (N).
    max_motion : float
        Largest displacement of a node from its starting position over the
        saved states (m): how much the structure moved.
    max_motion_node : str
        The node that moved most.
    size : float
        The structure's size (the diagonal of its bounding box, m), the scale
        of ``--perturb`` and of ``max_motion``.
    assumed : tuple of str
        What the member model (:mod:`tenseg.member_model`) assumed for member
        data the structure does not give.
    notes : tuple of str
        The defaults the model applied (member data the structure lacks) and
        remarks on the run.
    output : str or None
        The ``.npz`` file written, if any.
    """

    label: str
    dim: int
    nodes: int
    rods: int
    strings: int
    formulation: str
    n_state: int
    integrator: str
    t_end: float
    dt: float | None
    steps: int
    saved: int
    wall_s: float
    steps_per_s: float
    simulated_per_wall_s: float
    perturb: float
    seed: int
    gravity: tuple[float, ...]
    damping: float
    energy_initial: float
    energy_final: float
    energy_parts_initial: dict[str, float]
    energy_parts_final: dict[str, float]
    energy_change: float
    energy_drift: float
    max_unit_error: float
    slack_events: int
    slack_final: int
    tension_final_min: float
    tension_final_max: float
    max_motion: float = 0.0
    max_motion_node: str = ""
    size: float = 0.0
    assumed: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    output: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def _export(self) -> dict[str, Any]:
        data = super()._export()
        extra = data.pop("extra")
        # the simulation's own summary keys that this one does not already hold
        for key, value in extra.items():
            data.setdefault(key, value)
        return data

    def to_dict(self) -> dict[str, Any]:
        """Strict JSON data (see :class:`tenseg.results.Result`)."""
        return strict_data(self._export())

    def to_text(self) -> str:
        """The text summary ``tenseg simulate`` prints."""
        g = "none" if not any(self.gravity) else "(" + ", ".join(
            f"{v:.6g}" for v in self.gravity) + ") m/s^2"
        lines = [f"tenseg simulate: {self.label}", ""]
        lines.append(f"  structure           {self.dim}-D, {_count(self.nodes, 'node')}, "
                     f"{_count(self.rods, 'rod')}, {_count(self.strings, 'string')}")
        form = {"free": "free rods, Theorem 5.1 (5.37)",
                "constrained": "constrained rods, (5.49)-(5.51)"}.get(self.formulation,
                                                                    self.formulation)
        lines.append(f"  formulation         {form}; {self.n_state} state variables")
        lines.append(f"  integrator          {self.integrator}")
        start = ("the structure's configuration, at rest" if self.perturb == 0 else
                 f"perturbed, eps = {self.perturb:g} (seed {self.seed}), at rest")
        lines.append(f"  initial state       {start}")
        lines.append(f"  gravity, damping    {g}; {self.damping:g} N s/m")
        if self.assumed:
            lines.append("")
            lines.append("Assumed (member data the structure does not give)")
            lines.extend(f"  - {n}" for n in self.assumed)
        lines.append("")
        lines.append("Run")
        lines.append(f"  time span           0 .. {self.t_end:g} s")
        lines.append(f"  steps               {self.steps} ({self.saved} states saved)")
        lines.append(f"  wall time           {self.wall_s:.3g} s: {self.steps_per_s:,.0f} steps/s, "
                     f"{self.simulated_per_wall_s:.3g} simulated s per wall s")
        rel = self.max_motion / self.size if self.size > 0 else 0.0
        lines.append(f"  largest motion      {self.max_motion:.3g} m ({self.max_motion_node}), "
                     f"{rel:.3g} of the structure's size {self.size:.3g} m")
        lines.append("")
        lines.append(f"Energy (J)            {'initial':>13} {'final':>13}")
        for key, name in (("kinetic", "kinetic"), ("strings", "string potential"),
                          ("gravity", "gravity")):
            a = self.energy_parts_initial.get(key, math.nan)
            b = self.energy_parts_final.get(key, math.nan)
            lines.append(f"  {name:<19} {a + 0.0:>13.6g} {b + 0.0:>13.6g}")  # no "-0"
        lines.append(f"  {'total':<19} {self.energy_initial + 0.0:>13.6g} "
                     f"{self.energy_final + 0.0:>13.6g}")
        why = ("damping dissipates energy" if self.damping > 0 else
               "integration error: no damping, so the energy is conserved")
        lines.append(f"  change              {self.energy_change:.3g} J (final - initial)")
        lines.append(f"  largest drift       {self.energy_drift:.2g} of the energy in motion "
                     f"({why})")
        lines.append("")
        lines.append("Checks")
        lines.append(f"  max | ||b|| - 1 |   {self.max_unit_error:.3g}  (rod-length constraint "
                     "(5.6), not projected)")
        lines.append(f"  slack events        {self.slack_events}  (taut -> slack switches of any "
                     "string)")
        lines.append(f"  slack at the end    {self.slack_final} of {self.strings} strings; "
                     f"tensions {self.tension_final_min:.4g} .. {self.tension_final_max:.4g} N")
        if self.notes:
            lines.append("")
            lines.append("Defaults and notes")
            lines.extend(f"  - {n}" for n in self.notes)
        return "\n".join(lines)


def _count(n: int, what: str) -> str:
    return f"{n} {what}" + ("" if n == 1 else "s")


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
def _check_extra_args(target: str, args: Sequence[str]) -> None:
    """Name the simulate options when an argument is neither theirs nor the generator's."""
    from ..topologies import GENERATORS as gens

    known = ", ".join(flag for flag, *_ in SIMULATE_OPTIONS)
    known += ", --gravity, --adaptive, --json, -o"
    params = {p.cli for p in gens[target].params} if target in gens else set()
    for tok in args:
        if tok.startswith("-") and not tok.startswith("--") and not is_number(tok):
            raise StructureError(f"simulate: unknown option {tok!r}; options: {known}")
        if tok.startswith("--") and tok[2:].partition("=")[0] not in params:
            where = (f"; {target}'s parameters: "
                     f"{', '.join('--' + p for p in sorted(params)) or 'none'}"
                     if target in gens else "")
            raise StructureError(f"simulate: unknown option {tok!r}; options: {known}{where}")


def _energy_parts(row: np.ndarray) -> dict[str, float]:
    # + 0.0 turns -0.0 (a zero gravity term) into 0.0
    return {"kinetic": float(row[0]) + 0.0, "strings": float(row[1]) + 0.0,
            "gravity": float(row[2]) + 0.0}


def run_simulate(target: str, args: Sequence[str] = (), *, t: float | str = DEFAULT_T,
                 dt: float | str | None = None, gravity: bool = False,
                 damping: float | str = 0.0, perturb: float | str = DEFAULT_PERTURB,
                 seed: int | str = 0, members: MemberModel | None = None,
                 adaptive: bool = False, save_every: int | str | None = None,
                 max_steps: int | str | None = None, max_wall: float | str | None = None,
                 as_json: bool = False, output: str | None = None,
                 progress: bool | None = None,
                 echo: Callable[..., Any] = click.echo) -> SimulationRun:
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
        than about 1 s, True always, False never.
    echo : callable
        Prints a line (``click.echo``); ``echo(text, err=True)`` for messages.

    Returns
    -------
    SimulationRun
        What was printed.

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
    _check_extra_args(target, args)

    structure, label = resolve_target(target, args)
    if structure.n_bars == 0:
        raise StructureError(f"{label} has no bars: tenseg simulate moves rigid rods (the bars) "
                             "under the string forces; give a structure with at least one bar")
    from ..member_model import DEFAULT_MEMBERS

    model_of_members = DEFAULT_MEMBERS if members is None else members
    assumed = model_of_members.apply(structure) if structure.class_k == 1 else None
    if assumed is not None:
        structure = assumed.structure

    from ..dynamics.integrate import RK4, Adaptive, simulate
    from ..dynamics.model import rod_model

    g = np.zeros(structure.dim)
    if gravity:
        g[-1] = -STANDARD_GRAVITY
    size = float(np.linalg.norm(np.ptp(np.asarray(structure.nodes, dtype=float), axis=1)))
    if perturb * max(size, 1.0) > MAX_DISPLACEMENT:
        raise StructureError(f"--perturb {perturb:g} is out of range: times the structure's "
                             f"size ({size:.3g} m) it displaces the nodes by more than "
                             f"{MAX_DISPLACEMENT:g} m, where the arithmetic overflows; give "
                             f"--perturb <= {MAX_DISPLACEMENT / max(size, 1.0):.3g}")
    integrator: Any
    if adaptive:
        from ..dynamics.integrate import ADAPTIVE_MAX_STEPS

        bound = ADAPTIVE_MAX_STEPS if max_steps is None else max_steps
        if dt is not None and not t / dt <= bound:
            raise StructureError(f"--t {t:g} with --adaptive --dt {dt:g} (the largest step) is at "
                                 f"least {t / dt:.3g} steps, more than --max-steps {bound:,}: "
                                 "give a larger --dt, a shorter --t or a larger --max-steps")
        integrator = Adaptive(max_step=math.inf if dt is None else dt, max_steps=bound,
                              max_wall_s=wall_guard)
        steps_estimate = None
    else:
        dt = 1e-4 if dt is None else dt
        bound = MAX_STEPS if max_steps is None else max_steps
        ratio = t / dt
        if not ratio <= bound:
            raise StructureError(f"--t {t:g} with --dt {dt:g} is {ratio:.3g} steps, more than "
                                 f"--max-steps {bound:,}: give a larger --dt, a shorter --t or "
                                 "a larger --max-steps")
        steps_estimate = math.ceil(ratio - 1e-9)
        integrator = RK4(dt, max_wall_s=wall_guard)

    model = rod_model(structure, gravity=g if gravity else None, damping=damping)
    # the range check above keeps the displaced coordinates finite; numpy's warnings on
    # the way to a later error are never the message
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        x0 = model.perturbed_state(perturb, seed=seed) if perturb > 0 else model.initial_state()
    if save_every is None:
        save_every = max(1, (steps_estimate or 1000) // 1000)

    bar = _Progress(label, force=progress)
    try:
        result = simulate(model, (0.0, t), x0, integrator=integrator, save_every=save_every,
                          progress=bar)
    finally:
        bar.close()

    energy = np.asarray(result.energy, dtype=float)
    tensions = np.asarray(result.tensions, dtype=float)
    slack = np.asarray(result.slack, dtype=bool)
    e0, e1 = float(energy[0, 3]), float(energy[-1, 3])
    wall = float(result.wall_s)
    steps = int(result.steps)
    summary: Mapping[str, Any] = result.summary() if hasattr(result, "summary") else {}
    notes = list(getattr(model, "notes", ()))
    nodes = np.asarray(result.nodes, dtype=float)
    motion = np.linalg.norm(nodes - nodes[:1], axis=1) if nodes.size else np.zeros((1, 1))
    where = np.unravel_index(int(np.argmax(motion)), motion.shape) if motion.size else (0, 0)
    if output is not None:
        result.save(output)
    run = SimulationRun(
        label=label, dim=int(structure.dim), nodes=int(structure.n_nodes),
        rods=int(structure.n_bars), strings=int(structure.n_strings),
        formulation=str(model.formulation), n_state=int(model.n_state),
        integrator=str(result.integrator), t_end=float(t), dt=dt, steps=steps,
        saved=int(energy.shape[0]), wall_s=wall,
        steps_per_s=steps / wall if wall > 0 else math.inf,
        simulated_per_wall_s=t / wall if wall > 0 else math.inf,
        perturb=perturb, seed=seed, gravity=tuple(float(v) for v in model.gravity),
        damping=damping, energy_initial=e0, energy_final=e1,
        energy_parts_initial=_energy_parts(energy[0]),
        energy_parts_final=_energy_parts(energy[-1]), energy_change=e1 - e0,
        energy_drift=float(result.energy_drift()),
        max_unit_error=float(np.max(result.unit_error)),
        slack_events=int(result.slack_events), slack_final=int(slack[-1].sum()),
        tension_final_min=float(tensions[-1].min()) if tensions.shape[1] else 0.0,
        tension_final_max=float(tensions[-1].max()) if tensions.shape[1] else 0.0,
        max_motion=float(motion[where]) if motion.size else 0.0,
        max_motion_node=structure.topology.node_label(int(where[1])) if motion.size else "",
        size=size,
        assumed=() if assumed is None else assumed.notes,
        notes=tuple(notes), output=output,
        extra={k: v for k, v in dict(summary).items() if isinstance(v, int | float | str)})
    echo(run.to_json() if as_json else run.to_text())
    if output is not None:
        echo(f"wrote {label}: {run.saved} states of {run.steps} steps to {output}", err=True)
    return run


# --------------------------------------------------------------------------- the command
def _simulate(ctx: click.Context, /, target: str, gravity: bool, adaptive: bool, as_json: bool,
              output: str | None, progress: bool | None, **values: Any) -> None:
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
    """
    given = {k: v for k, v in values.items() if v is not None}
    try:
        given["members"] = member_model(given)
        run_simulate(target, ctx.args, gravity=gravity, adaptive=adaptive, as_json=as_json,
                     output=output, progress=progress, **given)
    except TensegError as exc:
        fail(exc)


_callback: Any = member_options(click.pass_context(_simulate))
for _flag, _dest, _kind, _help in reversed(SIMULATE_OPTIONS):
    # values arrive as text and are converted in run_simulate, so a bad one is one line
    _callback = click.option(_flag, _dest, type=str, default=None,
                             metavar="INT" if _kind is int else "FLOAT", help=_help)(_callback)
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
