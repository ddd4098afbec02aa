"""Exports for other tools (tenseg.export): CSV tables and VTK XML PolyData, read back.

Every number is compared exactly with the structure's own (``repr`` gives the
shortest text of a double, so the text reads back as the same double).
"""

from __future__ import annotations

import csv
import io
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from tenseg.errors import OutputError, StructureError
from tenseg.export import member_table, table_paths, to_csv, to_vtk, write_csv, write_vtk
from tenseg.materials import STEEL
from tenseg.sections import CrossSection
from tenseg.supports import Roller
from tenseg.topologies import planar_cross, regular_prism


def _rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def _floats(rows: list[dict[str, str]], key: str) -> np.ndarray:
    return np.array([float(r[key]) if r[key] else np.nan for r in rows])


def _sized_prism():
    """The prism with steel sections: stiffness E A / l0, mass rho A l, rest lengths (2.7)."""
    return regular_prism(3).with_materials(STEEL).with_sections(
        bars=CrossSection(0.01), strings=CrossSection(0.002))


# ------------------------------------------------------------------ CSV
def test_members_table_has_the_structures_numbers():
    s = regular_prism(3)
    rows = _rows(to_csv(s))
    assert len(rows) == s.n_members
    assert [r["kind"] for r in rows] == ["bar"] * 3 + ["string"] * 9
    assert [r["name"] for r in rows] == [*s.bar_names, *s.string_names]
    assert [(int(r["node_i"]), int(r["node_j"])) for r in rows] == [tuple(p) for p in
                                                                    s.members.tolist()]
    assert rows[0]["node_i_name"] == s.node_names[s.bars[0, 0]]
    np.testing.assert_array_equal(_floats(rows, "length_m"), s.lengths)
    np.testing.assert_array_equal(_floats(rows, "force_density_N_per_m"), s.force_density)
    np.testing.assert_array_equal(_floats(rows, "force_N"), s.member_forces)
    # bars push, strings pull (the self-stress of (3.49))
    assert (_floats(rows, "force_N")[:3] < 0).all() and (_floats(rows, "force_N")[3:] > 0).all()
    # no stiffness given: the cells are empty, and there is no area or mass column
    assert all(r["stiffness_N_per_m"] == "" and r["rest_length_m"] == "" for r in rows)
    assert "area_m2" not in rows[0] and "mass_kg" not in rows[0]


def test_members_table_with_sections_gives_the_elastic_law():
    s = _sized_prism()
    rows = _rows(to_csv(s))
    props = s.member_properties
    for key, values in (("stiffness_N_per_m", props.stiffness), ("rest_length_m",
                        props.rest_length), ("area_m2", props.area), ("mass_kg", props.mass)):
        np.testing.assert_array_equal(_floats(rows, key), values)
    area = _floats(rows, "area_m2")
    np.testing.assert_allclose(area[:3], np.pi * 0.01**2, rtol=1e-15)
    np.testing.assert_allclose(_floats(rows, "mass_kg"), STEEL.density * area * s.lengths,
                               rtol=1e-15)
    # (2.7): the strings' rest lengths are shorter than their lengths by gamma / kappa
    l0, k = _floats(rows, "rest_length_m")[3:], _floats(rows, "stiffness_N_per_m")[3:]
    np.testing.assert_allclose(l0, s.string_lengths * (1 - s.gamma / k), rtol=1e-14)


def test_nodes_table_coordinates_supports_loads_and_masses():
    s = _sized_prism().with_supports([(0, "xyz"), (2, "z"), Roller.plane(4, [1.0, 1.0, 0.0])])
    W = np.zeros((3, 6))
    W[2, 3:] = -1.5
    s = s.with_loads(W)
    rows = _rows(to_csv(s, "nodes"))
    assert len(rows) == 6 and list(rows[0])[:5] == ["index", "name", "x_m", "y_m", "z_m"]
    for c, axis in enumerate("xyz"):
        np.testing.assert_array_equal(_floats(rows, f"{axis}_m"), s.nodes[c])
        assert [int(r[f"fixed_{axis}"]) for r in rows] == s.supports[c].astype(int).tolist()
        np.testing.assert_array_equal(_floats(rows, f"load_{axis}_N"), W[c])
    assert json.loads(rows[4]["roller_fixed"]) == s.rollers[0].fixed.tolist()
    assert rows[0]["roller_fixed"] == ""
    # lumped masses: half of each member at its nodes, summing to the total mass
    mass = _floats(rows, "mass_kg")
    assert mass.sum() == pytest.approx(s.total_mass, rel=1e-14)
    assert mass[0] == pytest.approx(0.5 * s.member_properties.mass[
        (s.members == 0).any(axis=1)].sum(), rel=1e-14)


