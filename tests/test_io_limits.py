"""Bounded, total input handling of the loaders, and the numerical range of a Structure.

One regression test (or a parametrised group) per failure class that fuzzing found:
each used to escape as a raw Python error (TypeError, RecursionError, ValueError,
OverflowError, UnicodeEncodeError, scipy's MatReadError/IndexError) or to take
minutes; each must now be a result or a TensegError naming the file and the path
of the value, with the limits of :mod:`tenseg.io.limits` and
:func:`tenseg.validation.check_magnitudes` checked before the work they bound.
"""

from __future__ import annotations

import io as stdio
import json
import os
import sys
import warnings
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import scipy.io
from click.testing import CliRunner

import tenseg.io as tio
import tenseg.io.limits as limits
from tenseg import FileFormatError, Material, Structure, StructureError
from tenseg.cli import main
from tenseg.io.limits import MAX_DEPTH, json_depth, longest_digit_run
from tenseg.report import analyze
from tenseg.sections import Sections
from tenseg.topologies import regular_prism
from tenseg.validation import MAX_MAGNITUDE, MIN_MAGNITUDE

BASE: dict[str, Any] = {"format": "tenseg/1", "dim": 2,
                        "nodes": [[1, 0], [0, 1], [-1, 0], [0, -1]],
                        "bars": [[0, 2], [1, 3]], "strings": [[0, 1], [1, 2], [2, 3], [3, 0]]}


def doc(**changes: Any) -> dict[str, Any]:
    d = json.loads(json.dumps(BASE))
    d.update(changes)
    return d


def text(**changes: Any) -> str:
    return json.dumps(doc(**changes))


def nested(depth: int) -> str:
    """A JSON list nested ``depth`` levels deep."""
    return "[" * depth + "]" * depth


def cli_error(tmp_path: Path, name: str, content: str | bytes, command: str = "analyze") -> str:
    """The CLI's answer to a bad file: exit 2 and one line on stderr, which is returned."""
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, "utf-8", errors="surrogatepass")
    args = [command, str(path)] + ([] if command == "analyze" else ["-o", str(tmp_path / "o.png")])
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 2, res.output
    assert res.exception is None or isinstance(res.exception, SystemExit)
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and name in lines[0], res.output
    return lines[0]


# ----------------------------------------------------- "dim": 2.0 (a TypeError)
@pytest.mark.parametrize("extra", [
    {},
    {"supports": [[0, "xy"], [1, "y"]], "loads": [[2, [1.0, 0.0]]]},
    {"supports": [{"node": 0, "normal": [1, 1]}, [1, "xy"]]},
])
def test_dim_written_as_a_float_is_the_integer(extra: dict[str, Any]) -> None:
    """Class "dim": 2.0.  JSON Schema draft 2020-12 counts 2.0 as an integer; tenseg
    reads it as 2 everywhere (supports' letters, loads, rollers), never a TypeError."""
    s = tio.loads(text(dim=2.0, **extra))
    t = tio.loads(text(dim=2, **extra))
    assert s.dim == 2 and isinstance(s.dim, int)
    assert np.array_equal(s.nodes, t.nodes) and np.array_equal(s.supports, t.supports)
    with pytest.raises(FileFormatError, match=r"dim: 2\.5 is not of type 'integer'"):
        tio.loads(text(dim=2.5))


# ---------------------------------------------------------- deep nesting
def test_json_depth_scan_counts_brackets_outside_strings() -> None:
    assert json_depth(json.dumps({"a": [[1]], "b": "[[[[", "c": "\\\"[[["})) == 3
    assert json_depth(nested(200)) == 200
    assert json_depth("{}") == 1 and json_depth("1") == 0


def test_deep_json_is_refused_before_parsing() -> None:
    """Class deep nesting: 100000 '[' used to raise RecursionError in json.loads, in
    validation and in the metadata copy of with_metadata=True."""
    for depth in (MAX_DEPTH, 1000, 100_000):  # MAX_DEPTH inside x-a: the document is deeper
        bad = text()[:-1] + f', "x-a": {nested(depth)}}}'
        for meta in (False, True):
            with pytest.raises(FileFormatError, match=f"nested deeper than {MAX_DEPTH} levels"):
                tio.loads(bad, with_metadata=meta)
    # the deepest document allowed loads, metadata and all, and writes back
    ok = text()[:-1] + f', "x-a": {nested(MAX_DEPTH - 1)}}}'
    s, meta = tio.loads(ok, with_metadata=True)
    assert json_depth(tio.dumps(s, metadata=meta)) == MAX_DEPTH


