"""The ``tenseg`` command line.

::

    tenseg [--debug] COMMAND ...
    tenseg analyze TARGET [--json] [--modes K] [--prestress given|lp] [--stiffness KAPPA]
                          [--report FILE.html] [--PARAM VALUE ...]
    tenseg generate NAME [--PARAM VALUE ...] -o FILE
    tenseg generate --list
    tenseg draw TARGET -o FILE.png [--PARAM VALUE ...]
    tenseg design FAMILY [--n N] [--eps E] [--alpha-deg A] ... [--json] [--verify] [-o FILE]
    tenseg simulate TARGET [--t T] [--dt DT] [--gravity] [--damping C] [--perturb EPS] [--json]
    tenseg control TARGET --to FILE [--delta D] [--norm 1|2|inf] [--t T] [--json]

TARGET is a structure file (JSON, YAML, or the MATLAB tools' .mat / JSON) or
the name of a built-in generator (``tenseg generate --list``).  A built-in's
name is its Python function's (``regular-prism`` is
:func:`tenseg.topologies.regular_prism`); the short names (``prism``,
``tower``, ``cross``, ``ball``, ...) are aliases.  Generator parameters use the
book's symbols: ``--p 5``, ``--n 3``, ``--alpha-deg 30``; a flag such as
``--diagonal`` takes no value.

Errors are one line on stderr, ``error: ...``, exit status 2 (an unknown
command included, with the commands listed); ``tenseg --debug COMMAND`` shows
the traceback instead.  Ctrl-C ends a command with ``error: interrupted`` and
exit status 130 (128 + SIGINT, as the shells report it); no partial output
file is left (files are written atomically).  Progress bars go to stderr, only
on a terminal and never with ``--json``.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, ClassVar, NoReturn

import click

from ..errors import ResourceLimitError, TensegError

if TYPE_CHECKING:
    from ..member_model import MemberModel
    from ..structure import Structure
    from ..topologies.registry import Registry

__all__ = ["check_range", "fail", "generator_help_epilog", "is_number", "main",
           "parse_generator_args", "parse_number", "progress_stages", "resolve_target"]

#: File extensions the structure files can have (the format follows from them).


def _generators() -> Registry:
    from .. import topologies

    return topologies.GENERATORS


def parse_generator_args(name: str, args: Sequence[str]) -> dict[str, Any]:
    """Turn ``["--p", "5", "--diagonal"]`` into keyword values for generator ``name``.

    Raises :class:`~tenseg.errors.StructureError` for an unknown option, a
    missing value or a value of the wrong type, naming the option.
    """
    from ..errors import StructureError
    from ..topologies.registry import PARAM_ALIASES

    gen = _generators()[name]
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
            raise StructureError(f"{name} has no parameter --{key}; its parameters: {allowed}")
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


#: ``builtin:NAME`` names the built-in structure NAME even where a file NAME exists.
BUILTIN_PREFIX = "builtin:"


#: What each command spends on a structure after building it, bytes per member (measured
#: on 10^4-10^5-member towers; tenseg.resources): the JSON text it writes, the statics it
#: solves, the figure or page it draws.  The generators' estimates use it before building.
COMMAND_BYTES_PER_MEMBER: dict[str, tuple[float, str]] = {
    "generate": (600.0, "to build and write"),
    "analyze": (8000.0, "to analyse"),
    "draw": (2000.0, "to draw"),
    "export": (2500.0, "to export"),
    "view": (12000.0, "to view"),
    "simulate": (2000.0, "to simulate"),
}


def _command_cost() -> tuple[float, str]:
    """(bytes per member, what) of the command running now (0 outside the command line)."""
    ctx = click.get_current_context(silent=True)
    name = ctx.info_name if ctx is not None else None
    return COMMAND_BYTES_PER_MEMBER.get(name or "", (0.0, ""))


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


def resolve_target(target: str, args: Sequence[str] = ()) -> tuple[Structure, str]:
    """Load a structure file or build a registered generator; return it with a label.

    ``target`` is a file's path or a built-in's name; ``builtin:NAME`` is always
    the built-in, ``./NAME`` always the file.  A bare name that is both (a file
    ``prism`` in the current folder) is an error that says how to choose.
    """
    from ..errors import StructureError

    gens = _generators()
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
    if target in gens:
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
                return gens[target](**values), label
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
    raise StructureError(
        f"{target!r} is neither a file nor a built-in structure; built-ins: "
        f"{', '.join(sorted(gens))} (see tenseg generate --list)"
    )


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
    gens = _generators()
    lines = ["\b", "Built-in structures (TARGET; parameters as --PARAM VALUE, "
             "see tenseg generate --list):"]
    for name in sorted(gens):
        gen = gens[name]
        also = gens.aliases_of(name)
        params = " ".join(f"--{p.cli}" for p in gen.params) or "(no parameters)"
        alias = f" (also {', '.join(also)})" if also else ""
        lines.append(f"  {name}{alias}: {params}")
    return "\n".join(lines)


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


_EXTRA = {"ignore_unknown_options": True, "allow_extra_args": True,
          "help_option_names": ["-h", "--help"]}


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


class _Commands(click.Group):
    """The tenseg commands; ``simulate`` is imported only when it is asked for (it loads SciPy).

    Every way the group itself can end is one line on stderr: an unknown
    command (``error: no command 'frobnicate'; commands: ...``, with a close
    match where there is one), a usage error before the command, an error of
    tenseg that a command did not catch itself (a missing optional
    dependency), all with exit status 2, and Ctrl-C (``error: interrupted``,
    exit status 130, the shells' 128 + SIGINT).
    """

    LAZY: ClassVar[dict[str, tuple[str, str]]] = {
        "simulate": ("tenseg.cli.simulate", "simulate_command"),
        "control": ("tenseg.cli.control", "control_command"),
        "view": ("tenseg.cli.view", "view_command"),
        "export": ("tenseg.cli.export", "export_command")}

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(super().list_commands(ctx)) | set(self.LAZY))

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name in self.LAZY:
            import importlib

            module, name = self.LAZY[cmd_name]
            command: click.Command = getattr(importlib.import_module(module), name)
            return command
        return super().get_command(ctx, cmd_name)

    #: The first paragraph of each lazy command's help, for the list of ``tenseg --help``,
    #: which so imports none of them (their modules load NumPy).  tests/test_startup.py
    #: checks that it is the commands' own.
    LAZY_HELP: ClassVar[dict[str, str]] = {
        "simulate": "Simulate the motion of TARGET (a file or a built-in name): Chapter 5 "
                    "dynamics.",
        "control": "Drive TARGET to an equilibrium with string inputs: Chapter 6 Lyapunov "
                   "control.",
        "view": "Write an interactive 3-D view of TARGET (a file or a built-in name) as one "
                "HTML file.",
        "export": "Export TARGET (a file or a built-in name) as CSV tables, VTK PolyData or "
                  "MuJoCo MJCF."}

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """click's list of the commands, with the lazy ones' help from :attr:`LAZY_HELP`."""
        commands = []
        for name in self.list_commands(ctx):
            help_text = self.LAZY_HELP.get(name)
            command = (click.Command(name, help=help_text) if help_text is not None
                       else self.get_command(ctx, name))
            if command is not None and not command.hidden:
                commands.append((name, command))
        if commands:
            limit = formatter.width - 6 - max(len(name) for name, _ in commands)
            with formatter.section("Commands"):
                formatter.write_dl([(name, command.get_short_help_str(limit))
                                    for name, command in commands])

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        try:
            return super().parse_args(ctx, args)
        except click.UsageError as exc:
            if type(exc).__name__ == "NoArgsIsHelpError":  # plain `tenseg`: click shows the help
                raise
            click.echo(f"error: {exc.format_message()}", err=True)
            ctx.exit(2)
            raise  # pragma: no cover  (ctx.exit raises)

    def resolve_command(self, ctx: click.Context, args: list[str]
                        ) -> tuple[str | None, click.Command | None, list[str]]:
        name = args[0] if args else ""
        if name and not name.startswith("-") and self.get_command(ctx, name) is None:
            import difflib

            known = self.list_commands(ctx)
            close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
            hint = f" (did you mean {close[0]}?)" if close else ""
            click.echo(f"error: no command {name!r}{hint}; commands: {', '.join(known)} "
                       "(see tenseg --help)", err=True)
            ctx.exit(2)
        return super().resolve_command(ctx, args)

    def invoke(self, ctx: click.Context) -> Any:
        debug = bool(ctx.params.get("debug"))
        try:
            return super().invoke(ctx)
        except TensegError as exc:  # one a command did not catch (MissingDependencyError)
            if debug:
                raise
            click.echo(f"error: {exc}", err=True)
            ctx.exit(2)
        except MemoryError as exc:
            # past every estimate (another process took the memory, or a limit set outside):
            # one line, as for any error; what failed to allocate is all numpy says
            if debug:
                raise
            detail = str(exc).split(";")[0].strip()
            click.echo(f"error: out of memory{f' ({detail})' if detail else ''}; give smaller "
                       f"parameters or free memory (tenseg's estimates are limited by "
                       f"TENSEG_MAX_MEMORY, see tenseg.resources)", err=True)
            ctx.exit(2)
        except KeyboardInterrupt:
            if debug:
                import traceback

                traceback.print_exc()
            # after the terminal's "^C", on a line of its own
            lead = "\n" if getattr(sys.stderr, "isatty", lambda: False)() else ""
            click.echo(f"{lead}error: interrupted", err=True)
            ctx.exit(130)

    def main(self, *args: Any, **kwargs: Any) -> Any:
        """Run the command; a failing standard output (a full device) is one line, exit 2.

        click itself handles a closed pipe (EPIPE: a quiet exit 1, as ``head``
        expects); any other ``OSError`` writing the output, such as ENOSPC from
        ``tenseg generate prism > /dev/full``, would otherwise be a traceback.
        An ``OSError`` raised with a message only (no ``errno``: not a failed
        write) is that message.
        """
        try:
            return super().main(*args, **kwargs)
        except OSError as exc:
            if not kwargs.get("standalone_mode", True):
                raise
            if exc.errno is None:
                message = str(exc) or type(exc).__name__
            else:
                where = exc.filename if exc.filename is not None else "the standard output"
                message = f"cannot write {where}: {exc.strerror or exc}"
                _silence_stdout()
            click.echo(f"error: {message}", err=True)
            sys.exit(2)


def _silence_stdout() -> None:
    """Point standard output at the null device, so that the exit's flush cannot fail again."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # not a real file (a test runner's buffer)
        return
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, fd)
    finally:
        os.close(null)


