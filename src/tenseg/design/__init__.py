"""Closed-form minimal-mass design of tensegrity structures (Chapters 1, 3 and 4).

The closed forms are pure functions: numbers in, numbers out, validated, each
named after what it computes with the book's equation number in its
docstring; the generators of :mod:`tenseg.topologies` call them.  One module
per family:

- :mod:`~tenseg.design.tbar`: T-Bar units and columns, planar and 3-D (Sec. 3.2);
- :mod:`~tenseg.design.dbar`: D-Bar units and columns (Sec. 3.3);
- :mod:`~tenseg.design.selfsimilar`: unit-self-similar Box, D-Bar and T-Bar
  columns, C4T16, the two-bar-unit column of Chapter 1 (Secs. 3.1, 3.4);
- :mod:`~tenseg.design.prism`: regular prisms under compression, (1.1)-(1.2)
  (Secs. 3.6, 3.9, 3.11.1);
- :mod:`~tenseg.design.column`: prism columns, (1.3) (Sec. 3.7);
- :mod:`~tenseg.design.plate`: tensegrity plates (Sec. 3.8);
- :mod:`~tenseg.design.clothesline`: the clothesline of Fig. 1.7;
- :mod:`~tenseg.design.michell`: Michell topologies under bending (Chapter 4).

And the general machinery they are checked against:

- :mod:`~tenseg.design.sizing`: members sized for yield and buckling over load
  cases (:func:`size_members`, (3.1)-(3.9));
- :mod:`tenseg.formulas.complexity`: optimal complexity as an integer search;
- :mod:`~tenseg.design.result`: :class:`DesignResult`, what ``tenseg design`` prints;
- :mod:`~tenseg.design.verification`: closed form against the built, solved and
  sized structure (:func:`verify_design`);
- :mod:`~tenseg.design.families`: the families by name.

Every family has ``<family>_design(...) -> DesignResult`` and a registered
check (``verify_design("tbar", n=4)``).
"""