def test_deep_yaml_and_deep_python_documents_are_refused() -> None:
    flow = "format: tenseg/1\nx-a: " + nested(MAX_DEPTH) + "\n"
    with pytest.raises(FileFormatError, match=f"nested deeper than {MAX_DEPTH} levels"):
        tio.loads(flow, "yaml")
    block = "format: tenseg/1\nx-a:\n" + "".join("  " * k + "-\n" for k in range(1, 80))
    with pytest.raises(FileFormatError, match=f"nested deeper than {MAX_DEPTH} levels"):
        tio.loads(block, "yaml")
    with pytest.raises(FileFormatError, match="not valid YAML"):  # libyaml's own bound
        tio.loads("format: tenseg/1\nx-a: " + nested(100_000), "yaml")
    # a Python document given to from_dict: the walk is iterative, no RecursionError
    deep: list[Any] = []
    for _ in range(100_000):
        deep = [deep]
    with pytest.raises(FileFormatError, match=f"x-a/0/0/.*nested deeper than {MAX_DEPTH}"):
        tio.from_dict(doc(**{"x-a": deep}), with_metadata=True)
    ((path, message),) = tio.validate_with_schema(doc(**{"x-a": deep}))
    assert path.count("/") == MAX_DEPTH - 1 and "nested deeper" in message


def test_cli_refuses_deep_files_at_the_same_depth_as_the_api(tmp_path: Path) -> None:
    """The CLI used to fail at a shallower depth than the API (its stack is deeper)."""
    line = cli_error(tmp_path, "deep.json", text()[:-1] + f', "x-a": {nested(900)}}}')
    assert f"nested deeper than {MAX_DEPTH} levels" in line
    ok = tmp_path / "ok.json"
    ok.write_text(text()[:-1] + f', "x-a": {nested(MAX_DEPTH - 1)}}}')
    assert CliRunner().invoke(main, ["analyze", str(ok), "--json"]).exit_code == 0


# ------------------------------------------- integers beyond the float range
NUMERIC_FIELDS = {
    "nodes": ({"nodes": [["BIG", 0], [0, 1], [-1, 0], [0, -1]]}, "nodes/0/0"),
    "force_density": ({"force_density": [-1, -1, 1, 1, 1, "BIG"]}, "force_density/5"),
    "rest_length": ({"rest_length": [1, 1, 1, "BIG", 1, 1]}, "rest_length/3"),
    "mass": ({"mass": ["BIG", 1, 1, 1, 1, 1]}, "mass/0"),
    "bar_stiffness": ({"bar_stiffness": "BIG", "string_stiffness": 1}, "bar_stiffness"),
    "string_stiffness": ({"bar_stiffness": 1, "string_stiffness": [1, 1, "BIG", 1]},
                         "string_stiffness/2"),
    "loads": ({"loads": [[0, [1, "BIG"]]]}, "loads/0/1/1"),
    "materials": ({"materials": {"s": {"density": 1, "youngs_modulus": "BIG",
                                       "yield_strength": 1}},
                   "member_materials": ["s"] * 6}, "materials/s/youngs_modulus"),
    "sections": ({"sections": {"bars": {"radius": "BIG"}, "strings": {"radius": 1}}},
                 "sections/bars/radius"),
    "supports": ({"supports": [["BIG", "x"]]}, "supports/0/0"),
    "bars": ({"bars": [[0, "BIG"], [1, 3]]}, "bars/0/1"),
}


@pytest.mark.parametrize("digits", [310, 5000])
@pytest.mark.parametrize("field", sorted(NUMERIC_FIELDS))
def test_integers_beyond_the_float_range_are_refused_at_their_path(field: str,
                                                                    digits: int) -> None:
    """Classes: integer literals over 4,300 digits (ValueError: Python's int string
    limit) and integers beyond the float range (OverflowError) in every numeric field."""
    changes, path = NUMERIC_FIELDS[field]
    big = "1" + "0" * (digits - 1)
    bad = text(**changes).replace('"BIG"', big)
    for source, fmt in ((bad, "json"), (bad, "yaml")):  # JSON is YAML too
        with pytest.raises(FileFormatError) as info:
            tio.loads(source, fmt)
        assert info.value.problems[0][0] == path
        assert f"integer of {'about ' if digits < 401 else ''}{digits} digits is beyond" \
            in info.value.problems[0][1]