@click.group(cls=_Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="tenseg")
@click.option("--debug", is_flag=True,
              help="Show the full traceback of an error instead of the one-line message.")
@click.pass_context
def main(ctx: click.Context, debug: bool) -> None:
    """tenseg: tensegrity structures after Skelton and de Oliveira (2009).

    SI units throughout: lengths in m, forces in N, force densities and
    stiffnesses in N/m, angles in degrees on the command line.  Every command
    takes -h/--help.

    Work is estimated before it is done: a command whose structure or
    analysis would take more memory than TENSEG_MAX_MEMORY (default 1G; 4G,
    512M or unlimited) is refused in one line naming the option to lower.

    \b
    Examples:
      tenseg analyze prism --p 5
      tenseg analyze tbar --stiffness 1e4 --json
      tenseg generate --list
      tenseg --debug analyze my_structure.json
    """
    ctx.ensure_object(dict)
    ctx.obj["debug"] = debug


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



_ANALYZE_STAGES = ("geometry", "self-stress", "prestress", "stability", "loads")

#: ``tenseg analyze`` shows its progress bar from this many members on (below, it takes
#: well under a second).
PROGRESS_MEMBERS = 1000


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


def fail_usage(message: str) -> NoReturn:
    """A usage error: one line ``error: ...``, exit status 2 (a traceback under --debug)."""
    fail(click.UsageError(message))


