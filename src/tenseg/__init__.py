"""tenseg: tensegrity systems after Skelton and de Oliveira (2009).

The public API is re-exported here explicitly; submodules hold one concept
each (see the package layout in the user guide).  Names are loaded on first
use (PEP 562), so that ``import tenseg`` costs little more than Python itself
and a script pays only for what it uses (SciPy's sparse and dense linear
algebra, the LP solver, the file readers).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .design import size_members as size_members
    from .design import verify_design as verify_design
    from .elastic import MemberProperties as MemberProperties
    from .errors import ConvergenceError as ConvergenceError
    from .errors import FileFormatError as FileFormatError
    from .errors import InfeasibleError as InfeasibleError
    from .errors import OutputError as OutputError
    from .errors import ResourceLimitError as ResourceLimitError
    from .errors import SolverError as SolverError
    from .errors import StaticsError as StaticsError
    from .errors import StructureError as StructureError
    from .errors import TensegError as TensegError
    from .geometry import GeometryWarning as GeometryWarning
    from .geometry import geometry_warnings as geometry_warnings
    from .io import load as load
    from .io import save as save
    from .materials import STEEL as STEEL
    from .materials import Material as Material
    from .members import force_density_from_rest_length as force_density_from_rest_length
    from .members import lumped_node_masses as lumped_node_masses
    from .members import mass_matrix as mass_matrix
    from .members import nodal_forces as nodal_forces
    from .members import rest_length_from_force_density as rest_length_from_force_density
    from .sections import CrossSection as CrossSection
    from .sections import Sections as Sections
    from .statics import condense as condense
    from .statics import equilibrium_matrix as equilibrium_matrix
    from .statics import equilibrium_residual as equilibrium_residual
    from .statics import modes as modes
    from .statics import natural_frequencies as natural_frequencies
    from .statics import prestress as prestress
    from .statics import self_stress as self_stress
    from .statics import solve_member_forces as solve_member_forces
    from .statics import stability as stability
    from .statics import static_displacements as static_displacements
    from .statics import stiffness_matrix as stiffness_matrix
    from .statics import structure_volume as structure_volume
    from .structure import Structure as Structure
    from .supports import Roller as Roller
    from .topology import Topology as Topology
    from .transforms import affine as affine
    from .transforms import dual as dual
    from .transforms import merge as merge
    from .transforms import mirror as mirror
    from .transforms import rotate as rotate
    from .transforms import rotation_matrix as rotation_matrix
    from .transforms import translate as translate

#: public name -> the submodule that defines it
_EXPORTS: dict[str, str] = {
    "ConvergenceError": "errors",
    "CrossSection": "sections",
    "FileFormatError": "errors",
    "GeometryWarning": "geometry",
    "InfeasibleError": "errors",
    "Material": "materials",
    "MemberProperties": "elastic",
    "OutputError": "errors",
    "ResourceLimitError": "errors",
    "Roller": "supports",
    "STEEL": "materials",
    "Sections": "sections",
    "SolverError": "errors",
    "StaticsError": "errors",
    "Structure": "structure",
    "StructureError": "errors",
    "TensegError": "errors",
    "Topology": "topology",
    "affine": "transforms",
    "condense": "statics",
    "dual": "transforms",
    "equilibrium_matrix": "statics",
    "equilibrium_residual": "statics",
    "force_density_from_rest_length": "members",
    "geometry_warnings": "geometry",
    "load": "io",
    "lumped_node_masses": "members",
    "mass_matrix": "members",
    "merge": "transforms",
    "mirror": "transforms",
    "modes": "statics",
    "natural_frequencies": "statics",
    "nodal_forces": "members",
    "prestress": "statics",
    "rest_length_from_force_density": "members",
    "rotate": "transforms",
    "rotation_matrix": "transforms",
    "save": "io",
    "self_stress": "statics",
    "size_members": "design",
    "solve_member_forces": "statics",
    "stability": "statics",
    "static_displacements": "statics",
    "stiffness_matrix": "statics",
    "structure_volume": "statics",
    "translate": "transforms",
    "verify_design": "design",
}

__all__ = sorted(_EXPORTS)

__version__ = "0.1.0"



def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'tenseg' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # later lookups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