from ..formulas.complexity import ComplexityCurve as ComplexityCurve
from ..formulas.complexity import optimal_complexity as optimal_complexity
from .clothesline import ClotheslineForces as ClotheslineForces
from .clothesline import ClotheslineMass as ClotheslineMass
from .clothesline import clothesline_design as clothesline_design
from .clothesline import clothesline_forces as clothesline_forces
from .clothesline import clothesline_mass as clothesline_mass
from .clothesline import clothesline_optimal_angle as clothesline_optimal_angle
from .clothesline import clothesline_pole_angle as clothesline_pole_angle
from .clothesline import clothesline_yield_angle as clothesline_yield_angle
from .clothesline import clothesline_yield_angles as clothesline_yield_angles
from .column import column_bar_optimum as column_bar_optimum
from .column import column_mass_ratio as column_mass_ratio
from .column import column_mass_ratios as column_mass_ratios
from .column import column_optimal_mass_ratio as column_optimal_mass_ratio
from .column import column_optimal_units as column_optimal_units
from .column import prism_column_design as prism_column_design
from .dbar import DBarComplexity as DBarComplexity
from .dbar import DBarMassRatio as DBarMassRatio
from .dbar import DBarUnitForces as DBarUnitForces
from .dbar import DBarUnitLengths as DBarUnitLengths
from .dbar import dbar_angle_limit as dbar_angle_limit
from .dbar import dbar_bar_force_ratio as dbar_bar_force_ratio
from .dbar import dbar_complexity as dbar_complexity
from .dbar import dbar_design as dbar_design
from .dbar import dbar_mass_parts as dbar_mass_parts
from .dbar import dbar_mass_ratio as dbar_mass_ratio
from .dbar import dbar_mass_ratio_levels as dbar_mass_ratio_levels
from .dbar import dbar_member_groups as dbar_member_groups
from .dbar import dbar_optimal_complexity as dbar_optimal_complexity
from .dbar import dbar_unit_forces as dbar_unit_forces
from .dbar import dbar_unit_lengths as dbar_unit_lengths
from .dbar import dbar_unit_mass_ratio as dbar_unit_mass_ratio
from .dbar import dbar_yield_limit as dbar_yield_limit
from .dbar import dbar_yield_volume as dbar_yield_volume
from .families import FAMILIES as FAMILIES
from .families import design as design
from .family import Family as Family
from .michell import MichellForces as MichellForces
from .michell import MichellGeometry as MichellGeometry
from .michell import MichellOptimum as MichellOptimum
from .michell import MichellSigns as MichellSigns
from .michell import michell_angles as michell_angles
from .michell import michell_band_matrices as michell_band_matrices
from .michell import michell_continuous_spiral as michell_continuous_spiral
from .michell import michell_cost as michell_cost
from .michell import michell_cost_limit as michell_cost_limit
from .michell import michell_design as michell_design
from .michell import michell_forces as michell_forces
from .michell import michell_geometry as michell_geometry
from .michell import michell_joint_complexity as michell_joint_complexity
from .michell import michell_joint_cost as michell_joint_cost
from .michell import michell_load_forces as michell_load_forces
from .michell import michell_node_index as michell_node_index
from .michell import michell_node_number as michell_node_number
from .michell import michell_normalized_cost as michell_normalized_cost
from .michell import michell_optimal_beta as michell_optimal_beta
from .michell import michell_optimal_cost as michell_optimal_cost
from .michell import michell_optimal_phi as michell_optimal_phi
from .michell import michell_optimum as michell_optimum
from .michell import michell_overlap_rho as michell_overlap_rho
from .michell import michell_parameters as michell_parameters
from .michell import michell_sign_pattern as michell_sign_pattern
from .michell import michell_spiral as michell_spiral
from .michell import michell_total_angle as michell_total_angle
from .michell import michell_total_angle_limit as michell_total_angle_limit
from .michell import michell_volume as michell_volume
from .plate import PlateOffset as PlateOffset
from .plate import hexagonal_plate_mass_ratio as hexagonal_plate_mass_ratio
from .plate import hexagonal_plate_units as hexagonal_plate_units
from .plate import plate_area_factor as plate_area_factor
from .plate import plate_design as plate_design
from .plate import plate_mass_ratio as plate_mass_ratio
from .plate import plate_mass_ratios as plate_mass_ratios
from .plate import plate_offset as plate_offset
from .plate import plate_unit_radius as plate_unit_radius
from .prism import PrismForceDensities as PrismForceDensities
from .prism import PrismLengths as PrismLengths
from .prism import PrismMassRatio as PrismMassRatio
from .prism import prism_admissible_twist as prism_admissible_twist
from .prism import prism_bar_mass as prism_bar_mass
from .prism import prism_design as prism_design
from .prism import prism_design_force_densities as prism_design_force_densities
from .prism import prism_force_densities as prism_force_densities
from .prism import prism_lengths as prism_lengths
from .prism import prism_loaded_force_densities as prism_loaded_force_densities
from .prism import prism_loaded_twist_range as prism_loaded_twist_range
from .prism import prism_mass_ratio as prism_mass_ratio
from .prism import prism_twist as prism_twist
from .result import DesignResult as DesignResult
from .result import MemberGroup as MemberGroup
from .selfsimilar import BoxUnitForces as BoxUnitForces
from .selfsimilar import C4T16Forces as C4T16Forces
from .selfsimilar import USSMassRatio as USSMassRatio
from .selfsimilar import box_column_bar_mass as box_column_bar_mass
from .selfsimilar import box_design as box_design
from .selfsimilar import box_optimal_units as box_optimal_units
from .selfsimilar import box_unit_forces as box_unit_forces
from .selfsimilar import c4t16_forces as c4t16_forces
from .selfsimilar import two_bar_column_units as two_bar_column_units
from .selfsimilar import uss_complexity as uss_complexity
from .selfsimilar import uss_mass_parts as uss_mass_parts
from .selfsimilar import uss_mass_ratio as uss_mass_ratio
from .selfsimilar import uss_member_groups as uss_member_groups
from .selfsimilar import uss_stationary_units as uss_stationary_units
from .selfsimilar import uss_unit_angle as uss_unit_angle
from .sizing import SizingResult as SizingResult
from .sizing import bar_mass_buckling as bar_mass_buckling
from .sizing import bar_mass_yield as bar_mass_yield
from .sizing import bar_radius_buckling as bar_radius_buckling
from .sizing import hollow_bar_mass as hollow_bar_mass
from .sizing import size_members as size_members
from .sizing import string_mass as string_mass
from .tbar import TBarComplexity as TBarComplexity
from .tbar import TBarMassRatio as TBarMassRatio
from .tbar import TBarTwoLoadForces as TBarTwoLoadForces
from .tbar import TBarUnitForces as TBarUnitForces
from .tbar import TBarUnitLengths as TBarUnitLengths
from .tbar import constant_width_angles as constant_width_angles
from .tbar import constant_width_bar_limit as constant_width_bar_limit
from .tbar import constant_width_complexity as constant_width_complexity
from .tbar import constant_width_levels as constant_width_levels
from .tbar import constant_width_mass_ratio as constant_width_mass_ratio
from .tbar import constant_width_phi as constant_width_phi
from .tbar import tbar_angle_limit as tbar_angle_limit
from .tbar import tbar_complexity as tbar_complexity
from .tbar import tbar_design as tbar_design
from .tbar import tbar_mass_parts as tbar_mass_parts
from .tbar import tbar_mass_ratio as tbar_mass_ratio
from .tbar import tbar_member_counts as tbar_member_counts
from .tbar import tbar_member_groups as tbar_member_groups
from .tbar import tbar_optimal_complexity as tbar_optimal_complexity
from .tbar import tbar_two_load_bar_mass_ratio as tbar_two_load_bar_mass_ratio
from .tbar import tbar_two_load_forces as tbar_two_load_forces
from .tbar import tbar_unit_forces as tbar_unit_forces
from .tbar import tbar_unit_lengths as tbar_unit_lengths
from .tbar import tbar_unit_mass_ratio as tbar_unit_mass_ratio
from .tbar import tbar_yield_limit as tbar_yield_limit
from .tbar import tbar_yield_volume as tbar_yield_volume
from .verification import DesignCheck as DesignCheck
from .verification import verify_design as verify_design

