"""The result base (tenseg.results): strict JSON, null reasons, immutability, hashing, plots.

Every result class is built here from a small structure (``BUILDERS``); a
meta-test fails when a frozen dataclass of tenseg is neither a result with a
builder nor on the short list of value types that are not results.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import math
import pkgutil
import subprocess
import sys
from collections.abc import Callable
from typing import Any

import matplotlib
import numpy as np
import pytest

import tenseg
from tenseg.report import AnalysisReport, analyze
from tenseg.results import NULL_REASONS_KEY, Null, Result, finite_or_null, strict_data
from tenseg.statics import (
    Class1Partition,
    Class1Residuals,
    CondensationResult,
    DisplacementResult,
    ModesResult,
    PrestressResult,
    SelfStressResult,
    StabilityResult,
    VolumeResult,
    class1_partition,
    class1_residuals,
    condense,
    modes,
    prestress,
    self_stress,
    stability,
    static_displacements,
    structure_volume,
)
from tenseg.statics.vibration import VibrationResult, natural_frequencies
from tenseg.structure import Structure
from tenseg.topologies import planar_cross, prism_tower

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # after choosing the backend


def _raise_on_constant(name: str) -> Any:
    raise ValueError(f"not strict JSON: {name}")


def strict_loads(text: str) -> Any:
    """json.loads that refuses NaN, Infinity and -Infinity."""
    return json.loads(text, parse_constant=_raise_on_constant)


def cross() -> Structure:
    """Example 2.1's planar cross with stiffnesses (bars 5 N/m, strings 2 N/m)."""
    return planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)


def prism() -> Structure:
    """A one-stage prism (class 1) with stiffnesses."""
    return prism_tower(1).with_stiffness(bars=100.0, strings=10.0)


def infeasible_prestress() -> PrestressResult:
    """A vertical load on one node of a free prism: no admissible force densities carry it."""
    s = prism_tower(1)
    W = np.zeros((3, s.n_nodes))
    W[2, 0] = 1.0
    return prestress(s, loads=W)


def displacement() -> DisplacementResult:
    W = np.zeros((2, 4))
    W[0, 0], W[0, 2] = 1.0, -1.0  # self-equilibrated: pulls nodes 0 and 2 apart
    return static_displacements(cross(), loads=W)


BUILDERS: dict[type, Callable[[], Result]] = {
    SelfStressResult: lambda: self_stress(planar_cross()),
    PrestressResult: lambda: prestress(planar_cross()),
    StabilityResult: lambda: stability(cross()),
    ModesResult: lambda: modes(cross()),
    DisplacementResult: displacement,
    CondensationResult: lambda: condense(prism(), [0, 1]),
    VolumeResult: lambda: structure_volume(planar_cross(), yield_bars=2e8, yield_strings=1e9),
    Class1Partition: lambda: class1_partition(prism()),
    Class1Residuals: lambda: class1_residuals(prism()),
    AnalysisReport: lambda: analyze(planar_cross(), name="cross", prestress="lp"),
}

def vibration() -> Result:
    """One free coordinate (mass 1 kg on a 4 N/m string): omega = 2 rad/s."""
    s = Structure(np.array([[0.0, 1.0], [0.0, 0.0]]), strings=np.array([[0, 1]]),
                  supports=[(0, "xy"), (1, "y")], stiffness=np.array([4.0]),
                  mass=np.array([2.0]), force_density=np.array([0.0]))
    return natural_frequencies(s)


BUILDERS[VibrationResult] = vibration


