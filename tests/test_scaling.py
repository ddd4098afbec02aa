"""Structures at any scale: 1e-13 m and 1e13 m models save, load and analyse as at unit size.

Force densities and stiffnesses (N/m) act on unit member directions in the
stiffness matrix, and every rank and stability decision is scale-free, so
a uniformly scaled cross gives the same report (rtol 1e-9: rounding only).
"""

import json

import numpy as np
import pytest

from tenseg import load, save
from tenseg.report import analyze
from tenseg.topologies import planar_cross, prism_tower


@pytest.mark.parametrize("scale", [1e-13, 1e13])
@pytest.mark.parametrize("make", [planar_cross, lambda: prism_tower(n=4)])
def test_scaled_structure_analyses_as_unit(tmp_path, scale, make):
    unit = make().with_stiffness(10.0)
    small = unit.with_nodes(unit.nodes * scale)
    path = tmp_path / "s.json"
    save(small, path)
    back = load(path)
    np.testing.assert_array_equal(back.nodes, small.nodes)
    a, b = analyze(unit), analyze(back)
    for key in ("rank", "self_stress_count", "mechanism_count", "rigid_mode_count",
                "internal_mechanism_count",
                "prestress_feasible", "verdict"):
        assert getattr(a, key) == getattr(b, key), key
    np.testing.assert_allclose(b.lowest_elastic_eigenvalues, a.lowest_elastic_eigenvalues,
                               rtol=1e-9)
    np.testing.assert_allclose(b.force_density, a.force_density, rtol=1e-12)
    assert json.loads(b.to_json())["verdict"] == "stable"