def test_huge_integers_in_matlab_files_and_python_documents() -> None:
    m = json.dumps({"N": [[1, 0], [0, 1]], "C_s": [[-1, 1]]}).replace("[[1, 0]", "[[1" + "0" * 400
                                                                      + ", 0]")
    with pytest.raises(FileFormatError, match="N: holds a number beyond the float range"):
        tio.loads(m, "matlab-json")
    with pytest.raises(FileFormatError, match=r"nodes/1/1: an integer of about 331 digits"):
        tio.from_dict(doc(nodes=[[1, 0], [0, 10**330], [-1, 0], [0, -1]]))
    assert longest_digit_run("ab 123 4567 x") == 4


# ------------------------------------------------------------------- YAML
def test_yaml_key_that_is_a_list_is_refused() -> None:
    """Class YAML non-scalar key (``? [a, b] : 1``): used to raise TypeError (unhashable)."""
    for source in ("format: tenseg/1\n? [a, b]\n: 1\n", "format: tenseg/1\n? {a: 1}\n: 1\n"):
        with pytest.raises(FileFormatError, match="a key is a list or a mapping; keys must be "
                                                  "text at line 2"):
            tio.loads(source, "yaml")


def test_yaml_recursive_alias_is_refused() -> None:
    """Class YAML recursive alias (``&a [*a]``): used to raise RecursionError."""
    for source in ("format: tenseg/1\nx-a: &a [*a]\n", "format: tenseg/1\nx-a: &a {b: [1, *a]}\n"):
        with pytest.raises(FileFormatError, match="recursive alias"):
            tio.loads(source, "yaml")


def test_yaml_alias_bomb_is_refused_before_expansion() -> None:
    """Class YAML alias bomb: 9 levels of 9 aliases (a few hundred bytes) expand to 9^9
    values; the composed graph is measured first, in time linear in the text."""
    names = "abcdefghij"
    bomb = "format: tenseg/1\na: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{names[k + 1]}: &{names[k + 1]} [{', '.join([f'*{names[k]}'] * 9)}]\n"
        for k in range(9))
    assert len(bomb) < 500
    with pytest.raises(FileFormatError, match=r"its aliases expand 32 values to 4\.41e\+09; "
                                              r"tenseg expands at most 1000000"):
        tio.loads(bomb, "yaml")


def test_yaml_aliases_within_the_limit_load() -> None:
    source = ("format: tenseg/1\ndim: 2\nnodes: [&p [0, 0], [1, 0], [1, 1]]\nbars: []\n"
              "strings: [[0, 1], [1, 2]]\nx-copy: [*p, *p]\n")
    s, meta = tio.loads(source, "yaml", with_metadata=True)
    assert s.n_strings == 2 and meta["x-copy"] == [[0, 0], [0, 0]]
    nodes, expanded, depth, cyclic = limits.yaml_expanded_size(
        __import__("yaml").compose(source))
    assert (expanded > nodes, depth, cyclic) == (True, 3, False)


# ---------------------------------------------------------- lone surrogates
@pytest.mark.parametrize(("changes", "path"), [
    ({"node_names": ["\ud800", "b", "c", "d"]}, "node_names/0"),
    ({"bar_names": ["ok", "x\udfffy"]}, "bar_names/1"),
    ({"name": "\udc80"}, "name"),
    ({"x-notes": {"k": ["\ud801"]}}, "x-notes/k/0"),
    ({"x-\ud800": 1}, "x-\ud800"),
])
def test_text_with_lone_surrogates_is_refused_at_load(changes: dict[str, Any], path: str) -> None:
    """Class lone surrogates: names with "\\ud800" (a JSON escape) loaded but could not be
    saved (UnicodeEncodeError); they are refused at load, at their path."""
    source = json.dumps(doc(**changes))  # ensure_ascii: the surrogate is a \\ud800 escape
    with pytest.raises(FileFormatError, match="lone surrogate") as info:
        tio.loads(source)
    assert info.value.problems[0][0] == path
    # a surrogate pair is one character: it loads and saves
    s = tio.loads(json.dumps(doc(node_names=["\U0001f600", "b", "c", "d"])))
    assert tio.loads(tio.dumps(s)).node_names == ("\U0001f600", "b", "c", "d")