def _design_results() -> None:
    from tenseg.design import (
        ComplexityCurve,
        DesignCheck,
        DesignResult,
        SizingResult,
        optimal_complexity,
        size_members,
        verify_design,
    )
    from tenseg.design.tbar import tbar_design
    from tenseg.statics import MemberForces, solve_member_forces

    BUILDERS[MemberForces] = lambda: solve_member_forces(planar_cross(), loads=0,
                                                         given={2: 1.0})
    BUILDERS[SizingResult] = lambda: size_members(planar_cross())
    BUILDERS[ComplexityCurve] = lambda: optimal_complexity(lambda n: 1.0 / n + 0.1 * n,
                                                           n_max=8)
    BUILDERS[DesignResult] = lambda: tbar_design(n=2)
    BUILDERS[DesignCheck] = lambda: verify_design("tbar", n=2)

    from tenseg.design.michell import (
        MichellForces,
        MichellGeometry,
        MichellOptimum,
        MichellSigns,
        michell_geometry,
        michell_load_forces,
        michell_optimum,
        michell_sign_pattern,
    )

    phi, beta = math.pi / 16, math.pi / 6
    BUILDERS[MichellGeometry] = lambda: michell_geometry(4, phi, beta)
    BUILDERS[MichellForces] = lambda: michell_load_forces(4, phi, beta, {(0, 0): 1j, (1, 1): 0.5})
    BUILDERS[MichellSigns] = lambda: michell_sign_pattern(4, phi, beta, 0.2)
    BUILDERS[MichellOptimum] = lambda: michell_optimum(0.2, 5)


_design_results()


def _dynamics_results() -> None:
    from tenseg.cli.simulate import SimulationRun, run_simulate
    from tenseg.dynamics import RK4, SimulationResult, rod_model, simulate
    from tenseg.topologies import class1_prism

    def run() -> SimulationResult:
        m = rod_model(class1_prism())
        return simulate(m, 0.002, m.perturbed_state(1e-3), integrator=RK4(1e-4))

    BUILDERS[SimulationResult] = run
    BUILDERS[SimulationRun] = lambda: run_simulate("prism", t=0.002, echo=lambda *a, **k: None)
    from tenseg.dynamics import BatchResult, simulate_batch

    BUILDERS[BatchResult] = lambda: simulate_batch(rod_model(class1_prism()), 0.001,
                                                   perturb=1e-3, prestress=[0.5, 1.0])


_dynamics_results()


def _control_results() -> None:
    from tenseg.control import (
        ControlResult,
        ControlSequence,
        RestLengths,
        example_6_1,
        follow,
        rest_lengths,
    )

    BUILDERS[ControlResult] = lambda: example_6_1().run(t=0.2)
    BUILDERS[RestLengths] = lambda: rest_lengths([0.5, 2.0], [1.0, 1.0], 1.0,
                                                 l0_range=(0.1, 2.0))
    BUILDERS[ControlSequence] = lambda: follow(
        example_6_1().model, [example_6_1().target], 0.2)


_control_results()


def _geometry_results() -> None:
    from tenseg import GeometryWarning, geometry_warnings
    from tenseg.topologies import regular_prism

    # a 2-bar prism: its bars cross at the axis
    BUILDERS[GeometryWarning] = lambda: geometry_warnings(regular_prism(2))[0]


_geometry_results()


def _formfind_results() -> None:
    from tenseg.formfind import FormFindingResult, force_density_method
    from tenseg.statics.nonlinear import nonlinear_statics
    from tenseg.statics.nonlinear_result import NonlinearPath, NonlinearState

    def path() -> NonlinearPath:
        s = prism_tower(1).with_stiffness(bars=100.0, strings=10.0).with_supports(
            [(i, "xyz") for i in range(3)])
        W = np.zeros((3, 6))
        W[2, 3:] = -0.01
        return nonlinear_statics(s, loads=W, steps=2)

    BUILDERS[FormFindingResult] = lambda: force_density_method(prism_tower(1))
    BUILDERS[NonlinearPath] = path
    BUILDERS[NonlinearState] = lambda: path().final


_formfind_results()

