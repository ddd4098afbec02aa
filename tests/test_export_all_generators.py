"""Every built-in generator exported as ``tenseg export`` does, and loaded by its target.

Each generator of :data:`tenseg.topologies.GENERATORS` (default parameters:
the largest has 95 nodes, so no size is reduced), completed by the default
member model (:data:`tenseg.member_model.DEFAULT_MEMBERS`, as ``tenseg
export`` applies it), is written through :func:`tenseg.cli.export.run_export`
(the command's logic) as MJCF, VTK PolyData and CSV, and read back:

* the MJCF by MuJoCo's loader (``mujoco.MjModel.from_xml_path``; skipped with
  a reason where MuJoCo is not installed), stepped 20 times from the keyframe
  ``equilibrium``: the state stays finite and the nodes stay where they were
  (to 1e-3 of the structure's size), with a positive time step and positive
  definite inertias; class-k structures (several bars at a node) are exported
  with one ``connect`` constraint per extra bar end (issue 18: "exports that
  run");
* the VTK file by ``xml.etree``: one point per node, one line cell per member,
  every data array of the right length and finite;
* the CSV tables by the ``csv`` module: one row per member and per node,
  every number finite.
"""

from __future__ import annotations

import csv
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tenseg.cli.export import run_export
from tenseg.member_model import DEFAULT_MEMBERS
from tenseg.structure import Structure
from tenseg.topologies import GENERATORS

NAMES = sorted(GENERATORS)
_BUILT: dict[str, Structure] = {}


def _structure(name: str) -> Structure:
    """The generator's structure with the default members (what tenseg export writes)."""
    if name not in _BUILT:
        _BUILT[name] = DEFAULT_MEMBERS.apply(GENERATORS[name]()).structure
    return _BUILT[name]


def _export(name: str, path: Path) -> list[str]:
    return run_export(name, [], str(path), progress=False)


def test_every_generator_is_covered():
    assert len(NAMES) >= 20
    # the largest default structure: small enough to export every one in a few seconds
    assert max(_structure(n).n_nodes for n in ("deployable-column", "plate")) < 200


@pytest.fixture(scope="module")
def mujoco() -> Any:
    return pytest.importorskip("mujoco", reason="MuJoCo is not installed (pip install "
                               "tenseg[mujoco]): the MJCF exports are not loaded")


@pytest.mark.parametrize("name", NAMES)
def test_mjcf_loads_and_steps_in_mujoco(name, tmp_path, mujoco):
    s = _structure(name)
    path = tmp_path / f"{name}.xml"
    assert _export(name, path) == [str(path)]
    model = mujoco.MjModel.from_xml_path(str(path))
    assert 1e-15 <= model.opt.timestep <= 1e-3
    moving = model.body_dofnum[1:] > 0
    assert (model.body_mass[1:][moving] >= 1e-12).all()
    assert (model.body_inertia[1:][moving] >= 1e-12 * 0.99).all()  # principal moments
    # class k: one connect constraint per bar end beyond the first at a node
    extra = int(np.maximum(s.bars_per_node - 1, 0).sum())
    assert model.neq == extra
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("equilibrium").id)
    mujoco.mj_forward(model, data)
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"n{i}") for i in range(s.n_nodes)]
    assert min(ids) >= 0
    start = data.site_xpos[ids].copy()
    np.testing.assert_allclose(start.T[: s.dim], s.nodes, atol=1e-9 * _size(s))
    mujoco.mj_step(model, data, 20)
    assert np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()
    assert np.abs(data.site_xpos[ids] - start).max() <= 1e-3 * _size(s)


def _size(s: Structure) -> float:
    return float(np.ptp(s.nodes, axis=1).max())


def _floats(text: str | None) -> np.ndarray:
    return np.array(str(text).split(), dtype=float)


@pytest.mark.parametrize("name", NAMES)
def test_vtk_parses_with_a_point_per_node_and_a_cell_per_member(name, tmp_path):
    s = _structure(name)
    path = tmp_path / f"{name}.vtp"
    _export(name, path)
    piece = ET.parse(path).getroot().find("PolyData/Piece")
    assert piece is not None
    n, m = s.n_nodes, s.n_members
    assert (piece.get("NumberOfPoints"), piece.get("NumberOfLines")) == (str(n), str(m))
    points = piece.find("Points/DataArray")
    assert points is not None
    np.testing.assert_array_equal(_floats(points.text).reshape(n, 3)[:, : s.dim], s.nodes.T)
    lines = {a.get("Name"): _floats(a.text) for a in piece.iterfind("Lines/DataArray")}
    np.testing.assert_array_equal(lines["connectivity"].reshape(m, 2), s.members)
    np.testing.assert_array_equal(lines["offsets"], 2 * np.arange(1, m + 1))
    for part, count in (("PointData", n), ("CellData", m)):
        arrays = list(piece.iterfind(f"{part}/DataArray"))
        assert arrays
        for a in arrays:
            values = _floats(a.text)
            assert values.size == count * int(a.get("NumberOfComponents", "1")), a.get("Name")
            assert np.isfinite(values).all(), a.get("Name")
    cells = {a.get("Name") for a in piece.iterfind("CellData/DataArray")}
    # the default members give every member its force, stiffness, rest length and mass
    assert {"force_N", "stiffness_N_per_m", "rest_length_m", "mass_kg"} <= cells


@pytest.mark.parametrize("name", NAMES)
def test_csv_tables_have_a_row_per_member_and_per_node(name, tmp_path):
    s = _structure(name)
    members, nodes = _export(name, tmp_path / f"{name}.csv")
    for path, count in ((members, s.n_members), (nodes, s.n_nodes)):
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
        assert len(rows) == count
        for column in rows[0]:
            if column.endswith(("_m", "_N", "_kg", "_m2", "_N_per_m")):
                values = np.array([r[column] for r in rows], dtype=float)
                assert np.isfinite(values).all(), (path, column)
    with open(members, newline="") as fh:
        first = next(csv.DictReader(fh))
    assert first["stiffness_N_per_m"] and first["rest_length_m"] and first["mass_kg"]
