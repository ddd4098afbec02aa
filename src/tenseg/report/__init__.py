r"""The analysis report behind ``tenseg analyze``.

:func:`analyze` runs the Chapter 2 pipeline on one structure: geometry
warnings, counts and class, the rank of the equilibrium matrix with its
self-stress states and mechanisms (Maxwell–Calladine), the prestress LP, the
sign check of the force densities the analysis uses, the stability verdict
with the lowest elastic eigenvalues of the stiffness matrix, and for a loaded
structure the displacements, support reactions and member forces.

Which numbers are used, and nothing else:

- *Force densities* (``prestress``): ``"given"`` uses the structure's own
  (its force densities, else the ones the elastic law (2.6) gives from its
  rest lengths and stiffnesses) exactly as given; ``"lp"`` uses those of the
  prestress LP (Secs. 2.4, 2.6; for the loads when the structure is loaded).
  The default is ``"given"`` when the structure has force densities, else
  ``"lp"``.  Nothing is rescaled.
- *Sign check*: the force densities used must be those of a tensegrity:
  strings :math:`\sigma_k \ge 0` (pulling; :math:`\sigma_k = 0` is a slack
  string, named), bars :math:`\sigma_k < 0` (:math:`\lambda_k = -\sigma_k > 0`,
  pushing; an unloaded bar is named).  A string that pushes is no tensegrity
  prestress, and the verdict says so whatever the stiffness matrix says.
- *Stiffnesses* :math:`\kappa_k` (N/m, the axial stiffness of the elastic law
  :math:`\sigma = \kappa(1 - \ell^0/\ell)`, (2.6)): the structure's own, from its
  materials and sections, else ``stiffness`` for every member without one,
  else :data:`DEFAULT_STIFFNESS_RATIO` times the largest :math:`|\sigma|`, so
  that every rest length stays positive (:math:`\kappa > \sigma`, (2.7)).  The
  report says which.  The stability verdict does not depend on a common
  scale of :math:`(\kappa, \sigma)`; eigenvalues and displacements do.
- *Loads* W: when the force densities balance them (``load_case ==
  "carried"``: the given state is the loaded equilibrium, e.g. a T-Bar design
  case), the member forces are :math:`\sigma_k\ell_k` and the reactions
  :math:`\boldsymbol\rho = -(\mathbf F + \mathbf W)` at the supports; the
  displacements are the linearised response :math:`\mathbf K\mathbf h =
  \mathbf w` (Sec. 2.5.4) to a further load W.  When the force densities are a
  self-stress and the loads come on top (``"increment"``), the response
  :math:`\mathbf K\mathbf h = \mathbf w` gives the displacements, the member
  forces :math:`\sigma_k\ell_k + \kappa_k\,\delta\ell_k` and the reactions.

The package: :func:`analyze` (:mod:`~tenseg.report.analysis`) composes the
results of the statics into an :class:`AnalysisReport`
(:mod:`~tenseg.report.result`, which holds them as :class:`AnalysisResults`);
:mod:`~tenseg.report.choice` picks the force densities and stiffnesses,
:mod:`~tenseg.report.state` the sign check, load case and loaded response,
:mod:`~tenseg.report.text` writes the sentences and
:mod:`~tenseg.report.tables` the tables ``tenseg analyze`` prints.
"""

from .analysis import analyze as analyze
from .choice import DEFAULT_STIFFNESS_RATIO as DEFAULT_STIFFNESS_RATIO
from .result import AnalysisReport as AnalysisReport
from .result import AnalysisResults as AnalysisResults
from .state import EQUILIBRIUM_RTOL as EQUILIBRIUM_RTOL
from .state import SIGN_RTOL as SIGN_RTOL

__all__ = ["DEFAULT_STIFFNESS_RATIO", "SIGN_RTOL", "AnalysisReport", "AnalysisResults", "analyze"]
