"""Meta-tests over the public API: every entry point validates, every generator is sound."""

import inspect

import numpy as np
import pytest

import tenseg
import tenseg.statics as statics
from support import qr_counts
from tenseg.errors import TensegError
from tenseg.report import analyze
from tenseg.statics.equilibrium import free_dof_residual
from tenseg.topologies import GENERATORS

STRUCTURE_FUNCTIONS = [
    obj for name, obj in vars(statics).items()
    if inspect.isfunction(obj) and not name.startswith("_")
    and next(iter(inspect.signature(obj).parameters), None) in ("structure", "structure_or_K")
]


def test_the_function_list_is_not_empty():
    names = {f.__name__ for f in STRUCTURE_FUNCTIONS}
    assert {"self_stress", "prestress", "stability", "stiffness_matrix", "modes",
            "equilibrium_matrix", "static_displacements"} <= names


@pytest.mark.parametrize("func", STRUCTURE_FUNCTIONS, ids=lambda f: f.__name__)
@pytest.mark.parametrize("bad", ["cross.json", np.eye(3), None, 3.0])
def test_statics_entry_points_reject_non_structures(func, bad):
    if func is statics.modes and isinstance(bad, np.ndarray):
        pytest.skip("modes also takes a stiffness matrix, and eye(3) is one")
    required = {name: 1.0 for name, p in inspect.signature(func).parameters.items()
                if p.kind is p.KEYWORD_ONLY and p.default is p.empty}
    with pytest.raises(TensegError):
        func(bad, **required)


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_every_generator_is_in_equilibrium_with_its_loads(name):
    s = GENERATORS[name]()
    assert isinstance(s, tenseg.Structure)
    if s.force_density is None:
        pytest.skip(f"{name} carries no force densities")
    forces = np.abs(s.force_density * s.lengths).max()
    # rounding of sums of member forces at a node: 1e-10 of the largest force
    assert np.abs(free_dof_residual(s)).max() <= 1e-10 * max(forces, 1.0)
    strings = s.force_density[s.n_bars:]
    assert np.all(strings >= -1e-12 * forces), f"{name}: a string pushes"


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_every_generator_analyses(name):
    s = GENERATORS[name]()
    d = analyze(s, name=name).to_dict()
    # the counts against a pivoted QR of the dense equilibrium matrix (not the SVD's rank)
    assert (d["self_stress_count"], d["mechanism_count"] - d["rigid_mode_count"]) == qr_counts(s)
    assert (d["bars"], d["strings"], d["nodes"]) == (s.n_bars, s.n_strings, s.n_nodes)
    lowest = np.asarray(d["lowest_elastic_eigenvalues"])
    assert lowest.size and np.all(np.isfinite(lowest))
    # the verdict follows the sign of the smallest elastic eigenvalue (Sec. 2.5.3)
    sign = {"stable": 1, "infinitesimal mechanism": 0, "unstable": -1}[d["verdict"]]
    assert d["stable"] is (sign == 1)
    assert sign == 0 or np.sign(lowest.min()) == sign


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_every_generator_rejects_unknown_parameters(name):
    with pytest.raises(TensegError, match="has no parameter"):
        GENERATORS[name](no_such_parameter=1)


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_every_generator_round_trips_through_the_file_format(name, tmp_path):
    s = GENERATORS[name]()
    t = tenseg.load(tenseg.save(s, tmp_path / f"{name}.json"))
    np.testing.assert_array_equal(t.nodes, s.nodes)
    np.testing.assert_array_equal(t.members, s.members)
    np.testing.assert_array_equal(t.supports, s.supports)


@pytest.mark.parametrize("name", sorted(GENERATORS))
@pytest.mark.parametrize("bad", ["x", None, float("nan"), float("inf"), [1, 2]])
def test_every_generator_rejects_garbage_with_a_tenseg_error(name, bad):
    # From Python, not only from the CLI: no TypeError/ValueError from a conversion.
    for p in GENERATORS[name].params:
        if p.kind is bool:
            continue
        try:
            GENERATORS[name].func(**{p.kwarg: bad})
        except TensegError as exc:
            assert str(exc), f"{name}({p.kwarg}={bad!r}) raised an empty message"
        except Exception as exc:  # pragma: no cover - the failure message is the point
            pytest.fail(f"{name}({p.kwarg}={bad!r}) raised {type(exc).__name__}: {exc}")


def test_import_is_lazy_and_every_name_resolves():
    # `import tenseg` loads no SciPy (names load on first use, PEP 562) ...
    import subprocess
    import sys

    code = ("import sys, tenseg; print(sorted(m for m in ('scipy', 'scipy.sparse', "
            "'scipy.optimize', 'jsonschema', 'matplotlib', 'yaml') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"
    # ... and every public name resolves to an object defined in its submodule
    import tenseg

    for name in tenseg.__all__:
        assert getattr(tenseg, name) is getattr(
            __import__(f"tenseg.{tenseg._EXPORTS[name]}", fromlist=[name]), name)
    assert set(tenseg.__all__) <= set(dir(tenseg))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = tenseg.nope
