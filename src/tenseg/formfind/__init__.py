"""Form-finding: equilibrium shapes from a topology and force densities or rest lengths.

- :mod:`~tenseg.formfind.matrix`: the force density matrix and its null space;
- :mod:`~tenseg.formfind.fdm`: the force density method (fixed nodes: one sparse
  solve; free-standing: the null space with the rank condition);
- :mod:`~tenseg.formfind.afdm`: the adaptive force density method of Zhang and
  Ohsaki (2006), and force densities adjusted to target lengths;
- :mod:`~tenseg.formfind.relaxation`: dynamic relaxation with kinetic damping;
- :mod:`~tenseg.formfind.result`: :class:`FormFindingResult`.
"""

from .fdm import canonical_shape as canonical_shape
from .fdm import force_density_method as force_density_method
from .matrix import force_density_matrix as force_density_matrix
from .matrix import null_space as null_space
from .result import FormFindingResult as FormFindingResult

__all__ = ["FormFindingResult", "canonical_shape", "force_density_matrix",
           "force_density_method", "null_space"]
