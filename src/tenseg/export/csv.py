r"""Member and node tables as CSV, for spreadsheets and data-frame tools.

Two tables describe a structure:

* **members**, one row per member, bars first (the order of every per-member
  array of :class:`~tenseg.Structure`): ``index, name, kind, node_i, node_j,
  node_i_name, node_j_name, length_m, force_density_N_per_m, force_N,
  stiffness_N_per_m, rest_length_m`` and, when some member has a
  cross-section or a mass, ``area_m2`` and ``mass_kg``.  The member runs from
  ``node_i`` to ``node_j`` (its vector is :math:`\mathbf n_j - \mathbf n_i`,
  Sec. 2.1); the force density :math:`\sigma` is positive in tension and the
  force is :math:`\sigma\,\|\mathbf m\|` (Sec. 2.2); stiffness, rest length,
  area and mass are those of the structure's elastic law (2.6)-(2.7)
  (:attr:`~tenseg.Structure.member_properties`).
* **nodes**, one row per node: ``index, name, x_m, y_m[, z_m]``, one
  ``fixed_x, fixed_y[, fixed_z]`` flag (0 or 1) per axis, ``roller_fixed``
  (the oblique fixed directions of a roller, as a JSON list of rows) when the
  structure has rollers, ``load_x_N, ...`` when it has loads, and
  ``mass_kg`` when the member masses are known: the lumped mass of the node,
  half the mass of every member that meets it
  (:func:`tenseg.lumped_node_masses`).

Numbers are written with Python's ``repr`` (the shortest text that reads
back as the same double); a value the structure does not know (a stiffness
never given, say) is an empty cell.  Indices are 0-based; units are in the
column names.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import OutputError
from ..structure import Structure, as_structure
from ..validation import check_choice

__all__ = ["TABLES", "member_table", "node_table", "table_paths", "to_csv", "write_csv"]

#: The tables :func:`to_csv` writes.
TABLES = ("members", "nodes")

_AXES = "xyz"

Column = tuple[str, list[Any]]


def _numbers(values: np.ndarray) -> list[Any]:
    """Floats as their repr, unknown (non-finite) values as empty cells."""
    return [repr(v) if v == v and abs(v) != float("inf") else "" for v in values.tolist()]


def _names(names: Sequence[str] | None, count: int) -> list[str]:
    return [""] * count if names is None else list(names)


def member_table(structure: Structure) -> list[Column]:
    """The members table as ``(column name, values)`` pairs, one value per member.

    Parameters
    ----------
    structure : Structure

    Returns
    -------
    list of (str, list)
        Columns in order; numbers are text (``repr``), unknown values ``""``.
    """
    s = as_structure(structure)
    props = s.member_properties
    kb, m = s.n_bars, s.n_members
    members = s.members
    node_names = _names(s.node_names, s.n_nodes)
    names = _names(s.bar_names, kb) + _names(s.string_names, s.n_strings)
    cols: list[Column] = [
        ("index", list(range(m))),
        ("name", names),
        ("kind", ["bar"] * kb + ["string"] * s.n_strings),
        ("node_i", members[:, 0].tolist()),
        ("node_j", members[:, 1].tolist()),
        ("node_i_name", [node_names[i] for i in members[:, 0].tolist()]),
        ("node_j_name", [node_names[j] for j in members[:, 1].tolist()]),
        ("length_m", _numbers(s.lengths)),
        ("force_density_N_per_m", _numbers(props.force_density)),
        ("force_N", _numbers(props.force_density * s.lengths)),
        ("stiffness_N_per_m", _numbers(props.stiffness)),
        ("rest_length_m", _numbers(props.rest_length)),
    ]
    if np.isfinite(props.area).any():
        cols.append(("area_m2", _numbers(props.area)))
    if np.isfinite(props.mass).any():
        cols.append(("mass_kg", _numbers(props.mass)))
    return cols


def node_table(structure: Structure) -> list[Column]:
    """The nodes table as ``(column name, values)`` pairs, one value per node.

    See the module notes for the columns.
    """
    s = as_structure(structure)
    d, n = s.dim, s.n_nodes
    cols: list[Column] = [("index", list(range(n))), ("name", _names(s.node_names, n))]
    cols += [(f"{_AXES[c]}_m", _numbers(s.nodes[c])) for c in range(d)]
    fixed = s.supports.astype(int)
    cols += [(f"fixed_{_AXES[c]}", fixed[c].tolist()) for c in range(d)]
    if s.rollers:
        oblique = [""] * n
        for roller in s.rollers:
            oblique[roller.node] = json.dumps(roller.fixed.tolist())
        cols.append(("roller_fixed", oblique))
    if s.loads is not None:
        cols += [(f"load_{_AXES[c]}_N", _numbers(s.loads[c])) for c in range(d)]
    mass = s.member_properties.mass
    if np.isfinite(mass).all():
        from ..members import lumped_node_masses

        cols.append(("mass_kg", _numbers(lumped_node_masses(s, mass))))
    return cols


def _render(cols: list[Column]) -> str:
    buf = io.StringIO()
    # "\n" line ends: the same bytes on every platform (the csv module's default is \r\n)
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([name for name, _ in cols])
    writer.writerows(zip(*(values for _, values in cols), strict=True))
    return buf.getvalue()


def to_csv(structure: Structure, table: str = "members") -> str:
    """One table of the structure as CSV text (see the module notes).

    Parameters
    ----------
    structure : Structure
    table : {"members", "nodes"}

    Returns
    -------
    str
        A header line with the units in the column names, then one line per
        member or node.

    Examples
    --------
    >>> from tenseg.topologies import regular_prism
    >>> print(to_csv(regular_prism(3)).splitlines()[0])
    index,name,kind,node_i,node_j,node_i_name,node_j_name,length_m,force_density_N_per_m,\
