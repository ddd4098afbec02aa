r"""The logic of ``tenseg control`` (Chapter 6 closed-loop control from the command line).

::

    tenseg control TARGET --to FILE [--delta D] [--norm 1|2|inf] [--t T] [--u-min U]
                          [--adaptive] [--dt DT] [--band B] [--on-infeasible raise|hold|passive]
                          [--save-every K] [--max-wall S] [-o run.npz] [--json]
    tenseg control ex6.1 [--norm 1|2|inf] [...]
    tenseg control ex6.2 [--strings 9|12] [...]

TARGET is the structure at rest where the run starts (a structure file or a
built-in generator with its ``--PARAM VALUE``), and ``--to`` the same
structure with its nodes where the run should end (a file: same bars,
strings and supports).  ``ex6.1`` and ``ex6.2`` are the book's Examples 6.1
and 6.2 (:mod:`tenseg.control.book`), with their own delta, time and
weights unless the options say otherwise.  The strings' force densities are
the inputs (6.6); the law is Theorem 6.1 with the inputs of least p-norm of
Lemma 6.2 (:func:`tenseg.control.control`).  Fixed-step RK4 (``--dt``,
default 1e-3 s) unless ``--adaptive`` (DOP853, rtol 1e-9).

The summary gives V at the start and the end and its ratio beside
:math:`e^{-\delta T}`, the final distance :math:`\|\mathbf q - \mathbf q_d\|`, the
largest input, whether the law was feasible at every evaluation, and the
smallest margin :math:`\gamma` of Lemma 6.2; ``--json`` prints it as one
strict-JSON object (keys ``V_initial``, ``V_final``, ``t_final``, ``feasible``,
``min_margin``, ``final_error``, ``max_u``, ``steps`` and more).  Every bad input
(a target that is no equilibrium, weights, delta <= 0, an unknown norm, a
target of another topology, an infeasible step) is one line on stderr, exit
status 2.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import click

from ..errors import StructureError, TensegError
from ..validation import check_int, check_real
from .options import OneLineCommand, fail, parse_number

__all__ = ["CONTROL_OPTIONS", "DEFAULT_DT", "OPTION_TABLE", "control_command", "run_control"]

#: RK4 step (s) of ``tenseg control`` without ``--dt``.
DEFAULT_DT = 1e-3
#: Wall-clock guard of one command (s); ``--max-wall`` changes it.
MAX_WALL_S = 3600.0
#: A relative deviation of V from V(0) e^(-delta t) above which the summary says the
#: integration is too coarse (the law itself keeps Vdot = -delta V exactly).
DECAY_WARNING = 1e-3
#: Most RK4 steps one command runs (``--t`` / ``--dt``).
MAX_STEPS = 10_000_000

#: The options of ``tenseg control``: flag, metavar (FLAG: no value), help; an indented
#: line continues the help above it.  Values arrive as text and are converted in
#: run_control, so that a bad one is one line.
OPTION_TABLE = """
--to TEXT              the target: the structure (a file) with its nodes where the run
                       ends; same bars, strings and supports
