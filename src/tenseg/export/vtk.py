r"""The structure as VTK XML PolyData (``.vtp``), for ParaView and other VTK readers.

The file is the XML PolyData format of the VTK file-format specification
(``<VTKFile type="PolyData" version="1.0">``), written as ASCII:

* **Points**: the nodes, three coordinates each (a planar structure gets
  ``z = 0``);
* **Lines**: one two-point cell per member, bars first (the member order of
  :class:`~tenseg.Structure`), from node i to node j;
* **CellData** (one value per member): ``member`` (index), ``kind`` (0 bar,
  1 string), ``length_m``, and, where the structure's elastic law
  (:attr:`~tenseg.Structure.member_properties`) knows them for every member,
  ``force_density_N_per_m`` (:math:`\sigma`, tension positive), ``force_N``
  (:math:`\sigma\|\mathbf m\|`), ``stiffness_N_per_m``, ``rest_length_m``,
  ``area_m2`` and ``mass_kg``;
* **PointData** (one value per node): ``node`` (index), ``fixed`` (the
  number of fixed directions: 0 free, 3 pinned in space), ``fixed_xyz``
  (three 0/1 flags of the axis supports) and, with loads, ``load_N`` (a
  3-vector).

In ParaView: open the file, colour by ``force_N`` (cell data) and apply the
*Tube* filter for rods of visible thickness.
"""

from __future__ import annotations

import os
from xml.sax.saxutils import quoteattr

import numpy as np

from ..errors import StructureError
from ..structure import Structure, as_structure

__all__ = ["to_vtk", "write_vtk"]


def _text(values: np.ndarray) -> str:
    """Numbers separated by spaces: floats as repr (exact round trip), integers as such."""
    flat = np.ravel(values)
    if flat.dtype.kind in "iub":
        return " ".join(map(str, flat.astype(np.int64).tolist()))
    return " ".join(map(repr, flat.astype(float).tolist()))


def _array(name: str, values: np.ndarray, kind: str, components: int = 1,
           indent: str = "        ") -> str:
    comps = f' NumberOfComponents="{components}"' if components > 1 else ""
    return (f'{indent}<DataArray type="{kind}" Name={quoteattr(name)}{comps} format="ascii">\n'
            f"{indent}  {_text(values)}\n{indent}</DataArray>")


def to_vtk(structure: Structure) -> str:
    """The structure as the text of a VTK XML PolyData file (see the module notes).

    Parameters
    ----------
    structure : Structure

    Returns
    -------
    str
        The XML document, ``n`` points and ``m`` line cells.

    Examples
    --------
    >>> import xml.etree.ElementTree as ET
    >>> from tenseg.topologies import regular_prism
    >>> piece = ET.fromstring(to_vtk(regular_prism(3))).find("PolyData/Piece")
    >>> piece.get("NumberOfPoints"), piece.get("NumberOfLines")
    ('6', '12')
    """
    s = as_structure(structure)
    n, m, kb = s.n_nodes, s.n_members, s.n_bars
    points = np.zeros((n, 3))
    points[:, : s.dim] = s.nodes.T
    with np.errstate(over="ignore", invalid="ignore"):
        lengths = s.lengths
    for what, values in (("node coordinates", points), ("member lengths", lengths)):
        # a reader would load "inf" or "nan" and draw nothing meaningful
        if not np.isfinite(values).all():
            raise StructureError(f"the {what} of the VTK file would not all be finite numbers; "
                                 "express the structure in other units")
    props = s.member_properties
    cells = [_array("member", np.arange(m), "Int32"),
             _array("kind", (np.arange(m) >= kb).astype(np.uint8), "UInt8"),
             _array("length_m", lengths, "Float64")]
    sigma = props.force_density
    with np.errstate(over="ignore", invalid="ignore"):
        force = sigma * lengths  # an overflow is left out with the unknown arrays below
    optional = (("force_density_N_per_m", sigma), ("force_N", force),
                ("stiffness_N_per_m", props.stiffness), ("rest_length_m", props.rest_length),
                ("area_m2", props.area), ("mass_kg", props.mass))
    # only arrays known for every member: a partly known one would colour by NaN
    cells += [_array(name, a, "Float64") for name, a in optional if m and np.isfinite(a).all()]
    fixed = s.supports.astype(np.uint8)
    flags = np.zeros((n, 3), dtype=np.uint8)
    flags[:, : s.dim] = fixed.T
    count = fixed.sum(axis=0).astype(np.uint8)
    for roller in s.rollers:
        count[roller.node] = max(int(count[roller.node]), int(roller.fixed.shape[0]))
    point_data = [_array("node", np.arange(n), "Int32"), _array("fixed", count, "UInt8"),
                  _array("fixed_xyz", flags, "UInt8", 3)]
    if s.loads is not None:
        load = np.zeros((n, 3))
        load[:, : s.dim] = s.loads.T
        point_data.append(_array("load_N", load, "Float64", 3))
    out = [
        '<?xml version="1.0"?>',
        '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
        'header_type="UInt64">',
        "  <PolyData>",
        f'    <Piece NumberOfPoints="{n}" NumberOfVerts="0" NumberOfLines="{m}" '
        'NumberOfStrips="0" NumberOfPolys="0">',
        "      <PointData>", *point_data, "      </PointData>",
        "      <CellData>", *cells, "      </CellData>",
        "      <Points>", _array("Points", points, "Float64", 3, "        "), "      </Points>",
        "      <Lines>",
        _array("connectivity", s.members, "Int64"),
        _array("offsets", 2 * np.arange(1, m + 1), "Int64"),
        "      </Lines>",
        "    </Piece>",
        "  </PolyData>",
        "</VTKFile>",
    ]
    return "\n".join(out) + "\n"


def write_vtk(structure: Structure, path: str | os.PathLike[str]) -> None:
    """Write :func:`to_vtk` of the structure to ``path`` (atomically; ``.vtp`` by convention).

    Raises
    ------
    tenseg.errors.OutputError
        When the file cannot be written.
    """
    from ..io.atomic import atomic_write

    atomic_write(path, to_vtk(structure).encode())