force_N,stiffness_N_per_m,rest_length_m
    """
    table = check_choice("table", table, TABLES)
    return _render(member_table(structure) if table == "members" else node_table(structure))


def table_paths(path: str | os.PathLike[str]) -> tuple[str, str]:
    """The two files that ``write_csv(structure, path)`` writes: ``<stem>.members.csv``
    and ``<stem>.nodes.csv``, where ``<stem>`` is ``path`` without a ``.csv`` ending.

    >>> table_paths("out/prism.csv")
    ('out/prism.members.csv', 'out/prism.nodes.csv')
    """
    text = os.fspath(path)
    stem = text[:-4] if text.lower().endswith(".csv") else text
    return f"{stem}.members.csv", f"{stem}.nodes.csv"


def write_csv(structure: Structure, path: str | os.PathLike[str], *,
              table: str | None = None) -> list[str]:
    """Write the members and nodes tables as CSV files.

    Parameters
    ----------
    structure : Structure
    path : path
        With ``table=None`` (both tables), the files written are
        :func:`table_paths` of ``path``: ``prism.csv`` gives
        ``prism.members.csv`` and ``prism.nodes.csv``.  With ``table`` given,
        that one table is written to ``path`` itself.
    table : {"members", "nodes"}, optional

    Returns
    -------
    list of str
        The paths written.

    Raises
    ------
    tenseg.errors.OutputError
        When a file cannot be written (each is written atomically, through
        :func:`tenseg.io.atomic.atomic_write`).
    """
    from ..io.atomic import atomic_write

    s = as_structure(structure)
    if table is not None:
        text = to_csv(s, table)
        atomic_write(path, text.encode())
        return [os.fspath(path)]
    members, nodes = table_paths(path)
    if os.path.basename(os.fspath(path)).lower() in ("", ".csv"):
        raise OutputError(f"cannot write {os.fspath(path)}: it has no file name; give one such "
                          "as prism.csv", path=os.fspath(path))
    texts = [to_csv(s, "members"), to_csv(s, "nodes")]
    for target, text in zip((members, nodes), texts, strict=True):
        atomic_write(target, text.encode())
    return [members, nodes]
