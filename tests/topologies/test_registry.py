"""Every registered generator over the ends of its admissible ranges (tenseg.topologies.registry).

The registry takes the command-line units (degrees for ``*_deg``) and converts them; each
structure it builds must be in equilibrium with its stored force densities and loads.
"""

import numpy as np
import pytest

from tenseg.statics.equilibrium import free_dof_residual
from tenseg.topologies import GENERATORS

# Every generator over the ends of its admissible ranges (registry names, CLI units).
SWEEP = (
    [("prism", {"p": p, "alpha_deg": a, "diagonal": True, "rt": rt})
     for p in (2, 3, 7, 12) for a in (90 - 180 / p, 90.0) for rt in (0.5, 2.0) if p > 2]
    + [("prism", {"p": p, "rt": 0.3, "handedness": hand}) for p in range(2, 13)
       for hand in ("right", "left")]
    + [(name, {"n": n, "N": N, "alpha_deg": a}) for name in ("tbar", "dbar")
       for n, N in ((1, 2), (3, 2), (6, 2), (2, 3), (3, 6)) for a in (1.0, 89.0)]
    + [("michell", {"q": q, "phi_deg": phi, "beta_deg": beta}) for q in (1, 2, 5, 8)
       for phi, beta in ((1.0, 1.0), (20.0 / q, 79.0))]
    + [("plate", {"rings": r, "topology": t}) for r in (1, 3, 5) for t in "AB"]
    + [("snelson-tower", {"p": p, "n": 2}) for p in (3, 5, 8)]
    + [("deployable-column", {"n": n}) for n in (1, 7)]
    + [("tbar-constant-width", {"n": n, "width": w}) for n in (1, 6) for w in (0.05, 1.0)]
)


@pytest.mark.parametrize(("name", "kw"), SWEEP, ids=[f"{n}-{k}" for n, k in SWEEP])
def test_generators_in_equilibrium_over_their_ranges(name, kw):
    """Valid, in equilibrium with the stored force densities and loads, strings never
    pushing, bars never pulling.  Residual relative to the largest member force:
    ``1e-10`` is rounding of sums of up to a few thousand terms of O(1)."""
    s = GENERATORS[name](**kw)
    sigma = s.force_density
    forces = np.abs(sigma) * s.lengths
    assert forces.max() > 0  # a prestressed or loaded structure, not an all-zero one
    assert np.abs(free_dof_residual(s)).max() <= 1e-10 * forces.max()
    assert np.all(sigma[s.n_bars:] >= 0.0)
    assert np.all(sigma[: s.n_bars] <= 0.0)
