"""Form-finding acceptance (issue 22): FDM and AFDM reach the known shapes from random starts.

Known shapes: the regular minimal prisms p = 3..12 (twist 90 - 180/p deg, (3.50),
force densities (3.49), book line 2156), the expanded octahedron
(:func:`tenseg.topologies.six_bar_ball`) and the 30-strut sphere
(:func:`tenseg.topologies.tensegrity_sphere`, twist pi/10, lambda/gamma = 1/phi^2).
A shape found from force densities is an affine image of the known one (affine
invariance of the force density equilibrium), so it is compared after the
least-squares affine fit; the residual tolerance is the issue's 1e-10.
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.errors import SolverError, StructureError
from tenseg.formfind import force_density_method
from tenseg.formfind.afdm import adaptive_force_density, target_length_fdm
from tenseg.report import analyze
from tenseg.topologies import regular_prism, six_bar_ball, tensegrity_sphere
from tenseg.topologies.spheres import sphere_parameters

SEEDS = range(20)


def affine_misfit(found: np.ndarray, known: np.ndarray) -> float:
    """Relative residual of the least-squares affine map from ``found`` to ``known``."""
    X = np.vstack([found, np.ones(found.shape[1])]).T
    T, *_ = np.linalg.lstsq(X, known.T, rcond=None)
    K = known - known.mean(axis=1, keepdims=True)
    return float(np.linalg.norm(X @ T - known.T) / np.linalg.norm(K))


def check_analyze(s, count: int) -> None:
    """The found shape passes tenseg analyze: self-stress count and a stable verdict."""
    d = analyze(s, name="found").to_dict()
    assert d["self_stress_count"] == count
    assert d["verdict"] == "stable"


def affine_fit(found: np.ndarray, known: np.ndarray) -> np.ndarray:
    """``found`` mapped by the least-squares affine map onto ``known`` (d, n)."""
    X = np.vstack([found, np.ones(found.shape[1])]).T
    T, *_ = np.linalg.lstsq(X, known.T, rcond=None)
    return (X @ T).T


def prism_twist_deg(N: np.ndarray, p: int) -> np.ndarray:
    """The twist of every bar of a prism in the numbering of regular_prism (bar k from
    bottom node k to top node p + k): 180 deg less the angle about the axis from the
    bar's bottom end to its top end (the generator's shapes give 90 - 180/p, (3.50))."""
    a = np.degrees(np.arctan2(N[1], N[0]))
    return 180.0 - (a[p:] - a[:p]) % 360.0


def random_start(s, seed: int):
    return s.replace(nodes=np.random.default_rng(seed).standard_normal(s.nodes.shape),
                     force_density=None)


@pytest.mark.parametrize("p", range(3, 13))
def test_fdm_reaches_every_prism_from_20_random_starts(p):
    known = regular_prism(p)
    q = known.force_density
    np.testing.assert_allclose(prism_twist_deg(known.nodes, p), 90 - 180 / p, atol=1e-12)
    for seed in SEEDS:
        r = force_density_method(random_start(known, seed), q)
        assert r.deficiency == 4  # d + 1
        assert r.residual <= 1e-10
        assert affine_misfit(r.structure.nodes, known.nodes) <= 1e-10
        fitted = affine_fit(r.structure.nodes, known.nodes)
        np.testing.assert_allclose(prism_twist_deg(fitted, p), 90 - 180 / p, atol=1e-7)
        check_analyze(r.structure, 1)


@pytest.mark.parametrize("p", [3, 4] + [pytest.param(p, marks=pytest.mark.slow)
                                      for p in range(5, 11)])
def test_afdm_reaches_the_prisms_from_20_random_starts(p):
    """Zhang and Ohsaki's AFDM with the groups bars / rings / verticals from random
    coordinates (their force densities are the start): every seed for p = 3..10."""
    known = regular_prism(p)
    groups = [0] * p + [1] * 2 * p + [2] * p
    for seed in SEEDS:
        r = adaptive_force_density(random_start(known, seed), groups=groups)
        assert r.converged and r.residual <= 1e-10
        q = r.force_density / abs(r.force_density[0])
        np.testing.assert_allclose(q, known.force_density, rtol=1e-8)
        assert affine_misfit(r.structure.nodes, known.nodes) <= 1e-8
    check_analyze(r.structure, 1)


def test_octahedron_from_20_random_starts_fdm_and_afdm():
    known = six_bar_ball()
    count = 1  # the expanded octahedron: one self-stress (Pellegrino 1986; 6 bars, 24 strings)
    assert analyze(known, name="k").to_dict()["self_stress_count"] == count
    for seed in SEEDS:
        r = force_density_method(random_start(known, seed), known.force_density)
        assert r.residual <= 1e-10 and affine_misfit(r.structure.nodes, known.nodes) <= 1e-10
        check_analyze(r.structure, count)
        a = adaptive_force_density(random_start(known, seed))  # bars / strings
        assert a.converged and a.residual <= 1e-10
        np.testing.assert_allclose(a.force_density / abs(a.force_density[0]),
                                   known.force_density / 1.5, rtol=1e-8)
        assert affine_misfit(a.structure.nodes, known.nodes) <= 1e-8
        check_analyze(a.structure, count)


def test_thirty_strut_sphere_from_20_random_starts():
    known = tensegrity_sphere(30)
    _, theta, ratio = sphere_parameters(30)
    assert theta == pytest.approx(np.pi / 10, abs=1e-12)  # 18 deg
    assert ratio == pytest.approx(1 / ((1 + 5 ** 0.5) / 2) ** 2, rel=1e-12)
    for seed in SEEDS:
        r = force_density_method(random_start(known, seed), known.force_density)
        assert r.deficiency == 4 and r.residual <= 1e-10
        assert affine_misfit(r.structure.nodes, known.nodes) <= 1e-10
        check_analyze(r.structure, 1)
    # AFDM from 20 seeds: tests/formfind/test_afdm_random_starts.py


def test_canonical_shape_is_reproducible_and_whitened():
    known = regular_prism(5)
    a = force_density_method(random_start(known, 1), known.force_density, shape="canonical",
                             scale=1.0)
    b = force_density_method(random_start(known, 2), known.force_density, shape="canonical",
                             scale=1.0)
    np.testing.assert_allclose(a.structure.nodes, b.structure.nodes, atol=1e-12)
    X = a.structure.nodes
    np.testing.assert_allclose(X.mean(axis=1), 0, atol=1e-12)
    np.testing.assert_allclose(X @ X.T / X.shape[1], np.eye(3) / 3, atol=1e-12)


def test_fixed_nodes_cable_net_and_target_lengths():
    """A 2 x 2 cable net with its 8 boundary nodes fixed: the centre node's position is
    the force-density weighted mean (Schek 1974); target lengths are reached."""
    from tenseg import Structure

    N = np.array([[0, 1, 2, 0, 2, 0, 1, 2, 1.0], [0, 0, 0, 1, 1, 2, 2, 2, 1.0],
                  [0, 0.5, 0, 0.5, 0.5, 0, 0.5, 0, 0.0]])
    s = Structure(N, strings=[[8, 1], [8, 3], [8, 4], [8, 6]],
                  supports=[(i, "xyz") for i in range(8)])
    r = force_density_method(s, [1.0, 1.0, 1.0, 1.0])
    np.testing.assert_allclose(r.structure.nodes[:, 8], [1.0, 1.0, 0.5], atol=1e-14)
    W = np.zeros((3, 9))
    W[2, 8] = -1.0
    r = force_density_method(s, [1.0, 1.0, 1.0, 1.0], loads=W)
    assert r.structure.nodes[2, 8] == pytest.approx(0.5 - 0.25)
    # under the load the sag, so the lengths, follow the force densities:
    # 4 q (0.5 - z) = 1 and sqrt(1 + (z - 0.5)^2) = 1.2 give q = 1 / (4 sqrt(0.44))
    t = target_length_fdm(s.with_loads(W), [1.2] * 4, force_density=[1.0] * 4)
    assert t.converged
    np.testing.assert_allclose(t.force_density, 1 / (4 * np.sqrt(0.44)), rtol=1e-9)
    from tenseg.kernels import member_lengths, member_vectors
    ell = member_lengths(member_vectors(t.structure.nodes, s.members))
    np.testing.assert_allclose(ell, 1.2, rtol=1e-9)


def test_bad_input_messages():
    known = regular_prism(4)
    q = known.force_density.copy()
    q[:4] *= 1.3  # off the rank condition
    with pytest.raises(StructureError, match="rank deficiency 1, below d \\+ 1 = 4"):
        force_density_method(known, q)
    with pytest.raises(StructureError, match="every force density is zero"):
        force_density_method(known, np.zeros(16))
    fixed = known.with_supports([(0, "xyz"), (1, "xyz")])
    with pytest.raises(StructureError, match="held along some axes"):
        force_density_method(known.with_supports([(0, "xy")]))
    # a node whose force densities cancel: singular D_ff
    from tenseg import Structure
    s = Structure(np.array([[0.0, 1, 2], [0, 0, 0], [0, 0, 0]]), strings=[[0, 1], [1, 2]],
                  supports=[(0, "xyz"), (2, "xyz")])
    with pytest.raises(SolverError, match="singular"):
        force_density_method(s, [1.0, -1.0])
    assert force_density_method(fixed).residual <= 1e-12
