"""A peer's numbers (issue 22): TsgFEM's published static examples, rebuilt in tenseg.

Source: TsgFEM (Tensegrity Finite Element Method, M. Chen, S. Ma et al., MATLAB),
repository Muhao-Chen/Tensegrity_Finite_Element_Method_TsgFEM, commit
f26da6a2ad8e1ddb59bf8d32d864769f9ad139ac, the published runs of
Software_Verification_and_Examples/Statics_Examples/:

* 01_tower/main_tower_static.m and its saved workspace tower_static_linear_elastic.mat:
  the 2-stage prism tower (R = 10 m, h = 30 m, class 2) under a horizontal 9 kN at
  node 4, its three top nodes pulled up 5 m (forced motion) and its first bar
  shortened by 0.3 m (actuation), strings that may take compression ("for compare with
  ANSYS");
* 06_half_Tbar/main_half_Tbar_static.m, half_Tbar_linear_elastic_slack_1.mat: the half
  T-bar (one bar, two strings) under 10 kN sideways, one string going slack;
* 02_3D_Dbar/main_folding_3d_Dbar.m, 3d_Dbar_linear_elastic.mat: the 3D D-bar folded by
  its rest lengths (the vertical string -5 m, the three others +3 m);
* 03_lander/main_lander.m, tensegrity_balllinear_elastic.mat: the free-standing 6-bar
  lander with four strings shortened by 0.5 m.  With no supports its position is not
  determined: TsgFEM's regularised Newton (K + u I) lets it turn 4.5 degrees and move
  0.18 m, tenseg projects the rigid motions out; the shapes are compared after the
  best rigid fit (Kabsch).

Each .mat holds the inputs (N, C, E, A, l0, the load, forced motion and rest-length
histories w_t, dnb_t, l0_t) and the outputs (n_t, t_t: coordinates and member forces
at each of 100 load steps) of TsgFEM's modified Newton method (static_solver2.m,
static_solver.m; it stops when the out-of-balance norm is below 1e-5 N); the numbers
below are those of the last step, to all the digits stored (read once with
scipy.io.loadmat; the suite reads no .mat).  Conventions: coordinates, forces and
lengths in SI; C rows -1 at the first node; the member force E A (l - l0)/l0, as
tenseg's, so the stiffness is E A / l0; Ib's columns are the held coordinates; a
member that may take both signs (material{2} = 0, no slack) is a tenseg bar, a string
that slackens (material{2} = 1) a tenseg string; the forced motion is the held nodes
moved before the path starts (the state is path-independent here: the equilibrium
is unique and stable).  Solved by Newton (load steps) and by dynamic relaxation (the
full load at once), which agree with each other and with TsgFEM alike.

Measured (of the largest force; m): the tower's forces to 1.5e-12 (3.5e-12 member by
member) and its nodes to 9.5e-13 m, 11 and 13 digits; the half T-bar's to 6.1e-10
and 2.1e-12 m; the D-bar's to 6.9e-10 and 2.2e-8 m, which is TsgFEM's own
convergence there (its final out-of-balance force is 4.9e-5 N, the forces of its
bars at the two ends differ by 1.2e-4 N, its node 2 is 2.2e-8 m off the symmetry
plane; ours are equal and on the plane to 1.6e-14 m); the lander's forces to 3.9e-13
and its shape to 5.4e-13 m (Newton), 7.8e-13 and 3.9e-12 m (dynamic relaxation).
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import Structure
from tenseg.formfind.relaxation import dynamic_relaxation
from tenseg.statics.nonlinear import nonlinear_statics

CASES = {
    "tower": dict(
        bars=[[0, 4], [1, 5], [2, 3], [4, 8], [5, 6], [3, 7]],
        strings=[[3, 4], [4, 5], [5, 3], [6, 7], [7, 8], [8, 6], [0, 3], [1, 4], [2, 5],
                 [3, 6], [4, 7], [5, 8]],
        nodes=[[10.0, -4.999999999999998, -5.000000000000004, 8.660254037844386,
             -8.660254037844378, -4.2862637970157365e-15,
             4.999999999999999, -10.0, 4.999999999999973],
            [0.0, 8.660254037844387, -8.660254037844386, 5.0, 5.000000000000013, -10.0,
             8.660254037844387, 6.123233995736766e-15, -8.660254037844402],
            [0.0, 0.0, 0.0, 30.0, 30.0, 30.0, 60.0, 60.0, 60.0]],
        held=[0, 1, 2, 3, 4, 5, 6, 7, 8, 20, 23, 26],  # 0-based coordinates 3 i + axis (their Ib)
        moved={20: 5.0, 23: 5.0, 26: 5.0},  # forced motion (m)
        loads={9: 9000.0},  # N at coordinates
        E=[206043956043.95602, 206043956043.95602, 206043956043.95602,
            206043956043.95602, 206043956043.95602, 206043956043.95602,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542],
        A=[0.08870013911190683, 0.08870013911190686, 0.08870013911190686,
            0.08870013911190681, 0.08870013911190686, 0.08870013911190681,
            0.0004581174561287786, 0.0004581174561287789,
            0.00045811745612877886, 0.00022905872806438913,
            0.00022905872806438897, 0.00022905872806438932,
            0.0006973305097281041, 0.0006973305097281041,
            0.0006973305097281041, 0.000697330509728104,
            0.0006973305097281041, 0.0006973305097281039],
        l0=[35.68219463340943, 35.68219463340943, 35.68219463340943, 35.68219463340943,
            35.68219463340943, 35.68219463340943, 17.292668608495948,
            17.292668608495962, 17.29266860849596, 17.292668608495955,
            17.292668608495944, 17.292668608495973, 30.3943747371953,
            30.3943747371953, 30.3943747371953, 30.3943747371953,
            30.394374737195303, 30.394374737195292],
        dl0={0: -0.3},  # their ind_dl0 (0-based), dl0 (m)
        final_nodes=[[10.0, -4.999999999999998, -5.000000000000004, 9.142259588025533,
             -0.6009544114183621, -7.74288512677903, 6.900990047350015,
             3.3096775917253907, -9.212663500901511],
            [0.0, 8.660254037844387, -8.660254037844386, -4.288810872545768,
             9.506602010822279, -5.833654008180793, -7.375663586042122,
             9.175681413709293, -2.1654245342795733],
            [0.0, 0.0, 0.0, 32.47075090298145, 32.39502657998972, 32.494065345941934,
             65.0, 65.0, 65.0]],
        final_forces=[2144179.3042326267, 1737201.0238909314, 1748782.6249379623,
            1887596.3023534815, 1705548.6509511378, 1755430.024009102,
            -812068.7810605451, -747098.5156064635, -678470.3480130018,
            -358560.9798316621, -400660.69877045846, -359991.2688550871,
            4131702.4586452316, 4025871.361120846, 4075745.8958608583,
            4111069.381432725, 4264792.139145131, 4099035.2511692974],
        residual=4.236036528897667e-06),
    "half_tbar": dict(
        bars=[[1, 3]],
        strings=[[0, 3], [2, 3]],
        nodes=[[-1.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0]],
        held=[0, 1, 2, 3, 4, 5, 6, 7, 8, 10],  # 0-based coordinates 3 i + axis (their Ib)
        moved={},  # forced motion (m)
        loads={9: 10000.0},  # N at coordinates
        E=[206043956043.95602, 206043956043.95602, 206043956043.95602],
        A=[5.558532146071175e-05, 1.1785113019775802e-06, 1.1785113019775792e-06],
        l0=[1.0000043656799977, 1.4140076828544716, 1.4140076828544716],
        dl0={},  # their ind_dl0 (0-based), dl0 (m)
        final_nodes=[[-1.0, 0.0, 1.0, 0.12802678883395313],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.9908954889062259]],
        final_forces=[-9991.319866598958, 15014.387454101825, 0.0],
        residual=9.03576412455074e-06),
    "dbar": dict(
        bars=[[0, 2], [0, 4], [0, 3], [1, 2], [1, 4], [1, 3]],
        strings=[[2, 3], [3, 4], [4, 2], [0, 1]],
        nodes=[[0.0, 6.0, 3.0, 3.0, 3.0],
            [0.0, 0.0, 0.0, -0.9456224072877139, 0.9456224072877139],
            [0.0, 0.0, 1.091910702798607, -0.5459553513993035, -0.5459553513993035]],
        held=[0, 1, 2, 4, 5],  # 0-based coordinates 3 i + axis (their Ib)
        moved={},  # forced motion (m)
        loads={},  # N at coordinates
        E=[206043956043.95602, 206043956043.95602, 206043956043.95602,
            206043956043.95602, 206043956043.95602, 206043956043.95602,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542],
        A=[0.0014947102824499087, 0.0014947102824499087, 0.0014947102824499087,
            0.0014947102824499087, 0.0014947102824499087,
            0.0014947102824499087, 1.1450119206135572e-05,
            1.1450119206135574e-05, 1.1450119206135572e-05,
            8.173273395995094e-05],
        l0=[3.192570089361355, 3.192570089361355, 3.192570089361355, 3.192570089361355,
            3.192570089361355, 3.192570089361355, 1.8882049933566227,
            1.888204993356623, 1.8882049933566227, 5.990356125673278],
        dl0={9: -5.0, 6: 3.0, 7: 3.0, 8: 3.0},  # their ind_dl0 (0-based), dl0 (m)
        final_nodes=[[0.0, 0.997026606764176, 0.498513303385988, 0.49851330338598693,
             0.49851330338598765],
            [0.0, 0.0, -2.1803474334305712e-08, -2.730120763405672, 2.730120785209146],
            [0.0, 0.0, 3.152471927933144, -1.5762359828489345, -1.5762359450842092]],
        final_forces=[-89286.0010451791, -89286.0010451791, -89286.00104513628, -89286.0011626885,
            -89286.0011626885, -89286.00116264564, 101833.21466871457,
            101833.21466871459, 101833.21466871441, 41837.609770188494],
        residual=4.9362501808935834e-05),
    "lander": dict(
        bars=[[0, 1], [2, 3], [4, 5], [6, 7], [8, 9], [10, 11]],
        strings=[[1, 4], [1, 5], [1, 8], [1, 10], [3, 4], [3, 5], [3, 9], [3, 11], [0, 6],
                 [0, 7], [0, 8], [0, 10], [2, 6], [2, 7], [2, 9], [2, 11], [4, 8], [4, 9],
                 [6, 8], [6, 9], [5, 10], [5, 11], [7, 10], [7, 11]],
        nodes=[[0.25, 0.25, -0.25, -0.25, 0.0, 0.0, 0.0, 0.0, 0.5, -0.5, 0.5, -0.5],
            [0.0, 0.4472135954999579, 0.0, 0.4472135954999579, -0.11180339887498948,
             0.7826237921249264, -0.33541019662496846, 0.5590169943749475,
             0.0, 0.0, 0.4472135954999579, 0.4472135954999579],
            [2.0, 2.8944271909999157, 2.0, 2.8944271909999157, 2.8944271909999157,
             2.447213595499958, 2.447213595499958, 2.0, 2.5590169943749475,
             2.5590169943749475, 2.3354101966249683, 2.3354101966249683]],
        held=[],  # 0-based coordinates 3 i + axis (their Ib)
        moved={},  # forced motion (m)
        loads={},  # N at coordinates
        E=[206043956043.95602, 206043956043.95602, 206043956043.95602,
            206043956043.95602, 206043956043.95602, 206043956043.95602,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542,
            75998509224.17542, 75998509224.17542, 75998509224.17542],
        A=[0.002485851146746587, 0.002485851146746587, 0.002485851146746589,
            0.0024858511467465887, 0.0024858511467465887,
            0.0024858511467465887, 0.0003336724891408772,
            0.00033367248914087724, 0.00033367248914087713,
            0.000333672489140877, 0.000333672489140877,
            0.0003336724891408773, 0.0003336724891408773,
            0.0003336724891408772, 0.00033367248914087724,
            0.0003336724891408774, 0.0003336724891408765,
            0.00033367248914087697, 0.0003336724891408777,
            0.00033367248914087746, 0.00033367248914087713,
            0.00033367248914087724, 0.00033367248914087724,
            0.0003336724891408773, 0.0003336724891408777,
            0.0003336724891408775, 0.00033367248914087724,
            0.00033367248914087724, 0.0003336724891408775,
            0.00033367248914087757],
        l0=[1.0001952764179478, 1.0001952764179478, 1.0001952764179478,
            1.0001952764179478, 1.0001952764179478, 1.0001952764179478,
            0.6113881618939615, 0.6113881618939614, 0.6113881618939614,
            0.6113881618939614, 0.6113881618939614, 0.6113881618939614,
            0.6113881618939614, 0.6113881618939615, 0.6113881618939614,
            0.6113881618939615, 0.6113881618939615, 0.6113881618939614,
            0.6113881618939614, 0.6113881618939614, 0.6113881618939615,
            0.6113881618939614, 0.6113881618939614, 0.6113881618939614,
            0.6113881618939614, 0.6113881618939614, 0.6113881618939614,
            0.6113881618939614, 0.6113881618939614, 0.6113881618939613],
        dl0={6: -0.5, 7: -0.5, 8: -0.5, 9: -0.5},  # their ind_dl0 (0-based), dl0 (m)
        final_nodes=[[0.2454169078252946, 0.2316375042922441, -0.34503678641723556,
             -0.23117341859117568, 0.19052504689800853, 0.1905253048057466,
             0.05291044767061862, 0.052910742481739964,
             0.31876853006144035, -0.5126271742121822, 0.3187684952732271,
             -0.5126269005956234],
            [-0.08891954880205723, 0.3391872162619245, 0.019988476909110858,
             0.45811794590275084, -0.04552336241540918, 0.7256730374238599,
             -0.329323458136456, 0.5522215361631618, 0.32927850704795675,
             -0.1604218278292641, 0.2252546996876368, 0.657747129312027],
            [1.822160794624312, 2.6783741826990797, 2.0399764173282073,
             2.916235295526339, 2.8729485272817903, 2.487350267538701,
             2.443284062091569, 2.0025114965583137, 2.5285270785270018,
             2.70186685296371, 2.580538990276524, 2.292782310925842]],
        final_forces=[-21928099.495565753, -7124982.260192223, -70654441.58190648,
            -7475546.586731158, -10166370.359884286, -10166370.359884797,
            73234567.02223806, 73234567.02223802, 14167853.514095206,
            14167853.514095247, 1945736.3424910712, 1945736.3424911282,
            4196889.701411101, 4196889.7014111355, 3396927.582036044,
            3396927.5820359765, 8824749.86528411, 8824749.865284119,
            2249002.742841609, 2249002.7428416023, 3932958.9697945113,
            3932958.969794439, -3586134.644068476, 5032919.342689255,
            4311393.119645115, 1368407.1913320022, -3586134.6440685084,
            5032919.342689259, 4311393.119645145, 1368407.191332021],
        residual=7.320210780211185e-05),
}

# tolerance of the forces (relative to the largest) and of the nodes (m), from the
# measured agreement (module notes) with a margin
TOLERANCE = {"tower": (1e-10, 1e-10), "half_tbar": (2e-9, 1e-10), "dbar": (2e-9, 5e-8),
             "lander": (1e-11, 1e-10)}


def peer_structure(case: dict, slack: bool) -> tuple[Structure, np.ndarray]:
    """The structure at the start of the path (held nodes moved) and the load W."""
    N = np.array(case["nodes"], dtype=float)
    n = N.shape[1]
    for k, dz in case["moved"].items():
        N[k % 3, k // 3] += dz
    held = np.zeros(3 * n, dtype=bool)
    held[case["held"]] = True
    held = held.reshape(n, 3)
    supports = [(i, "".join(a for a, h in zip("xyz", held[i], strict=True) if h))
                for i in range(n) if held[i].any()]
    E, A, l0 = (np.array(case[k]) for k in ("E", "A", "l0"))
    kw = dict(bars=case["bars"], strings=case["strings"]) if slack else dict(
        bars=[*case["bars"], *case["strings"]])
    s = Structure(N, supports=supports, stiffness=E * A / l0, rest_length=l0, **kw)
    W = np.zeros(3 * n)
    for k, f in case["loads"].items():
        W[k] = f
    return s, W.reshape(n, 3).T


def rigid_fit(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """X moved by the rotation and translation that bring it nearest to Y (Kabsch)."""
    xc, yc = X.mean(axis=1, keepdims=True), Y.mean(axis=1, keepdims=True)
    U, _, Vt = np.linalg.svd((Y - yc) @ (X - xc).T)
    R = U @ np.diag([1.0, 1.0, np.linalg.det(U @ Vt)]) @ Vt
    return R @ (X - xc) + yc


@pytest.mark.parametrize("method", ["newton", "dr"])
@pytest.mark.parametrize("name", list(CASES))
def test_tsgfem_static_examples_reproduced(name, method):
    case = CASES[name]
    slack = name == "half_tbar"  # the one run with slack strings (material{2} = 1)
    s, W = peer_structure(case, slack)
    l0_end = np.array(case["l0"])  # their l0_t at the last step, bit for bit
    for k, dl in case["dl0"].items():
        l0_end[k] += dl
    if method == "newton":
        p = nonlinear_statics(s, loads=W, rest_length=l0_end, steps=10)
        assert p.converged and p.final.verdict == "stable"
        assert p.final.slack_members.tolist() == ([2] if slack else [])
        T, N = p.final.member_forces, p.final.nodes
    else:  # dynamic relaxation (0.5, 0.1, 0.2 s; 1,486, 196, 557 steps)
        d = dynamic_relaxation(s, loads=W, rest_length=l0_end, tol=1e-12)
        assert d.converged
        T, N = d.force_density * d.structure.lengths, d.structure.nodes
    f_tol, x_tol = TOLERANCE[name]
    forces = np.array(case["final_forces"])
    assert np.abs(T - forces).max() <= f_tol * np.abs(forces).max()
    theirs = np.array(case["final_nodes"])
    if name == "lander":  # free-standing: the shape, up to the rigid motion (module notes)
        N = rigid_fit(N, theirs)
    assert np.abs(N - theirs).max() <= x_tol
    if slack:  # TsgFEM's slack string carries exactly nothing, ours too
        assert T[2] == 0.0