# Frozen dataclasses of tenseg that are model data or values, not results of a computation.
# A new frozen dataclass must go either here or, as a Result with a builder, into BUILDERS.
NOT_RESULTS = {"Structure", "ResolvedStructure", "Param", "Generator", "Material", "Null",
               "StiffnessPattern",
               "MemberProperties", "CrossSection", "Sections", "Roller", "MemberGroup",
               # dynamics: the model and its parts, and the integrators' settings
               "RodModel", "RodConstraint", "RodMass", "Equations", "RK4", "Adaptive",
               "CompiledRK4",
               # the interactive view's data (tenseg.view.hover, .modes, .interactive) and the
               # report page's pictures
               "MemberNumbers", "AnimatedMode", "_Look", "_Simulation", "_Pictures",
               # the member model of the commands (a value, like Material) and the structure
               # it completes with its notes (tenseg.member_model)
               "MemberModel", "AssumedMembers",
               # what one entry of a saved run must be (tenseg.io.npz)
               "Entry",
               # the record of a design family (tenseg.design.family), like Generator
               "Family",
               # the results an analysis report is made of (each a Result of its own), and
               # the facts tenseg.report.text words (tenseg.report.choice, .state)
               "AnalysisResults", "ForceDensityChoice", "MemberData", "StiffnessChoice",
               "SignCheck", "LoadCase", "LoadedResponse",
               # control: the weights of V and a problem to run (tenseg.control)
               "LyapunovWeights", "ControlProblem"}


def _all_subclasses(cls: type) -> set[type]:
    out: set[type] = set()
    subs: list[type] = cls.__subclasses__()
    for sub in subs:
        # the package's own classes (a test may define a Result subclass of its own)
        if sub.__module__.startswith("tenseg."):
            out.add(sub)
        out |= _all_subclasses(sub)
    return out


def _tenseg_modules() -> list[Any]:
    mods = [tenseg]
    for info in pkgutil.walk_packages(tenseg.__path__, "tenseg."):
        mods.append(importlib.import_module(info.name))
    return mods


# --------------------------------------------------------------------------- meta-tests
def test_every_result_class_has_a_builder():
    assert set(BUILDERS) == _all_subclasses(Result)


def test_every_frozen_dataclass_of_tenseg_is_a_result_or_a_known_value_type():
    missing = []
    for mod in _tenseg_modules():
        for obj in vars(mod).values():
            if (isinstance(obj, type) and obj.__module__ == mod.__name__
                    and dataclasses.is_dataclass(obj) and obj.__dataclass_params__.frozen
                    and not issubclass(obj, Result) and obj.__name__ not in NOT_RESULTS):
                missing.append(f"{mod.__name__}.{obj.__name__}")
    assert missing == [], "frozen dataclasses that should derive from tenseg.results.Result"


RESULT_CLASSES = sorted(BUILDERS, key=lambda c: c.__name__)


@pytest.fixture(scope="module", params=RESULT_CLASSES, ids=[c.__name__ for c in RESULT_CLASSES])
def result(request: pytest.FixtureRequest) -> Any:
    return BUILDERS[request.param]()


def test_to_dict_is_strict_json(result: Any):
    d = result.to_dict()
    text = json.dumps(d, allow_nan=False)
    assert strict_loads(text) == d
    assert d[NULL_REASONS_KEY] == {}  # these small structures have every number finite
    assert strict_loads(result.to_json()) == d
    assert strict_loads(result.to_json(indent=2)) == d


def test_results_are_frozen_hashable_by_identity_and_read_only(result: Any):
    params = type(result).__dataclass_params__
    assert params.frozen and not params.eq
    other = dataclasses.replace(result)
    assert result == result and result != other and hash(result) != hash(other)
    assert len({result, other, result}) == 2
    first = dataclasses.fields(result)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(result, first, None)
    arrays = [(f.name, getattr(result, f.name)) for f in dataclasses.fields(result)
              if isinstance(getattr(result, f.name), np.ndarray)]
    for name, arr in arrays:
        assert not arr.flags.writeable, f"{type(result).__name__}.{name} can be written"


def test_the_callers_arrays_stay_writeable():
    W = np.zeros((2, 4))
    W[0, 0], W[0, 2] = 1.0, -1.0
    res = static_displacements(cross(), loads=W)
    W[1, 1] = 0.0  # the caller's own array is not frozen by the result
    assert not res.loads.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        res.loads[0, 0] = 2.0


