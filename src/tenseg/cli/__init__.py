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

The package is one module per command (:mod:`~tenseg.cli.analyze`,
:mod:`~tenseg.cli.design`, :mod:`~tenseg.cli.draw`, :mod:`~tenseg.cli.export`,
:mod:`~tenseg.cli.generate`, :mod:`~tenseg.cli.simulate`, :mod:`~tenseg.cli.view`)
and :mod:`~tenseg.cli.options`, what they share (the target, numbers, the member
options, one-line errors, the progress bar, JSON).  This module assembles them into
the command group :func:`main` and keeps the ways the group itself ends one line.
"""

from __future__ import annotations

import os
import sys
from typing import Any, ClassVar

import click

from ..errors import TensegError
from . import analyze, design, draw, generate

# the public names of the command line (tenseg.cli.NAME in scripts and tests), which the
# commands share from tenseg.cli.options
from .options import (
    check_range,
    fail,
    generator_help_epilog,
    is_number,
    parse_generator_args,
    parse_number,
    progress_stages,
    resolve_target,
)

__all__ = ["check_range", "fail", "generator_help_epilog", "is_number", "main",
           "parse_generator_args", "parse_number", "progress_stages", "resolve_target"]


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
        "export": ("tenseg.cli.export", "export_command"),
        "formfind": ("tenseg.cli.formfind", "formfind_command"),
        "solve": ("tenseg.cli.solve", "solve_command")}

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
                  "MuJoCo MJCF.",
        "formfind": "Find the equilibrium shape of TARGET (a file or a built-in name).",
        "solve": "Solve the nonlinear statics of TARGET (a file or a built-in name)."}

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


# the quick commands (click and tenseg.cli.options at import); simulate, view and export
# are _Commands.LAZY
for _command in (analyze.analyze_command, design.design_command, draw.draw_command,
                 generate.generate_command):
    main.add_command(_command)


if __name__ == "__main__":  # pragma: no cover
    main()
