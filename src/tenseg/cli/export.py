"""The logic of ``tenseg export``: a structure as CSV tables, VTK PolyData or MuJoCo MJCF.

::

    tenseg export TARGET -o FILE [--format csv|vtk|mjcf] [--table members|nodes]
                  [--rod-mass M] [--point-mass M] [--damping C]
                  [--gravity] [--timestep DT] [--integrator RK4] [--actuated]
                  [--material M] [--bar-radius R] [--string-radius R]
                  [--prestress-level F] [--stiffness KAPPA] [--PARAM VALUE ...]

TARGET is a structure file or a built-in generator (its parameters follow as
``--PARAM VALUE``).  The format is ``--format``, else the extension of FILE:
``.csv`` (both tables: ``NAME.csv`` writes ``NAME.members.csv`` and
``NAME.nodes.csv``; ``--table`` writes one table to FILE itself), ``.vtp``
(VTK XML PolyData) and ``.xml`` or ``.mjcf`` (MuJoCo).  Member data the
structure does not give come from the member model every command shares
(:mod:`tenseg.member_model`: steel, bars of 10 mm, strings of 1 mm, the
prestress at 30 % of yield in the most stressed string; ``--stiffness`` for
every member without one), so that the exported members are the ones
``tenseg analyze`` and ``tenseg simulate`` use; what was assumed is printed on
stderr.  The MuJoCo options fill in the rest (see :func:`tenseg.export.to_mjcf`).
Every bad input is one line ``error: ...`` on stderr and exit status 2.
"""

from __future__ import annotations

import os
import warnings
from typing import TYPE_CHECKING, Any

import click

from ..errors import OutputError, StructureError, TensegError
from ..validation import check_choice
from .options import (
    EXTRA,
    MEMBER_OPTIONS,
    PROGRESS_MEMBERS,
    OneLineCommand,
    check_range,
    member_model,
    member_options,
    parse_number,
    progress_stages,
    resolve_target,
)

if TYPE_CHECKING:
    from ..member_model import MemberModel
    from ..structure import Structure

__all__ = ["FORMATS", "export_command", "format_for", "run_export"]

#: Export formats and the file endings that select them.
FORMATS = {"csv": (".csv",), "vtk": (".vtp",), "mjcf": (".xml", ".mjcf")}

#: Options of ``tenseg export`` for MuJoCo: (flag, keyword of to_mjcf, kind, help).
_MJCF_OPTIONS: tuple[tuple[str, str, type, str], ...] = (
    ("--rod-mass", "rod_mass", float, "mass of every rod (kg) [default: the structure's]"),
    ("--point-mass", "point_mass", float, "mass (kg) of every movable node on no bar "
                                          "[default: half the mass of its strings]"),
    ("--damping", "damping", float, "string damping c (N s/m) [default 0]"),
    ("--timestep", "timestep", float, "MuJoCo time step (s) [default: 1/40 of the fastest "
                                      "period, at most 1e-3]"),
)


def format_for(path: str, fmt: str | None = None) -> str:
    """The export format: ``fmt`` when given, else the one of the file's extension.

    Raises :class:`~tenseg.errors.StructureError` for an unknown format or
    extension (naming the known ones) and for a ``.vtk`` file (the legacy VTK
    format, which this writer does not produce).
    """
    ext = os.path.splitext(path)[1].lower()
    if ext == ".vtk":
        raise StructureError(
            f"{path}: VTK files from tenseg are XML PolyData, whose name ends in .vtp (ParaView "
            "chooses its reader by the ending); write to a .vtp file")
    if fmt is not None:
        if fmt not in FORMATS:
            raise StructureError(f"--format must be one of {', '.join(FORMATS)}; got {fmt!r}")
        return fmt
    for name, endings in FORMATS.items():
        if ext in endings:
            return name
    known = ", ".join(e for endings in FORMATS.values() for e in endings)
    raise StructureError(f"cannot tell the format of {path} from its ending; name a file "
                         f"ending in {known}, or give --format {'|'.join(FORMATS)}")


def run_export(target: str, args: list[str], output: str, *, fmt: str | None = None,
               table: str | None = None, gravity: bool = False, actuated: bool = False,
               integrator: str | None = None, members: MemberModel | None = None,
               assumed: list[str] | None = None, progress: bool | None = None,
               **values: str | None) -> list[str]:
    """Export TARGET (a file or a built-in generator with ``args``) to ``output``.

    ``values`` are the MuJoCo options as text (``rod_mass="0.1"``), converted
    here so that a bad one is a one-line error.  ``members`` is the member
    model for the data the structure does not give (default
    :data:`~tenseg.member_model.DEFAULT_MEMBERS`); what it assumed is appended
    to ``assumed`` when given.  ``progress``: a bar over the stages on stderr
    (None: on a terminal, for structures of 1000 members or more).  Returns the
    paths written.
    """
    from ..member_model import DEFAULT_MEMBERS

    fmt = format_for(output, fmt)
    if table is not None:
        from ..export.csv import TABLES

        check_choice("--table", table, TABLES)
    given = {k: v for k, v in values.items() if v is not None}
    mjcf_only = [flag for flag, dest, _, _ in _MJCF_OPTIONS if dest in given]
    mjcf_only += [flag for flag, on in (("--gravity", gravity), ("--actuated", actuated),
                                        ("--integrator", integrator is not None)) if on]
    if fmt != "mjcf" and mjcf_only:
        raise StructureError(f"{mjcf_only[0]} applies to MuJoCo files (--format mjcf), not to "
                             f"{fmt}")
    if fmt != "csv" and table is not None:
        raise StructureError(f"--table applies to CSV files (--format csv), not to {fmt}")
    if os.path.isdir(output):
        raise OutputError(f"cannot write {output}: it is a directory; give a file name",
                          path=output)
    structure, label = resolve_target(target, args)
    # a bar only where completing the members and writing take a second or more
    big = structure.n_members >= PROGRESS_MEMBERS
    enabled = progress if progress is not None else (None if big else False)
    with progress_stages(f"export {label}", ("members", "write"), enabled=enabled) as stage:
        stage("members")
        done = (DEFAULT_MEMBERS if members is None else members).apply(structure)
        if assumed is not None:
            assumed.extend(done.notes)
        stage("write")
        return _write(done.structure, output, fmt, table, gravity, actuated, integrator,
                      given)


