"""``tenseg generate``: a built-in structure written in the tenseg file format.

::

    tenseg generate NAME [--PARAM VALUE ...] [-o FILE]
    tenseg generate --list

NAME is a generator of :data:`tenseg.topologies.GENERATORS` (or one of its
aliases); without ``-o`` the structure is printed as JSON, with it written to a
``.json``, ``.yaml``, ``.yml`` or ``.mat`` file (:func:`tenseg.io.save`).
``--list`` prints every generator with its aliases and its parameters with units.
"""

from __future__ import annotations

import click

from ..errors import TensegError
from .options import (
    EXTRA,
    OneLineCommand,
    check_structure_suffix,
    fail,
    fail_usage,
    generators,
    resolve_target,
)

__all__ = ["generate_command", "list_generators"]


def list_generators() -> str:
    """The text of ``tenseg generate --list``: each generator, its aliases and parameters."""
    from ..topologies.registry import PARAM_ALIASES

    lines = []
    gens = generators()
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


@click.command("generate", cls=OneLineCommand, context_settings=EXTRA)
@click.argument("name", required=False)
@click.option("-o", "--output", type=click.Path(),
              help="File to write (.json, .yaml, .yml or .mat); default: JSON on stdout.")
@click.option("--list", "list_", is_flag=True,
              help="List the generators, their aliases and their parameters with units.")
@click.pass_context
def generate_command(ctx: click.Context, name: str | None, output: str | None,
                     list_: bool) -> None:
    """Write the built-in structure NAME to a file in the tenseg format.

    \b
    Examples:
      tenseg generate regular-prism --p 5 -o prism5.json
      tenseg generate tower --n 10 -o tower.yaml
      tenseg generate --list
    """
    if list_:
        click.echo(list_generators())
        return
    if name is None:
        fail_usage("give a generator name or --list")
    try:
        if name not in generators():
            from ..errors import StructureError

            raise StructureError(
                f"no built-in structure {name!r}; known: {', '.join(sorted(generators()))} "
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

