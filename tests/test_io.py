"""Tests of tenseg.io: the tenseg/1 structure file format (JSON and YAML)."""

from __future__ import annotations

import io as stdio
import json
import os
import stat
from importlib import resources
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tenseg.io as tio
import tenseg.io.files
from tenseg import FileFormatError, Material, Structure, StructureError
from tenseg.io.atomic import atomic_write
from tenseg.io.text import yaml_text
from tenseg.materials import STEEL
from tenseg.topologies import planar_cross, prism_tower, simple_planar

DATA = Path(__file__).parent / "data"
EXAMPLES = Path(__file__).parent.parent / "examples" / "data"

MINIMAL = """{"format": "tenseg/1", "dim": 3, "nodes": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
 "bars": [[0, 1]], "strings": [[1, 2], [2, 0]]}"""

ALUMINIUM = Material("aluminium", density=2700.0, youngs_modulus=6.9e10, yield_strength=2.7e8)


def loaded_prism() -> Structure:
    """A 3-bar prism with every optional field set: supports, loads, stiffness, materials..."""
    p = prism_tower(1)
    m = p.n_members
    loads = np.zeros((3, p.n_nodes))
    loads[2, 3:] = -10.0
    loads[0, 4] = 1.0 / 3.0  # a float that needs all 17 digits
    kappa = np.concatenate([np.full(3, 2.5e7), np.linspace(1e3, 2e3, 9)])
    rest = p.lengths * np.where(np.arange(m) < p.n_bars, 1.01, 0.99)  # bars pushed, strings pulled
    return p.replace(
        supports=[(0, "xyz"), (1, "yz"), (2, "z")],
        loads=loads,
        force_density=kappa * (1.0 - rest / p.lengths),  # agrees with the elastic law (2.6)
        stiffness=kappa,
        rest_length=rest,
        mass=np.linspace(0.1, 1.2, m),
        materials=(STEEL,) * 3 + (ALUMINIUM,) * 8 + (None,),
        node_names=("b1", "b2", "b3", "t1", "t2", "t3"),
        bar_names=("bar 1", "bär 2", "no"),  # "no" would be a YAML 1.1 boolean unquoted
        string_names=tuple(f"s{k}" for k in range(9)),
    )


STRUCTURES = {
    "cross": planar_cross,
    "simple": simple_planar,
    "loaded": loaded_prism,
    "tower": lambda: prism_tower(4, p=4),
}


def assert_same(a: Structure, b: Structure) -> None:
    """Exact equality of every field (no tolerance: the formats keep every bit)."""
    for name in ("nodes", "bars", "strings", "supports", "loads", "force_density",
                 "stiffness", "rest_length", "mass"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None) == (y is None), name
        if x is not None:
            assert x.shape == y.shape, name
            assert np.array_equal(x, y), name
    for name in ("materials", "node_names", "bar_names", "string_names"):
        assert getattr(a, name) == getattr(b, name), name


def doc_of(structure: Structure) -> dict:
    return json.loads(tio.dumps(structure))


def message(excinfo: pytest.ExceptionInfo) -> str:
    return str(excinfo.value)


# ------------------------------------------------------------- round trips
@pytest.mark.parametrize("name", STRUCTURES)
@pytest.mark.parametrize("suffix", [".json", ".yaml", ".yml"])
def test_round_trip_file(tmp_path: Path, name: str, suffix: str) -> None:
    s = STRUCTURES[name]()
    path = tio.save(s, tmp_path / f"{name}{suffix}")
    assert path == tmp_path / f"{name}{suffix}"
    assert_same(tio.load(path), s)


@pytest.mark.parametrize("fmt", ["json", "yaml"])
def test_round_trip_text_with_metadata(fmt: str) -> None:
    s = loaded_prism()
    meta = {"name": "prism", "description": "a loaded prism\nsecond line",
            "x-project": {"id": 7, "tags": ["a", "b"]}}
    text = tio.dumps(s, fmt, metadata=meta)
    back, got = tio.loads(text, fmt, with_metadata=True)
    assert_same(back, s)
    assert got == meta


