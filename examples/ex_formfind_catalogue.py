r"""The form-finding catalogue: prisms p = 3..12, the expandable octahedron, spheres, dome, grid.

Each shape is *found*, not typed in, and its relative equilibrium residual printed:

- the regular minimal prisms p = 3..12 and the expandable octahedron (6 struts,
  :func:`tenseg.topologies.six_bar_ball`): the adaptive force density method of
  Zhang and Ohsaki (2006), :func:`tenseg.formfind.afdm.adaptive_force_density`,
  from random start coordinates (seed 0), one force density per member kind
  (prism: bars, rings, verticals).  It finds force densities with rank deficiency
  d + 1 = 4 of the force density matrix; the shape returned is the equilibrium of
  those force densities nearest (least squares) to the generator's nodes
  (``shape="reference"``).  The twist of the found prism is measured and compared
  with 90 - 180/p deg ((3.50), book line 2156);
- the 12- and 30-strut spheres (:func:`tenseg.topologies.tensegrity_sphere`):
  the force density method (Schek 1974) with the spheres' force densities, one per
  member type, free-standing: the null space of the force density matrix;
- the Geiger cable dome (:func:`tenseg.topologies.geiger_dome`): its shape is
  given and its prestress is the LP of :func:`tenseg.statics.prestress`; with the
  compression ring fixed, the free-node matrix :math:`\mathbf D_{ff}` of these force
  densities is singular (a 2-dimensional family of equilibria), and the force
  density method returns the member nearest the given nodes, the dome, and notes it;
- the tensegrity grid (:func:`tenseg.topologies.tensegrity_grid`, form-found by the
  force density method with its perimeter fixed; 10 x 10 cells drawn, 41 x 41 make
  10,333 members).

Run it to print the table and draw the two figures (prisms; the other shapes)::

    .venv/bin/python examples/ex_formfind_catalogue.py [prisms.png shapes.png]
"""

from __future__ import annotations

import functools
import sys
from typing import Any

import numpy as np
import pytest

from tenseg.formfind import force_density_method
from tenseg.formfind.afdm import adaptive_force_density
from tenseg.plot import render_figure
from tenseg.topologies import (
    geiger_dome,
    regular_prism,
    six_bar_ball,
    tensegrity_grid,
    tensegrity_sphere,
)

PRISMS = tuple(range(3, 13))
SEED = 0


def random_start(s: Any, seed: int = SEED) -> Any:
    """The structure with random node coordinates and no force densities."""
    nodes = np.random.default_rng(seed).standard_normal(s.nodes.shape)
    return s.replace(nodes=nodes, force_density=None)


def prism_twist(nodes: np.ndarray, p: int) -> float:
    """The twist (deg) of a prism's top polygon over its bottom one about the z axis.

    In the generator's numbering (Sec. 3.11.1) bottom node i lies at the angle
    2 pi i / p and top node p + i at 2 pi (i + 1) / p + alpha."""
    a = np.arctan2(nodes[1], nodes[0])
    turn = np.exp(1j * (a[p:] - a[:p] - 2 * np.pi / p))
    return float(np.degrees(np.angle(np.mean(turn))))


def _row(name: str, r: Any, known: Any, **extra: Any) -> dict[str, Any]:
    """One catalogue entry from a form-finding result and the known shape."""
    return {"name": name, "structure": r.structure, "method": r.method,
            "iterations": r.iterations, "residual": r.residual, "converged": r.converged,
            "deficiency": r.deficiency, "history": r.history, "members": known.n_members,
            "node_error": float(np.abs(r.structure.nodes - known.nodes).max()), **extra}


@functools.cache
def find_prism(p: int) -> dict[str, Any]:
    known = regular_prism(p)
    groups = [0] * p + [1] * 2 * p + [2] * p
    r = adaptive_force_density(random_start(known), groups=groups, shape="reference",
                               reference=known.nodes)
    q = r.force_density / abs(r.force_density[0])
    return _row(f"prism p = {p}", r, known, twist=prism_twist(r.structure.nodes, p),
                known_twist=90 - 180 / p,
                q_error=float(np.abs(q - known.force_density).max()))


@functools.cache
def find_others() -> tuple[dict[str, Any], ...]:
    ball = six_bar_ball()
    oct_ = adaptive_force_density(random_start(ball), shape="reference", reference=ball.nodes)
    rows = [_row("expandable octahedron", oct_, ball)]
    for struts in (12, 30):
        known = tensegrity_sphere(struts)
        r = force_density_method(random_start(known), known.force_density,
                                 reference=known.nodes)
        rows.append(_row(f"{struts}-strut sphere", r, known))
    rows.append(_dome())
    grid = tensegrity_grid(10)
    rows.append(_row("tensegrity grid 10 x 10", force_density_method(grid), grid))
    return tuple(rows)


def _dome() -> dict[str, Any]:
    """Geiger's dome: its shape is given and its prestress is the LP's.  With the ring
    fixed its free-node matrix D_ff is singular (the inner hoop may move: a family of
    equilibria), and the force density method returns the member nearest the given
    nodes, the dome itself, with a note."""
    dome = geiger_dome()
    r = force_density_method(dome)
    return _row("Geiger dome (ring fixed)", r, dome, notes=r.notes)


