"""tenseg: tensegrity systems after Skelton and de Oliveira (2009).

The public API is re-exported here explicitly; submodules hold one concept
each (see the package layout in the user guide).
"""

from .elastic import MemberProperties as MemberProperties
from .errors import (
    ConvergenceError as ConvergenceError,
)
from .errors import (
    FileFormatError as FileFormatError,
)
from .errors import (
    InfeasibleError as InfeasibleError,
)
from .errors import (
    SolverError as SolverError,
)
from .errors import (
    StructureError as StructureError,
)
from .errors import (
    TensegError as TensegError,
)
from .io import load as load
from .io import save as save
from .materials import STEEL as STEEL
from .materials import Material as Material
from .members import (
    force_density_from_rest_length as force_density_from_rest_length,
)
from .members import lumped_node_masses as lumped_node_masses
from .members import mass_matrix as mass_matrix
from .members import (
    nodal_forces as nodal_forces,
)
from .members import (
    rest_length_from_force_density as rest_length_from_force_density,
)
from .sections import CrossSection as CrossSection
from .sections import Sections as Sections
from .statics import (
    condense as condense,
)
from .statics import (
    equilibrium_matrix as equilibrium_matrix,
)
from .statics import (
    equilibrium_residual as equilibrium_residual,
)
from .statics import (
    modes as modes,
)
from .statics import natural_frequencies as natural_frequencies
from .statics import (
    prestress as prestress,
)
from .statics import (
    self_stress as self_stress,
)
from .statics import (
    stability as stability,
)
from .statics import (
    static_displacements as static_displacements,
)
from .statics import (
    stiffness_matrix as stiffness_matrix,
)
from .statics import (
    structure_volume as structure_volume,
)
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

__version__ = "0.1.0"