--delta FLOAT          decay rate of V, Vdot = -delta V (1/s), > 0 [default 1; ex6.1: 0.15]
--norm TEXT            the norm the inputs minimise (Lemma 6.2): 1, 2 or inf [default 2]
--t FLOAT              end time (s), > 0 [default 10; ex6.1: 60]
--u-min FLOAT          floor of every input (N/m), >= 0 [default 0]
--dt FLOAT             RK4 step (s) [default 1e-3]; with --adaptive the largest step
--band FLOAT           relative band in [0, 0.5] that makes the 1- and inf-norm inputs
                       continuous [default 0: the book's law]
--on-infeasible TEXT   raise, hold or passive: what an instant without admissible input
                       does [default raise]
--weights TEXT         X_b,Y_b,Z_b[,X_z,Y_z,Z_z]: the weights of V (6.13), numbers times
                       the identity [default 1,1,1.5 for both]
--strings INT          ex6.2: the 12 strings of Example 5.4 or the 9 of its printed
                       connectivity [default 12]
--save-every INT       keep every K-th step [default: about 1000 states]
--max-wall FLOAT       wall-clock guard (s) [default 3600]
--adaptive FLAG        adaptive DOP853 (rtol 1e-9) instead of RK4
--json FLAG            print one JSON object
-o/--output PATH       write the whole run to this .npz file
--progress/--no-progress FLAG  progress bar on stderr [default: on a terminal, runs > 1 s]
"""


def _options(table: str) -> list[tuple[str, str, str]]:
    """(flag, metavar, help) of every option of a table like :data:`OPTION_TABLE`."""
    rows: list[tuple[str, str, str]] = []
    for line in table.strip("\n").splitlines():
        if line.startswith(" "):
            flag, meta, text = rows.pop()
            rows.append((flag, meta, f"{text} {line.strip()}"))
        else:
            flag, meta, text = line.split(maxsplit=2)
            rows.append((flag, meta, text))
    return rows


#: The valued options: (flag, keyword of run_control, metavar, help).
CONTROL_OPTIONS: tuple[tuple[str, str, str, str], ...] = tuple(
    (flag, flag[2:].replace("-", "_"), meta, text)
    for flag, meta, text in _options(OPTION_TABLE) if meta not in ("FLAG", "PATH"))


def _problem(target: str, args: Sequence[str], to: str | None, strings: int | None
             ) -> tuple[Any, Any, Any, str, dict[str, Any]]:
    """(model, x0, target state, label, the problem's own settings)."""
    from ..control.book import EXAMPLES, example

    if target in EXAMPLES:
        if args:
            raise StructureError(f"control: unknown option {args[0]!r} for {target} (options: "
                                 + ", ".join(flag for flag, *_ in CONTROL_OPTIONS) + ")")
        if to is not None:
            raise StructureError(f"--to: {target} has its own target (Example "
                                 f"{target[2:]}); --to is for a structure of yours")
        if target == "ex6.1" and strings is not None:
            raise StructureError("--strings is for ex6.2 (9 or 12 strings)")
        options = {"strings": strings} if target == "ex6.2" and strings is not None else {}
        p = example(target, **options)
        return p.model, p.x0, p.target, p.name, {"delta": p.delta, "t": p.t,
                                                 "weights": p.weights}
    if strings is not None:
        raise StructureError("--strings is for ex6.2 (9 or 12 strings)")
    if to is None:
        raise StructureError(f"--to FILE is needed: the target of the run that starts at "
                             f"{target} (or use ex6.1 or ex6.2, the book's examples)")
    from ..cli import resolve_target
    from ..dynamics import rod_model

    start, label = resolve_target(target, args)
    goal, goal_label = resolve_target(to)
    model = rod_model(start)
    return model, None, goal, f"{label} -> {goal_label}", {}


def run_control(target: str, args: Sequence[str] = (), *, to: str | None = None,
                delta: float | str | None = None, norm: str | None = None,
                t: float | str | None = None, u_min: float | str = 0.0,
                dt: float | str | None = None, band: float | str = 0.0,
                on_infeasible: str = "raise", strings: int | str | None = None,
                weights: str | None = None,
                save_every: int | str | None = None, max_wall: float | str | None = None,
                adaptive: bool = False, as_json: bool = False, output: str | None = None,
                progress: bool | None = None,
                echo: Callable[..., Any] = click.echo) -> Any:
    """Run the closed loop and print the summary: the work of ``tenseg control``.

    Returns the :class:`~tenseg.control.ControlResult`.  Options as the command's;
    every bad value raises a :class:`~tenseg.errors.TensegError` of one line.
    """
    from ..control import control
    from ..control.allocation import check_norm
    from ..dynamics import RK4, Adaptive
    from .simulate import _Progress

    norm_name = check_norm("2" if norm is None else norm)
    strings_n = None if strings is None else check_int("--strings", parse_number(
        "--strings", int, strings), 9, "9 or 12 strings", maximum=12)
    model, x0, goal, label, own = _problem(target, args, to, strings_n)
    settings: dict[str, Any] = dict(own)
    if delta is not None:
        settings["delta"] = parse_number("--delta", float, delta)
    if weights is not None:
        settings["weights"] = _weights(weights)
    if t is not None:
        settings["t"] = check_real("--t", parse_number("--t", float, t), low=0.0,
                                   low_open=True, hint="end time, s")
    span = float(settings.get("t", 10.0))
    wall = MAX_WALL_S if max_wall is None else check_real(
        "--max-wall", parse_number("--max-wall", float, max_wall), low=0.0, low_open=True,
        hint="wall-clock guard, s")
    step = parse_number("--dt", float, dt)
    if step is not None:
        step = check_real("--dt", step, low=0.0, low_open=True, hint="time step, s")
    if adaptive:
        integrator: Any = Adaptive(max_step=math.inf if step is None else step, max_wall_s=wall)
        estimate = 1000
    else:
        step = DEFAULT_DT if step is None else step
        if not span / step <= MAX_STEPS:
            raise StructureError(f"--t {span:g} with --dt {step:g} is {span / step:.3g} steps, "
                                 f"more than {MAX_STEPS:,}: give a larger --dt or a shorter --t")
        integrator = RK4(step, max_wall_s=wall)
        estimate = math.ceil(span / step - 1e-9)
    every = parse_number("--save-every", int, save_every)
    every = max(1, estimate // 1000) if every is None else check_int(
        "--save-every", every, 1, "keep every K-th step")
    bar = _Progress(label, force=False if as_json else progress)
    try:
        result = control(model, goal, x0=x0, norm=norm_name,
                         u_min=parse_number("--u-min", float, u_min),
                         band=parse_number("--band", float, band), on_infeasible=on_infeasible,
                         integrator=integrator, save_every=every, progress=bar, **settings)
    finally:
        bar.close()
    if output is not None:
        result.save(output)
    summary = result.summary()
    summary["label"] = label
    if output is not None:
        summary["output"] = output
    echo(_json(summary) if as_json else _text(label, result, summary))
    if output is not None:
        echo(f"wrote {label}: {result.times.size} states of {result.steps} steps to {output}",
             err=True)
    return result


def _weights(text: str) -> Any:
    """``--weights 1,1,1.5[,1,1,1.5]`` as LyapunovWeights (b blocks, then z blocks)."""
    from ..control import LyapunovWeights

    parts = [p for p in text.replace(" ", "").split(",") if p]
    if len(parts) not in (3, 6):
        raise StructureError(f"--weights {text!r}: give X_b,Y_b,Z_b or X_b,Y_b,Z_b,X_z,Y_z,Z_z "
                             "(numbers: each block is the number times the identity)")
    values = [parse_number("--weights", float, p) for p in parts]
    if len(values) == 3:
        values += values
    return LyapunovWeights(*values)


def _json(summary: dict[str, Any]) -> str:
    import json

    return json.dumps(summary, allow_nan=False)


def _text(label: str, r: Any, s: dict[str, Any]) -> str:
    """The text summary ``tenseg control`` prints."""
    margin = "none (u = u_min throughout)" if s["min_margin"] is None else \
        f"{s['min_margin']:.4g}"
    feasible = ("yes, at every evaluation of the law" if s["feasible"] else
                f"NO: {s['infeasible_evaluations']} infeasible evaluations, the first at "
                f"t = {s['first_infeasible_t']:.6g} s (on infeasible: {s['on_infeasible']})")
    ratio = "n/a" if s["V_ratio"] is None else f"{s['V_ratio']:.6g}"
    lines = [f"tenseg control: {label}", "",
             f"  law                 Theorem 6.1, delta = {s['delta']:g} 1/s; least "
             f"{s['norm']}-norm inputs (Lemma 6.2)" + (f", band {s['band']:g}" if s["band"]
                                                      else ""),
             f"  inputs              {len(r.string_labels)} string force densities >= "
             f"{s['u_min']:g} N/m",
             f"  integrator          {s['integrator']}: {s['steps']} steps, "
             f"{s['evaluations']} evaluations of the law, {s['wall_s']:.3g} s", "",
             "Result",
             f"  V                   {s['V_initial']:.6g} -> {s['V_final']:.6g} at t = "
             f"{s['t_final']:g} s",
             f"  V ratio             {ratio} (e^(-delta t) = {s['V_expected_ratio']:.6g}; "
             f"largest deviation {s['decay_error']:.2g})",
             f"  final error         ||q - q_d|| = {s['final_error']:.4g}",
             f"  largest input       {s['max_u']:.4g} N/m (string force {s['max_force']:.4g} N)",
             f"  feasible            {feasible}",
             f"  smallest margin     gamma = {margin} (Lemma 6.2, (6.25))",
             f"  max | ||b|| - 1 |   {s['max_unit_error']:.3g}"]
    if s["decay_error"] > DECAY_WARNING:
        lines += ["", f"Note: V left V(0) e^(-delta t) by {s['decay_error']:.2g} (relative): the "
                      "integration is too coarse for this closed loop (a stiff transient?); run "
                      "it with --adaptive or a smaller --dt"]
    return "\n".join(lines)


# --------------------------------------------------------------------------- the command
def _control(ctx: click.Context, /, target: str, adaptive: bool, as_json: bool,
             output: str | None, progress: bool | None, **values: Any) -> None:
    """Drive TARGET to an equilibrium with string inputs: Chapter 6 Lyapunov control.

    The strings' force densities are the inputs; V decays as exp(-delta t)
    (Theorem 6.1) with the inputs of least 1-, 2- or inf-norm (Lemma 6.2).
    The summary gives V, the final error, the largest input, feasibility and
    the smallest margin; --json prints it as one object, -o saves the run.

    \b
    Examples:
      tenseg control ex6.1 --norm 2
      tenseg control ex6.1 --norm 1 --adaptive --band 1e-3
      tenseg control ex6.2 --strings 9 --adaptive --json
      tenseg control start.json --to target.json --delta 0.5 --t 20
    """
    given = {k: v for k, v in values.items() if v is not None}
    try:
        run_control(target, ctx.args, adaptive=adaptive, as_json=as_json, output=output,
                    progress=progress, **given)
    except TensegError as exc:
        fail(exc)


def _decorated(callback: Any) -> Any:
    """``callback`` with every option of :data:`OPTION_TABLE` and the TARGET argument."""
    for flag, meta, text in reversed(_options(OPTION_TABLE)):
        if meta == "FLAG" and "/" in flag:        # --x/--no-x: True, False or unset
            callback = click.option(flag, default=None, help=text)(callback)
        elif meta == "FLAG":
            dest = "as_json" if flag == "--json" else flag[2:]
            callback = click.option(flag, dest, is_flag=True, help=text)(callback)
        elif meta == "PATH":                      # the atomic writer refuses a folder
            short, long = flag.split("/")
            callback = click.option(short, long, type=click.Path(), default=None,
                                    help=text)(callback)
        else:
            callback = click.option(flag, flag[2:].replace("-", "_"), type=str,
                                    default=None, metavar=meta, help=text)(callback)
    return click.argument("target")(callback)


#: ``tenseg control``: registered lazily by :mod:`tenseg.cli`.
control_command: click.Command = click.command(
    "control", cls=OneLineCommand,
    context_settings={"ignore_unknown_options": True, "allow_extra_args": True,
                      "help_option_names": ["-h", "--help"]})(
    _decorated(click.pass_context(_control)))
