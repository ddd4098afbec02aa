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
  slack; analytic values printed to 6 digits);
* tests/MusclePyTests/solvers/nonlinear_dm/test_nonlinear_dm_2bars_truss.py and
  test_nonlinear_dm_prestressed_tight_rope.py (their Newton-Raphson: a two-bar truss
  under load and through a snap-through, a prestressed rope under two loads; printed
  values linear or approximate, asserted there to 2 %).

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

What matches (measured): musclepy's own converged dynamic-relaxation numbers to
1e-11 relative and 1e-12 m; the closed forms of the two-bar truss and of its
snap-through to 1e-11 (musclepy's steps without iterations drift by 0.14 % and
0.83 % there: a limitation of their method, which they state); the rope's
spreadsheet to 1e-11 once its law is translated; the cable tests' printed
coordinates to every printed digit (0.126554, 2 - 0.000476, 0.118795 truncated,
2 - 0.004) and tensions to 5 digits (7037.17 from EA 0.002 with the printed load
888.808 rounded: ours 7037.1757; 888.808 to all 6) or 4 (the 3-complex analytic
1823.48, 5365.62, 7037.17: ours 1823.526, 5365.706, 7037.302), within their atol; the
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


# ------------------------------------------- the nonlinear displacement method
# tests/MusclePyTests/solvers/nonlinear_dm/: MusclePy's incremental Newton-Raphson, load
# steps without iterations ("is_in_equilibrium will most probably be false"); their printed
# values are the linear or approximate analytic ones, asserted to 2 %.
BAR_EA = 2500.0 * 10000.0  # N, test_nonlinear_dm_2bars_truss.py
ROPE_EA = 50.0 * 100000.0  # N, test_nonlinear_dm_prestressed_tight_rope.py
LINE_FREE = [HELD, [True, False, True], HELD]


def two_bars(z: float, bars: bool = True, EA: float = BAR_EA, dl=(0.0, 0.0)):
    n = 2 if bars else 0
    return peer_structure([[0, 0, 0], [1, 0, z], [2, 0, 0]], [[0, 1], [1, 2]], EA, dl,
                          LINE_FREE, n_bars=n)


def down(fz: float) -> np.ndarray:
    W = np.zeros((3, 3))
    W[2, 1] = -fz
    return W


def test_two_bar_truss_under_load_is_the_closed_form():
    """test_vertical_load: 100 kN down at the apex of the 45-degree two-bar truss."""
    p = nonlinear_statics(two_bars(1.0), loads=down(1e5), steps=10)
    v, T = p.final.displacements[2, 1], p.final.member_forces
    # the closed form, 2 EA (L - sqrt2)/sqrt2 (1 - v)/L = -P, L = sqrt(1 + (1 - v)^2)
    # (brentq, xtol 1e-16): v = -5.681129514794098e-3 m, N = -70912.97172257278 N
    assert abs(v / -5.681129514794098e-3 - 1) <= 1e-10  # measured 8e-12
    np.testing.assert_allclose(T, -70912.97172257278, rtol=1e-10)
    # printed (linear, analytic) at their rtol 0.02: -5.6568e-3 m and P / sqrt2
    np.testing.assert_allclose(v, -5.6568e-3, rtol=0.02)
    np.testing.assert_allclose(T, -1e5 / np.sqrt(2), rtol=0.02)
    # musclepy 1.1.0 (numpy 2.2), n_steps=100 as the test: -5.688925125438876e-3 m and
    # -70911.21555433082 N, whose geometry gives -71014 N (0.14 % drift of the steps
    # without iterations, 142 N out of balance); ours is the closed form
    assert abs(v / -5.688925125438876e-3 - 1) <= 2e-3


def test_two_bar_snap_through_reaches_one_state_from_both_sides():
    """test_snap_through: 15 kN down on the apex at +0.1 m and at -0.1 m reach one state."""
    up, below = two_bars(0.1), two_bars(-0.1)
    stuck = nonlinear_statics(up, loads=down(15000.0), steps=10)
    assert not stuck.converged and stuck.limit_point  # load control stops at the limit
    a = nonlinear_statics(up, loads=down(15000.0), steps=10, method="arc-length").final
    b = nonlinear_statics(below, loads=down(15000.0), steps=10).final
    # closed form (brentq): z = -0.12244324434213295 m, N = 61710.32292173445 N
    for s in (a, b):
        assert abs(s.nodes[2, 1] / -0.12244324434213295 - 1) <= 1e-10
        np.testing.assert_allclose(s.member_forces, 61710.32292173445, rtol=1e-10)
    # musclepy 1.1.0, n_steps=100: z = -0.12346514311404 (up) and -0.122472121343043
    # (down), tensions 61080.9 and 61809.8 N: one state to their rtol 2e-2, not better
    np.testing.assert_allclose(a.nodes[2, 1], -0.12346514311404, rtol=2e-2)
    np.testing.assert_allclose(b.nodes[2, 1], -0.122472121343043, rtol=2e-2)


def test_prestressed_tight_rope_under_two_loads():
    """test_3stage_loading: prestress by -3.984 mm of free length, then 5109 N and 9988 N;
    the printed values come from the spreadsheet 'solution prestressed_tight_rope_3Load
    Stages.xlsx' beside the test, whose law is N = P + EA (l - l_span)/l_span (P = 20 kN)
    with the load approximated by 2 P u/l + EA (u/l)^3 (0.34 % above the exact 2 N u/l)."""
    rope = two_bars(0.0, bars=False, EA=ROPE_EA, dl=(-3.984e-3, -3.984e-3))
    for F, u, T in ((5109.0, -75.0e-3, 34043.0), (9988.0, -105.0e-3, 47487.0)):
        p = nonlinear_statics(rope, loads=down(F), steps=10).final
        np.testing.assert_allclose(p.nodes[2, 1], u, rtol=2e-2)  # their assertion
        np.testing.assert_allclose(p.member_forces, T, rtol=2e-2)
    # (measured, their free-length law: -75.0689 mm, 34124.50 N and -105.2328 mm,
    # 47718.74 N; musclepy 1.1.0 with n_steps=100: -75.33 mm, 34136.1 N)
    # the spreadsheet's law in tenseg terms: stiffness EA / l_span, rest length
    # l_span - P / stiffness; given its exact load at u = 75 and 105 mm, Newton lands on
    # u and on its column N (34042.780032894612, 47486.946775695522 N) to 1e-10
    kappa = ROPE_EA / 1.0
    sheet = Structure(np.array([[0.0, 1, 2], [0, 0, 0], [0, 0, 0]]), strings=[[0, 1], [1, 2]],
                      supports=supports_of(np.array(LINE_FREE)), stiffness=[kappa, kappa],
                      rest_length=[1 - 20000 / kappa] * 2)
    for u, N in ((0.075, 34042.780032894612), (0.105, 47486.946775695522)):
        p = nonlinear_statics(sheet, loads=down(2 * N * u / np.hypot(1, u)), steps=10).final
        assert abs(-p.nodes[2, 1] / u - 1) <= 1e-10  # measured 8e-12
        np.testing.assert_allclose(p.member_forces, N, rtol=1e-10)  # measured 7e-12
