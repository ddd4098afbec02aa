"""``tenseg design``: minimal-mass design of a family (Chapters 3 and 4) from the command line.

::

    tenseg design FAMILY [--n N] [--eps E] [--alpha-deg A] ... [--material M] [--json]
                         [--verify] [-o FILE]

The design is :func:`tenseg.design.families.design` (one
:class:`~tenseg.design.result.DesignResult`), its cross-check with ``--verify``
:func:`tenseg.design.verification.verify_design`.  This command reads the options
(:data:`DESIGN_OPTIONS`: each flag, the keyword of the design functions it sets, its
type), runs the design and the check under one progress bar, prints the result
(text, or strict JSON with ``--json``) and writes the designed structure with ``-o``.

The design functions name their keywords in their messages (``alpha_deg must be
...``, ``regular_prism(p=100000000) ...; lower p``); :func:`flag_message` says the
same with the command's flags (``--alpha-deg must be ...``, ``design prism --p
100000000 ...; lower --p``), from the one table :data:`DESIGN_OPTIONS`.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, NamedTuple

import click

from ..errors import ResourceLimitError, StructureError, TensegError
from .options import (
    EXTRA,
    OneLineUsage,
    check_structure_suffix,
    echo_json,
    fail,
    parse_number,
    progress_stages,
)

if TYPE_CHECKING:
    from ..design.result import DesignResult
    from ..design.verification import DesignCheck

__all__ = ["DESIGN_OPTIONS", "DesignOption", "design_command", "flag_message"]


class DesignOption(NamedTuple):
    """One option of ``tenseg design``: its flag, the design keyword it sets, its type."""

    flag: str
    dest: str
    kind: type
    help: str


#: The options of ``tenseg design`` that set the design functions' keywords; each family
#: takes those of its function (:func:`tenseg.design.families.family_options`).
DESIGN_OPTIONS: tuple[DesignOption, ...] = tuple(DesignOption(*row) for row in (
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
))

#: The design options by their keyword.
_BY_DEST = {option.dest: option for option in DESIGN_OPTIONS}

#: The stages of the design and of its check, as the progress bar names them.
DESIGN_STAGES = ("build", "solve", "size")
VERIFY_STAGES = ("build", "solve", "size", "compare")


def _with_design_options(command: click.Command) -> click.Command:
    """Add :data:`DESIGN_OPTIONS` to the command, after its own options (in ``--help`` too).

    Values arrive as text and are converted in the command, so that a bad one is one line.
    """
    for option in DESIGN_OPTIONS:
        metavar = "INT" if option.kind is int else ("FLOAT" if option.kind is float else "TEXT")
        command = click.option(option.flag, option.dest, type=str, default=None,
                               metavar=metavar, help=option.help)(command)
    return command


@_with_design_options
@click.command("design", cls=OneLineUsage, context_settings=EXTRA)
@click.argument("family")
@click.option("--material", default=None,
              help="steel (default), or name:density,youngs_modulus,yield_strength in SI units.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@click.option("--verify", is_flag=True,
              help="Also build, solve and size the structure and compare with the closed form.")
@click.option("-o", "--output", type=click.Path(),
              help="Write the designed structure (materials, sections) to this file.")
def design_command(family: str, material: str | None, as_json: bool, verify: bool,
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
    try:
        given = _given_options(family, material, output, values,
                               click.get_current_context().args)
        result, check = _designed(family, given, verify, quiet=as_json)
        if output is not None:
            _save_structure(family, result, output)
        if as_json:
            _check_curve_memory(family, result)
    except TensegError as exc:
        fail(_design_error(exc, family))
    except (ArithmeticError, ValueError) as exc:
        fail(StructureError(f"design {family}: cannot evaluate these parameters "
                            f"({type(exc).__name__}: {exc})"))
    _print_design(result, check, as_json)
    if output is not None:
        s = result.structure
        assert s is not None
        click.echo(f"wrote the {family} design ({s.n_nodes} nodes, {s.n_bars} bars, "
                   f"{s.n_strings} strings) to {output}", err=True)


# --------------------------------------------------------------------------- the stages
def _given_options(family: str, material: str | None, output: str | None,
                   values: Mapping[str, str | None], extra: list[str]) -> dict[str, Any]:
    """The design keywords of the options given, converted and checked against the family.

    Raises a :class:`~tenseg.errors.StructureError` naming the flag for an
    argument the command does not take, a value that is not a number, an
    option the family does not take, and a michell design without its options.
    """
    from ..design.families import family_options

    if extra:
        known = ", ".join(option.flag for option in DESIGN_OPTIONS)
        raise StructureError(f"design: unknown argument {extra[0]!r}; options: {known}, "
                             "--material, --json, --verify, -o (see tenseg design --help)")
    given = {k: _convert(_BY_DEST[k], v) for k, v in values.items() if v is not None}
    if material is not None:
        given["material"] = _material(material)
    allowed = family_options(family)
    if family == "michell":
        _michell_needs(given)
    for key in given:
        if key not in allowed:
            opts = [*_flags(allowed).values(), *(["--material"] if "material" in allowed
                                                 else [])]
            raise StructureError(f"design {family} has no option "
                                 f"--{key.replace('_', '-')}; its options: "
                                 f"{', '.join(opts)}")
    if output is not None:
        check_structure_suffix(output)
        if "build" in allowed:
            given["build"] = True
    return given


def _designed(family: str, given: dict[str, Any], verify: bool, *, quiet: bool
              ) -> tuple[DesignResult, DesignCheck | None]:
    """The design and, with ``verify``, its check, under one progress bar (none if ``quiet``).

    The check is of the design that is printed: at its complexity when the
    options gave none.
    """
    from ..design.families import design

    stages = [*DESIGN_STAGES, *([f"verify: {name}" for name in VERIFY_STAGES]
                                if verify else [])]
    with progress_stages(f"design {family}", stages,
                         enabled=False if quiet else None) as stage:
        result = design(family, progress=stage, **given)
        if not verify:
            return result, None
        return result, _verified(family, given, result, stage)


def _verified(family: str, given: dict[str, Any], result: DesignResult,
              stage: Callable[[str], None]) -> DesignCheck:
    """The check of ``result`` (:func:`~tenseg.design.verification.verify_design`)."""
    from ..design.verification import check_options, verify_design

    accepted = check_options(family)
    chosen = {k: v for k, v in given.items() if k in accepted}
    # check the design that was printed: its complexity when the user gave none
    key = "rings" if family == "plate" else "n"
    if key in accepted and key not in chosen and result.n is not None:
        chosen[key] = result.n
    return verify_design(family, progress=lambda name: stage(f"verify: {name}"), **chosen)


def _save_structure(family: str, result: DesignResult, output: str) -> None:
    """Write the designed structure (``-o``); an error when it was too large to build."""
    if result.structure is None:
        raise StructureError(f"design {family}: the structure at n = {result.n} was not "
                             "built (too many members); give a smaller --n to write it")
    from ..io import save

    save(result.structure, output)


def _check_curve_memory(family: str, result: DesignResult) -> None:
    """Refuse the JSON of a mass-ratio curve beyond the memory limit, before writing it."""
    if result.curve is None:
        return
    from ..design._common import CURVE_JSON_BYTES_PER_POINT
    from ..resources import check_memory

    # the JSON of a curve takes several times the memory of the curve itself
    points = len(result.curve.n)
    check_memory(CURVE_JSON_BYTES_PER_POINT * points,
                 f"the JSON of design {family}'s mass-ratio curve of {points:,} orders",
                 "give a smaller --n (--rings), or leave out --json")


def _print_design(result: DesignResult, check: DesignCheck | None, as_json: bool) -> None:
    """The design (and its check) as text, or as one strict JSON object."""
    if as_json:
        data = result.to_dict()
        if check is not None:
            data["verify"] = check.to_dict()
        echo_json(data)
        return
    click.echo(result.to_text())
    if check is not None:
        click.echo("")
        click.echo("verify: " + check.summary())


# --------------------------------------------------------------------------- the options
def _convert(option: DesignOption, raw: str) -> Any:
    """A design option's value, or a one-line error naming the option."""
    value = parse_number(option.flag, option.kind, raw)
    if option.kind is float and value != value:
        raise StructureError(f"{option.flag} is nan; give a number")
    return value


