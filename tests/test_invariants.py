"""Invariant properties on random valid structures (hypothesis), through the public API.

Structures: random nodes in general position joined by random distinct member pairs,
split at random into bars and strings, some with nodes pinned or fixed along axes; and
the built-in generators with random parameters under random well-conditioned affine
maps.  The properties (Secs. 2.4-2.5):

* the self-stress states are in the null space of A, the mechanisms in that of A^T,
  both bases orthonormal;
* the counts: s = m - r, k = n_f - r (Maxwell-Calladine s - k = m - n_f), r the
  numerical rank of A; rigid plus internal mechanisms make k;
* K is symmetric for any force densities and stiffnesses;
* an infinitesimal rotation U = Omega N (Omega skew) gives K vec(U) = vec(Omega F), with
  F = N C^T Sigma C the internal nodal forces: rigid motions are in the kernel of K at
  an equilibrium, and only there (translations always, C 1 = 0);
* affine invariance: A(T N + t 1^T) = (I kron T) A(N), so the counts, the self-stress
  space and the feasibility of a prestress are kept by any nonsingular T;
* dual invariance: the dual has the same A up to the order of the members, the same
  counts, and a feasible prestress exactly when the structure has one; dual(dual(s)) = s;
* save/load identity: every field back bit for bit through JSON and YAML texts and
  files, and the same equilibrium matrix.

``tests/statics/test_stiffness_properties.py`` and ``test_equilibrium_properties.py``
check some of these on a few fixed structures; here the structures are random.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tenseg
import tenseg.io as tio
from tenseg.topologies import GENERATORS

SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])


def vec(U: np.ndarray) -> np.ndarray:
    """vec of a d x n node matrix, node-major (the order of ``Structure.free_dofs``)."""
    return np.asarray(U).T.ravel()


@st.composite
def random_structures(draw: st.DrawFn, supports: bool = True) -> tenseg.Structure:
    """Random nodes in [-1, 1]^d and random distinct members; bars and strings at random."""
    dim = draw(st.sampled_from([2, 3]))
    n = draw(st.integers(3, 8))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    nodes = rng.uniform(-1.0, 1.0, (dim, n))
    # general position, members of comparable lengths: no two nodes closer than 0.05
    gaps = np.linalg.norm(nodes[:, :, None] - nodes[:, None, :], axis=0)
    if np.min(gaps + 10 * np.eye(n)) < 0.05:
        nodes += np.arange(n) * 0.1
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    m = draw(st.integers(1, len(pairs)))
    chosen = rng.permutation(len(pairs))[:m]
    members = [pairs[k] if rng.random() < 0.5 else pairs[k][::-1] for k in chosen]
    mb = draw(st.integers(0, m))
    fixed = None
    if supports and draw(st.booleans()):
        fixed = rng.random((dim, n)) < 0.2
    return tenseg.Structure(nodes, bars=members[:mb], strings=members[mb:], supports=fixed)


#: generators and random parameters that keep them small
_GENERATED = {
    "prism": lambda d: {"p": d(st.integers(3, 6)), "h": d(st.floats(0.3, 3.0)),
                        "rb": d(st.floats(0.5, 2.0))},
    "cross": lambda d: {"gamma": d(st.floats(0.2, 3.0))},
    "simple": lambda d: {"alpha": d(st.floats(0.1, 0.6))},
    "tower": lambda d: {"n": d(st.integers(1, 3)), "p": d(st.integers(3, 4))},
    "snelson-tower": lambda d: {"n": d(st.integers(2, 3))},
    "class1-prism": lambda d: {"h": d(st.floats(0.4, 0.9))},
    "ball": lambda d: {"length": d(st.floats(0.5, 3.0))},
    "two-bar-unit": lambda d: {"width": d(st.floats(0.3, 2.0))},
}


@st.composite
def generated_structures(draw: st.DrawFn) -> tenseg.Structure:
    """A built-in structure with random parameters under a random affine map."""
    name = draw(st.sampled_from(sorted(_GENERATED)))
    s = GENERATORS[name](**_GENERATED[name](draw))
    d = s.dim
    T = np.eye(d) + np.reshape(draw(st.lists(st.floats(-0.4, 0.4), min_size=d * d,
                                             max_size=d * d)), (d, d))
    t = draw(st.lists(st.floats(-5.0, 5.0), min_size=d, max_size=d))
    return tenseg.affine(s, T, t)


def _skews(dim: int) -> list[np.ndarray]:
    if dim == 2:
        return [np.array([[0.0, -1.0], [1.0, 0.0]])]
    out = []
    for a, b in ((1, 2), (2, 0), (0, 1)):
        W = np.zeros((3, 3))
        W[a, b], W[b, a] = -1.0, 1.0
        out.append(W)
    return out


# ------------------------------------------------------------------ null spaces and counts

@SETTINGS
@given(s=st.one_of(random_structures(), generated_structures()))
def test_self_stresses_and_mechanisms_span_the_null_spaces(s: tenseg.Structure) -> None:
    A = tenseg.equilibrium_matrix(s).toarray()
    ss = tenseg.self_stress(s)
    scale = max(np.abs(A).max(), 1.0)
    m, nf = s.n_members, A.shape[0]
    assert ss.self_stress.shape == (m, ss.n_self_stress)
    assert ss.mechanisms.shape == (nf, ss.n_mechanisms)
    # null-space membership: the columns are unit vectors (the states as forces, D x)
    X = ss.self_stress
    assert np.abs(A @ X).max(initial=0.0) <= 1e-9 * scale * max(1.0, np.abs(X).max(initial=0))
    U = ss.mechanisms
    assert np.abs(A.T @ U).max(initial=0.0) <= 1e-9 * scale
    np.testing.assert_allclose(U.T @ U, np.eye(ss.n_mechanisms), atol=1e-10)
    # the counts, against numpy's rank of the dense matrix
    r = int(np.linalg.matrix_rank(A)) if A.size else 0
    assert ss.rank == r
    assert ss.n_self_stress == m - r
    assert ss.n_mechanisms == nf - r
    assert ss.n_self_stress - ss.n_mechanisms == m - nf  # Maxwell-Calladine
    assert ss.n_rigid_modes + ss.n_internal_mechanisms == ss.n_mechanisms


# ------------------------------------------------------------------ stiffness

@SETTINGS
@given(s=random_structures(), data=st.data())
def test_K_is_symmetric_for_any_force_densities(s: tenseg.Structure, data: st.DataObject
                                                ) -> None:
    m = s.n_members
    sigma = np.array(data.draw(st.lists(st.floats(-5, 5), min_size=m, max_size=m)))
    kappa = np.array(data.draw(st.lists(st.floats(0.1, 50), min_size=m, max_size=m)))
    for keep in (False, True):
        K = tenseg.stiffness_matrix(s, force_density=sigma, stiffness=kappa,
                                    keep_supports=keep)
        assert abs(K - K.T).max() <= 1e-14 * max(abs(K).max(), 1.0)


@SETTINGS
@given(s=random_structures(supports=False), data=st.data())
def test_rigid_motions_are_in_the_kernel_of_K_exactly_at_equilibrium(
        s: tenseg.Structure, data: st.DataObject) -> None:
    """K vec(Omega N) = vec(Omega F): the material part sees no stretch in a rotation
    (m^T Omega m = 0) and the geometric part is C^T Sigma C kron I (Sec. 2.5)."""
    m, d, n = s.n_members, s.dim, s.n_nodes
    ss = tenseg.self_stress(s)
    if ss.n_self_stress and data.draw(st.booleans()):
        # a force density in equilibrium: a combination of the self-stress states
        w = np.array(data.draw(st.lists(st.floats(-1, 1), min_size=ss.n_self_stress,
                                        max_size=ss.n_self_stress)))
        sigma = ss.self_stress @ w
    else:
        sigma = np.array(data.draw(st.lists(st.floats(-2, 2), min_size=m, max_size=m)))
    kappa = np.array(data.draw(st.lists(st.floats(0.1, 20), min_size=m, max_size=m)))
    K = tenseg.stiffness_matrix(s, force_density=sigma, stiffness=kappa).toarray()
    N = s.nodes
    C = s.C.toarray()
    F = N @ C.T @ np.diag(sigma) @ C  # internal nodal forces; 0 at an equilibrium
    scale = max(np.abs(K).max(), 1.0)
    for t in np.eye(d):  # translations: always in the kernel (C 1 = 0)
        assert np.abs(K @ vec(np.outer(t, np.ones(n)))).max() <= 1e-12 * scale
    for W in _skews(d):
        KU = K @ vec(W @ N)
        np.testing.assert_allclose(KU, vec(W @ F), atol=1e-11 * scale)
    residual = np.abs(tenseg.equilibrium_residual(s, sigma)).max(initial=0.0)
    rotations = max(np.abs(K @ vec(W @ N)).max() for W in _skews(d))
    if residual <= 1e-12 * scale:  # at an equilibrium: every rigid motion in the kernel
        assert rotations <= 1e-10 * scale
    elif residual > 1e-6 * scale:  # out of equilibrium: the rotations are not
        assert rotations > 1e-9 * scale


# ------------------------------------------------------------------ affine and dual

@SETTINGS
@given(s=random_structures(supports=False), data=st.data())
def test_affine_invariance_of_the_statics(s: tenseg.Structure, data: st.DataObject) -> None:
    d = s.dim
    T = np.eye(d) * data.draw(st.floats(0.5, 2.0)) + np.reshape(
        data.draw(st.lists(st.floats(-0.4, 0.4), min_size=d * d, max_size=d * d)), (d, d))
    t = data.draw(st.lists(st.floats(-10, 10), min_size=d, max_size=d))
    s2 = tenseg.affine(s, T, t)
    A = tenseg.equilibrium_matrix(s).toarray()
    A2 = tenseg.equilibrium_matrix(s2).toarray()
    blocks = np.kron(np.eye(s.n_nodes), T)  # node-major: each node's d rows times T
    np.testing.assert_allclose(A2, blocks @ A, atol=1e-12 * max(np.abs(A2).max(), 1.0))
    a, b = tenseg.self_stress(s), tenseg.self_stress(s2)
    assert (a.rank, a.n_self_stress, a.n_mechanisms) == (b.rank, b.n_self_stress,
                                                         b.n_mechanisms)
    if a.n_self_stress:  # the same self-stress space: each basis in the other's null space
        assert np.abs(A2 @ a.self_stress).max() <= 1e-9 * max(np.abs(A2).max(), 1.0)
    assert tenseg.prestress(s).feasible == tenseg.prestress(s2).feasible


@SETTINGS
@given(s=st.one_of(random_structures(supports=False), generated_structures()))
def test_dual_invariance_of_the_statics(s: tenseg.Structure) -> None:
    du = tenseg.dual(s)
    mb = s.n_bars
    A = tenseg.equilibrium_matrix(s).toarray()
    Ad = tenseg.equilibrium_matrix(du).toarray()
    order = np.r_[mb:s.n_members, 0:mb]  # the dual lists the old strings first
    np.testing.assert_array_equal(Ad, A[:, order])
    a, b = tenseg.self_stress(s), tenseg.self_stress(du)
    assert (a.rank, a.n_self_stress, a.n_mechanisms) == (b.rank, b.n_self_stress,
                                                         b.n_mechanisms)
    pa, pb = tenseg.prestress(s), tenseg.prestress(du)
    assert pa.feasible == pb.feasible
    if pa.feasible:  # -sigma, reordered, is a strict prestress of the dual
        flipped = -pa.force_density[order]
        assert np.abs(Ad @ flipped).max() <= 1e-8 * max(np.abs(flipped).max(), 1.0) * \
            max(np.abs(A).max(), 1.0)
        assert np.all(np.where(du.is_bar, flipped < 0, flipped > 0))
    back = tenseg.dual(du)
    np.testing.assert_array_equal(back.nodes, s.nodes)
    np.testing.assert_array_equal(back.bars, s.bars)
    np.testing.assert_array_equal(back.strings, s.strings)
    if s.force_density is not None:
        np.testing.assert_array_equal(back.force_density, s.force_density)


# ------------------------------------------------------------------ save and load

def _same(a: tenseg.Structure, b: tenseg.Structure) -> None:
    np.testing.assert_array_equal(a.nodes, b.nodes)
    np.testing.assert_array_equal(a.bars, b.bars)
    np.testing.assert_array_equal(a.strings, b.strings)
    for name in ("force_density", "stiffness", "rest_length", "mass", "loads", "supports"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None) == (y is None), name
        if x is not None:
            np.testing.assert_array_equal(np.asarray(x), np.asarray(y), err_msg=name)


@SETTINGS
@given(s=st.one_of(random_structures(), generated_structures()),
       fmt=st.sampled_from(["json", "yaml"]), data=st.data())
def test_save_load_identity(tmp_path: Path, s: tenseg.Structure, fmt: str,
                            data: st.DataObject) -> None:
    m = s.n_members
    if data.draw(st.booleans()):  # per-member data at full precision
        s = s.with_stiffness(np.array(data.draw(st.lists(
            st.floats(1e-3, 1e6, allow_subnormal=False), min_size=m, max_size=m))))
    back = tio.loads(tio.dumps(s, fmt), fmt)
    _same(s, back)
    path = tenseg.save(s, tmp_path / f"s.{fmt}")
    again = tenseg.load(path)
    _same(s, again)
    np.testing.assert_array_equal(tenseg.equilibrium_matrix(again).toarray(),
                                  tenseg.equilibrium_matrix(s).toarray())
    assert tio.dumps(again, fmt) == tio.dumps(s, fmt)  # a fixed point after one write
