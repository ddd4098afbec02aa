"""Checks of tenseg.io against the rest of the package: files read back analyse exactly like
the structures they were written from, and the shipped example files hold what they say.

Kept apart from test_io.py (the format itself) so that the two can change independently.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import tenseg.io as tio
from tenseg.cli import main
from tenseg.statics.equilibrium import free_dof_residual
from tenseg.structure import Structure

EXAMPLES = Path(__file__).parent.parent / "examples" / "data"


@pytest.mark.parametrize("ext", ["json", "yaml", "mat"])
def test_analyze_file_gives_the_same_report_as_the_builtin(tmp_path, ext):
    """``tenseg generate NAME -o f`` then ``tenseg analyze f`` reports exactly what
    ``tenseg analyze NAME`` does.  The loader used to keep the node matrix in
    Fortran order (the transpose of the file's row list), and the eigensolver's
    rounding then differed in the last digits (1e-14 relative)."""
    runner = CliRunner()
    args = ["--n", "3", "--p", "4"]
    out = tmp_path / f"tower.{ext}"
    assert runner.invoke(main, ["generate", "tower", *args, "-o", str(out)]).exit_code == 0
    built = json.loads(runner.invoke(main, ["analyze", "tower", *args, "--json"]).output)
    read = json.loads(runner.invoke(main, ["analyze", str(out), "--json"]).output)
    built.pop("name")
    read.pop("name")
    assert read == built
    # not two empty reports: the 3-stage, 4-bar tower has one self-stress per stage
    assert (read["nodes"], read["bars"], read["self_stress_count"]) == (16, 12, 3)


def test_loaded_nodes_are_in_c_order():
    """The file's row list is read into C order (the eigensolver's rounding depends on it)."""
    X = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    s = Structure(X.T, strings=[[0, 1], [1, 2], [2, 0]])
    back = tio.loads(tio.dumps(s))
    assert back.nodes.flags.c_contiguous
    np.testing.assert_array_equal(back.nodes, X.T)


# (file, dim, nodes, bars, strings, fixed coordinates)
SHIPPED = [
    (EXAMPLES / "planar_cross.json", 2, 4, 2, 4, 0),
    (EXAMPLES / "planar_cross.yaml", 2, 4, 2, 4, 0),
    (EXAMPLES / "prism3.json", 3, 6, 3, 9, 6),
    (EXAMPLES / "prism3.yaml", 3, 6, 3, 9, 6),
]


@pytest.mark.parametrize(("path", "dim", "nodes", "bars", "strings", "fixed"), SHIPPED,
                         ids=lambda v: v.name if isinstance(v, Path) else None)
def test_shipped_examples_hold_the_structures_they_describe(path, dim, nodes, bars, strings,
                                                            fixed):
    """Each example file is the structure of its description, self-stressed in equilibrium:
    the cross with all force densities equal (Example 2.1, book line 762), the prism with
    (3.49) (book line 2158) at lambda_b = 1: gamma_v = 1, gamma_t = gamma_b = 1/(2 sin 60°)."""
    s, meta = tio.load(path, with_metadata=True)
    assert (s.dim, s.n_nodes, s.n_bars, s.n_strings, int(s.supports.sum())) == (
        dim, nodes, bars, strings, fixed)
    assert np.abs(free_dof_residual(s)).max() < 1e-12
    if s.dim == 2:
        assert meta["name"] == "planar tensegrity cross"
        np.testing.assert_array_equal(s.force_density, [-1, -1, 1, 1, 1, 1])
    else:
        assert meta["name"] == "regular minimal 3-bar prism"
        ring = 1 / (2 * math.sin(math.pi / 3))
        np.testing.assert_allclose(s.force_density, [-1] * 3 + [1] * 3 + [ring] * 6,
                                   rtol=1e-15)


def test_minimal_file_has_no_optional_fields():
    s = tio.load(Path(__file__).parent / "data" / "minimal.json")
    assert (s.dim, s.n_nodes, s.n_bars, s.n_strings) == (2, 4, 2, 4)
    assert s.force_density is None and s.stiffness is None and not s.supports.any()
