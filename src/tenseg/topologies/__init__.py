"""Generators of the book's structures; each returns a :class:`~tenseg.Structure`.

Every generator is registered (see :mod:`tenseg.topologies.registry`) under the
name the command line uses: ``tenseg generate --list`` shows them all.  Importing
this package imports every generator module, which is what registers them.

No module here has the name of a function this package exports: the T-Bar,
D-Bar, column and plate generators live in :mod:`tenseg.topologies.tbars`,
:mod:`~tenseg.topologies.dbars`, :mod:`~tenseg.topologies.columns` and
:mod:`~tenseg.topologies.plates`, so that ``tenseg.topologies.tbar`` is the
function and ``import tenseg.topologies.tbars`` gives the module and its notes.
"""

from .columns import column as column
from .columns import column_optimal_units as column_optimal_units
from .dbars import dbar as dbar
from .formfound import geiger_dome as geiger_dome
from .formfound import tensegrity_grid as tensegrity_grid
from .geometry import find_nodes_on_strings as find_nodes_on_strings
from .geometry import merge as merge
from .geometry import merge_coincident_nodes as merge_coincident_nodes
from .geometry import mirror as mirror
from .geometry import rotate as rotate
from .geometry import rotation_matrix as rotation_matrix
from .geometry import split_string_at_node as split_string_at_node
from .geometry import translate as translate
from .michell import michell_angles as michell_angles
from .michell import michell_forces as michell_forces
from .michell import michell_node_index as michell_node_index
from .michell import michell_parameters as michell_parameters
from .michell import michell_topology as michell_topology
from .planar import planar_cross as planar_cross
from .planar import simple_planar as simple_planar
from .plates import PlateOffset as PlateOffset
from .plates import hexagonal_lattice as hexagonal_lattice
from .plates import plate as plate
from .plates import plate_offset as plate_offset
from .plates import plate_units as plate_units
from .prism import PrismForceDensities as PrismForceDensities
from .prism import loaded_prism as loaded_prism
from .prism import prism_force_densities as prism_force_densities
from .prism import prism_twist as prism_twist
from .prism import regular_prism as regular_prism
from .registry import GENERATORS as GENERATORS
from .registry import Generator as Generator
from .registry import Param as Param
from .registry import build as build
from .registry import register as register
from .selfsimilar import box as box
from .selfsimilar import box_optimal_units as box_optimal_units
from .selfsimilar import c4t16 as c4t16
from .selfsimilar import deployable_column as deployable_column
from .selfsimilar import uss_box as uss_box
from .selfsimilar import uss_dbar as uss_dbar
from .selfsimilar import uss_tbar as uss_tbar
from .small import class1_prism as class1_prism
from .small import clothesline as clothesline
from .small import clothesline_pole_angle as clothesline_pole_angle
from .small import pinned_rod as pinned_rod
from .small import six_bar_ball as six_bar_ball
from .small import two_bar_unit as two_bar_unit
from .snelson import snelson_tower as snelson_tower
from .snelson import snelson_tower_geometry as snelson_tower_geometry
from .spheres import sphere_parameters as sphere_parameters
from .spheres import tensegrity_sphere as tensegrity_sphere
from .tbars import DEFAULT_ALPHA as DEFAULT_ALPHA
from .tbars import TBarUnitForces as TBarUnitForces
from .tbars import constant_width_angles as constant_width_angles
from .tbars import tbar as tbar
from .tbars import tbar_constant_width as tbar_constant_width
from .tbars import tbar_unit_forces as tbar_unit_forces
from .tower import prism_tower as prism_tower
