"""simulate_batch's seed, core and label, BatchResult.save, and the memory estimate (issue 21).

The compiled lanes and the numpy path give the copies of one batch to rounding (the
sums of the string forces in another order, tests/dynamics/test_compiled.py: 1e-12 of
the state over a few hundred steps); copy k starts from ``perturbed_state(eps, seed +
k)``.
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.dynamics import RK4, rod_model, simulate, simulate_batch
from tenseg.dynamics.batch import BATCH_FORMAT, batch_bytes
from tenseg.dynamics.fast import FALLBACK_NOTE, compiled_available
from tenseg.errors import StructureError
from tenseg.topologies import regular_prism

DT = 1e-4


@pytest.fixture(scope="module")
def model():
    return rod_model(regular_prism(3))


def test_copy_k_starts_from_seed_plus_k_on_the_numpy_path(model):
    seen: list[float] = []
    batch = simulate_batch(model, 0.002, perturb=1e-3, seed=7, copies=2, core="numpy",
                           label="prism", progress=seen.append)
    assert seen[-1] == 1.0 and seen == sorted(seen) and any(0.4 < f < 0.6 for f in seen)
    assert batch.core == "numpy" and batch.threads == 0 and batch.label == "prism"
    assert FALLBACK_NOTE not in batch.notes  # numpy asked for: no note
    np.testing.assert_array_equal(batch.parameters["perturb_seed"], [7.0, 8.0])
    for k in range(2):
        run = simulate(model, 0.002, model.perturbed_state(1e-3, seed=7 + k),
                       integrator=RK4(DT))
        np.testing.assert_array_equal(batch.states[k], run.states)
    data = batch.to_dict()
    assert data["core"] == "numpy" and data["label"] == "prism"
    assert batch.to_text().startswith("tenseg simulate: prism\nbatch of 2 copies")


@pytest.mark.skipif(not compiled_available(), reason="needs numba (the fast extra)")
def test_the_compiled_lanes_and_the_numpy_path_agree(model):
    kw = {"perturb": 1e-3, "seed": 2, "prestress": [0.5, 1.0, 2.0], "save_every": 10}
    fast = simulate_batch(model, 0.02, core="compiled", **kw)
    ref = simulate_batch(model, 0.02, core="numpy", **kw)
    assert (fast.core, ref.core) == ("compiled", "numpy")
    scale = np.abs(ref.states).max()
    assert np.abs(fast.states - ref.states).max() <= 1e-12 * scale
    np.testing.assert_array_equal(fast.slack_events, ref.slack_events)
    auto = simulate_batch(model, 0.02, **kw)
    assert auto.core == "compiled"


def test_the_batch_file(model, tmp_path):
    batch = simulate_batch(model, 0.001, perturb=1e-4, copies=2, core="numpy",
                           prestress=[1.0, 1.5], label="prism")
    path = batch.save(tmp_path / "b.npz")
    with np.load(path) as f:
        assert str(f["format"]) == BATCH_FORMAT
        np.testing.assert_array_equal(f["states"], batch.states)
        np.testing.assert_array_equal(f["parameter_prestress"], [1.0, 1.5])
        assert str(f["label"]) == "prism" and int(f["steps"]) == 10
        assert f["notes"].tolist() == list(batch.notes)
    assert [p.name for p in tmp_path.iterdir()] == ["b.npz"]


def test_bad_options(model):
    with pytest.raises(StructureError, match=r"core must be one of 'auto', 'compiled', "
                                             r"'numpy'; got 'fast'"):
        simulate_batch(model, 0.001, core="fast")
    with pytest.raises(StructureError, match=r"seed must be"):
        simulate_batch(model, 0.001, perturb=1e-3, seed=-1)
    with pytest.raises(StructureError, match=r"empty sequence"):
        simulate_batch([], 0.001)


def test_the_memory_estimate_grows_with_copies_and_states():
    one = batch_bytes(36, 1, 1000)
    assert one == 1.25 * 8.0 * 36 * 1000
    assert batch_bytes(36, 10, 1000) == 10 * one
    assert batch_bytes(36, 1, 1000, in_turn=True) > 3 * one  # the histories of the numpy path


def test_the_wall_clock_guard_is_the_batch_s_on_the_numpy_path(model):
    from tenseg.errors import SolverError

    with pytest.raises(SolverError, match=r"wall-clock guard max_wall_s = 1e-09 s"):
        simulate_batch(model, 0.01, perturb=1e-3, copies=3, core="numpy", max_wall_s=1e-9)