def test_minimal_form_loads_and_saves_the_same_keys() -> None:
    s = tio.loads(MINIMAL)
    assert (s.dim, s.n_nodes, s.n_bars, s.n_strings) == (3, 3, 1, 2)
    assert s.loads is None and s.force_density is None and not s.supports.any()
    doc = tio.to_dict(s)
    assert list(doc) == ["format", "dim", "nodes", "bars", "strings"]
    assert doc == json.loads(MINIMAL)  # 0 == 0.0: the same numbers


def test_only_set_optional_keys_are_written() -> None:
    s = tio.loads(MINIMAL).with_force_density([-1.0, 1.0, 1.0])
    assert list(tio.to_dict(s)) == ["format", "dim", "nodes", "bars", "strings",
                                    "force_density"]


def test_uniform_stiffness_written_as_one_number() -> None:
    s = planar_cross().with_stiffness(bars=5.0, strings=[1.0, 2.0, 3.0, 4.0])
    doc = tio.to_dict(s)
    assert doc["bar_stiffness"] == 5.0
    assert doc["string_stiffness"] == [1.0, 2.0, 3.0, 4.0]


def test_zero_loads_kept_as_loads() -> None:
    s = planar_cross().with_loads(np.zeros((2, 4)))
    assert tio.to_dict(s)["loads"] == []
    back = tio.loads(tio.dumps(s))
    assert back.loads is not None and not back.loads.any()


def test_floats_keep_every_bit_in_yaml() -> None:
    # Values whose repr has an exponent without a dot, which YAML 1.1 would read as text.
    values = [1e-5, 1e7, 5e-324, 2.5e-300, -0.0, 0.1 + 0.2, 1 / 3]
    nodes = np.array([np.arange(len(values), dtype=float), values])
    s = Structure(nodes, strings=[[k, k + 1] for k in range(len(values) - 1)],
                  force_density=[1e17, 9.999999999999999e49, -1e-5, 1e22, -0.0, 2e-50])
    back = tio.loads(tio.dumps(s, "yaml"), "yaml")
    assert np.array_equal(back.nodes, s.nodes)
    assert np.array_equal(back.force_density, s.force_density)
    assert np.signbit(back.nodes[1, 4])  # -0.0 stays negative zero


@pytest.mark.parametrize("path", [*sorted(EXAMPLES.glob("*.*")), DATA / "minimal.json"],
                         ids=lambda p: p.name)
def test_example_files_load(path: Path) -> None:
    s, meta = tio.load(path, with_metadata=True)
    assert isinstance(s, Structure)
    if path.parent == EXAMPLES:
        assert meta["name"]


def test_example_json_and_yaml_agree() -> None:
    for stem in ("planar_cross", "prism3"):
        assert_same(tio.load(EXAMPLES / f"{stem}.json"), tio.load(EXAMPLES / f"{stem}.yaml"))
    assert_same(tio.load(EXAMPLES / "planar_cross.json"), planar_cross())


# ----------------------------------------------------- formats and files
def test_file_objects_and_sniffing(tmp_path: Path) -> None:
    s = planar_cross()
    for fmt in ("json", "yaml"):
        text = tio.dumps(s, fmt)
        assert_same(tio.load(stdio.StringIO(text)), s)  # no name: sniffed
        assert_same(tio.load(stdio.BytesIO(text.encode())), s)
        assert_same(tio.loads(("\ufeff" + text).encode(), fmt), s)  # a byte-order mark
        other = tmp_path / f"cross.{fmt}.txt"
        other.write_text(text)
        assert_same(tio.load(other, format=fmt), s)
        with open(other) as f:
            assert_same(tio.load(f), s)


def test_format_argument_and_extension_errors(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="unknown format 'xml'"):
        tio.load(DATA / "minimal.json", format="xml")
    with pytest.raises(FileFormatError, match=r"cross\.txt.*extension '\.txt'"):
        tio.save(planar_cross(), tmp_path / "cross.txt")
    path = tio.save(planar_cross(), tmp_path / "cross.txt", format="yaml")
    assert path.read_text().startswith("format: tenseg/1")
    with pytest.raises(FileFormatError, match="MATLAB formats only"):
        tio.save(planar_cross(), tmp_path / "c.json", connectivity="index")
    with pytest.raises(FileFormatError, match="binary"):
        tio.dumps(planar_cross(), "matlab")
    with pytest.raises(FileFormatError, match="binary"):
        tio.loads("{}", "matlab")


