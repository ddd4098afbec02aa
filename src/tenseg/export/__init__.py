"""Exports of a structure for other tools: CSV tables, VTK PolyData, MuJoCo MJCF.

* :func:`to_csv` / :func:`write_csv`: the members table (kind, nodes,
  length, force density, force, stiffness, rest length, area, mass) and the
  nodes table (coordinates, supports, loads, lumped masses), units in the
  column names (:mod:`tenseg.export.csv`);
* :func:`to_vtk` / :func:`write_vtk`: VTK XML PolyData (``.vtp``) for
  ParaView: nodes as points, members as lines with their forces as cell data
  (:mod:`tenseg.export.vtk`);
* :func:`to_mjcf` / :func:`write_mjcf`: a MuJoCo model, bars as rigid rods
  with free or supported joints, strings as spatial tendons that pull only
  (a dead-band spring, or actuators whose controls are the rest lengths)
  (:mod:`tenseg.export.mjcf`).

The command line is ``tenseg export TARGET -o FILE`` (:mod:`tenseg.cli.export`).
"""

from .csv import member_table as member_table
from .csv import node_table as node_table
from .csv import table_paths as table_paths
from .csv import to_csv as to_csv
from .csv import write_csv as write_csv
from .mjcf import to_mjcf as to_mjcf
from .mjcf import write_mjcf as write_mjcf
from .vtk import to_vtk as to_vtk
from .vtk import write_vtk as write_vtk

__all__ = ["member_table", "node_table", "table_paths", "to_csv", "to_mjcf", "to_vtk",
           "write_csv", "write_mjcf", "write_vtk"]