def main(prisms_png: str | None = None, shapes_png: str | None = None,
         prisms: tuple[int, ...] = PRISMS) -> dict[str, Any]:
    out = {"prisms": [find_prism(p) for p in prisms], "others": list(find_others())}
    if prisms_png:
        render_figure(draw_prisms, prisms_png, out)
    if shapes_png:
        render_figure(draw_shapes, shapes_png, out)
    return out


def table(out: dict[str, Any]) -> str:
    """One line per shape: method, iterations, residual, deficiency (and the twist)."""
    lines = [f"{'shape':26} {'members':>7} {'method':>6} {'its':>4} {'residual':>9} "
             f"{'rank def.':>9}  twist (deg)"]
    for row in out["prisms"] + out["others"]:
        twist = (f"{row['twist']:.10f} (90 - 180/p = {row['known_twist']:.10f})"
                 if "twist" in row else "")
        deficiency = str(row["deficiency"]) if row["deficiency"] >= 0 else "fixed"
        lines.append(f"{row['name']:26} {row['members']:7d} {row['method']:>6} "
                     f"{row['iterations']:4d} {row['residual']:9.1e} {deficiency:>9}  {twist}"
                     .rstrip())
    return "\n".join(lines)


def _subplots(n: int, cols: int, size: float) -> tuple[Any, list[Any]]:
    import matplotlib.pyplot as plt

    rows = -(-n // cols)
    fig = plt.figure(figsize=(size * cols, size * rows))
    return fig, [fig.add_subplot(rows, cols, k + 1, projection="3d") for k in range(n)]


def draw_prisms(out: dict[str, Any]) -> Any:
    """The found prisms, each with its residual and measured twist (bars dark red,
    strings blue: :func:`tenseg.plot.draw`)."""
    from tenseg.plot import draw

    fig, axes = _subplots(len(out["prisms"]), 5, 3.4)
    for ax, row in zip(axes, out["prisms"], strict=True):
        draw(row["structure"], ax, legend=False,
             title=f"{row['name']}: twist {row['twist']:.4f} deg\nAFDM {row['iterations']} "
                   f"its, residual {row['residual']:.0e}")
        ax.title.set_fontsize(9)
        ax.view_init(elev=22, azim=-60)
    fig.tight_layout()
    return fig


def draw_shapes(out: dict[str, Any]) -> Any:
    """The octahedron, the spheres, the dome and the grid."""
    from tenseg.plot import draw

    fig, axes = _subplots(len(out["others"]), 3, 4.6)
    for ax, row in zip(axes, out["others"], strict=True):
        big = row["members"] > 200
        draw(row["structure"], ax, legend=False, show_nodes=not big, show_supports=not big,
             bar_width=1.5 if big else None, string_width=0.4 if big else None,
             title=f"{row['name']}: {row['members']} members\n{row['method'].upper()}, "
                   f"residual {row['residual']:.0e}")
        ax.title.set_fontsize(10)
        if big:  # a flat grid: its z label would run into the next panel
            ax.set_zlabel("")
    # the last panel: how the adaptive method converged (restarts show as jumps)
    ax = fig.add_subplot(2, 3, 6)
    rows = [row for row in out["prisms"] + out["others"] if row["method"] == "afdm"]
    for row in rows[:: max(1, len(rows) // 5)]:
        ax.semilogy(row["history"], lw=1, label=row["name"])
    ax.set_xlabel("AFDM iteration")
    ax.set_ylabel("relative equilibrium residual")
    ax.set_title("AFDM from random coordinates (seed 0)", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- tests
def test_small_prisms_and_the_other_shapes():
    out = main(prisms=(3, 4))
    for row in out["prisms"]:
        assert row["converged"] and row["residual"] <= 1e-10
        assert abs(row["twist"] - row["known_twist"]) <= 1e-8
        assert row["q_error"] <= 1e-8 and row["node_error"] <= 1e-8
        assert row["deficiency"] == 4
    for row in out["others"]:
        assert row["converged"] and row["residual"] <= 1e-10 and row["node_error"] <= 1e-8
    dome = out["others"][3]
    assert "2-dimensional family" in dome["notes"][0]  # the ring alone leaves a family


@pytest.mark.slow
def test_every_prism_has_the_twist_of_3_50(tmp_path):
    out = main(str(tmp_path / "p.png"), str(tmp_path / "s.png"))
    for row in out["prisms"]:
        assert row["converged"] and abs(row["twist"] - row["known_twist"]) <= 1e-8
    assert (tmp_path / "p.png").stat().st_size > 0 and (tmp_path / "s.png").stat().st_size > 0


if __name__ == "__main__":
    args = sys.argv[1:3] if len(sys.argv) > 2 else ["catalogue_prisms.png",
                                                     "catalogue_shapes.png"]
    print(table(main(*args)))