# --------------------------------------------------------------------------- null reasons
def test_strict_data_replaces_nan_and_inf_with_null_and_a_generic_reason():
    d = strict_data({"a": math.nan, "b": np.float64("inf"), "c": -math.inf, "n": np.int64(3),
                     "ok": np.float32(0.5), "flag": np.bool_(True),
                     "x": np.array([1.0, np.nan, np.inf]), "all": np.full(3, np.nan),
                     "nested": {"y": [1.0, (math.nan, 2)]}})
    assert d == {"a": None, "b": None, "c": None, "n": 3, "ok": 0.5, "flag": True,
                 "x": [1.0, None, None], "all": None, "nested": {"y": [1.0, [None, 2]]},
                 NULL_REASONS_KEY: {
                     "a": "not finite (nan)", "b": "not finite (+inf)", "c": "not finite (-inf)",
                     "x[1]": "not finite (nan)", "x[2]": "not finite (+inf)",
                     "all": "every entry not finite (nan)",
                     "nested.y[1][0]": "not finite (nan)"}}
    assert type(d["n"]) is int and type(d["flag"]) is bool and type(d["ok"]) is float
    json.dumps(d, allow_nan=False)


def test_strict_data_reports_the_path_of_a_2d_entry_and_a_stated_reason():
    d = strict_data({"M": np.array([[1.0, 2.0], [np.nan, 4.0]]), "why": Null("no solution"),
                     "kept": finite_or_null(2.0, "unused"), "gone": finite_or_null(
                         np.array([1.0, np.nan]), "the LP failed")})
    assert d["M"] == [[1.0, 2.0], [None, 4.0]] and d["kept"] == 2.0
    assert d[NULL_REASONS_KEY] == {"M[1][0]": "not finite (nan)", "why": "no solution",
                                   "gone": "the LP failed"}


def test_strict_data_refuses_values_without_a_json_form():
    with pytest.raises(TypeError, match=r"z\.w: complex"):
        strict_data({"z": {"w": np.array([1j])}})
    with pytest.raises(TypeError, match="object has no JSON form"):
        strict_data({"o": object()})
    with pytest.raises(ValueError, match="reserved"):
        strict_data({NULL_REASONS_KEY: 1})
    with pytest.raises(TypeError, match="allow_nan"):
        BUILDERS[VolumeResult]().to_json(allow_nan=True)


def test_infeasible_prestress_says_why_its_numbers_are_null():
    res = infeasible_prestress()
    assert res.status == "infeasible" and res.margin == -math.inf
    d = strict_loads(res.to_json())
    assert d["margin"] is None and d["force_density"] is None and d["reactions"] is None
    reasons = d[NULL_REASONS_KEY]
    assert set(reasons) == {"margin", "peak", "residual", "force_density", "reactions"}
    assert reasons["margin"].startswith("infeasible: no force densities")
    assert "balance the loads" in reasons["margin"]


def test_analysis_report_of_an_infeasible_load_has_a_null_margin_with_its_reason():
    s = prism_tower(1)
    W = np.zeros((3, s.n_nodes))
    W[2, 0] = 1.0
    report = analyze(s.with_loads(W), name="loaded prism", prestress="lp")
    assert report.prestress_margin == -math.inf and report.prestress_status == "infeasible"
    d = strict_loads(report.to_json())
    assert d["prestress_margin"] is None and d["prestress_feasible"] is False
    assert d[NULL_REASONS_KEY] == {
        "prestress_margin": f"infeasible: {report.prestress_message}"}


def test_volume_with_member_yield_stresses_has_no_j_and_says_why():
    s = planar_cross()
    res = structure_volume(s, yield_bars=[2e8, 3e8], yield_strings=1e9)
    assert math.isnan(res.J) and res.volume > 0
    d = res.to_dict()
    assert d["J"] is None and d["J_trace_form"] is None
    assert "vary by member" in d[NULL_REASONS_KEY]["J"]
    np.testing.assert_allclose(d["member_volumes"], res.member_volumes, rtol=0)


