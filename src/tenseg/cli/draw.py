"""``tenseg draw``: a structure drawn to an image file (matplotlib, :func:`tenseg.plot.draw`).

::

    tenseg draw TARGET -o FILE.png [--labels] [--color-by kind|force|force-density]
                [--PARAM VALUE ...]
"""

from __future__ import annotations

import click

from ..errors import TensegError
from .options import (
    COLOR_BY,
    EXTRA,
    PROGRESS_MEMBERS,
    OneLineCommand,
    fail,
    progress_stages,
    resolve_target,
)

__all__ = ["draw_command"]


@click.command("draw", cls=OneLineCommand, context_settings=EXTRA)
@click.argument("target")
@click.option("-o", "--output", type=click.Path(), required=True,
              help="Image file to write (.png, .svg, .pdf).")
@click.option("--labels", is_flag=True, help="Write node indices.")
@click.option("--color-by", "color_by", type=click.Choice(list(COLOR_BY)),
              default="kind", show_default=True,
              help="Colour members by kind (bars dark red, strings blue), by force sigma l (N) "
                   "or by force density sigma (N/m), with a colour bar.")
@click.pass_context
def draw_command(ctx: click.Context, target: str, output: str, labels: bool,
                 color_by: str) -> None:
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

    colour = COLOR_BY[color_by]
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
