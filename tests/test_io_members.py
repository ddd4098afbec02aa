"""tenseg/1 carries the member model and oblique supports: ``sections`` and roller entries of
``supports`` (tenseg.io.document, tenseg.io.validate, tenseg.io.matlab).

Round trips are exact (no tolerance): floats are written with full precision and the
loaded arrays are the saved ones bit for bit, so derived quantities (E A / l0, rho A l,
the free basis, static displacements) are compared with ``array_equal`` too.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import tenseg.io as tio
from tenseg import FileFormatError, Material, Structure, static_displacements
from tenseg.io import document
from tenseg.io.text import yaml_text
from tenseg.materials import STEEL
from tenseg.sections import CrossSection, Sections
from tenseg.supports import Roller
from tenseg.topologies import planar_cross, prism_tower, regular_prism

DATA = Path(__file__).parent / "data"
EXAMPLES = Path(__file__).parent.parent / "examples" / "data"
FORMATS = ["json", "yaml"]

NYLON = Material("nylon", density=1140.0, youngs_modulus=2.8e9, yield_strength=7.5e7)


def steel_prism() -> Structure:
    """A 3-bar prism of steel tubes and nylon strings of different radii, no stiffness given."""
    p = regular_prism(3)
    radii = np.linspace(1e-3, 2e-3, p.n_strings)
    return p.with_sections(bars=CrossSection(0.012, 0.01), strings=list(map(CrossSection, radii))
                           ).with_materials(bars=STEEL, strings=NYLON)


def rollers_3d() -> Structure:
    """A loaded prism with a pinned node, a node on an oblique plane and one on a line."""
    base = regular_prism(3).with_stiffness(bars=200.0, strings=20.0)
    W = 0.01 * np.random.default_rng(3).standard_normal(base.nodes.shape)
    return base.replace(loads=W, supports=[
        (0, "xyz"), Roller.plane(1, normal=[0.2, -0.3, 1.0]),
        Roller.line(2, direction=[1.0, 0.4, -0.1]), (2, "z")])


def rollers_2d() -> Structure:
    """The planar cross pinned at node 0, node 2 on an oblique line."""
    s = planar_cross().with_stiffness(bars=100.0, strings=10.0)
    W = np.zeros((2, 4))
    W[:, 1] = [0.3, -0.2]
    W[:, 3] = [-0.1, 0.25]
    return s.replace(loads=W, supports=[(0, "xy"), Roller.line(2, direction=[1.0, 0.3])])


def round_trip(s: Structure, fmt: str) -> Structure:
    return tio.loads(tio.dumps(s, fmt), fmt)


# ---------------------------------------------------------------- sections
@pytest.mark.parametrize("fmt", FORMATS)
def test_sections_and_materials_round_trip(fmt: str) -> None:
    s = steel_prism()
    back = round_trip(s, fmt)
    assert back.sections is not None and s.sections is not None
    assert np.array_equal(back.sections.radius, s.sections.radius)
    assert np.array_equal(back.sections.inner_radius, s.sections.inner_radius)
    assert back.materials == s.materials
    a, b = s.member_properties, back.member_properties
    # E A / l0 and rho A l: the same numbers from the same bits
    assert np.all(np.isfinite(a.stiffness)) and np.all(np.isfinite(a.mass))
    assert np.array_equal(a.stiffness, b.stiffness)
    assert np.array_equal(a.mass, b.mass)
    assert back.total_mass == s.total_mass
    area = np.pi * (0.012**2 - 0.01**2)
    np.testing.assert_allclose(b.mass[:3], STEEL.density * area * s.bar_lengths, rtol=1e-14)


def test_sections_written_per_group() -> None:
    doc = tio.to_dict(steel_prism())
    keys = list(doc)
    assert keys.index("sections") == keys.index("member_materials") + 1  # the schema's order
    sec = doc["sections"]
    assert sec["bars"] == {"radius": 0.012, "inner_radius": 0.01}  # one number: all alike
    assert sec["strings"]["radius"] == np.linspace(1e-3, 2e-3, 9).tolist()
    assert "inner_radius" not in sec["strings"]  # solid members
    solid = tio.to_dict(planar_cross().with_sections(CrossSection(0.01)))
    assert solid["sections"] == {"bars": {"radius": 0.01}, "strings": {"radius": 0.01}}


def test_sections_of_a_structure_without_bars() -> None:
    net = Structure(np.array([[0.0, 1, 2], [0, 1, 0]]), strings=[[0, 1], [1, 2]]
                    ).with_sections(Sections([1e-3, 2e-3], [0.0, 5e-4]))
    doc = tio.to_dict(net)
    assert doc["sections"]["bars"] == {"radius": []}
    for written in (doc, {**doc, "sections": {"strings": doc["sections"]["strings"]}}):
        back = tio.from_dict(written)
        assert back.sections is not None and net.sections is not None
        assert np.array_equal(back.sections.radius, net.sections.radius)
        assert np.array_equal(back.sections.inner_radius, net.sections.inner_radius)


def test_hand_written_sections() -> None:
    doc = tio.to_dict(planar_cross())
    doc["sections"] = {"bars": {"radius": [0.01, 0.02], "inner_radius": 0.005},
                       "strings": {"radius": 1, "inner_radius": [0, 0.5, 0, 0]}}
    s = tio.from_dict(doc)
    assert s.sections is not None
    assert s.sections.radius.tolist() == [0.01, 0.02, 1.0, 1.0, 1.0, 1.0]
    assert s.sections.inner_radius.tolist() == [0.005, 0.005, 0.0, 0.5, 0.0, 0.0]


# ----------------------------------------------------------------- rollers
@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("make", [rollers_3d, rollers_2d], ids=["3-D", "2-D"])
def test_rollers_round_trip(make: Callable[[], Structure], fmt: str) -> None:
    s = make()
    back = round_trip(s, fmt)
    assert [r.node for r in back.rollers] == [r.node for r in s.rollers]
    for r, q in zip(s.rollers, back.rollers, strict=True):
        assert np.array_equal(r.fixed, q.fixed)  # the stored directions exactly
    assert np.array_equal(back.supports, s.supports)
    assert back.n_free == s.n_free
    Ts, Tb = s.topology.free_basis, back.topology.free_basis
    assert Ts.shape == Tb.shape and np.array_equal(Ts.toarray(), Tb.toarray())
    a, b = static_displacements(s), static_displacements(back)
    for name in ("displacements", "reactions", "elongations", "member_force_changes"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.abs(a.displacements).max() > 0


def test_rollers_written_as_fixed_directions_by_node() -> None:
    s = rollers_3d()
    sup = tio.to_dict(s)["supports"]
    assert sup[0] == [0, "xyz"]
    assert sup[1] == {"node": 1, "fixed": [[0.2, -0.3, 1.0]]}
    assert sup[2] == [2, "z"] and sup[3]["node"] == 2 and len(sup[3]["fixed"]) == 2
    only = tio.to_dict(planar_cross().with_supports([Roller.plane(1, [1.0, 1.0])]))
    assert only["supports"] == [{"node": 1, "fixed": [[1.0, 1.0]]}]


def test_roller_spellings_load_like_the_python_ones() -> None:
    doc = tio.to_dict(regular_prism(3))
    doc["supports"] = [[0, "xyz"], {"node": 1, "normal": [0, 0, 1]},
                       {"node": 2, "line": [1.0, 1.0, 0]},
                       {"node": 3, "fixed": [[1, 0, 0], [0, 1, 1.0]]}]
    s = tio.from_dict(doc)
    expect = regular_prism(3).with_supports([
        (0, "xyz"), Roller.plane(1, [0, 0, 1.0]), Roller.line(2, [1.0, 1.0, 0]),
        Roller(3, [[1.0, 0, 0], [0, 1, 1]])])
    for r, q in zip(s.rollers, expect.rollers, strict=True):
        assert r.node == q.node and np.array_equal(r.fixed, q.fixed)
    assert np.array_equal(s.topology.free_basis.toarray(), expect.topology.free_basis.toarray())


def test_two_rollers_on_one_node_are_merged_and_round_trip() -> None:
    s = regular_prism(3).with_supports([Roller.plane(1, [1.0, 0, 0]),
                                        Roller.plane(1, [0, 1.0, 1.0])])
    assert len(s.rollers) == 1
    back = tio.loads(tio.dumps(s))
    assert np.array_equal(back.rollers[0].fixed, s.rollers[0].fixed)


# ------------------------------------------------------------ bad entries
def _cross_doc() -> dict[str, Any]:
    return tio.to_dict(planar_cross())


def _prism_doc() -> dict[str, Any]:
    return tio.to_dict(regular_prism(3))


def _with(make: Callable[[], dict[str, Any]], **changes: Any) -> Callable[[], dict[str, Any]]:
    return lambda: {**make(), **changes}


def _sec(bars: Any, strings: Any) -> dict[str, Any]:
    return {"bars": bars, "strings": strings}


BAD: dict[str, tuple[Callable[[], dict[str, Any]], list[str], str]] = {
    # name: (document, the paths of all its problems, text in the message)
    "radius negative": (_with(_cross_doc, sections=_sec({"radius": -1.0}, {"radius": 1.0})),
                        ["sections/bars/radius"],
                        "sections/bars/radius: -1.0 is less than or equal to the minimum of 0"),
    "radius zero in list": (_with(_cross_doc, sections=_sec({"radius": 1.0},
                                                            {"radius": [1, 0, 1, 1]})),
                            ["sections/strings/radius/1"], "0 is less than or equal to"),
    "radius nan": (_with(_cross_doc, sections=_sec({"radius": float("nan")}, {"radius": 1.0})),
                   ["sections/bars/radius"], "nan is not a finite number"),
    "radius text": (_with(_cross_doc, sections=_sec({"radius": "1e-3"}, {"radius": 1.0})),
                    ["sections/bars/radius"], "write 1.0e-5"),
    "inner negative": (_with(_cross_doc, sections=_sec({"radius": 1.0, "inner_radius": -0.1},
                                                       {"radius": 1.0})),
                       ["sections/bars/inner_radius"], "-0.1 is less than the minimum of 0"),
    "inner not less": (_with(_cross_doc, sections=_sec({"radius": 0.01, "inner_radius": 0.02},
                                                       {"radius": 1.0})),
                       ["sections/bars/inner_radius"],
                       "inner radius 0.02 of bar 0 is not less than its radius 0.01"),
    "inner equal in list": (_with(_cross_doc, sections=_sec(
        {"radius": 1.0}, {"radius": 1.0, "inner_radius": [0, 0, 1.0, 1.5]})),
        ["sections/strings/inner_radius/2", "sections/strings/inner_radius/3"],
        "string 2 is not less than its radius 1.0"),
    "radius list under one inner": (_with(_cross_doc, sections=_sec(
        {"radius": [0.1, 0.01], "inner_radius": 0.05}, {"radius": 1.0})),
        ["sections/bars/radius/1"], "inner radius 0.05 of bar 1"),
    "radius count": (_with(_cross_doc, sections=_sec({"radius": 1.0}, {"radius": [1.0] * 3})),
                     ["sections/strings/radius"], "3 values for 4 strings"),
    "inner count": (_with(_cross_doc, sections=_sec({"radius": 1.0, "inner_radius": [0.0]},
                                                    {"radius": 1.0})),
                    ["sections/bars/inner_radius"], "1 value for 2 bars"),
    "group missing": (_with(_cross_doc, sections={"bars": {"radius": 1.0}}),
                      ["sections/strings"], "the 4 strings have none"),
    "radius missing": (_with(_cross_doc, sections=_sec({"inner_radius": 0.1}, {"radius": 1.0})),
                       ["sections/bars/radius"], "missing (a required key)"),
    "group misspelt": (_with(_cross_doc, sections={"bars": {"radius": 1.0},
                                                   "string": {"radius": 1.0}}),
                       ["sections/string"], "unknown key (did you mean 'strings'?)"),
    "sections a list": (_with(_cross_doc, sections=[0.01]), ["sections"],
                        "is not of type 'object'"),
    "roller node out of range": (_with(_prism_doc, supports=[{"node": 9, "normal": [0, 0, 1]}]),
                                 ["supports/0/node"], "node 9 does not exist (nodes 0..5)"),
    "roller node negative": (_with(_prism_doc, supports=[{"node": -1, "normal": [0, 0, 1]}]),
                             ["supports/0/node"], "-1 is less than the minimum of 0"),
    "roller node missing": (_with(_prism_doc, supports=[[0, "x"], {"normal": [0, 0, 1]}]),
                            ["supports/1/node", "supports/1"], "missing (a required key)"),
    "roller two kinds": (_with(_prism_doc, supports=[{"node": 1, "normal": [0, 0, 1],
                                                      "line": [1, 0, 0]}]),
                         ["supports/0"], "exactly one of 'normal'"),
    "roller no kind": (_with(_prism_doc, supports=[{"node": 1}]), ["supports/0"],
                       "exactly one of 'normal'"),
    "roller misspelt": (_with(_prism_doc, supports=[{"node": 1, "normals": [0, 0, 1]}]),
                        ["supports/0/normals"], "unknown key (did you mean 'normal'?)"),
    "normal of 2-D in 3-D": (_with(_prism_doc, supports=[{"node": 1, "normal": [0, 1]}]),
                             ["supports/0/normal"], "2 components, but dim is 3"),
    "normal too long": (_with(_prism_doc, supports=[{"node": 1, "normal": [0, 1, 0, 0]}]),
                        ["supports/0/normal"], "expected a direction [x, y] or [x, y, z]"),
    "normal zero": (_with(_prism_doc, supports=[{"node": 1, "normal": [0, 0, 0]}]),
                    ["supports/0/normal"], "roller on node 1: the fixed directions"),
    "normal nan": (_with(_prism_doc, supports=[{"node": 1, "normal": [0, float("nan"), 1]}]),
                   ["supports/0/normal/1"], "nan is not a finite number"),
    "normal text": (_with(_prism_doc, supports=[{"node": 1, "normal": [0, "a", 1]}]),
                    ["supports/0/normal/1"], "'a' is not of type 'number'"),
    "line zero": (_with(_prism_doc, supports=[{"node": 2, "line": [0.0, 0.0, 0.0]}]),
                  ["supports/0/line"], "roller on node 2: direction"),
    "line in 2-D of 3 components": (_with(_cross_doc, supports=[{"node": 2, "line": [1, 0, 0]}]),
                                    ["supports/0/line"], "3 components, but dim is 2"),
    "fixed dependent": (_with(_prism_doc, supports=[{"node": 1, "fixed": [[1, 0, 0],
                                                                          [2, 0, 0]]}]),
                        ["supports/0/fixed"], "are zero or dependent"),
    "fixed row short": (_with(_prism_doc, supports=[{"node": 1, "fixed": [[1, 0, 0], [0, 1]]}]),
                        ["supports/0/fixed/1"], "2 components, but dim is 3"),
    "fixed too many in 2-D": (_with(_cross_doc, supports=[{"node": 1, "fixed": [[1, 0], [0, 1],
                                                                                [1, 1]]}]),
                              ["supports/0/fixed"], "3 fixed directions, but a node of a 2-D"),
    "fixed empty": (_with(_prism_doc, supports=[{"node": 1, "fixed": []}]),
                    ["supports/0/fixed"], "expected a list of 1 to 3 directions"),
    "fixed not rows": (_with(_prism_doc, supports=[{"node": 1, "fixed": [1, 0, 0]}]),
                       ["supports/0/fixed/0", "supports/0/fixed/1", "supports/0/fixed/2"],
                       "1 is not of type 'array'"),
    "fixed inf": (_with(_prism_doc, supports=[{"node": 1, "fixed": [[1, 0, float("inf")]]}]),
                  ["supports/0/fixed/0/2"], "inf is not a finite number"),
    "roller and pair problems together": (
        _with(_prism_doc, supports=[[7, "x"], {"node": 8, "line": [1, 0, 0]}]),
        ["supports/0", "supports/1/node"], "node 7 does not exist"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_entries_reported_at_their_path(case: str) -> None:
    make, paths, text = BAD[case]
    with pytest.raises(FileFormatError) as exc:
        tio.from_dict(make(), source="s.json")
    assert text in str(exc.value)
    assert [p for p, _ in exc.value.problems] == paths
    assert str(exc.value).startswith("s.json: ")


@pytest.mark.parametrize("fmt", FORMATS)
def test_bad_roller_in_a_file(tmp_path: Path, fmt: str) -> None:
    doc = BAD["normal zero"][0]()
    path = tmp_path / f"bad.{fmt}"
    path.write_text(json.dumps(doc) if fmt == "json" else yaml_text(doc))
    with pytest.raises(FileFormatError, match=r"bad\.(json|yaml): supports/0/normal: roller"):
        tio.load(path)


def test_structure_errors_of_sections_map_to_their_group() -> None:
    doc = _cross_doc()
    doc["sections"] = _sec({"radius": 1.0}, {"radius": 1.0})
    assert document.document_path(("sections", 1), doc) == "sections/bars"
    assert document.document_path(("sections", 2), doc) == "sections/strings"
    assert document.document_path(("sections",), doc) == "sections"
    assert document.document_path(("sections", 1), _cross_doc()) == ""


# --------------------------------------------------------------- old files
@pytest.mark.parametrize("path", sorted(DATA.glob("*.json")) + sorted(EXAMPLES.glob("*.*")),
                         ids=lambda p: p.name)
def test_files_written_before_the_new_keys_load_and_write_the_same(path: Path) -> None:
    s, meta = tio.load(path, with_metadata=True)
    assert s.sections is None and s.rollers == ()
    if path.parent == EXAMPLES:  # written by tenseg.save: written again byte for byte
        fmt = "json" if path.suffix == ".json" else "yaml"
        assert tio.dumps(s, fmt, metadata=meta) == path.read_text("utf-8")


def test_no_new_keys_without_sections_or_rollers() -> None:
    s = prism_tower(2).with_supports([(0, "xyz"), (1, "z")]).with_materials(STEEL)
    doc = tio.to_dict(s)
    assert "sections" not in doc
    assert all(isinstance(e, list) for e in doc["supports"])


# ------------------------------------------------------------------ MATLAB
@pytest.mark.parametrize("make, text", [
    (rollers_3d, "cannot express oblique supports: node\\(s\\) 1, 2"),
    (rollers_2d, "cannot express oblique supports: node\\(s\\) 2"),
    (steel_prism, "no variable for cross-sections"),
])
def test_matlab_refuses_what_it_cannot_express(tmp_path: Path, make: Callable[[], Structure],
                                               text: str) -> None:
    s = make()
    with pytest.raises(FileFormatError, match=text):
        tio.to_matlab_dict(s)
    with pytest.raises(FileFormatError, match=text):
        tio.dumps(s, "matlab-json")
    target = tmp_path / "s.mat"
    with pytest.raises(FileFormatError, match=text):
        tio.save(s, target)
    assert not target.exists() and list(tmp_path.iterdir()) == []
    # the fix the message names works
    plain = s.replace(rollers=(), sections=None)
    assert tio.from_matlab_dict(tio.to_matlab_dict(plain, dense=True)).n_nodes == s.n_nodes


def test_file_format_page_examples_load() -> None:
    import re

    text = (Path(__file__).parent.parent / "docs" / "file-format.md").read_text("utf-8")
    blocks = re.findall(r"```json\n(.*?)```", text, re.S)
    assert len(blocks) >= 2
    s = tio.loads(blocks[-1])  # the sections and rollers example
    assert s.sections is not None and [r.node for r in s.rollers] == [1, 2]
    assert np.all(np.isfinite(s.member_properties.stiffness))
    assert [tio.loads(b).dim for b in blocks[:-1]]