def test_self_stress_with_an_empty_side_of_the_gap():
    """A bar held (0, "xy"), (1, "x"): rank 0, so no nonzero singular value."""
    s = Structure(np.array([[0.0, 1.0], [0.0, 0.0]]), bars=[[0, 1]],
                  supports=[(0, "xy"), (1, "x")])
    res = self_stress(s, method="dense")
    assert res.rank == 0 and math.isnan(res.smallest_nonzero_singular_value)
    d = strict_loads(res.to_json())
    assert d["smallest_nonzero_singular_value"] is None
    assert d[NULL_REASONS_KEY] == {
        "smallest_nonzero_singular_value":
            "no nonzero singular value: the equilibrium matrix has rank 0"}
    # the same bar held (0, "xy"), (1, "y"): one free coordinate that the bar resists
    held = Structure(s.nodes, bars=[[0, 1]], supports=[(0, "xy"), (1, "y")])
    full = self_stress(held, method="dense")
    assert full.rank == 1 and math.isnan(full.largest_zero_singular_value)
    assert full.to_dict()[NULL_REASONS_KEY] == {
        "largest_zero_singular_value":
            "no zero singular value: the equilibrium matrix has full rank"}


def test_nested_results_export_as_dictionaries():
    res = BUILDERS[Class1Residuals]()
    d = res.to_dict()
    assert d["partition"]["permutation"] == res.partition.permutation.tolist()
    c1 = d["partition"]["C_s1"]
    assert c1["shape"] == list(res.partition.C_s1.shape)
    dense = np.zeros(c1["shape"])
    np.add.at(dense, (c1["row"], c1["col"]), c1["data"])
    np.testing.assert_array_equal(dense, res.partition.C_s1.toarray())
    assert d["max_abs"] == res.max_abs


def test_existing_keys_are_kept():
    assert {"shapes", "eigenvalues", "method", "n_dofs"} <= set(BUILDERS[ModesResult]().to_dict())
    assert "shapes" not in BUILDERS[ModesResult]().to_dict(include_vectors=False)
    ss = BUILDERS[SelfStressResult]()
    assert {"self_stress", "mechanisms", "maxwell_calladine"} <= set(ss.to_dict())
    assert "self_stress" not in ss.to_dict(bases=False)
    d = BUILDERS[StabilityResult]().to_dict()
    assert {"verdict", "stable", "smallest_elastic_eigenvalue", "mode", "notes"} <= set(d)


def test_import_tenseg_does_not_import_matplotlib():
    code = ("import sys, tenseg, tenseg.results, tenseg.report, tenseg.cli, tenseg.plot\n"
            "from tenseg.topologies import planar_cross\n"
            "r = tenseg.report.analyze(planar_cross()); r.to_json()\n"
            "assert 'matplotlib' not in sys.modules, 'matplotlib was imported'\n")
    subprocess.run([sys.executable, "-c", code], check=True)


# --------------------------------------------------------------------------- plots
@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _draw_collections(s: Structure) -> int:
    """Collections one tenseg.plot.draw call adds: strings, bars, nodes, supports."""
    return int(s.n_strings > 0) + int(s.n_bars > 0) + 1 + int(s.supports.any())


def test_plot_self_stress():
    res = BUILDERS[SelfStressResult]()
    ax = res.plot()
    nonzero, zero, tol = ax.lines
    assert len(nonzero.get_xdata()) == 5 and len(zero.get_xdata()) == 1  # rank 5 of 6
    assert tol.get_ydata()[0] == res.tolerance
    assert ax.get_title() == "dense: rank 5, s = 1, k = 3"


def test_plot_prestress_of_an_infeasible_load():
    ax = infeasible_prestress().plot()
    assert ax.containers == [] and ax.get_title() == "infeasible"
    assert "no solution" in ax.texts[0].get_text()