def test_planar_tables_have_two_coordinates():
    s = planar_cross()
    rows = _rows(to_csv(s, "nodes"))
    assert "z_m" not in rows[0] and "fixed_z" not in rows[0]
    assert [name for name, _ in member_table(s)][:3] == ["index", "name", "kind"]


def test_write_csv_both_tables_and_one(tmp_path):
    s = regular_prism(3)
    target = tmp_path / "prism.csv"
    written = write_csv(s, target)
    assert written == list(table_paths(target))
    assert written[0].endswith("prism.members.csv") and written[1].endswith("prism.nodes.csv")
    assert (tmp_path / "prism.members.csv").read_text() == to_csv(s, "members")
    assert (tmp_path / "prism.nodes.csv").read_text() == to_csv(s, "nodes")
    assert not target.exists()
    one = tmp_path / "nodes only.csv"
    assert write_csv(s, one, table="nodes") == [str(one)]
    assert one.read_text() == to_csv(s, "nodes")
    assert table_paths("a/b") == ("a/b.members.csv", "a/b.nodes.csv")


def test_csv_bad_input():
    with pytest.raises(StructureError, match="table must be one of 'members', 'nodes'"):
        to_csv(regular_prism(3), "bars")
    with pytest.raises(StructureError, match="expected a tenseg Structure"):
        to_csv("prism.json")


def test_write_csv_needs_a_file_name(tmp_path):
    with pytest.raises(OutputError, match="has no file name"):
        write_csv(regular_prism(3), str(tmp_path) + "/.csv")
    assert not list(tmp_path.iterdir())


# ------------------------------------------------------------------ VTK
def _piece(text: str) -> ET.Element:
    root = ET.fromstring(text)
    assert root.tag == "VTKFile" and root.get("type") == "PolyData"
    piece = root.find("PolyData/Piece")
    assert piece is not None
    return piece


def _arrays(piece: ET.Element, where: str) -> dict[str, ET.Element]:
    parent = piece.find(where)
    assert parent is not None, where
    return {str(a.get("Name")): a for a in parent.findall("DataArray")}


def _data(piece: ET.Element, where: str, name: str) -> np.ndarray:
    a = _arrays(piece, where)[name]
    values = np.array((a.text or "").split(), dtype=float)
    comps = int(a.get("NumberOfComponents", "1"))
    return values.reshape(-1, comps) if comps > 1 else values


def _names(piece: ET.Element, where: str) -> set[str]:
    return set(_arrays(piece, where))


def test_vtk_polydata_reads_back():
    s = _sized_prism().with_supports([(0, "xyz"), (2, "z")])
    piece = _piece(to_vtk(s))
    assert (piece.get("NumberOfPoints"), piece.get("NumberOfLines")) == ("6", "12")
    np.testing.assert_array_equal(_data(piece, "Points", "Points"), s.nodes.T)
    conn = _data(piece, "Lines", "connectivity").astype(int)
    np.testing.assert_array_equal(conn.reshape(-1, 2), s.members)
    np.testing.assert_array_equal(_data(piece, "Lines", "offsets"), 2 * np.arange(1, 13))
    np.testing.assert_array_equal(_data(piece, "CellData", "kind"), [0] * 3 + [1] * 9)
    np.testing.assert_array_equal(_data(piece, "CellData", "force_N"), s.member_forces)
    np.testing.assert_array_equal(_data(piece, "CellData", "stiffness_N_per_m"),
                                  s.member_properties.stiffness)
    np.testing.assert_array_equal(_data(piece, "CellData", "length_m"), s.lengths)
    np.testing.assert_array_equal(_data(piece, "PointData", "fixed"), [3, 0, 1, 0, 0, 0])
    np.testing.assert_array_equal(_data(piece, "PointData", "fixed_xyz"), s.supports.T)
    assert "load_N" not in _names(piece, "PointData")


def test_vtk_omits_unknown_arrays_and_pads_the_plane(tmp_path):
    s = planar_cross()
    W = np.zeros((2, 4))
    W[1, 0] = -2.0
    s = s.with_loads(W)
    path = tmp_path / "cross.vtp"
    write_vtk(s, path)
    piece = _piece(path.read_text())
    points = _data(piece, "Points", "Points")
    assert points.shape == (4, 3) and (points[:, 2] == 0).all()
    np.testing.assert_array_equal(points[:, :2], s.nodes.T)
    np.testing.assert_array_equal(_data(piece, "PointData", "load_N")[:, :2], W.T)
    cells = _names(piece, "CellData")
    assert {"member", "kind", "length_m", "force_N", "force_density_N_per_m"} <= cells
    # no stiffness, rest length, area or mass in the structure: no array of NaN
    assert not cells & {"stiffness_N_per_m", "rest_length_m", "area_m2", "mass_kg"}