def test_bad_arguments_to_writers() -> None:
    with pytest.raises(StructureError, match="expected a Structure"):
        tio.to_dict({"nodes": []})  # type: ignore[arg-type]
    with pytest.raises(FileFormatError, match="metadata key 'author'"):
        tio.dumps(planar_cross(), metadata={"author": "me"})
    with pytest.raises(FileFormatError, match="metadata 'name' must be text"):
        tio.dumps(planar_cross(), metadata={"name": 3})
    with pytest.raises(FileFormatError, match="cannot write the structure as json"):
        tio.dumps(planar_cross(), metadata={"x-obj": object()})
    twin = Material("steel", density=1.0, youngs_modulus=1.0, yield_strength=1.0)
    s = planar_cross().replace(materials=(STEEL, twin, None, None, None, None))
    with pytest.raises(FileFormatError, match="two different materials are both named 'steel'"):
        tio.to_dict(s)


# ------------------------------------------------------------ atomic writes
def _leftovers(directory: Path) -> list[str]:
    return sorted(p.name for p in directory.iterdir() if p.name.endswith(".tmp"))


def test_failing_serialisation_leaves_old_file(tmp_path: Path, monkeypatch) -> None:
    path = tio.save(planar_cross(), tmp_path / "s.json")
    before = path.read_bytes()

    def boom(doc):
        raise RuntimeError("serialiser failed")

    monkeypatch.setattr(tenseg.io.files, "json_text", boom)
    with pytest.raises(RuntimeError, match="serialiser failed"):
        tio.save(prism_tower(2), path)
    assert path.read_bytes() == before
    assert _leftovers(tmp_path) == []


def test_failing_write_leaves_old_file_and_no_temporary(tmp_path: Path, monkeypatch) -> None:
    path = tio.save(planar_cross(), tmp_path / "s.yaml")
    before = path.read_bytes()
    real = os.replace

    def half_written(src, dst):
        assert Path(src).read_bytes()  # the new text is complete in the temporary file
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", half_written)
    with pytest.raises(OSError, match="disk full"):
        tio.save(prism_tower(2), path)
    monkeypatch.setattr(os, "replace", real)
    assert path.read_bytes() == before
    assert _leftovers(tmp_path) == []


def test_writer_failing_midway_leaves_old_file(tmp_path: Path) -> None:
    path = tio.save(planar_cross(), tmp_path / "s.json")
    before = path.read_bytes()

    def writer(f):
        f.write(b'{"format": "tens')
        raise ValueError("stopped halfway")

    with pytest.raises(ValueError, match="halfway"):
        atomic_write(path, writer)
    assert path.read_bytes() == before
    assert _leftovers(tmp_path) == []


@pytest.mark.skipif(os.name != "posix", reason="POSIX file modes")
def test_save_keeps_file_mode_and_follows_symlink(tmp_path: Path) -> None:
    path = tio.save(planar_cross(), tmp_path / "s.json")
    path.chmod(0o640)
    tio.save(simple_planar(), path)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    link = tmp_path / "link.json"
    link.symlink_to(path)
    tio.save(planar_cross(), link)
    assert link.is_symlink()
    assert_same(tio.load(path), planar_cross())


