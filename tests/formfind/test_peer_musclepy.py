"""A peer's numbers (issue 22): MusclePy's published nonlinear examples, rebuilt in tenseg.

Source: MusclePy, the Python core of Muscle (J. Feron, UCLouvain), repository
JonasFeron/Muscle, commit 46d146a51fc5bbeadca41d6df340cdbf7c0e0563, files

* tests/MusclePyTests/solvers/dr/test_dr_simplex.py (the experimental simplex of
  Feron, Rhode-Barbarigos and Latteur, ASCE J. Struct. Eng. 149(7), 2023, under
  its self-weight with the struts lengthened by 0.835 mm and one top cable
  shortened by 35 mm; the expected forces and coordinates are printed to 15
  digits, "from Landolf Rhode Barbarigos' MATLAB implementation", and asserted
  there to rtol 1e-2);
* tests/MusclePyTests/solvers/dr/test_dr_2cables.py, test_dr_3simplecables.py,
  test_dr_3complexcables.py (cables loaded from the unstressed state, one going
  slack; analytic values printed to 6 digits).

The same structures are built here and solved by Newton's method
(:func:`tenseg.statics.nonlinear.nonlinear_statics`) and by dynamic relaxation
(:func:`tenseg.formfind.relaxation.dynamic_relaxation`, theirs is dynamic
relaxation too).  Their conventions translate as: coordinates in m; E in MPa times
A in mm^2 gives EA in N; the *free length* l0 is the initial length plus the
``free_length_variation``; the tension is EA (l - l0)/l0 (their
``elastic_elongation / flexibility``, flexibility l0/EA), so the stiffness is
EA/l0; ``dof`` True is free (a supported coordinate is ``not dof``); a cable with
E_compression = 0 is a tenseg string (slack, no compression); loads (n, 3) are W^T.

Besides the printed numbers, ``MUSCLEPY_*`` hold what musclepy 1.1.0 (PyPI; its
solvers/dr/main.py is the one of the commit above) computes for the same inputs
with its tolerances tightened (``zero_residual_rtol=1e-12`` or 1e-13,
``max_ke_reset`` raised), run once in a separate environment; this suite does not
import musclepy.

What matches (measured): musclepy's own converged numbers to 1e-11 relative and
1e-12 m; the printed analytic values of the cable tests to the digits printed
(the last digit of 7037.17 and of the 3-complex tensions within the rounding of
the printed load or the analytic approximation, as their atol allows); the
printed MATLAB simplex to 8.2e-3 with the test's loads (+z, as MusclePy itself:
its assertion is rtol 1e-2), and to 9.0e-4 (forces) and 0.037 mm (coordinates)
with the self-weight pointing down (-z), which is evidently what the MATLAB model
had.  The remaining 9e-4 is within the inputs' precision, and its cause is not
determined: a change of the shortened cable's free length by 0.034 mm (the
caliper's stated precision, +-0.03 mm, in the paper's Appendix B) brings the forces
to 2.7e-6, the strain on the initial length EA (l - l0)/l_initial to 1.6e-5, and
neither the coordinates below 0.026 mm; the vertical cables' modulus of the paper
(72.19 GPa) makes it worse (3.8e-3).
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import Structure
from tenseg.formfind.relaxation import dynamic_relaxation
from tenseg.statics.nonlinear import nonlinear_statics

# ---------------------------------------------------------------- the simplex
SIMPLEX_NODES = np.array([  # mm, test_dr_simplex.py setUp
    [0.00, -2043.82, 0.00], [0.00, 0.00, 0.00], [1770.00, -1021.91, 0.00],
    [590.00, -2201.91, 1950.00], [-431.91, -431.91, 1950.00],
    [1611.91, -431.91, 1950.00]]) * 1e-3
SIMPLEX_FREE = np.array([  # their dof: True where free
    [False, True, False], [False, False, False], [True, True, False],
    [True, True, True], [True, True, True], [True, True, True]])
SIMPLEX_ENDS = np.array([[2, 4], [1, 3], [0, 5],  # struts
                         [1, 2], [0, 1], [0, 2], [4, 5], [3, 4], [3, 5], [2, 5], [1, 4],
                         [0, 3]])
SIMPLEX_EA = np.r_[np.full(3, 70390.0 * 364.4), np.full(9, 71750.0 * 50.3)]  # N
SIMPLEX_DL = np.r_[np.full(3, 0.835e-3), 0, 0, 0, 0, 0, -35e-3, 0, 0, 0]  # m
# printed in test_dr_simplex.py, "from Landolf Rhode Barbarigos' MATLAB implementation"
MATLAB_TENSION = np.array([
    -9848.26151894298, -9882.41664832343, -9874.50280077890, 3953.87930064950,
    3835.52819661200, 3808.51599478652, 3859.21359327111, 3858.16975358279,
    3947.80984861979, 6653.65253640084, 6677.35302197632, 6744.48294062936])
MATLAB_NODES = np.array([
    [0.00, -2045.97206933403, 0.00], [0.00, 0.00, 0.00],
    [1771.89364968302, -1023.06835531595, 0.00],
    [616.024764975095, -2197.43254689303, 1946.45254155930],
    [-427.528116330227, -437.602999235727, 1953.63046329029],
    [1618.37958793442, -454.066751469362, 1960.50103999593]]) * 1e-3
# musclepy 1.1.0, main_dynamic_relaxation on the inputs of test_dr_simplex.py (loads +z),
# zero_residual_rtol=1e-12, atol=1e-14, max_ke_reset=1e5: 231,852 steps, residual 1.9e-9 N
MUSCLEPY_TENSION = np.array([
    -9797.95896694444, -9834.13921469876, -9826.415183155825, 3930.146162588981,
    3813.4891289465672, 3784.584568150109, 3835.7556103966253, 3834.7235112132444,
    3925.664549885423, 6708.4443223558455, 6730.101366856837, 6798.605044712339])
MUSCLEPY_NODES = np.array([
    [0.0, -2045.979609687249, 0.0], [0.0, 0.0, 0.0],
    [1771.898966695289, -1023.072238548209, 0.0],
    [611.6975393682239, -2197.433606329573, 1947.877526591712],
    [-425.2766336684103, -433.7117550491619, 1955.048384388539],
    [1620.561930312225, -457.8533824531048, 1961.824349338453]]) * 1e-3


def supports_of(free: np.ndarray) -> list[tuple[int, str]]:
    """MusclePy's dof mask (n, 3), True free, as tenseg's (node, "axes held") pairs."""
    return [(i, "".join(a for a, f in zip("xyz", row, strict=True) if not f))
            for i, row in enumerate(free) if not row.all()]


def peer_structure(nodes, ends, EA, dl, free, n_bars=0):
    """The structure with free lengths initial + dl and stiffness EA / l0 (module notes)."""
    N = np.asarray(nodes, dtype=float).T
    ends = np.asarray(ends)
    l0 = np.linalg.norm(N[:, ends[:, 1]] - N[:, ends[:, 0]], axis=0) + np.asarray(dl)
    return Structure(N, bars=ends[:n_bars], strings=ends[n_bars:],
                     supports=supports_of(np.asarray(free)), stiffness=EA / l0,
                     rest_length=l0)


def simplex_loads(sign: float) -> np.ndarray:
    W = np.zeros((3, 6))
    W[2, :3], W[2, 3:] = 45.7, 41.6  # N, self-weight per node (test_dr_simplex.py)
    return sign * W


@pytest.fixture(scope="module")
def simplex():
    return peer_structure(SIMPLEX_NODES, SIMPLEX_ENDS, SIMPLEX_EA, SIMPLEX_DL, SIMPLEX_FREE,
                          n_bars=3)


@pytest.mark.parametrize("method", ["newton", "dr"])
def test_simplex_matches_musclepy_and_the_printed_matlab_forces(simplex, method):
    W = simplex_loads(+1.0)  # as in test_dr_simplex.py
    if method == "newton":
        p = nonlinear_statics(simplex, loads=W, steps=1)
        assert p.converged and p.final.verdict == "stable"
        T, N = p.final.member_forces, p.final.nodes
    else:
        d = dynamic_relaxation(simplex, loads=W, tol=1e-12)
        assert d.converged
        T, N = d.force_density * d.structure.lengths, d.structure.nodes
    # musclepy's own converged answer: measured 1.1e-12 relative, 1.3e-14 m
    assert np.abs(T / MUSCLEPY_TENSION - 1).max() <= 1e-10
    assert np.abs(N - MUSCLEPY_NODES.T).max() <= 1e-11
    # the printed MATLAB numbers at MusclePy's own tolerance (measured 8.2e-3, 4.3 mm)
    np.testing.assert_allclose(T, MATLAB_TENSION, rtol=1e-2)
    np.testing.assert_allclose(N.T.ravel(), MATLAB_NODES.ravel(), rtol=1e-2, atol=1e-3)


def test_simplex_with_the_self_weight_down_matches_matlab_to_its_input_precision(simplex):
    p = nonlinear_statics(simplex, loads=simplex_loads(-1.0), steps=1)
    T, N = p.final.member_forces, p.final.nodes
    assert np.abs(T / MATLAB_TENSION - 1).max() <= 1e-3  # measured 9.0e-4
    assert np.abs(N - MATLAB_NODES.T).max() <= 4e-5  # measured 3.7e-5 m
    # with the loads up, ten times worse: the sign of the printed script's loads is the cause
    up = nonlinear_statics(simplex, loads=simplex_loads(+1.0), steps=1).final
    assert np.abs(up.member_forces / MATLAB_TENSION - 1).max() >= 5e-3


# ------------------------------------------------------------------ the cables
CABLE_EA = 70000.0 * np.pi * 4.0 ** 2  # 8 mm rods, E = 70 GPa (N)
HELD = [False, False, False]
TWO_CABLES = dict(nodes=[[-2, 0, 0], [0, 0, 0], [2, 0, 0]], ends=[[0, 1], [1, 2]],
                  free=[HELD, [True, False, True], HELD])
THREE_SIMPLE = dict(nodes=[[2, 0, 1], [0, 0, 0], [4, 0, 0], [2, 0, 0]],
                    ends=[[0, 3], [1, 3], [2, 3]], free=[HELD] * 3 + [[True] * 3])
THREE_COMPLEX = dict(THREE_SIMPLE, nodes=[[0, 0, 1], [0, 0, 0], [4, 0, 0], [2, 0, 0]])

# (case, node loaded, load z (N), dl (m), printed tensions, printed node, printed atol (N, m),
#  musclepy 1.1.0 at zero_residual_rtol=1e-13: tensions, node)
CASES = {
    "test_dr_2cables.test_2cables_loading": (
        TWO_CABLES, 1, 888.808, [0, 0], [7037.17, 7037.17], [0, 0, 0.126554], (0.01, 1e-6),
        [7037.175712280601] * 2, [0, 0, 0.1265544096774060]),
    "test_dr_3simplecables.test_cable_slackening_under_loading": (
        THREE_SIMPLE, 3, 888.808, [0, 0, 0], [0.0, 7037.17, 7037.17], [2, 0, 0.126554],
        (0.01, 1e-6), [0.0, 7037.175711611823, 7037.175711611823], [2, 0, 0.126554409671385]),
    "test_dr_3simplecables.test_cable_prestressing": (
        THREE_SIMPLE, 3, 0.0, [-126.775e-3, 0, 0], [888.808, 7037.17, 7037.17],
        [2, 0, 0.126554], (0.01, 1e-6), [888.8082149944854, 7037.176848233386,
                                         7037.176848233386], [2, 0, 0.126554419901919]),
    "test_dr_3complexcables.test_nonlinear_prestress": (
        THREE_COMPLEX, 3, 0.0, [-52.110e-3, 0, 0], [1823.48, 5365.62, 7037.17],
        [2 - 0.000476, 0, 0.118795], (0.2, 1e-6),
        [1823.5256777958168, 5365.705624907963, 7037.301546253341],
        [1.999524086332028, 0, 0.118795724319981]),
    "test_dr_3complexcables.test_cable_slackening": (
        THREE_COMPLEX, 3, 0.0, [0, -7.984e-3, 0], [0.0, 7037.17, 7037.17],
        [2 - 0.004000, 0, 0.0], (0.04, 1e-6), [0.0, 7037.139339075922, 7037.139339071761],
        [1.996000016032001, 0, 0]),
}


@pytest.mark.parametrize("name", list(CASES))
def test_cables_match_the_printed_values_and_musclepy(name):
    geo, node, fz, dl, printed_t, printed_x, (atol_t, atol_x), mp_t, mp_x = CASES[name]
    s = peer_structure(geo["nodes"], geo["ends"], CABLE_EA, dl, geo["free"])
    W = np.zeros((3, s.n_nodes))
    W[2, node] = fz
    d = dynamic_relaxation(s, loads=W, tol=1e-13)
    assert d.converged
    T, X = d.force_density * d.structure.lengths, d.structure.nodes[:, node]
    np.testing.assert_allclose(T, printed_t, atol=atol_t)  # their assertion
    np.testing.assert_allclose(X, printed_x, atol=atol_x)
    np.testing.assert_allclose(T, mp_t, rtol=1e-10, atol=1e-6)  # a slack cable: 0 vs -1e-7 N
    np.testing.assert_allclose(X, mp_x, rtol=0, atol=1e-11)
    if fz == 0.0:  # prestressed by actuation: Newton from the unstressed shape reaches it too
        p = nonlinear_statics(s, loads=W, steps=1)
        assert p.converged
        np.testing.assert_allclose(p.final.member_forces, T, rtol=1e-10, atol=1e-6)
        np.testing.assert_allclose(p.final.nodes, d.structure.nodes, rtol=0, atol=1e-11)


def test_loaded_unstressed_cables_are_a_mechanism_for_newton_with_a_clear_message():
    """Their loading cases start from straight, unstressed cables: a mechanism under the
    load, which dynamic relaxation passes (above) and Newton's tangent cannot."""
    from tenseg.errors import SolverError

    geo = TWO_CABLES
    s = peer_structure(geo["nodes"], geo["ends"], CABLE_EA, [0, 0], geo["free"])
    W = np.zeros((3, 3))
    W[2, 1] = 888.808
    with pytest.raises(SolverError, match="mechanism"):
        nonlinear_statics(s, loads=W)
