"""Statics of Chapter 2: equilibrium, self-stress, prestress, stiffness, stability.

One concept per module; everything public is re-exported here.
"""

from .class1 import Class1Partition as Class1Partition
from .class1 import Class1Residuals as Class1Residuals
from .class1 import class1_partition as class1_partition
from .class1 import class1_residuals as class1_residuals
from .condensation import CondensationResult as CondensationResult
from .condensation import condense as condense
from .displacement import DisplacementResult as DisplacementResult
from .displacement import static_displacements as static_displacements
from .equilibrium import equilibrium_matrix as equilibrium_matrix
from .equilibrium import equilibrium_residual as equilibrium_residual
from .equilibrium import free_dof_residual as free_dof_residual
from .equilibrium import resolve_loads as resolve_loads
from .equilibrium import support_reactions as support_reactions
from .feasibility import PrestressResult as PrestressResult
from .feasibility import prestress as prestress
from .forces import MemberForces as MemberForces
from .forces import solve_member_forces as solve_member_forces
from .modal import ModesResult as ModesResult
from .modal import modes as modes
from .rigid import rigid_body_basis as rigid_body_basis
from .rigid import rigid_body_motions as rigid_body_motions
from .selfstress import SelfStressResult as SelfStressResult
from .selfstress import rank_tolerance as rank_tolerance
from .selfstress import self_stress as self_stress
from .stability_check import StabilityResult as StabilityResult
from .stability_check import elastic_basis as elastic_basis
from .stability_check import elastic_stiffness as elastic_stiffness
from .stability_check import stability as stability
from .stiffness import stiffness_blocks as stiffness_blocks
from .stiffness import stiffness_matrix as stiffness_matrix
from .stiffness import stiffness_split as stiffness_split
from .vibration import VibrationResult as VibrationResult
from .vibration import natural_frequencies as natural_frequencies
from .volume import VolumeResult as VolumeResult
from .volume import member_volumes as member_volumes
from .volume import structure_volume as structure_volume
