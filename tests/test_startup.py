"""Start-up of the command line: what each quick command imports (no timing here).

The figures are in benchmarks/README.md ("Start-up", ``benchmarks/bench_startup.py``);
these tests guard the lazy imports behind them, by the modules each process loads.
"""

from __future__ import annotations

import json
import subprocess
import sys

import click
import pytest

from tenseg.cli import _Commands, main

#: The libraries that the quick commands must not load (each costs 0.1-0.5 s to import).
HEAVY = ("scipy", "matplotlib", "plotly", "jsonschema", "mujoco", "rich")

#: Runs the command line in this process and prints, after it, the heavy modules it loaded.
_RUN = """
import json, sys
from tenseg.cli import main
try:
    main(sys.argv[1:], prog_name="tenseg")
except SystemExit:
    pass
heavy = sorted(m for m in sys.modules if m.split(".")[0] in json.loads({heavy!r}))
print("\\nMODULES " + json.dumps(heavy))
"""


def _heavy_modules(*args: str, extra: tuple[str, ...] = ()) -> list[str]:
    """The heavy modules loaded by ``tenseg ARGS`` in a fresh interpreter."""
    code = _RUN.format(heavy=json.dumps([*HEAVY, *extra]))
    proc = subprocess.run([sys.executable, "-c", code, *args], capture_output=True,
                          text=True, timeout=120)
    line = proc.stdout.rstrip().rsplit("\n", 1)[-1]
    assert line.startswith("MODULES "), proc.stdout + proc.stderr
    return list(json.loads(line.removeprefix("MODULES ")))


def test_importing_the_command_line_loads_no_heavy_library() -> None:
    code = ("import sys, tenseg.cli; print(sorted(m for m in sys.modules "
            "if m.split('.')[0] in ('numpy', 'yaml', *sys.argv[1:])))")
    out = subprocess.run([sys.executable, "-c", code, *HEAVY], capture_output=True, text=True,
                         check=True, timeout=120).stdout.strip()
    assert out == "[]"


@pytest.mark.parametrize("args", [("--version",), ("--help",)], ids=["version", "help"])
def test_version_and_help_load_neither_numpy_nor_any_heavy_library(args: tuple[str, ...]
                                                                    ) -> None:
    assert _heavy_modules(*args, extra=("numpy", "yaml")) == []


def test_generate_writes_json_without_scipy() -> None:
    # building a structure and writing it take NumPy only; the connectivity matrices
    # (scipy.sparse) are built when something asks for them
    assert _heavy_modules("generate", "prism") == []


def test_the_help_list_gives_each_lazy_command_its_own_help() -> None:
    # `tenseg --help` lists simulate, view and export from _Commands.LAZY_HELP, without
    # importing them: the text must be their own docstrings' first paragraph
    assert set(_Commands.LAZY_HELP) == set(_Commands.LAZY)
    ctx = click.Context(main)
    for name in _Commands.LAZY:
        command = main.get_command(ctx, name)
        assert command is not None and command.help is not None
        first = command.help.split("\n\n")[0]
        assert " ".join(first.split()) == _Commands.LAZY_HELP[name], name
        for limit in (30, 45, 80, 200):
            listed = click.Command(name, help=_Commands.LAZY_HELP[name])
            assert listed.get_short_help_str(limit) == command.get_short_help_str(limit)


def test_the_help_list_is_clicks_own() -> None:
    # the same rows click would write from the imported commands
    ctx = click.Context(main, info_name="tenseg")
    ours = click.HelpFormatter(width=80)
    main.format_commands(ctx, ours)
    theirs = click.HelpFormatter(width=80)
    click.Group.format_commands(main, ctx, theirs)
    assert ours.getvalue() == theirs.getvalue()
    assert "simulate" in ours.getvalue() and "export" in ours.getvalue()


def test_a_structure_needs_scipy_only_for_its_matrices() -> None:
    code = ("import sys; from tenseg.topologies import regular_prism; s = regular_prism(); "
            "a = s.lengths.sum() > 0 and 'scipy.sparse' not in sys.modules; "
            "C = s.C; print(a, 'scipy.sparse' in sys.modules, C.shape)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120).stdout.strip()
    assert out == "True True (12, 6)"


def test_analyze_of_a_small_structure_needs_neither_the_lp_nor_the_kd_tree() -> None:
    """scipy.optimize and scipy.spatial were a third of the start of `tenseg analyze prism`:
    one self-stress state has the LP's optimum in closed form, and a few nodes their close
    pairs from all distances (tests/statics/test_prestress.py, tests/test_geometry_pairs.py)."""
    loaded = _heavy_modules("analyze", "prism")
    assert not [m for m in loaded if m.startswith(("scipy.optimize", "scipy.spatial"))]
    assert "scipy.sparse" in loaded  # the statics itself: the check sees the real run