__all__ = [
    "FAMILIES",
    "BoxUnitForces",
    "C4T16Forces",
    "ClotheslineForces",
    "ClotheslineMass",
    "ComplexityCurve",
    "DBarComplexity",
    "DBarMassRatio",
    "DBarUnitForces",
    "DBarUnitLengths",
    "DesignCheck",
    "DesignResult",
    "Family",
    "MemberGroup",
    "MichellForces",
    "MichellGeometry",
    "MichellOptimum",
    "MichellSigns",
    "PlateOffset",
    "PrismForceDensities",
    "PrismLengths",
    "PrismMassRatio",
    "SizingResult",
    "TBarComplexity",
    "TBarMassRatio",
    "TBarTwoLoadForces",
    "TBarUnitForces",
    "TBarUnitLengths",
    "USSMassRatio",
    "bar_mass_buckling",
    "bar_mass_yield",
    "bar_radius_buckling",
    "box_column_bar_mass",
    "box_design",
    "box_optimal_units",
    "box_unit_forces",
    "c4t16_forces",
    "clothesline_design",
    "clothesline_forces",
    "clothesline_mass",
    "clothesline_optimal_angle",
    "clothesline_pole_angle",
    "clothesline_yield_angle",
    "clothesline_yield_angles",
    "column_bar_optimum",
    "column_mass_ratio",
    "column_mass_ratios",
    "column_optimal_mass_ratio",
    "column_optimal_units",
    "constant_width_angles",
    "constant_width_bar_limit",
    "constant_width_complexity",
    "constant_width_levels",
    "constant_width_mass_ratio",
    "constant_width_phi",
    "dbar_angle_limit",
    "dbar_bar_force_ratio",
    "dbar_complexity",
    "dbar_design",
    "dbar_mass_parts",
    "dbar_mass_ratio",
    "dbar_mass_ratio_levels",
    "dbar_member_groups",
    "dbar_optimal_complexity",
    "dbar_unit_forces",
    "dbar_unit_lengths",
    "dbar_unit_mass_ratio",
    "dbar_yield_limit",
    "dbar_yield_volume",
    "design",
    "hexagonal_plate_mass_ratio",
    "hexagonal_plate_units",
    "hollow_bar_mass",
    "michell_angles",
    "michell_band_matrices",
    "michell_continuous_spiral",
    "michell_cost",
    "michell_cost_limit",
    "michell_design",
    "michell_forces",
    "michell_geometry",
    "michell_joint_complexity",
    "michell_joint_cost",
    "michell_load_forces",
    "michell_node_index",
    "michell_node_number",
    "michell_normalized_cost",
    "michell_optimal_beta",
    "michell_optimal_cost",
    "michell_optimal_phi",
    "michell_optimum",
    "michell_overlap_rho",
    "michell_parameters",
    "michell_sign_pattern",
    "michell_spiral",
    "michell_total_angle",
    "michell_total_angle_limit",
    "michell_volume",
    "optimal_complexity",
    "plate_area_factor",
    "plate_design",
    "plate_mass_ratio",
    "plate_mass_ratios",
    "plate_offset",
    "plate_unit_radius",
    "prism_admissible_twist",
    "prism_bar_mass",
    "prism_column_design",
    "prism_design",
    "prism_design_force_densities",
    "prism_force_densities",
    "prism_lengths",
    "prism_loaded_force_densities",
    "prism_loaded_twist_range",
    "prism_mass_ratio",
    "prism_twist",
    "size_members",
    "string_mass",
    "tbar_angle_limit",
    "tbar_complexity",
    "tbar_design",
    "tbar_mass_parts",
    "tbar_mass_ratio",
    "tbar_member_counts",
    "tbar_member_groups",
    "tbar_optimal_complexity",
    "tbar_two_load_bar_mass_ratio",
    "tbar_two_load_forces",
    "tbar_unit_forces",
    "tbar_unit_lengths",
    "tbar_unit_mass_ratio",
    "tbar_yield_limit",
    "tbar_yield_volume",
    "two_bar_column_units",
    "uss_complexity",
    "uss_mass_parts",
    "uss_mass_ratio",
    "uss_member_groups",
    "uss_stationary_units",
    "uss_unit_angle",
    "verify_design",
]