def _material(text: str) -> Any:
    """The material ``--material`` names (:func:`~tenseg.materials.material_named`)."""
    from ..materials import material_named

    try:
        return material_named(text)
    except StructureError as exc:
        message = str(exc)
        if message.startswith("material "):
            raise StructureError("--material " + message[len("material "):]) from None
        raise StructureError("--material: " + message) from None


def _michell_needs(given: dict[str, Any]) -> None:
    """The options ``design michell`` needs on the command line, named by their flags.

    (The Python function also takes ``rq`` and ``r0`` for the ratio, which the
    command does not offer.)
    """
    if "rho" not in given:
        raise StructureError("design michell needs --rho, the radius ratio r_q / r_0 in (0, 1)")
    if "q" not in given and "joint_mass" not in given:
        raise StructureError("design michell needs --q (the order, >= 1) or --joint-mass "
                             "(the joint mass ratio mu > 0, to choose the optimal q)")


def _flags(allowed: Any) -> dict[str, str]:
    """Keyword -> flag of the design options among ``allowed``, in the table's order."""
    return {option.dest: option.flag for option in DESIGN_OPTIONS if option.dest in allowed}


# --------------------------------------------------------------------------- the messages
def _design_error(exc: TensegError, family: str) -> TensegError:
    """``exc`` said with the flags of the family's options (:func:`flag_message`)."""
    from ..design.families import family_options

    try:
        allowed = set(family_options(family))
    except TensegError:
        return exc
    text = str(exc)
    new = flag_message(text, f"design {family}", _flags(allowed))
    if new == text:
        return exc
    if isinstance(exc, ResourceLimitError):
        return ResourceLimitError(new, estimate=exc.estimate, limit=exc.limit)
    try:
        return type(exc)(new)
    except TypeError:  # a subclass with another signature
        return StructureError(new)


