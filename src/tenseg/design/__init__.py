"""Closed-form optimal design of tensegrity structures (Chapter 3).

Pure functions: numbers in, numbers out, validated, each named after what it
computes with the book's equation number in its docstring.  The generators
of :mod:`tenseg.topologies` call them; nothing here builds a structure.
One module per family: :mod:`~tenseg.design.prism` (Secs. 3.6, 3.9),
:mod:`~tenseg.design.column` (Sec. 3.7), :mod:`~tenseg.design.tbar`
(Sec. 3.2), :mod:`~tenseg.design.dbar` (Sec. 3.3),
:mod:`~tenseg.design.selfsimilar` (Secs. 3.1, 3.4) and
:mod:`~tenseg.design.plate` (Sec. 3.8).
"""

from .column import column_optimal_units as column_optimal_units
from .complexity import ComplexityCurve as ComplexityCurve
from .complexity import optimal_complexity as optimal_complexity
from .dbar import DBarUnitForces as DBarUnitForces
from .dbar import DBarUnitLengths as DBarUnitLengths
from .dbar import dbar_bar_force_ratio as dbar_bar_force_ratio
from .dbar import dbar_unit_forces as dbar_unit_forces
from .dbar import dbar_unit_lengths as dbar_unit_lengths
from .plate import PlateOffset as PlateOffset
from .plate import hexagonal_plate_units as hexagonal_plate_units
from .plate import plate_offset as plate_offset
from .prism import PrismForceDensities as PrismForceDensities
from .prism import prism_admissible_twist as prism_admissible_twist
from .prism import prism_force_densities as prism_force_densities
from .prism import prism_twist as prism_twist
from .result import DesignResult as DesignResult
from .result import MemberGroup as MemberGroup
from .selfsimilar import BoxUnitForces as BoxUnitForces
from .selfsimilar import C4T16Forces as C4T16Forces
from .selfsimilar import box_optimal_units as box_optimal_units
from .selfsimilar import box_unit_forces as box_unit_forces
from .selfsimilar import c4t16_forces as c4t16_forces
from .selfsimilar import uss_unit_angle as uss_unit_angle
from .sizing import SizingResult as SizingResult
from .sizing import bar_mass_buckling as bar_mass_buckling
from .sizing import bar_mass_yield as bar_mass_yield
from .sizing import bar_radius_buckling as bar_radius_buckling
from .sizing import hollow_bar_mass as hollow_bar_mass
from .sizing import size_members as size_members
from .sizing import string_mass as string_mass
from .tbar import TBarUnitForces as TBarUnitForces
from .tbar import TBarUnitLengths as TBarUnitLengths
from .tbar import constant_width_angles as constant_width_angles
from .tbar import tbar_unit_forces as tbar_unit_forces
from .tbar import tbar_unit_lengths as tbar_unit_lengths
from .verification import DesignCheck as DesignCheck
from .verification import register_check as register_check
from .verification import verify_design as verify_design

__all__ = [
    "BoxUnitForces",
    "C4T16Forces",
    "ComplexityCurve",
    "DBarUnitForces",
    "DBarUnitLengths",
    "DesignCheck",
    "DesignResult",
    "MemberGroup",
    "PlateOffset",
    "PrismForceDensities",
    "SizingResult",
    "TBarUnitForces",
    "TBarUnitLengths",
    "bar_mass_buckling",
    "bar_mass_yield",
    "bar_radius_buckling",
    "box_optimal_units",
    "box_unit_forces",
    "c4t16_forces",
    "column_optimal_units",
    "constant_width_angles",
    "dbar_bar_force_ratio",
    "dbar_unit_forces",
    "dbar_unit_lengths",
    "hexagonal_plate_units",
    "hollow_bar_mass",
    "optimal_complexity",
    "plate_offset",
    "prism_admissible_twist",
    "prism_force_densities",
    "prism_twist",
    "register_check",
    "size_members",
    "string_mass",
    "tbar_unit_forces",
    "tbar_unit_lengths",
    "uss_unit_angle",
    "verify_design",
]