def _write(structure: Structure, output: str, fmt: str, table: str | None, gravity: bool,
           actuated: bool, integrator: str | None, given: dict[str, str]) -> list[str]:
    """Write the completed structure in ``fmt``; return the paths written."""
    if fmt == "csv":
        from ..export.csv import write_csv

        return write_csv(structure, output, table=table)
    if fmt == "vtk":
        from ..export.vtk import write_vtk

        write_vtk(structure, output)
        return [output]
    from ..export.mjcf import write_mjcf

    kinds = {dest: (flag, kind) for flag, dest, kind, _ in _MJCF_OPTIONS}
    options: dict[str, Any] = {k: parse_number(*kinds[k], v) for k, v in given.items()}
    if integrator is not None:
        options["integrator"] = integrator
    try:
        write_mjcf(structure, output, gravity=gravity, actuated=actuated, **options)
    except StructureError as exc:
        # to_mjcf names its keywords ("rod_mass of bar 0 ..."): name the options instead
        text = str(exc)
        for flag, dest, _, _ in _MJCF_OPTIONS:
            if text.startswith(dest + " ") and dest in options:
                raise StructureError(flag + text[len(dest):]) from None
        raise
    return [output]


def _check_option_ranges(values: dict[str, Any]) -> None:
    """Every numeric member or MuJoCo option within the magnitudes tenseg computes with."""
    flags = [(flag, dest) for flag, dest, kind, *_ in MEMBER_OPTIONS if kind is not str]
    flags += [("--prestress-level", "prestress_level")]
    flags += [(flag, dest) for flag, dest, _, _ in _MJCF_OPTIONS]
    for flag, dest in flags:
        raw = values.get(dest)
        if isinstance(raw, str):
            check_range(flag, raw)


def _export(ctx: click.Context, /, target: str, output: str, fmt: str | None, table: str | None,
            gravity: bool, actuated: bool, integrator: str | None, **values: str | None) -> None:
    """Export TARGET (a file or a built-in name) as CSV tables, VTK PolyData or MuJoCo MJCF.

    The format follows the ending of FILE (.csv, .vtp, .xml or .mjcf) unless
    --format names it.  CSV writes two tables, NAME.members.csv and
    NAME.nodes.csv, or with --table one table to FILE.  The MuJoCo model has
    rods as rigid bodies and strings as tendons that pull only; --rod-mass
    and --point-mass supply data the structure does not have.

    Member data the structure does not give come from the member model that
    analyze, simulate and view use too (steel, bars of 10 mm, strings of 1 mm,
    prestress at 30 % of yield); what was assumed is printed on stderr.

    \b
    Examples:
      tenseg export prism -o prism.csv
      tenseg export prism --p 4 -o prism.vtp
      tenseg export prism --stiffness 100 --rod-mass 1 -o prism.xml
    """
    assumed: list[str] = []
    # warnings wait for the outcome: an error is one line, with no numerical warning before it
    # (recorded under the filters in force, and shown as they would have been on success)
    with warnings.catch_warnings(record=True) as caught:
        try:
            _check_option_ranges(values)
            members = member_model(values)
            mjcf: dict[str, Any] = dict(values)  # the MuJoCo options, as text
            written = run_export(target, list(ctx.args), output, fmt=fmt, table=table,
                                 gravity=gravity, actuated=actuated, integrator=integrator,
                                 members=members, assumed=assumed, **mjcf)
        except TensegError as exc:
            click.echo(f"error: {exc}", err=True)
            ctx.exit(2)
    for w in caught:
        warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    for note in assumed:
        click.echo(f"assumed: {note}", err=True)
    click.echo(f"wrote {' and '.join(written)}", err=True)


_callback: Any = member_options(click.pass_context(_export))
for _flag, _dest, _kind, _help in reversed(_MJCF_OPTIONS):
    # values arrive as text and are converted in run_export, so that a bad one is one line
    _callback = click.option(_flag, _dest, type=str, default=None, metavar="FLOAT",
                             help=_help)(_callback)
_callback = click.option("--integrator", type=str, default=None,
                         help="MuJoCo integrator: RK4 (default), Euler, implicit, implicitfast"
                         )(_callback)
_callback = click.option("--actuated", is_flag=True,
                         help="MuJoCo: strings as actuators whose controls are the rest lengths"
                         )(_callback)
_callback = click.option("--gravity", is_flag=True,
                         help="MuJoCo: gravity 9.80665 m/s^2 down the last axis")(_callback)
_callback = click.option("--table", type=str, default=None, metavar="members|nodes",
                         help="CSV: write only this table, to FILE itself")(_callback)
_callback = click.option("--format", "fmt", type=str, default=None, metavar="csv|vtk|mjcf",
                         help="file format [default: from the ending of FILE]")(_callback)
_callback = click.option("-o", "--output", type=click.Path(), required=True, metavar="FILE",
                         help="file to write")(_callback)
_callback = click.argument("target")(_callback)

#: ``tenseg export`` (registered lazily by :mod:`tenseg.cli`).
export_command: click.Command = click.command(
    "export", cls=OneLineCommand, context_settings=EXTRA)(_callback)