def test_plot_stability_and_modes_draw_the_mode_on_the_structure():
    s = cross()
    st = stability(s)
    ax = st.plot(1)
    assert len(ax.collections) == 2 * _draw_collections(s)
    assert ax.get_title().startswith("stable: elastic mode 1, xi = ")
    shown = ax.collections[_draw_collections(s) + 2].get_offsets()  # displaced nodes
    np.testing.assert_allclose(shown - s.nodes.T, 0.15 * 2 / np.abs(st.mode_shape(1)).max()
                               * st.mode_shape(1).T, atol=1e-12)
    md = modes(s)
    ax = md.plot()
    (line,) = ax.lines[:1]
    np.testing.assert_allclose(line.get_ydata(), md.eigenvalues)
    assert ax.get_title() == "8 modes (dense)"
    ax = md.plot(4)
    assert len(ax.collections) == 2 * _draw_collections(s)
    assert ax.get_title() == f"mode 4: xi = {md.eigenvalues[4]:.4g}"
    with pytest.raises(tenseg.StructureError, match="no shape to draw"):
        modes(np.eye(4)).plot(0)


def test_plot_displacements():
    res = displacement()
    ax = res.plot()
    assert len(ax.collections) == 2 * _draw_collections(res.structure)
    peak = np.abs(res.displacements).max()
    assert ax.get_title() == f"static displacements (largest {peak:.3g} m)"


def test_plot_condensation_volume_and_class1():
    c = BUILDERS[CondensationResult]()
    ax = c.plot()
    (im,) = ax.images
    np.testing.assert_array_equal(im.get_array(), c.K_e)
    assert "K_e (12 x 12" in ax.get_title()
    v = BUILDERS[VolumeResult]()
    ax = v.plot()
    bars, strings = ax.containers
    assert (bars.get_label(), strings.get_label()) == ("bars", "strings")
    np.testing.assert_allclose([p.get_height() for p in bars] + [p.get_height() for p in strings],
                               v.member_volumes)
    part = BUILDERS[Class1Partition]()
    ax = part.plot()
    (pattern, _) = ax.lines
    assert len(pattern.get_xdata()) == part.C_s1.nnz + part.C_s2.nnz
    r = BUILDERS[Class1Residuals]()
    ax = r.plot()
    start, end = ax.lines
    assert len(start.get_xdata()) == len(end.get_xdata()) == 3
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["start node", "end node"]


def test_plot_report():
    report = BUILDERS[AnalysisReport]()
    ax = report.plot()
    bars, strings = ax.containers
    heights = [p.get_height() for p in bars] + [p.get_height() for p in strings]
    np.testing.assert_allclose(heights, report.force_density)
    assert (len(bars), len(strings)) == (2, 4)
    assert ax.get_title() == "cross: stable, feasible prestress"


def test_plot_vibration():
    res = vibration()
    ax = res.plot()
    (line,) = ax.lines[:1]
    np.testing.assert_allclose(line.get_ydata(), [1 / np.pi])  # f = omega / 2 pi, omega = 2
    assert ax.get_title() == "1 natural frequencies (lumped mass)"
    ax = res.plot(0)
    assert len(ax.collections) == 2 * _draw_collections(res.structure)
    assert ax.get_title() == f"mode 0: f = {1 / np.pi:.4g} Hz"


def test_plot_result_refuses_other_objects():
    from tenseg.plot import plot_result

    with pytest.raises(TypeError, match="no figure for Structure"):
        plot_result(planar_cross())


def test_render_the_result_plots(tmp_path):
    """Every result's figure renders to PNG (the pictures were checked by eye)."""
    for cls, build in BUILDERS.items():
        ax = build().plot()
        path = tmp_path / f"{cls.__name__}.png"
        ax.figure.savefig(path, dpi=60)
        plt.close(ax.figure)
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_michell_forces_colours_bars_by_their_own_order():
    # member_force is in the generator's order (bars first), is_bar in the natural order
    res = BUILDERS[next(c for c in BUILDERS if c.__name__ == "MichellForces")]()
    ax = res.plot()
    bars, strings = ax.containers[0], ax.containers[1]
    assert all(p.get_height() < 0 for p in bars) and all(p.get_height() >= 0 for p in strings)
    assert len(bars) == int(res.is_bar.sum())