def flag_message(text: str, command: str, flags: Mapping[str, str]) -> str:
    """A library message about the keywords ``flags`` maps, said with their flags.

    Three forms, in this order:

    - a resource message about a generator call, ``regular_prism(p=100000000) ...``, is
      said as the command that made it, ``design prism --p 100000000 ...``, when every
      argument it names is one of the command's options;
    - its advice ``...; lower q or p, or raise ...`` names the flags, ``lower --q or --p``;
    - a keyword with an underscore (``alpha_deg``) becomes its flag wherever it stands as
      a word; the others (``p``, ``eps``, ``rings``) only where the message starts with
      them, since a lone letter elsewhere is often a symbol of a formula (``n = 3``).
    """
    return _keywords_as_flags(_lower_flags(_command_form(text, command, flags), flags), flags)


def _command_form(text: str, command: str, flags: Mapping[str, str]) -> str:
    """``regular_prism(p=100000000) ...`` as ``design prism --p 100000000 ...``."""
    call = re.match(r"^[a-z_]\w*\(([^()]*)\)", text)
    if call is None:
        return text
    pairs = [kv.split("=", 1) for kv in call.group(1).split(", ") if kv]
    if not all(len(kv) == 2 and kv[0] in flags for kv in pairs):
        return text
    return " ".join([command, *(f"{flags[k]} {v}" for k, v in pairs)]) + text[call.end():]


def _lower_flags(text: str, flags: Mapping[str, str]) -> str:
    """``...; lower q or p, or raise ...`` with the options' flags."""
    return re.sub(r"; lower ([\w ]+?), or raise",
                  lambda m: "; lower " + " or ".join(flags.get(w, w)
                                                     for w in m.group(1).split(" or "))
                  + ", or raise", text)


def _keywords_as_flags(text: str, flags: Mapping[str, str]) -> str:
    """``alpha_deg`` anywhere, and a leading ``p``, ``eps`` ..., as their flags."""
    for dest, flag in flags.items():
        if "_" in dest:
            text = re.sub(rf"(?<![\w-]){dest}(?!\w)", flag, text)
        else:
            text = re.sub(rf"^{re.escape(dest)}(?=[ \[=:,;]|$)", flag, text)
    return text