# ---------------------------------------------------------- corrupt .mat
def _mat_bytes() -> bytes:
    buf = stdio.BytesIO()
    scipy.io.savemat(buf, {"N": np.eye(2), "C_s": np.array([[-1.0, 1.0]])})
    return buf.getvalue()


@pytest.mark.parametrize("damage", ["truncated", "random", "header", "empty", "zeros"])
def test_corrupt_mat_files_name_the_file(tmp_path: Path, damage: str) -> None:
    """Class corrupt .mat: scipy's MatReadError, ValueError, IndexError... became raw."""
    good = _mat_bytes()
    data = {"truncated": good[: len(good) // 2 + 7], "random": os.urandom(400),
            "header": b"MATLAB 5.0 MAT-file" + os.urandom(200), "empty": b"",
            "zeros": good[:128] + bytes(len(good) - 128)}[damage]
    path = tmp_path / f"{damage}.mat"
    path.write_bytes(data)
    for target in (path, stdio.BytesIO(data)):
        with pytest.raises(FileFormatError, match=r"not a readable MATLAB \.mat file"):
            tio.load(target, format="matlab")
    with pytest.raises(FileFormatError, match=rf"{damage}\.mat: not a readable"):
        tio.load_matlab(path)
    assert "not a readable MATLAB .mat file" in cli_error(tmp_path, f"{damage}.mat", data)


# ---------------------------------------------------------------- file size
def test_files_over_the_size_limit_are_refused_before_reading(tmp_path: Path,
                                                             monkeypatch: pytest.MonkeyPatch
                                                             ) -> None:
    monkeypatch.setattr(limits, "MAX_FILE_BYTES", 100)
    path = tmp_path / "big.json"
    path.write_text(text())
    assert path.stat().st_size > 100
    with pytest.raises(FileFormatError, match=r"big\.json: the file is 0\.0 MiB; tenseg reads "
                                              r"structure files of at most 0\.0 MiB"):
        tio.load(path)
    with pytest.raises(FileFormatError, match="larger than"):
        tio.load(stdio.BytesIO(text().encode()))
    mat = tmp_path / "big.mat"
    mat.write_bytes(_mat_bytes())
    with pytest.raises(FileFormatError, match=r"big\.mat: the file is"):
        tio.load_matlab(mat)
    assert limits.MAX_FILE_BYTES == 100 and tio.loads(text()).n_members == 6  # text: no file


# ------------------------------------------------------- numerical range
def prism() -> Structure:
    return regular_prism(3)


def _scaled(s: Structure, size: float) -> Structure:
    return s.with_nodes(s.nodes / np.abs(s.nodes).max() * size)


RANGE_CASES = {
    "coordinates 1e154": (lambda s: _scaled(s, 1e154), r"coordinate [xyz] of node \d+ .*is "
                          r"1\.?\d*e\+154: beyond 1e50", ("nodes", 0)),
    "coordinates 1e-300": (lambda s: s.with_nodes(s.nodes * 1e-300), r"the nodes span only "
                           r"\d\.\d+e-300 along any axis: below 1e-50", ("nodes",)),
    "stiffness 1e308": (lambda s: s.with_stiffness(np.full(s.n_members, 1e308)),
                        r"stiffness of bar 0 \('b0'\) is 1e\+308: beyond 1e50", ("stiffness", 0)),
    "stiffness 1e-300": (lambda s: s.with_stiffness(np.full(s.n_members, 1e-300)),
                         r"stiffness of bar 0 .* is 1e-300: below 1e-50", ("stiffness", 0)),
    "loads 1e300": (lambda s: s.replace(loads=np.full(s.nodes.shape, 1e300)),
                    r"the x component of the load on node 0 .* is 1e\+300: beyond 1e50",
                    ("loads", 0)),
    "force density 1e300": (lambda s: s.with_force_density(np.full(s.n_members, 1e300)),
                            r"force density of bar 0 .* is 1e\+300", ("force_density", 0)),
    "mass 1e300": (lambda s: s.replace(mass=np.full(s.n_members, 1e300)), r"mass of bar 0",
                   ("mass", 0)),
    "force density 1e-300": (lambda s: s.with_force_density(s.force_density * 1e-300),
                             r"the largest force density, of bar 0 \('b0'\), is -1e-300: "
                             r"below 1e-50", ("force_density", 0)),
    "section radius 1e153": (lambda s: s.replace(
        sections=Sections(np.full(s.n_members, 1.2e153), np.zeros(s.n_members))),
        r"section radius of bar 0 .* is 1\.2e\+153: beyond 1e50", ("sections", 0)),
    "mass 1e-300": (lambda s: s.replace(mass=np.full(s.n_members, 1e-300)),
                    r"mass of bar 0 .* is 1e-300: below 1e-50", ("mass", 0)),
    "rest length 1e300": (lambda s: s.replace(force_density=None,
                                              rest_length=np.full(s.n_members, 1e300)),
                          r"rest length of bar 0", ("rest_length", 0)),
    "E A / l 1e59": (lambda s: s.replace(
        force_density=None, sections=Sections(np.full(s.n_members, 1e5), np.zeros(s.n_members)),
        materials=Material("m", density=1.0, youngs_modulus=1e49, yield_strength=1.0)),
        r"stiffness \(E A / l .*\) of bar 0 .* is 1\.44\d+e\+59: beyond 1e50", ("sections", 0)),
}


@pytest.mark.parametrize("case", sorted(RANGE_CASES))
def test_magnitudes_an_analysis_cannot_carry_are_refused(case: str) -> None:
    """Item 2: coordinates near 1e154, stiffness 1e308, loads 1e300 gave raw SciPy/NumPy
    errors in the analysis; they are refused where the Structure is validated."""
    make, message, path = RANGE_CASES[case]
    with pytest.raises(StructureError, match=message) as info:
        make(prism())
    assert info.value.path == path


def test_range_errors_in_files_and_on_the_command_line(tmp_path: Path) -> None:
    coords = text(nodes=[[1e154, 0], [0, 1], [-1, 0], [0, -1]])
    with pytest.raises(FileFormatError, match=r"nodes/0: coordinate x of node 0 is 1e\+154"):
        tio.loads(coords)
    assert "beyond 1e50" in cli_error(tmp_path, "far.json", coords)
    tiny = text(nodes=[[1e-300, 0], [0, 1e-300], [-1e-300, 0], [0, -1e-300]])
    assert "span only 2e-300" in cli_error(tmp_path, "tiny.json", tiny, "draw")
    stiff = text(bar_stiffness=1e308, string_stiffness=1.0)
    assert "bar_stiffness: stiffness of bar 0 is 1e+308" in cli_error(tmp_path, "k.json", stiff,
                                                                     "simulate")


AT_THE_LIMITS = {
    "coordinates 1e50": lambda s: _scaled(s, MAX_MAGNITUDE),
    "extent 1e-50": lambda s: s.with_nodes(s.nodes / np.ptp(s.nodes, axis=1).max()
                                           * MIN_MAGNITUDE * 1.0001),
    "far from the origin": lambda s: s.with_nodes(s.nodes * 1e36 + 0.99e50),
    "everything 1e50": lambda s: _scaled(s, MAX_MAGNITUDE).replace(
        stiffness=np.full(s.n_members, MAX_MAGNITUDE), mass=np.full(s.n_members, MIN_MAGNITUDE),
        force_density=s.force_density / np.abs(s.force_density).max() * MAX_MAGNITUDE),
    "small structure, stiff, light": lambda s: s.with_nodes(
        s.nodes / np.ptp(s.nodes, axis=1).max() * MIN_MAGNITUDE * 1.0001).replace(
        stiffness=np.full(s.n_members, MAX_MAGNITUDE), mass=np.full(s.n_members, MIN_MAGNITUDE)),
    "loads 1e50, force densities 1e-50": lambda s: s.replace(
        supports=[(0, "xyz"), (1, "xyz"), (2, "xyz")], loads=np.full(s.nodes.shape, 1e50),
        force_density=s.force_density / np.abs(s.force_density).min() * MIN_MAGNITUDE),
    "tiny loads": lambda s: s.replace(supports=[(0, "xyz"), (1, "xyz"), (2, "xyz")],
                                      loads=np.full(s.nodes.shape, 1e-300)),
}


@pytest.mark.parametrize("case", sorted(AT_THE_LIMITS))
def test_structures_at_the_limits_analyse_without_overflow(case: str) -> None:
    """At the limits every analysis stays finite: no floating-point warning at all, and
    the report is strict JSON."""
    s = AT_THE_LIMITS[case](prism())
    # underflow to subnormals or 0 is harmless (a force density of 1e-300 N/m)
    with warnings.catch_warnings(), np.errstate(over="raise", invalid="raise", divide="raise"):
        warnings.simplefilter("error", RuntimeWarning)
        report = analyze(s)
    data = json.loads(report.to_json(), parse_constant=lambda c: pytest.fail(c))
    assert data["nodes"] == 6 and data["bars"] == 3


# ---------------------------------------------------- linear-time loading
def _grid(m: int) -> Structure:
    """A valid structure of ``m`` members on a jittered grid, with loads and supports."""
    rng = np.random.default_rng(1)
    n = m // 3 + 200
    side = int(np.ceil(n ** (1 / 3)))
    grid = np.stack(np.meshgrid(*[np.arange(side)] * 3, indexing="ij"), 0).reshape(3, -1)
    nodes = grid[:, :n] + rng.uniform(-0.2, 0.2, (3, n))
    idx = np.arange(n)
    pairs = np.concatenate([np.stack([idx[:-o], idx[o:]], 1) for o in (1, side, side * side)])
    pairs = pairs[rng.permutation(len(pairs))[:m]]
    mb = m // 4
    return Structure(nodes, bars=pairs[:mb], strings=pairs[mb:], loads=rng.normal(size=(3, n)),
                     force_density=np.r_[-np.ones(mb), np.ones(m - mb)],
                     supports=[(i, "xyz") for i in range(0, n, 7)],
                     stiffness=np.full(m, 1e3), mass=np.ones(m),
                     node_names=[f"n{i}" for i in range(n)])


def _io_calls(text_: str) -> int:
    """The Python function calls inside tenseg.io while loading ``text_``."""
    calls: Counter[str] = Counter()
    io_dir = str(Path(tio.__file__).parent)

    def count(frame: Any, event: str, arg: Any) -> None:
        if event == "call" and frame.f_code.co_filename.startswith(io_dir):
            calls[frame.f_code.co_name] += 1

    sys.setprofile(count)
    try:
        tio.loads(text_)
    finally:
        sys.setprofile(None)
    return sum(calls.values())


def test_loading_does_no_python_work_per_member() -> None:
    """Loading was superlinear (100k members in 45 s).  The loaders check the arrays
    with numpy, a column at a time: twice the members, the same Python calls within a few
    (a per-member loop would add thousands)."""
    small, large = (tio.dumps(_grid(m)) for m in (3000, 6000))
    n_small, n_large = _io_calls(small), _io_calls(large)
    assert n_large - n_small < 50, (n_small, n_large)
    assert tio.loads(large).n_members == 6000


# ------------------------------------------- YAML tags, MATLAB values (fuzzing)
YAML_BASE = ("format: tenseg/1\ndim: 2\nnodes: [[1, 0], [0, 1], [-1, 0], [0, -1]]\n"
             "bars: [[0, 2], [1, 3]]\nstrings: [[0, 1], [1, 2], [2, 3], [3, 0]]\n")


@pytest.mark.parametrize(("line", "message"), [
    ("nodes: !!timestamp x", "cannot be read as the type its tag"),
    ("format: !!bool 2001-12-14", "cannot be read as the type its tag"),
    ("dim: !!int x", "cannot be read as the type its tag"),
    ("format: !!set [[0, 1]]", "expected a mapping; got a sequence at line 1"),
    ("bars: !!map aGVsbG8=", "expected a mapping; got a scalar at line 4"),
    ("nodes: !!omap [1]", "expected a mapping of length 1"),
])
def test_yaml_tags_on_values_of_the_wrong_kind(line: str, message: str) -> None:
    """Fuzzing: explicit tags on values of the wrong kind raised AttributeError, KeyError,
    TypeError or ValueError inside PyYAML's constructors."""
    key = line.split(":")[0]
    source = "\n".join(line if row.startswith(f"{key}:") else row
                       for row in YAML_BASE.splitlines())
    with pytest.raises(FileFormatError, match=f"not valid YAML: .*{message}"):
        tio.loads(source, "yaml")


def test_yaml_reader_errors_give_line_and_column_not_pyyaml_marks() -> None:
    with pytest.raises(FileFormatError) as info:
        tio.loads(YAML_BASE + "x-b: a\x00\n", "yaml")
    assert str(info.value) == ("not valid YAML: unacceptable character #x0000: control "
                               "characters are not allowed at line 6, column 7")


def test_matlab_complex_values_and_huge_index_lists() -> None:
    """Fuzzing: a complex N gave numpy's ComplexWarning (the imaginary part dropped); an
    index list of 1e300 gave "invalid value encountered in cast" while writing the message."""
    s = regular_prism(3)
    d = tio.to_matlab_dict(s)
    for name, value in (("N", d["N"] + 1j), ("C_s", d["C_s"] * 1j)):
        buf = stdio.BytesIO()
        scipy.io.savemat(buf, {**d, name: value})
        buf.seek(0)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with pytest.raises(FileFormatError, match=f"{name}: has complex values"):
                tio.load_matlab(buf)
    d = tio.to_matlab_dict(s, connectivity="index")
    buf = stdio.BytesIO()
    scipy.io.savemat(buf, {**d, "C_s_in": np.array(d["C_s_in"]) * 1e300})
    buf.seek(0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(FileFormatError, match=r"C_s_in row 0 \(1-based 1\) is \[1e\+300, "):
            tio.load_matlab(buf)


def test_a_mat_file_that_crashes_scipy_is_a_file_format_error(tmp_path: Path) -> None:
    """Fuzzing: a byte-flipped savemat output makes scipy's compiled reader crash the
    process (SIGSEGV) where no except can catch it; the file is read in a forked child."""
    path = Path(__file__).parent / "data" / "damaged_crashes_scipy.mat"
    # whether the reader crashes or raises depends on what lies in memory after the file
    with pytest.raises(FileFormatError, match=r"damaged_crashes_scipy\.mat: not a readable "
                                              r"MATLAB \.mat file \(damaged"):
        tio.load(path)
    assert "not a readable MATLAB" in cli_error(tmp_path, "crash.mat", path.read_bytes())
    good = tmp_path / "good.mat"
    good.write_bytes(_mat_bytes())
    assert tio.load(good).n_strings == 1  # read in the child, sent back whole


@pytest.mark.parametrize(("line", "what"), [
    ("x-t: !!binary aGk=", "binary"), ("x-d: 2001-12-14", "date"),
    ("description: 2001-12-14 21:59:43.10", "timestamp"), ("x-s: !!set {a: null}", "set"),
])
def test_yaml_values_that_cannot_be_written_back_are_refused(line: str, what: str) -> None:
    """Fuzzing: !!binary, timestamps and sets loaded into the metadata, and saving failed."""
    with pytest.raises(FileFormatError, match=f"a {what}.* value .* cannot be written back"):
        tio.loads(YAML_BASE + line + "\n", "yaml", with_metadata=True)


def test_matlab_null_node_matrix_and_paths_with_newlines() -> None:
    """Fuzzing: ``N: null`` hit an assertion; a key holding a newline split the message."""
    with pytest.raises(FileFormatError, match="N: missing: the node matrix N"):
        tio.loads("N: null\nC_b_in: [[1, 2]]\nC_s_in: []\n", "yaml")
    with pytest.raises(FileFormatError) as info:
        tio.loads(json.dumps(doc(**{"x-a\nb": float("nan")})))
    assert "\n" not in str(info.value) and str(info.value).startswith("x-a\\nb: nan is not")


def test_material_constants_written_as_huge_integers_are_floats() -> None:
    """Fuzzing: 2**64 + 1 (inside the float range, beyond int64) stayed a Python int and
    made an object array (TypeError in np.isfinite)."""
    big = 2**64 + 1
    changes = {"materials": {"s": {"density": big, "youngs_modulus": big, "yield_strength": big}},
               "member_materials": ["s"] * 6,
               "sections": {"bars": {"radius": 0.01}, "strings": {"radius": 0.001}}}
    s = tio.loads(text(**changes))
    assert s.materials is not None and type(s.materials[0].density) is float
    assert np.isfinite(s.member_properties.stiffness).all()
    for line in ("dim: !!int ''", "dim: !!float ''"):
        with pytest.raises(FileFormatError, match="cannot be read as the type its tag"):
            tio.loads(YAML_BASE.replace("dim: 2", line), "yaml")
