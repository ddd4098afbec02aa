"""What the ``tenseg`` commands share: options, numbers, targets, one-line errors, JSON.

Every command module of :mod:`tenseg.cli` takes these from here, and nothing
else from another command:

- the *target* of a command, a structure file or a built-in generator with its
  ``--PARAM VALUE`` parameters (:func:`resolve_target`, :func:`parse_generator_args`),
  with the memory each command spends on it (:data:`COMMAND_BYTES_PER_MEMBER`);
- numbers typed on the command line (:func:`is_number`, :func:`parse_number`,
  :func:`check_range`);
- the member-model options of analyze, simulate, export and view
  (:data:`MEMBER_OPTIONS`, :func:`member_options`, :func:`member_model`);
- one-line errors: :func:`fail`, :func:`fail_usage` and the command classes
  whose usage errors are one line (:class:`OneLineUsage`, :class:`OneLineCommand`);
- the progress bar over named stages (:func:`progress_stages`) and JSON on
  standard output (:func:`echo_json`).

Importing it loads click and tenseg's errors only (``tenseg --help`` stays quick);
the library is imported inside the functions.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, NoReturn

import click

from ..errors import TensegError

if TYPE_CHECKING:
    from ..member_model import MemberModel
    from ..results import Result
    from ..structure import Structure
    from ..topologies.registry import Registry

__all__ = ["BUILTIN_PREFIX", "COLOR_BY", "COMMAND_BYTES_PER_MEMBER", "EXTRA", "MEMBER_OPTIONS",
           "PROGRESS_MEMBERS", "BuiltinsHelpCommand", "OneLineCommand", "OneLineUsage",
           "check_range", "check_structure_suffix", "echo_json", "fail", "fail_usage",
           "generator_help_epilog", "generators", "is_number", "member_model",
           "member_options", "parse_generator_args", "parse_number", "progress_stages",
           "resolve_target"]
__all__ += ["PERCENT_STAGES", "percent_progress", "target_and_members", "target_command"]

#: The context settings of a command that takes a target's ``--PARAM VALUE`` parameters.
EXTRA = {"ignore_unknown_options": True, "allow_extra_args": True,
         "help_option_names": ["-h", "--help"]}

#: ``builtin:NAME`` names the built-in structure NAME even where a file NAME exists.
BUILTIN_PREFIX = "builtin:"

#: ``--color-by`` of draw and view: its values and the ``color_by`` they stand for in
#: :func:`tenseg.plot.draw` and :func:`tenseg.view.structure_figure`.
COLOR_BY: dict[str, str | None] = {"kind": None, "force": "force",
                                   "force-density": "force_density"}

#: The commands show their progress bar from this many members on (below, the work takes
#: well under a second).
PROGRESS_MEMBERS = 1000


# --------------------------------------------------------------------------- targets
def generators() -> Registry:
    """The built-in structures (:data:`tenseg.topologies.GENERATORS`), imported on call."""
    from .. import topologies

    return topologies.GENERATORS


def _did_you_mean(key: str, params: list[str]) -> str:
    """The option of the running command or the parameter that ``--key`` is closest to
    (a misspelt option reaches the generator's parameters, which do not know it)."""
    import difflib

    ctx = click.get_current_context(silent=True)
    opts = [] if ctx is None else [o for p in ctx.command.params
                                    for o in getattr(p, "opts", []) if o.startswith("--")]
    close = difflib.get_close_matches("--" + key, opts + ["--" + p for p in params], n=1,
                                      cutoff=0.75)
    if not close:
        return ""
    where = f" (an option of tenseg {ctx.command.name})" if ctx and close[0] in opts else ""
    return f"; did you mean {close[0]}{where}?"


def parse_generator_args(name: str, args: Sequence[str]) -> dict[str, Any]:
    """Turn ``["--p", "5", "--diagonal"]`` into keyword values for generator ``name``.

    Raises :class:`~tenseg.errors.StructureError` for an unknown option, a
    missing value or a value of the wrong type, naming the option.
    """
    from ..errors import StructureError
    from ..topologies.registry import PARAM_ALIASES

    gen = generators()[name]
    params = {p.cli: p for p in gen.params}
    aliases = PARAM_ALIASES.get(gen.name, {})
    values: dict[str, Any] = {}
    args = list(args)
    i = 0
    while i < len(args):
        tok = args[i]
        if not tok.startswith("--"):
            raise StructureError(f"unexpected argument {tok!r}; parameters look like --p 5")
        key, _, inline = tok[2:].partition("=")
        key = aliases.get(key, key)
        if key not in params:
            allowed = ", ".join("--" + p for p in params) or "none"
            raise StructureError(f"{name} has no parameter --{key}; its parameters: {allowed}"
                                 f"{_did_you_mean(key, list(params))}")
        p = params[key]
        if key.replace("-", "_") in values:
            raise StructureError(f"--{key} is given twice; give each parameter once")
        if p.kind is bool:
            if tok != "--" + key:  # "--diagonal=0" must not switch the flag on
                raise StructureError(f"--{key} is a flag and takes no value; got {tok!r} "
                                     f"(give --{key} to switch it on, leave it out otherwise)")
            values[key.replace("-", "_")] = True
            i += 1
            continue
        if inline:
            raw = inline
            i += 1
        else:
            if i + 1 >= len(args):
                raise StructureError(f"--{key} needs a value ({p.help})")
            raw = args[i + 1]
            i += 2
        try:
            values[key.replace("-", "_")] = p.kind(raw)
        except ValueError:
            raise StructureError(
                f"--{key} expects {p.kind.__name__}; got {raw!r} ({p.help})"
            ) from None
    return values


#: What each command spends on a structure after building it, bytes per member (measured
#: on 10^4-10^5-member towers; tenseg.resources): the JSON text it writes, the statics it
#: solves, the figure or page it draws.  The generators' estimates use it before building.
#: formfind (the shape and its analysis) and solve: measured on the square tensegrity grids
#: of 2,500-10,000 members, whose sparse factors fill more than a tower's.
COMMAND_BYTES_PER_MEMBER: dict[str, tuple[float, str]] = {
    "generate": (600.0, "to build and write"),
    "analyze": (6000.0, "to analyse"),
    "draw": (2000.0, "to draw"),
    "export": (2500.0, "to export"),
    "view": (12000.0, "to view"),
    "simulate": (2000.0, "to simulate"),
    "formfind": (14000.0, "to form-find and analyse"),
    "solve": (15000.0, "to solve the nonlinear statics"),
}


def _command_cost() -> tuple[float, str]:
    """(bytes per member, what) of the command running now (0 outside the command line)."""
    ctx = click.get_current_context(silent=True)
    name = ctx.info_name if ctx is not None else None
    return COMMAND_BYTES_PER_MEMBER.get(name or "", (0.0, ""))


def resolve_target(target: str, args: Sequence[str] = ()) -> tuple[Structure, str]:
    """Load a structure file or build a registered generator; return it with a label.

    ``target`` is a file's path or a built-in's name; ``builtin:NAME`` is always
    the built-in, ``./NAME`` always the file.  A bare name that is both (a file
    ``prism`` in the current folder) is an error that says how to choose.
    """
    from ..errors import StructureError

    gens = generators()
    builtin = target.startswith(BUILTIN_PREFIX)
    if builtin:
        target = target[len(BUILTIN_PREFIX):]
        if target not in gens:
            raise StructureError(
                f"no built-in structure {target!r}; built-ins: {', '.join(sorted(gens))} "
                "(see tenseg generate --list)")
    elif target in gens and os.path.exists(target):
        # a file named like a built-in must not silently win (or lose): ask which is meant
        raise StructureError(
            f"{target!r} is both a file here and a built-in structure: write ./{target} for "
            f"the file or {BUILTIN_PREFIX}{target} for the built-in")
    if not builtin and os.path.exists(target):
        return _load_file(target, args)
    if target in gens:
        return _build_builtin(target, args)
    raise StructureError(
        f"{target!r} is neither a file nor a built-in structure; built-ins: "
        f"{', '.join(sorted(gens))} (see tenseg generate --list)"
    )


def _load_file(target: str, args: Sequence[str]) -> tuple[Structure, str]:
    """The structure file ``target`` and its name, within the command's memory."""
    from ..errors import StructureError

    if args:
        raise StructureError(
            f"parameters {' '.join(args)} apply to built-in structures, not to the file "
            f"{target}"
        )
    from ..io import load

    loaded = load(target)
    cost, doing = _command_cost()
    if cost:
        from ..resources import check_memory

        check_memory(cost * max(loaded.n_members, 1),
                     f"{os.path.basename(target)} ({loaded.n_nodes:,} nodes and "
                     f"{loaded.n_members:,} members, {doing})", "give a smaller structure")
    return loaded, os.path.basename(target)


def _build_builtin(target: str, args: Sequence[str]) -> tuple[Structure, str]:
    """The built-in structure ``target`` built with the parameters ``args``, and its label
    (the command line as typed, ``prism --p 5``); every failure one line naming it."""
    from ..errors import StructureError

    values = parse_generator_args(target, args)
    # the command line as typed: a flag has no value ("prism --diagonal")
    shown = " ".join(f"--{k.replace('_', '-')}" + ("" if v is True else f" {v}")
                     for k, v in values.items())
    label = target + (" " + shown if shown else "")
    # before the generator runs: "dbar --length 1e300" names --length rather than
    # overflowing inside the generator (and printing its RuntimeWarnings)
    for key, value in values.items():
        if isinstance(value, float):
            check_range(f"--{key.replace('_', '-')}", value, prefix=f"{target} ")
    try:
        from ..resources import spending

        cost, doing = _command_cost()
        with spending(cost, doing):  # the generator checks it before building
            return generators()[target](**values), label
    except StructureError as exc:
        if not shown:
            raise
        # name the command line the values came from
        raise StructureError(f"{label}: {exc}", path=exc.path) from None
    except TensegError:
        raise
    except (ArithmeticError, MemoryError, ValueError) as exc:
        # Values far outside any design (1e300 m, orders in the thousands) overflow the
        # generator's arithmetic or memory: say so instead of printing a traceback.
        raise StructureError(
            f"{label}: cannot build this structure ({type(exc).__name__}: {exc}); "
            f"choose parameters of ordinary size (see tenseg generate --list)"
        ) from exc


def check_structure_suffix(path: str, option: str = "-o") -> None:
    """A one-line error for a structure file name whose extension gives no format."""
    from ..errors import FileFormatError
    from ..io.files import SUFFIXES  # the endings of structure files

    suffix = os.path.splitext(path)[1].lower()
    if suffix not in SUFFIXES:
        raise FileFormatError(
            f"{option} {path}: cannot tell the file format from the extension "
            f"{suffix or '(none)'!r}; give the file a .json, .yaml, .yml or .mat extension")


def generator_help_epilog() -> str:
    """The built-in structures and their parameters, for the end of a command's ``--help``.

    Each line is kept as it is by click (``\\b`` paragraphs): the name, its
    aliases, and its ``--PARAM`` options with their units.
    """
    gens = generators()
    lines = ["\b", "Built-in structures (TARGET; parameters as --PARAM VALUE, "
             "see tenseg generate --list):"]
    for name in sorted(gens):
        gen = gens[name]
        also = gens.aliases_of(name)
        params = " ".join(f"--{p.cli}" for p in gen.params) or "(no parameters)"
        alias = f" (also {', '.join(also)})" if also else ""
        lines.append(f"  {name}{alias}: {params}")
    return "\n".join(lines)


# --------------------------------------------------------------------------- numbers
def is_number(text: str) -> bool:
    """Whether ``text`` reads as a number (``-1``, ``2.5e3``): a value, not an option."""
    try:
        float(text)
    except ValueError:
        return False
    return True


def check_range(flag: str, raw: str | float, prefix: str = "") -> None:
    """Refuse a number (or its text) beyond the magnitudes tenseg computes with, naming ``flag``.

    ``|value|`` above 1e50 or below 1e-50 (zero allowed), or not finite; text that is not a
    number passes (the option's own parser says so).
    """
    import math

    from ..errors import StructureError
    from ..validation import MAX_MAGNITUDE, MIN_MAGNITUDE

    try:
        value = float(raw)
    except ValueError:
        return  # not a number: the option's own parser says so
    if not math.isfinite(value):
        raise StructureError(f"{prefix}{flag} {raw}: it must be a finite number")
    size = abs(value)
    if size > MAX_MAGNITUDE:
        raise StructureError(f"{prefix}{flag} {value:g} is beyond 1e50, the largest magnitude "
                             "tenseg computes with (so that every product stays a finite "
                             "float); express the structure in other units")
    if 0 < size < MIN_MAGNITUDE:
        raise StructureError(f"{prefix}{flag} {value:g} is below 1e-50, the smallest nonzero "
                             "magnitude tenseg computes with (so that no product underflows "
                             "to 0); express the structure in other units")


def parse_number(flag: str, kind: type, value: Any) -> Any:
    """An option's value given as text, converted to ``kind``; a one-line error naming it.

    ``None`` and values that are not text (defaults, numbers from Python)
    come back unchanged; range checks are the caller's.
    """
    from ..errors import StructureError

    if not isinstance(value, str):
        return value
    try:
        return kind(value)
    except ValueError:
        from ..io.problems import printable

        text = value.strip().lstrip("+-")
        if kind is int and text.isdigit():  # beyond Python's 4,300 digits of int()
            shown = f"an integer of {len(text):,} digits"
        else:
            shown = repr(printable(value if len(value) <= 60 else value[:57] + "..."))
        raise StructureError(f"{flag} expects {'an integer' if kind is int else 'a number'}; "
                             f"got {shown}") from None


# --------------------------------------------------------------------------- member model
#: The member-model options that analyze, simulate, export and view share, with one
#: meaning in each (:mod:`tenseg.member_model`): (flag, keyword of
#: :meth:`~tenseg.member_model.MemberModel.from_options`, kind, metavar, help).
MEMBER_OPTIONS: tuple[tuple[str, str, type, str, str], ...] = (
    ("--material", "material", str, "NAME",
     "material of members without one: steel (the default; rho 7862 kg/m^3, E 2.06e11 Pa, "
     "yield 6.9e8 Pa) or name:density,youngs_modulus,yield_strength in SI units"),
    ("--bar-radius", "bar_radius", float, "M",
     "radius (m) of the solid bars of a structure without sections [default 0.01]"),
    ("--string-radius", "string_radius", float, "M",
     "radius (m) of the strings of a structure without sections [default 0.001]"),
    ("--prestress-level", "prestress_level", str, "F|given",
     "stress of the most stressed string over its yield strength, in (0, 1], for force "
     "densities that no member data fix; 'given' keeps them as they are [default 0.3]"),
    ("--stiffness", "stiffness", float, "KAPPA",
     "axial stiffness kappa (N/m, sigma = kappa (1 - l0/l), eq. 2.6) of every member "
     "without one, in place of E A / l0 of the material"),
)


def member_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """Add the :data:`MEMBER_OPTIONS` to a click command (values arrive as text)."""
    for flag, dest, _kind, metavar, help_ in reversed(MEMBER_OPTIONS):
        command = click.option(flag, dest, type=str, default=None, metavar=metavar,
                               help=help_)(command)
    return command


def member_model(values: dict[str, Any]) -> MemberModel:
    """The member model of the :data:`MEMBER_OPTIONS` in ``values`` (removed from it).

    Raises :class:`~tenseg.errors.StructureError` naming the option for a
    value that is not a number, not positive, or a level outside (0, 1].
    """
    from ..errors import StructureError
    from ..member_model import MemberModel

    given: dict[str, Any] = {}
    for flag, dest, kind, _metavar, _help in MEMBER_OPTIONS:
        raw = values.pop(dest, None)
        if raw is None:
            continue
        if dest == "prestress_level" and isinstance(raw, str) and raw.strip() == "given":
            given[dest] = "given"
            continue
        value = parse_number(flag, float if dest == "prestress_level" else kind, raw)
        given[dest] = value
    try:
        return MemberModel.from_options(**given)
    except StructureError as exc:
        # the model's messages start with the quantity ("bar radius must be ..."): name the
        # option instead ("--bar-radius must be ...")
        text = str(exc)
        for flag, dest, *_ in MEMBER_OPTIONS:
            if dest in given and text.startswith(dest.replace("_", " ")):
                raise StructureError(flag + text[len(dest):]) from None
        raise


# --------------------------------------------------------------------------- errors
def _debugging() -> bool:
    ctx = click.get_current_context(silent=True)
    if ctx is None:
        return False
    root = ctx.find_root()
    return bool(isinstance(root.obj, dict) and root.obj.get("debug"))


def fail(exc: Exception) -> NoReturn:
    """End a command on an error: ``error: ...`` on stderr and exit status 2.

    Under ``tenseg --debug`` the exception is raised again instead, so that
    its traceback shows.  Call it inside the ``except`` block that caught it.
    """
    if _debugging():
        raise exc
    click.echo(f"error: {exc}", err=True)
    sys.exit(2)


def fail_usage(message: str) -> NoReturn:
    """A usage error: one line ``error: ...``, exit status 2 (a traceback under --debug)."""
    fail(click.UsageError(message))


class BuiltinsHelpCommand(click.Command):
    """A command whose ``--help`` ends with the built-in structures and their parameters.

    The list (:func:`generator_help_epilog`) is built only when the help is
    shown, so that starting the command line does not import the generators.
    """

    def format_epilog(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        super().format_epilog(ctx, formatter)
        formatter.write_paragraph()
        formatter.write_text(generator_help_epilog())


class OneLineUsage(click.Command):
    """A command whose usage errors are one line ``error: ...`` with exit status 2.

    click's own usage errors (an unknown option, a value not among the
    choices) otherwise print the usage and a boxed message; every tenseg
    command says one line, like its other errors.
    """

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        try:
            return super().parse_args(ctx, args)
        except click.UsageError as exc:
            click.echo(f"error: {exc.format_message()}", err=True)
            ctx.exit(2)
            raise  # pragma: no cover  (ctx.exit raises)


class OneLineCommand(OneLineUsage, BuiltinsHelpCommand):
    """:class:`OneLineUsage` whose ``--help`` ends with the built-in structures."""


# --------------------------------------------------------------------------- output
@contextmanager
def progress_stages(label: str, stages: Sequence[str], *, enabled: bool | None = None
                    ) -> Iterator[Callable[[str], None]]:
    """A rich progress bar over named stages on stderr; yields the ``stage(name)`` callback.

    ``enabled``: None (default) draws it only when stderr is a terminal;
    the bar disappears when the work is done, so a terminal keeps only the result.
    """
    if enabled is None:
        enabled = bool(getattr(sys.stderr, "isatty", lambda: False)())
    if not enabled:
        yield lambda name: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    done = {"n": 0}
    with Progress(TextColumn(f"{label}: [progress.description]{{task.description}}"),
                  BarColumn(), TextColumn("{task.completed}/{task.total}"),
                  TimeElapsedColumn(), console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(stages[0] if stages else "", total=len(stages))

        def stage(name: str) -> None:
            if name in stages:
                done["n"] = stages.index(name)
            bar.update(task, description=name, completed=done["n"])

        yield stage
        bar.update(task, completed=len(stages))


def echo_json(data: Result | Mapping[str, Any]) -> None:
    """Print a result (its :meth:`~tenseg.results.Result.to_json`) or a mapping as one line
    of strict JSON: NaN and infinity are never written (a result writes them as null)."""
    if isinstance(data, Mapping):
        click.echo(json.dumps(data, allow_nan=False))
    else:
        click.echo(data.to_json())


# --------------------------------------------------------------------------- target commands
#: The stages of a percent progress bar (:func:`percent_progress`).
PERCENT_STAGES = tuple(f"{k}%" for k in range(101))


def target_command(name: str) -> Callable[[Callable[..., Any]], click.Command]:
    """The click command ``name`` of a TARGET with the member options: analyze, formfind
    and solve.

    Stacked above the command's own options, it adds the ``TARGET`` argument first,
    the :data:`MEMBER_OPTIONS` after the command's own, passes the context first (its
    extra arguments are the generator's ``--PARAM VALUE``) and makes the usage errors
    one line (:class:`OneLineCommand`).
    """

    def deco(func: Callable[..., Any]) -> click.Command:
        f = click.pass_context(func)
        own = getattr(f, "__click_params__", [])
        f.__click_params__ = []  # type: ignore[attr-defined]
        member_options(f)  # listed after the command's own options, as in --help
        f.__click_params__ += own  # type: ignore[attr-defined]
        f = click.argument("target")(f)
        return click.command(name, cls=OneLineCommand, context_settings=EXTRA)(f)

    return deco


def target_and_members(target: str, ctx: click.Context, values: dict[str, Any]
                       ) -> tuple[Structure, str, MemberModel]:
    """The command's member model (its options removed from ``values``), then its target
    resolved with the generator parameters of ``ctx``: (structure, label, member model)."""
    members = member_model(values)
    structure, label = resolve_target(target, ctx.args)
    return structure, label, members


@contextmanager
def percent_progress(label: str, *, quiet: bool) -> Iterator[None]:
    """A progress bar of the percent stages (:data:`PERCENT_STAGES`) that the library's
    iterations report (:func:`tenseg._progress.stage`); none when ``quiet`` (``--json``)."""
    from .._progress import reporting

    with progress_stages(label, PERCENT_STAGES, enabled=False if quiet else None) as stage, \
            reporting(stage):
        yield