@main.command(cls=OneLineCommand, context_settings=_EXTRA)
@click.argument("target")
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
@member_options
@click.pass_context
def analyze(ctx: click.Context, /, target: str, as_json: bool, modes: int,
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
        members = member_model(values)
        structure, label = resolve_target(target, ctx.args)
        # a bar only where the analysis can take a while, and never in --json output
        quick = structure.n_members < PROGRESS_MEMBERS
        with progress_stages(f"analyze {label}", _ANALYZE_STAGES,
                             enabled=False if (as_json or quick) else None) as stage:
            report = run(structure, name=label, n_modes=modes, prestress=prestress,
                         members=members, progress=stage)
    except TensegError as exc:
        fail(exc)
    if as_json:
        click.echo(report.to_json())  # strict JSON: NaN and infinity become null
    elif _stdout_is_terminal():
        from rich.console import Console

        console = Console(highlight=False)
        for part in report.renderables(fancy=True):
            console.print(part)
    else:
        click.echo(report.to_text())
    if report_path is not None:
        try:
            from ..view.page import write_report

            write_report(structure, report, report_path,
                         target=target if os.path.exists(target) else None)
        except TensegError as exc:
            fail(exc)
        click.echo(f"wrote {report_path}", err=True)


def _stdout_is_terminal() -> bool:
    return bool(getattr(sys.stdout, "isatty", lambda: False)())


def _list_generators() -> str:
    from ..topologies.registry import PARAM_ALIASES

    lines = []
    gens = _generators()
    for name, gen in sorted(gens.items()):
        also = gens.aliases_of(name)
        alias = f" (also: {', '.join(also)})" if also else ""
        lines.append(f"{name}{alias}: {gen.summary}")
        for p in gen.params:
            kind = "flag" if p.kind is bool else p.kind.__name__
            default = "" if p.default is None or p.kind is bool else f" (default {p.default})"
            choices = f" [{'|'.join(p.choices)}]" if p.choices else ""
            lines.append(f"    --{p.cli} {kind}{choices}: {p.help}{default}")
        for alias, target in PARAM_ALIASES.get(name, {}).items():
            lines.append(f"    --{alias}: the same as --{target}")
    return "\n".join(lines)


@main.command(cls=OneLineCommand, context_settings=_EXTRA)
@click.argument("name", required=False)
@click.option("-o", "--output", type=click.Path(),
              help="File to write (.json, .yaml, .yml or .mat); default: JSON on stdout.")
@click.option("--list", "list_", is_flag=True,
              help="List the generators, their aliases and their parameters with units.")
@click.pass_context
def generate(ctx: click.Context, name: str | None, output: str | None, list_: bool) -> None:
    """Write the built-in structure NAME to a file in the tenseg format.

    \b
    Examples:
      tenseg generate regular-prism --p 5 -o prism5.json
      tenseg generate tower --n 10 -o tower.yaml
      tenseg generate --list
    """
    if list_:
        click.echo(_list_generators())
        return
    if name is None:
        fail(click.UsageError("give a generator name or --list"))
    try:
        if name not in _generators():
            from ..errors import StructureError

            raise StructureError(
                f"no built-in structure {name!r}; known: {', '.join(sorted(_generators()))} "
                "(see tenseg generate --list)"
            )
        if output is not None:
            check_structure_suffix(output)
        structure, label = resolve_target(name, ctx.args)
        if output is None:
            from ..io import dumps

            click.echo(dumps(structure))
            return
        from ..io import save

        save(structure, output)
    except TensegError as exc:
        fail(exc)
    click.echo(f"wrote {label} ({structure.n_nodes} nodes, {structure.n_bars} bars, "
               f"{structure.n_strings} strings) to {output}", err=True)


@main.command(cls=OneLineCommand, context_settings=_EXTRA)
@click.argument("target")
@click.option("-o", "--output", type=click.Path(), required=True,
              help="Image file to write (.png, .svg, .pdf).")
@click.option("--labels", is_flag=True, help="Write node indices.")
@click.option("--color-by", "color_by", type=click.Choice(["kind", "force", "force-density"]),
              default="kind", show_default=True,
              help="Colour members by kind (bars dark red, strings blue), by force sigma l (N) "
                   "or by force density sigma (N/m), with a colour bar.")
@click.pass_context
def draw(ctx: click.Context, target: str, output: str, labels: bool, color_by: str) -> None:
    """Draw TARGET (a file or a built-in name) to an image file.

    Bars are drawn thick, strings thin, supports as triangles and loads as
    arrows; coordinates in m, one scale on every axis.

    \b
    Examples:
      tenseg draw prism --p 5 -o prism.png
      tenseg draw structure.json -o structure.svg --labels
      tenseg draw tbar --n 2 --color-by force -o tbar.png
    """
    try:
        structure, label = resolve_target(target, ctx.args)
    except TensegError as exc:
        fail(exc)
    from .._optional import require

    require("matplotlib", "plot", "tenseg draw").use("Agg")
    import matplotlib.pyplot as plt

    from ..plot import draw as draw_structure
    from ..plot import save_figure

    colour = {"kind": None, "force": "force", "force-density": "force_density"}[color_by]
    fig = None
    try:
        # a bar only where drawing and saving take a second or more (thousands of members)
        with progress_stages(f"draw {label}", ("draw", "save"),
                             enabled=None if structure.n_members >= PROGRESS_MEMBERS
                             else False) as stage:
            stage("draw")
            # without axes, draw makes a figure shaped like the structure (towers tall)
            ax = draw_structure(structure, None, title=label, labels=labels, color_by=colour)
            fig = ax.figure
            stage("save")
            save_figure(fig, output)
    except TensegError as exc:  # no force densities, an unknown extension: one line
        fail(exc)
    finally:
        if fig is not None:
            plt.close(fig)
    click.echo(f"wrote {output}", err=True)


_DESIGN_OPTIONS = (
    ("--n", "n", int, "complexity: iterations, units or stages (default: the optimum)"),
    ("--eps", "eps", float, "load parameter epsilon of (3.11), > 0"),
    ("--alpha-deg", "alpha_deg", float, "angle alpha (deg)"),
    ("--N", "N", int, "bars per node: 2 planar, >= 3 three-dimensional"),
    ("--p", "p", int, "bars per prism"),
    ("--aspect", "aspect", float, "aspect ratio l0/w of the space to fill"),
    ("--rings", "rings", int, "rings n_r of a plate"),
    ("--area-ratio", "area_ratio", float, "plate area over l0^2, A/l0^2"),
    ("--length", "length", float, "length l0 (m)"),
    ("--n-max", "n_max", int, "largest complexity of the mu_n table"),
    ("--mode", "mode", str, "failure mode of the clothesline pole: buckling or yield"),
    ("--unit", "unit", str, "unit of a unit-self-similar column: box, dbar or tbar"),
    ("--topology", "topology", str, "plate topology: A or B"),
    ("--rho", "rho", float, "Michell radius ratio r_q / r_0, in (0, 1)"),
    ("--q", "q", int, "order of the Michell topology"),
    ("--joint-mass", "joint_mass", float, "Michell joint-mass ratio mu: choose the optimal q"),
)


@main.command(cls=OneLineUsage, context_settings=_EXTRA)
@click.argument("family")
@click.option("--material", default=None,
              help="steel (default), or name:density,youngs_modulus,yield_strength in SI units.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@click.option("--verify", is_flag=True,
              help="Also build, solve and size the structure and compare with the closed form.")
@click.option("-o", "--output", type=click.Path(),
              help="Write the designed structure (materials, sections) to this file.")
def design(family: str, material: str | None, as_json: bool, verify: bool,
           output: str | None, **values: Any) -> None:
    """Minimal-mass design of FAMILY (Chapters 3 and 4): mass ratio over n, optimum, members.

    FAMILY is one of tbar, dbar, box, prism, prism-column, plate,
    clothesline (Chapter 3) and michell (Chapter 4).  Each takes the options
    that apply to it (an option it does not take is an error listing the ones
    it does).  Angles are in degrees.

    \b
    Examples:
      tenseg design tbar --eps 0.05 --alpha-deg 15
      tenseg design tbar --aspect 10 --eps 0.02 --json
      tenseg design dbar --N 3 --n 3 --verify -o dbar.json
      tenseg design michell --rho 0.25 --q 4
    """
    from ..design.families import design as run
    from ..design.families import family_options
    from ..errors import StructureError

    try:
        extra = click.get_current_context().args
        if extra:
            known = ", ".join(flag for flag, _, _, _ in _DESIGN_OPTIONS)
            raise StructureError(f"design: unknown argument {extra[0]!r}; options: {known}, "
                                 "--material, --json, --verify, -o (see tenseg design --help)")
        kinds = {dest: (flag, kind) for flag, dest, kind, _ in _DESIGN_OPTIONS}
        given = {k: _convert(*kinds[k], v) for k, v in values.items() if v is not None}
        if material is not None:
            from ..materials import material_named

            try:
                given["material"] = material_named(material)
            except StructureError as exc:
                raise StructureError(_material_message(str(exc))) from None
        allowed = family_options(family)
        if family == "michell":
            _michell_needs(given)
        for key in given:
            if key not in allowed:
                opts = [o for o, k, _, _ in _DESIGN_OPTIONS if k in allowed]
                opts += ["--material"] if "material" in allowed else []
                raise StructureError(f"design {family} has no option "
                                     f"--{key.replace('_', '-')}; its options: "
                                     f"{', '.join(opts)}")
        if output is not None:
            check_structure_suffix(output)
        if output is not None and "build" in allowed:
            given["build"] = True
        # a bar over the stages (building and solving a large design takes seconds)
        stages = ["build", "solve", "size"]
        stages += [f"verify: {name}" for name in ("build", "solve", "size", "compare")
                   ] if verify else []
        with progress_stages(f"design {family}", stages,
                             enabled=False if as_json else None) as stage:
            result = run(family, progress=stage, **given)
            check = None
            if verify:
                from ..design.verification import check_options, verify_design

                accepted = check_options(family)
                chosen = {k: v for k, v in given.items() if k in accepted}
                # check the design that was printed: its complexity when the user gave none
                key = "rings" if family == "plate" else "n"
                if key in accepted and key not in chosen and result.n is not None:
                    chosen[key] = result.n
                check = verify_design(family, progress=lambda name: stage(f"verify: {name}"),
                                      **chosen)
        if output is not None:
            if result.structure is None:
                raise StructureError(f"design {family}: the structure at n = {result.n} was not "
                                     "built (too many members); give a smaller --n to write it")
            from ..io import save

            save(result.structure, output)
        if as_json and result.curve is not None:
            from ..design._common import CURVE_JSON_BYTES_PER_POINT
            from ..resources import check_memory

            # the JSON of a curve takes several times the memory of the curve itself
            points = len(result.curve.n)
            check_memory(CURVE_JSON_BYTES_PER_POINT * points,
                         f"the JSON of design {family}'s mass-ratio curve of {points:,} orders",
                         "give a smaller --n (--rings), or leave out --json")
    except TensegError as exc:
        fail(_design_error(exc, family))
    except (ArithmeticError, ValueError) as exc:
        fail(StructureError(f"design {family}: cannot evaluate these parameters "
                            f"({type(exc).__name__}: {exc})"))
    if as_json:
        import json

        data = result.to_dict()
        if check is not None:
            data["verify"] = check.to_dict()
        click.echo(json.dumps(data, allow_nan=False))
    else:
        click.echo(result.to_text())
        if check is not None:
            click.echo("")
            click.echo("verify: " + check.summary())
    if output is not None:
        s = result.structure
        assert s is not None
        click.echo(f"wrote the {family} design ({s.n_nodes} nodes, {s.n_bars} bars, "
                   f"{s.n_strings} strings) to {output}", err=True)


def _design_error(exc: TensegError, family: str) -> TensegError:
    """``exc`` with the Python names of the family's options replaced by their flags.

    The design functions name their keywords (``alpha_deg must be ...``,
    ``... with 0 < alpha_deg < 90``); the command line says ``--alpha-deg``.
    Names with an underscore are replaced wherever they stand as a word; the
    others (``p``, ``eps``, ``rings``) only where the message starts with them,
    since a lone letter elsewhere is often a symbol of a formula (``n = 3``).
    """
    import re

    from ..design.families import family_options

    text = str(exc)
    try:
        allowed = set(family_options(family))
    except TensegError:
        return exc
    flags = {dest: flag for flag, dest, _kind, _help in _DESIGN_OPTIONS if dest in allowed}
    new = _lower_flags(_command_form(text, f"design {family}", flags), flags)
    for flag, dest, _kind, _help in _DESIGN_OPTIONS:
        if dest not in allowed:
            continue
        if "_" in dest:
            new = re.sub(rf"(?<![\w-]){dest}(?!\w)", flag, new)
        else:
            new = re.sub(rf"^{re.escape(dest)}(?=[ \[=:,;]|$)", flag, new)
    if new == text:
        return exc
    if isinstance(exc, ResourceLimitError):
        return ResourceLimitError(new, estimate=exc.estimate, limit=exc.limit)
    try:
        out = type(exc)(new)
    except TypeError:  # a subclass with another signature
        from ..errors import StructureError

        out = StructureError(new)
    return out


def _command_form(text: str, command: str, flags: dict[str, str]) -> str:
    """A resource message about a generator call, ``regular_prism(p=100000000) ...; lower
    p, ...``, said as the command that made it, ``design prism --p 100000000 ...; lower
    --p, ...``, when every argument it names is one of the command's options (``flags``)."""
    import re

    call = re.match(r"^[a-z_]\w*\(([^()]*)\)", text)
    if call is None:
        return text
    pairs = [kv.split("=", 1) for kv in call.group(1).split(", ") if kv]
    if not all(len(kv) == 2 and kv[0] in flags for kv in pairs):
        return text
    return " ".join([command, *(f"{flags[k]} {v}" for k, v in pairs)]) + text[call.end():]


def _lower_flags(text: str, flags: dict[str, str]) -> str:
    """``...; lower q or p, or raise ...`` of a resource message with the options' flags."""
    import re

    return re.sub(r"; lower ([\w ]+?), or raise",
                  lambda m: "; lower " + " or ".join(flags.get(w, w)
                                                     for w in m.group(1).split(" or "))
                  + ", or raise", text)


def _material_message(text: str) -> str:
    """A message of :func:`~tenseg.materials.material_named` that names ``--material``."""
    if text.startswith("material "):
        return "--material " + text[len("material "):]
    return "--material: " + text


def _michell_needs(given: dict[str, Any]) -> None:
    """The options ``design michell`` needs on the command line, named by their flags.

    (The Python function also takes ``rq`` and ``r0`` for the ratio, which the
    command does not offer.)
    """
    from ..errors import StructureError

    if "rho" not in given:
        raise StructureError("design michell needs --rho, the radius ratio r_q / r_0 in (0, 1)")
    if "q" not in given and "joint_mass" not in given:
        raise StructureError("design michell needs --q (the order, >= 1) or --joint-mass "
                             "(the joint mass ratio mu > 0, to choose the optimal q)")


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


def _convert(flag: str, kind: type, raw: str) -> Any:
    """A design option's value, or a one-line error naming the option."""
    from ..errors import StructureError

    value = parse_number(flag, kind, raw)
    if kind is float and value != value:
        raise StructureError(f"{flag} is nan; give a number")
    return value


# values arrive as text and are converted in design(), so that a bad one is one line
for _flag, _dest, _kind, _help in _DESIGN_OPTIONS:
    _metavar = "INT" if _kind is int else ("FLOAT" if _kind is float else "TEXT")
    design = click.option(_flag, _dest, type=str, default=None, metavar=_metavar,
                          help=_help)(design)


if __name__ == "__main__":  # pragma: no cover
    main()
