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
  its rest lengths (the vertical string -5 m, the three others +3 m).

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
plane; ours are equal and on the plane to 1.6e-14 m).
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
        l0_end=[35.38219463340943, 35.68219463340943, 35.68219463340943, 35.68219463340943,
            35.68219463340943, 35.68219463340943, 17.292668608495948,
            17.292668608495962, 17.29266860849596, 17.292668608495955,
            17.292668608495944, 17.292668608495973, 30.3943747371953,
            30.3943747371953, 30.3943747371953, 30.3943747371953,
            30.394374737195303, 30.394374737195292],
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
        l0_end=[1.0000043656799977, 1.4140076828544716, 1.4140076828544716],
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
        l0_end=[3.192570089361355, 3.192570089361355, 3.192570089361355, 3.192570089361355,
            3.192570089361355, 3.192570089361355, 4.888204993356623,
            4.888204993356623, 4.888204993356623, 0.9903561256732782],
        final_nodes=[[0.0, 0.997026606764176, 0.498513303385988, 0.49851330338598693,
             0.49851330338598765],
            [0.0, 0.0, -2.1803474334305712e-08, -2.730120763405672, 2.730120785209146],
            [0.0, 0.0, 3.152471927933144, -1.5762359828489345, -1.5762359450842092]],
        final_forces=[-89286.0010451791, -89286.0010451791, -89286.00104513628, -89286.0011626885,
            -89286.0011626885, -89286.00116264564, 101833.21466871457,
            101833.21466871459, 101833.21466871441, 41837.609770188494],
        residual=4.9362501808935834e-05),
}

# tolerance of the forces (relative to the largest) and of the nodes (m), from the
# measured agreement (module notes) with a margin
TOLERANCE = {"tower": (1e-10, 1e-10), "half_tbar": (2e-9, 1e-10), "dbar": (2e-9, 5e-8)}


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


@pytest.mark.parametrize("method", ["newton", "dr"])
@pytest.mark.parametrize("name", list(CASES))
def test_tsgfem_static_examples_reproduced(name, method):
    case = CASES[name]
    slack = name == "half_tbar"  # the one run with slack strings (material{2} = 1)
    s, W = peer_structure(case, slack)
    if method == "newton":
        p = nonlinear_statics(s, loads=W, rest_length=case["l0_end"], steps=10)
        assert p.converged and p.final.verdict == "stable"
        assert p.final.slack_members.tolist() == ([2] if slack else [])
        T, N = p.final.member_forces, p.final.nodes
    else:  # dynamic relaxation (0.5, 0.1, 0.2 s; 1,486, 196, 557 steps)
        d = dynamic_relaxation(s, loads=W, rest_length=case["l0_end"], tol=1e-12)
        assert d.converged
        T, N = d.force_density * d.structure.lengths, d.structure.nodes
    f_tol, x_tol = TOLERANCE[name]
    forces = np.array(case["final_forces"])
    assert np.abs(T - forces).max() <= f_tol * np.abs(forces).max()
    assert np.abs(N - np.array(case["final_nodes"])).max() <= x_tol
    if slack:  # TsgFEM's slack string carries exactly nothing, ours too
        assert T[2] == 0.0