# ------------------------------------------------------------------ schema
def test_schema_file_is_valid_draft_2020_12() -> None:
    text = resources.files("tenseg").joinpath("schemas/tenseg-1.schema.json").read_text("utf-8")
    sch = json.loads(text)
    jsonschema.Draft202012Validator.check_schema(sch)
    assert sch["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert tio.schema() == sch
    for name in STRUCTURES:  # what tenseg writes, the schema accepts
        jsonschema.validate(doc_of(STRUCTURES[name]()), sch,
                            cls=jsonschema.Draft202012Validator)


def test_every_schema_error_reported_at_once_with_file_name(tmp_path: Path) -> None:
    doc = doc_of(prism_tower(2))
    doc["bars"][3][1] = -1
    doc["nodes"][2][0] = "a"
    doc["strings"][0] = [0, 1, 2]
    doc["nodse"] = []
    path = tmp_path / "broken.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(FileFormatError) as exc:
        tio.load(path)
    text = message(exc)
    assert text.startswith(f"{path}: 4 problems:")
    assert "bars/3/1: -1 is less than the minimum of 0" in text
    assert "nodes/2/0: 'a' is not of type 'number'" in text
    assert "strings/0: expected a node index pair [i, j]; got [0, 1, 2]" in text
    assert "nodse: unknown key (did you mean 'nodes'?)" in text
    assert {p for p, _ in exc.value.problems} == {"bars/3/1", "nodes/2/0", "nodse", "strings/0"}


def test_many_problems_are_summarised() -> None:
    doc = doc_of(prism_tower(20))  # 60 vertical and 63 ring strings
    for pair in doc["strings"]:
        pair[0] = -1
    with pytest.raises(FileFormatError, match=r"123 problems:(.|\n)*\.\.\. and 98 more"):
        tio.from_dict(doc)


# --------------------------------------------------------- version checks
@pytest.mark.parametrize("fmt, expected", [
    ("tenseg/2", "format: format 'tenseg/2' is newer than this tenseg reads (tenseg/1)"),
    ("tenseg/0", "format: 'tenseg/0' is not a format this tenseg reads"),
    ("tensegrity", "format: 'tensegrity' is not a format"),
    (1, "format: 1 is not a format"),
])
def test_version(fmt, expected) -> None:
    doc = json.loads(MINIMAL)
    doc["format"] = fmt
    with pytest.raises(FileFormatError) as exc:
        tio.from_dict(doc, source="s.json")
    assert message(exc) == f"s.json: {expected}" or message(exc).startswith(f"s.json: {expected}")


def test_missing_format() -> None:
    doc = json.loads(MINIMAL)
    del doc["format"]
    with pytest.raises(FileFormatError, match='format: missing; a tenseg file starts with'):
        tio.from_dict(doc)


# ------------------------------------------------------------ bad input
def _cross_doc() -> dict:
    return doc_of(planar_cross())


def _ten_node_doc() -> dict:
    # prism_tower(1, p=5): 10 nodes, 5 bars, 15 strings (20 members).
    return doc_of(prism_tower(1, p=5))


def _set(doc: dict, path: str, value) -> dict:
    *parents, last = path.split("/")
    target = doc
    for p in parents:
        target = target[int(p)] if isinstance(target, list) else target[p]
    if isinstance(target, list):
        target[int(last)] = value
    else:
        target[last] = value
    return doc


def _del(doc: dict, key: str) -> dict:
    del doc[key]
    return doc


BAD = {
    # name: (make the document, expected text)
    "dim mismatch": (lambda: _set(_ten_node_doc(), "nodes/2", [0.0, 1.0]),
                     "nodes/2: 2 coordinates, but dim is 3"),
    # Member checks are the Structure's (its wording), reported at the member's path:
    # test_member_problems_at_their_document_path.
    "node out of range": (lambda: _set(_ten_node_doc(), "strings/7", [0, 12]),
                          "joins nodes [0, 12], but the structure has nodes 0..9"),
    "negative index": (lambda: _set(_cross_doc(), "bars/1/1", -1),
                       "bars/1/1: -1 is less than the minimum of 0"),
    "self join": (lambda: _set(_cross_doc(), "bars/1", [3, 3]), "joins node 3 to itself"),
    "duplicate": (lambda: _set(_cross_doc(), "strings/2", [2, 0]),
                  "both join nodes [0, 2]; remove one"),
    "zero length": (lambda: _set(_cross_doc(), "nodes/1", [1.0, 0.0]),
                    "has zero length: nodes [0, 1] coincide"),
    "force density count": (lambda: _set(_ten_node_doc(), "force_density", [1.0] * 19),
                            "force_density: 19 values for 20 members"),
    "rest length count": (lambda: _set(_cross_doc(), "rest_length", [1.0] * 7),
                          "rest_length: 7 values for 6 members"),
    "mass count": (lambda: _set(_cross_doc(), "mass", [1.0]), "mass: 1 value for 6 members"),
    "bar stiffness count": (lambda: _set(_set(_cross_doc(), "bar_stiffness", [1.0]),
                                         "string_stiffness", 1.0),
                            "bar_stiffness: 1 value for 2 bars"),
    "stiffness half given": (lambda: _set(_cross_doc(), "bar_stiffness", 1.0),
                             "string_stiffness: missing"),
    "stiffness not positive": (lambda: _set(_set(_cross_doc(), "bar_stiffness", 0),
                                            "string_stiffness", 1.0),
                               "bar_stiffness: 0 is less than or equal to the minimum of 0"),
    "node names count": (lambda: _set(_cross_doc(), "node_names", ["a"]),
                         "node_names: 1 names for 4 nodes"),
    "name not text": (lambda: _set(_cross_doc(), "bar_names/1", 2),
                      "bar_names/1: 2 is not of type 'string'"),
    "support letter": (lambda: _set(_cross_doc(), "supports", [[0, "xz"]]),
                       "supports/0/1: 'xz': a 2-D structure has no coordinate 'z'"),
    "support letters": (lambda: _set(_cross_doc(), "supports", [[0, "xq"]]),
                        "supports/0/1: 'xq' must be made of the letters 'x', 'y', 'z'"),
    "support node": (lambda: _set(_cross_doc(), "supports", [[0, "x"], [4, "y"]]),
                     "supports/1: node 4 does not exist (nodes 0..3)"),
    "support shape": (lambda: _set(_cross_doc(), "supports", [[0]]),
                      "supports/0: expected a pair [node, 'xyz']; got [0]"),
    "load length": (lambda: _set(_cross_doc(), "loads", [[1, [1.0, 2.0, 3.0]]]),
                    "loads/0/1: 3 components, but dim is 2"),
    "load node": (lambda: _set(_cross_doc(), "loads", [[9, [1.0, 2.0]]]),
                  "loads/0: node 9 does not exist (nodes 0..3)"),
    "load twice": (lambda: _set(_cross_doc(), "loads", [[1, [1.0, 2.0]], [1, [0.0, 1.0]]]),
                   "loads/1: node 1 already has a load (loads/0)"),
    "load shape": (lambda: _set(_cross_doc(), "loads", [[1, [1.0]]]),
                   "loads/0/1: expected a force [fx, fy] or [fx, fy, fz]; got [1.0]"),
    "unknown key": (lambda: _set(_cross_doc(), "force_densities", []),
                    "force_densities: unknown key (did you mean 'force_density'?) "
                    "(keys of your own must start with 'x-')"),
    "unknown material key": (lambda: _set(_set(_cross_doc(), "materials",
                                               {"steel": {"density": 1, "youngs_modulus": 1,
                                                          "yield_strength": 1, "densty": 2}}),
                                          "member_materials", ["steel"] * 6),
                             "materials/steel/densty: unknown key (did you mean 'density'?)"),
    "material missing property": (lambda: _set(_set(_cross_doc(), "materials",
                                                    {"steel": {"density": 1,
                                                               "youngs_modulus": 1}}),
                                               "member_materials", ["steel"] * 6),
                                  "materials/steel/yield_strength: missing"),
    "material not in table": (lambda: _set(_set(_cross_doc(), "materials",
                                                {"steel": {"density": 1, "youngs_modulus": 1,
                                                           "yield_strength": 1}}),
                                           "member_materials", ["steel"] * 5 + ["wood"]),
                              "member_materials/5: material 'wood' is not in the materials "
                              "table (it has 'steel')"),
    "materials without members": (lambda: _set(_cross_doc(), "materials", {}),
                                  "materials: a materials table needs member_materials"),
    "missing bars": (lambda: _del(_cross_doc(), "bars"), "bars: missing (a required key)"),
    "dim": (lambda: _set(_cross_doc(), "dim", 4), "dim: 4 is not one of [2, 3]"),
    "dim not integer": (lambda: _set(_cross_doc(), "dim", "3"), "dim: '3' is not of type"),
    "no nodes": (lambda: _set(_cross_doc(), "nodes", []), "nodes: [] should be non-empty"),
    "node shape": (lambda: _set(_cross_doc(), "nodes/0", [1.0, 2.0, 3.0, 4.0]),
                   "nodes/0: expected a point [x, y] or [x, y, z]; got [1.0, 2.0, 3.0, 4.0]"),
    "bool index": (lambda: _set(_cross_doc(), "bars/0/0", True),
                   "bars/0/0: True is not of type 'integer'"),
    "nan coordinate": (lambda: _set(_cross_doc(), "nodes/1/0", float("nan")),
                       "nodes/1/0: nan is not a finite number"),
    "inf force density": (lambda: _set(_cross_doc(), "force_density/3", float("-inf")),
                          "force_density/3: -inf is not a finite number"),
    "nan stiffness": (lambda: _set(_set(_cross_doc(), "bar_stiffness", float("nan")),
                                   "string_stiffness", 1.0),
                      "bar_stiffness: nan is not a finite number"),
    "nan in extension": (lambda: _set(_cross_doc(), "x-data", [1.0, float("inf")]),
                         "x-data/1: inf is not a finite number"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_document(case: str) -> None:
    make, expected = BAD[case]
    with pytest.raises(FileFormatError) as exc:
        tio.from_dict(make())
    assert expected in message(exc)


def _structure_gives_paths() -> bool:
    try:
        Structure(np.eye(2), bars=[[0, 0]])
    except StructureError as exc:
        return getattr(exc, "path", ()) == ("bars", 0)
    return False


# The member checks are made by Structure, whose errors carry the member's path.
MEMBER_PATHS = {"node out of range": "strings/7", "self join": "bars/1",
                "duplicate": "strings/2", "zero length": "strings/0"}


@pytest.mark.xfail(not _structure_gives_paths(), strict=True,
                   reason="this Structure's errors carry no path yet")
@pytest.mark.parametrize("case", MEMBER_PATHS)
def test_member_problems_at_their_document_path(case: str) -> None:
    make, expected = BAD[case]
    with pytest.raises(FileFormatError) as exc:
        tio.from_dict(make(), source="s.json")
    assert message(exc).startswith(f"s.json: {MEMBER_PATHS[case]}: ")
    assert expected in message(exc)
    assert [p for p, _ in exc.value.problems] == [MEMBER_PATHS[case]]


@pytest.mark.parametrize("case", ["node out of range", "duplicate", "nan coordinate",
                                  "unknown key", "load twice"])
@pytest.mark.parametrize("suffix", [".json", ".yaml"])
def test_bad_file_names_file_and_path(tmp_path: Path, case: str, suffix: str) -> None:
    make, expected = BAD[case]
    doc = make()
    path = tmp_path / f"bad{suffix}"
    # json.dumps writes NaN/Infinity, which Python's json reads back: tenseg must reject it.
    path.write_text(json.dumps(doc) if suffix == ".json" else yaml_text(doc))
    with pytest.raises(FileFormatError) as exc:
        tio.load(path)
    assert message(exc).startswith(f"{path}: ")
    assert expected in message(exc)


def test_nan_spellings_in_text() -> None:
    json_text = MINIMAL.replace("[1, 0, 0]", "[NaN, 0, 0]")
    with pytest.raises(FileFormatError, match="nodes/1/0: nan is not a finite number"):
        tio.loads(json_text)
    yaml_text = tio.dumps(tio.loads(MINIMAL), "yaml").replace("[1.0, 0.0, 0.0]", "[.inf, 0, 0]")
    with pytest.raises(FileFormatError, match="nodes/1/0: inf is not a finite number"):
        tio.loads(yaml_text, "yaml")


def test_x_keys_are_kept() -> None:
    doc = _cross_doc()
    doc["x-author"] = {"name": "R. E. Skelton"}
    s, meta = tio.from_dict(doc, with_metadata=True)
    assert meta == {"x-author": {"name": "R. E. Skelton"}}
    assert_same(s, planar_cross())


@pytest.mark.parametrize("text, fmt, expected", [
    ('{"format": "tenseg/1", "dim": 2,', "json", "not valid JSON: Expecting property name "
                                                 "enclosed in double quotes at line 1"),
    ('{"format": "tenseg/1", "format": "tenseg/1"}', "json", "duplicate key 'format'"),
    ("format: tenseg/1\nformat: tenseg/1\n", "yaml", "duplicate key 'format' at line 2"),
    ("format: [tenseg/1\n", "yaml", "not valid YAML"),
    ("[1, 2]", "json", "expected a mapping with keys format, dim, nodes"),
    ("format: tenseg/1\n1: 2\n", "yaml", "1: key 1 is not text"),
    ("format: tenseg/1\ndim: 2\nnodes: [[0, 0], [1e-5, 1]]\nbars: []\nstrings: [[0, 1]]\n",
     "yaml", "nodes/1/0: '1e-5' is not of type 'number' (YAML reads a number without a "
             "decimal point"),
])
def test_bad_text(text: str, fmt: str, expected: str) -> None:
    with pytest.raises(FileFormatError) as exc:
        tio.loads(text, fmt, source="in.txt")
    assert message(exc).startswith("in.txt: ")
    assert expected in message(exc)


def test_materials_table() -> None:
    doc = _cross_doc()
    doc["materials"] = {"steel": {"density": 7862, "youngs_modulus": 2.06e11,
                                  "yield_strength": 6.9e8}}
    doc["member_materials"] = ["steel"] * 2 + [None] * 4
    s = tio.from_dict(doc)
    assert s.materials == (STEEL, STEEL, None, None, None, None)
    assert tio.to_dict(s)["materials"] == doc["materials"]


# ------------------------------------------------------------- hypothesis
_names = st.text(alphabet=st.characters(exclude_categories=("Cs",)), max_size=6)


@st.composite
def structures(draw) -> Structure:
    dim = draw(st.sampled_from([2, 3]))
    n = draw(st.integers(2, 6))
    floats = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
    # values below 1e-50 as 0: force densities that are all tiny are refused (tenseg's range)
    floats = floats.map(lambda x: x if abs(x) >= 1e-50 else 0.0)
    # Distinct x coordinates (k + u, 0 <= u < 1) keep every member of nonzero length.
    x = np.arange(n) + np.array(draw(st.lists(st.floats(0, 0.99), min_size=n, max_size=n)))
    rest = np.array(draw(st.lists(floats, min_size=(dim - 1) * n, max_size=(dim - 1) * n)))
    nodes = np.vstack([x, rest.reshape(dim - 1, n)])
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    chosen = draw(st.lists(st.sampled_from(pairs), min_size=1, max_size=len(pairs), unique=True))
    flips = draw(st.lists(st.booleans(), min_size=len(chosen), max_size=len(chosen)))
    members = [(j, i) if f else (i, j) for (i, j), f in zip(chosen, flips, strict=True)]
    mb = draw(st.integers(0, len(members)))
    m = len(members)

    def maybe(strategy):
        return draw(st.one_of(st.none(), strategy))

    per_member = st.lists(floats, min_size=m, max_size=m)
    # the range tenseg analyses (tenseg.validation.check_magnitudes)
    positive = st.lists(st.floats(1e-50, 1e50), min_size=m, max_size=m)
    supports = maybe(st.lists(st.booleans(), min_size=dim * n, max_size=dim * n))
    loads = maybe(st.lists(floats, min_size=dim * n, max_size=dim * n))
    mats = maybe(st.lists(st.sampled_from([STEEL, ALUMINIUM, None]), min_size=m, max_size=m))
    force_density, stiffness, rest_length = maybe(per_member), maybe(positive), maybe(positive)
    if stiffness is not None and rest_length is not None:
        force_density = None  # two of the three decide the third (the elastic law, 2.6)
    return Structure(
        nodes, bars=members[:mb], strings=members[mb:],
        supports=None if supports is None else np.array(supports).reshape(dim, n),
        loads=None if loads is None else np.array(loads).reshape(dim, n),
        force_density=force_density, stiffness=stiffness,
        rest_length=rest_length, mass=maybe(st.lists(st.just(0.0) | st.floats(1e-50, 1e6),
                                                        min_size=m, max_size=m)),
        materials=None if mats is None else tuple(mats),
        node_names=maybe(st.lists(_names, min_size=n, max_size=n)),
        bar_names=maybe(st.lists(_names, min_size=mb, max_size=mb)),
        string_names=maybe(st.lists(_names, min_size=m - mb, max_size=m - mb)),
    )


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(s=structures(), fmt=st.sampled_from(["json", "yaml"]))
def test_round_trip_random_structures(s: Structure, fmt: str) -> None:
    assert_same(tio.loads(tio.dumps(s, fmt), fmt), s)


def test_load_rejects_what_is_not_a_file(tmp_path):
    with pytest.raises(FileFormatError, match="takes a path or an open file; got int"):
        tio.load(123)
    with pytest.raises(FileFormatError, match=r"nope\.json: the file does not exist"):
        tio.load(tmp_path / "nope.json")
    with pytest.raises(FileFormatError, match="the file is a directory"):
        tio.load(tmp_path)
