"""AFDM from random starts (issue 22 acceptance): the 11- and 12-prisms and the spheres.

Zhang and Ohsaki's adaptive force density method (:mod:`tenseg.formfind.afdm`)
from 20 random start coordinates (seeds 0-19, standard normal), the start force
densities those of the coordinates: every run reaches the known shape (an affine
image of the generator's, with its force densities up to scale) to a relative
equilibrium residual of 1e-10, and the found shape passes ``tenseg analyze``
with one self-stress and a stable verdict.  Before the restarts with the bars'
magnitudes scaled up (module notes of afdm), 14 of the 20 seeds stalled at the
12-prism; the stall is reported in the reason (``test_a_stall_says_why``).
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.formfind.afdm import adaptive_force_density
from tenseg.topologies import regular_prism, tensegrity_sphere

from .test_fdm import (
    SEEDS,
    affine_fit,
    affine_misfit,
    check_analyze,
    prism_twist_deg,
    random_start,
)


def prism_groups(p: int) -> list[int]:
    """Bars, both rings, verticals: the grouping of the symmetric prism (3.49)."""
    return [0] * p + [1] * 2 * p + [2] * p


def check_found(r, known, count: int = 1) -> None:
    assert r.converged, r.reason
    assert r.residual <= 1e-10
    q = r.force_density / abs(r.force_density[0])
    np.testing.assert_allclose(q, known.force_density / abs(known.force_density[0]),
                               rtol=1e-8)
    assert affine_misfit(r.structure.nodes, known.nodes) <= 1e-8
    check_analyze(r.structure, count)


@pytest.mark.parametrize("p", [12, pytest.param(11, marks=pytest.mark.slow)])
def test_afdm_reaches_the_11_and_12_prisms_from_20_random_starts(p):
    known = regular_prism(p)
    for seed in SEEDS:
        r = adaptive_force_density(random_start(known, seed), groups=prism_groups(p))
        check_found(r, known)
        np.testing.assert_allclose(prism_twist_deg(affine_fit(r.structure.nodes, known.nodes),
                                                   p), 90 - 180 / p, atol=1e-7)


@pytest.mark.slow
@pytest.mark.parametrize("struts", [12, 30])
def test_afdm_reaches_the_spheres_from_20_random_starts(struts):
    """Bars one group, strings another: the rank condition fixes their ratio, and the
    known sphere (equal string force densities; 30 struts: bars / strings = -1/phi^2)
    is reached from every seed."""
    known = tensegrity_sphere(struts)
    groups = np.where(known.is_bar, 0, 1)
    for seed in SEEDS:
        check_found(adaptive_force_density(random_start(known, seed), groups=groups), known)


@pytest.mark.slow
def test_afdm_sphere_by_names_finds_a_member_of_a_family():
    """The groups of the names (bars, two string kinds) leave one ratio free: every seed
    converges to a super-stable sphere with one self-stress, not always the known one."""
    known = tensegrity_sphere(30)
    ratios = []
    for seed in SEEDS:
        r = adaptive_force_density(random_start(known, seed))
        assert r.converged and r.residual <= 1e-10 and r.deficiency == 4
        check_analyze(r.structure, 1)
        ratios.append(r.force_density[-1] / r.force_density[known.n_bars])
    assert np.ptp(ratios) > 0.1  # a family, not one shape


def test_a_stall_says_why():
    """From verticals pulling harder than the bars push (q_v > |q_b|) the 12-prism's axial
    eigenvalue 2 (q_v + q_b) is not among the lowest: without restarts the iteration
    stalls, and the reason says so, with the indefinite force density matrix."""
    known = regular_prism(12)
    q = np.where(known.is_bar, -1.0, 1.0) * np.repeat([1.0, 0.775, 0.775, 1.87], 12)
    r = adaptive_force_density(known, groups=prism_groups(12), start="force-density",
                               force_density=q, max_iterations=40)
    assert not r.converged
    assert "stalled at relative residual" in r.reason
    assert "indefinite" in r.reason and "start='force-density'" in r.reason
    assert np.all(np.isfinite(r.structure.nodes)) and np.isfinite(r.residual)
    # with its restarts the same start converges
    check_found(adaptive_force_density(known, groups=prism_groups(12), start="force-density",
                                       force_density=q), known)
