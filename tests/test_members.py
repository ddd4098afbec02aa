"""Member laws of Secs. 2.2-2.3: force density, rest length, nodal forces."""

import numpy as np
import pytest

from tenseg import (
    Structure,
    StructureError,
    force_density_from_rest_length,
    mass_matrix,
    nodal_forces,
    rest_length_from_force_density,
)
from tenseg.topologies import planar_cross, prism_tower


def test_single_string_pulls_nodes_together():
    s = Structure(np.array([[0.0, 2.0], [0.0, 0.0]]), strings=[[0, 1]])
    F = nodal_forces(s, [3.0])  # 3 N/m over 2 m: 6 N tension
    np.testing.assert_allclose(F, [[6.0, -6.0], [0.0, 0.0]])


def test_nodal_forces_equal_matrix_form():
    # F = -N C^T Sigma C (Sec. 2.2, ERRATA 3)
    s = prism_tower(n=3)
    rng = np.random.default_rng(1)
    sigma = rng.standard_normal(s.n_members)
    C = s.C.toarray()
    expected = -s.nodes @ C.T @ np.diag(sigma) @ C
    np.testing.assert_allclose(nodal_forces(s, sigma), expected, atol=1e-12)


def test_cross_in_equilibrium_example_2_1():
    # Example 2.1 (line 762): all force densities equal is an equilibrium.
    np.testing.assert_allclose(nodal_forces(planar_cross(gamma=0.7)), 0.0, atol=1e-15)


def test_rest_length_round_trip_2_6_2_7():
    s = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    l0 = rest_length_from_force_density(s)
    # l0 = ||m|| (1 - sigma/kappa)
    np.testing.assert_allclose(l0[:2], 2 * (1 + 0.5 / 5))
    np.testing.assert_allclose(l0[2:], np.sqrt(2) * (1 - 0.5 / 2))
    sigma = force_density_from_rest_length(s, l0)
    np.testing.assert_allclose(sigma, s.force_density, rtol=1e-14)


def test_slack_string_has_zero_force_density():
    s = Structure(np.array([[0.0, 1.0], [0.0, 0.0]]), strings=[[0, 1]])
    assert force_density_from_rest_length(s, [2.0], [10.0])[0] == 0.0
    b = Structure(np.array([[0.0, 1.0], [0.0, 0.0]]), bars=[[0, 1]])
    assert force_density_from_rest_length(b, [2.0], [10.0])[0] == pytest.approx(-10.0)


def test_rest_length_errors_name_the_member():
    s = planar_cross(gamma=3.0).with_stiffness(bars=5.0, strings=2.0)
    with pytest.raises(StructureError, match=r"stiffness 2 <= force density 3 for string 0"):
        rest_length_from_force_density(s)
    with pytest.raises(StructureError, match="strings cannot push"):
        rest_length_from_force_density(s, [-1, -1, -1, 1, 1, 1])
    with pytest.raises(StructureError, match="need force densities and stiffnesses"):
        rest_length_from_force_density(planar_cross().replace(force_density=None))
    with pytest.raises(StructureError, match="one value per member"):
        nodal_forces(s, [1.0, 2.0])
    with pytest.raises(StructureError, match="no force densities"):
        nodal_forces(s.replace(force_density=None))
    with pytest.raises(StructureError, match="need both rest_length and stiffness"):
        force_density_from_rest_length(planar_cross())


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"rest_length": -1.0, "stiffness": 10.0}, "rest length of bar 0"),
    ({"rest_length": 0.0, "stiffness": 10.0}, "rest length of bar 0"),
    ({"rest_length": 1.0, "stiffness": -10.0}, "stiffness of bar 0"),
])
def test_force_density_from_rest_length_rejects_nonphysical_members(kwargs, match):
    """(2.6): sigma = kappa (1 - l0 / ||m||) needs l0 > 0 and kappa > 0 (as Structure
    demands); a negative rest length used to give a tension silently."""
    s = planar_cross()
    with pytest.raises(StructureError, match=match):
        force_density_from_rest_length(s, **kwargs)


@pytest.mark.parametrize(("field", "value"), [("rest_length", 0.0), ("stiffness", -10.0),
                                              ("mass", -1.0)])
def test_member_laws_and_structure_refuse_with_one_sign_rule(field, value):
    """members.py and Structure apply the one rule (validation.check_member_signs): the
    same member named with the same words."""
    s = planar_cross().replace(force_density=None, stiffness=np.full(6, 10.0),
                               rest_length=np.ones(6), mass=np.ones(6))
    with pytest.raises(StructureError) as from_structure:
        s.replace(**{field: np.full(6, value)})
    law = {"rest_length": lambda: force_density_from_rest_length(s, rest_length=value),
           "stiffness": lambda: force_density_from_rest_length(s, stiffness=value),
           "mass": lambda: mass_matrix(s, mass=value)}[field]
    with pytest.raises(StructureError) as from_law:
        law()
    assert str(from_law.value) == str(from_structure.value)
