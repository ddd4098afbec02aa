"""Shape trajectories (beyond the book): the prism morphing 0.8 -> 0.6 -> 0.7 m in turn."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from tenseg.control import ControlError, example_6_2, follow
from tenseg.topologies import class1_prism

TOPS = [1, 3, 5]


def _morph(durations):
    p = example_6_2()
    return follow(p.model, [class1_prism(h=0.6).nodes, class1_prism(h=0.7).nodes], durations,
                  x0=p.x0, delta=1.0)


def test_sequence_switches_and_logs():
    seq = _morph([1.5, 1.0])
    a, b = seq.segments
    assert seq.switch_times.tolist() == [1.5] and b.times[0] == 1.5 and b.times[-1] == 2.5
    # each segment decays as e^(-delta t) from its own start; V jumps at the switch
    for s in seq.segments:
        assert s.all_feasible and s.decay_error() < 1e-8
    assert seq.V_before[0] == pytest.approx(a.V[-1]) and seq.V_after[0] == b.V[0]
    # continuous motion across the switch: the new segment starts at the old one's end
    np.testing.assert_allclose(b.states[0], a.states[-1], atol=1e-12)
    data = json.loads(seq.to_json())
    assert [s["target"] for s in data["segments"]] == [0, 1]
    assert data["switches"][0]["t"] == 1.5 and data["durations"] == [1.5, 1.0]
    assert seq.times.size == a.times.size + b.times.size - 1


def test_sequence_errors_name_the_segment():
    p = example_6_2()
    with pytest.raises(ControlError, match=r"target 1 of the sequence .*different topology"):
        follow(p.model, [class1_prism(h=0.6).nodes,
                         class1_prism(h=0.7).replace(strings=class1_prism().strings[:9],
                                                     force_density=None)], 0.5, x0=p.x0)
    with pytest.raises(ControlError, match="durations"):
        follow(p.model, [p.target], [1.0, 2.0])
    with pytest.raises(ControlError, match="at least one target"):
        follow(p.model, [], 1.0)


@pytest.mark.slow
def test_prism_morphs_through_0_6_to_0_7():
    seq = _morph(10.0)
    first, second = seq.segments
    np.testing.assert_allclose(first.nodes[-1, 2, TOPS], 0.6, atol=2e-3)
    np.testing.assert_allclose(second.nodes[-1, 2, TOPS], 0.7, atol=2e-3)
    for s in seq.segments:
        assert s.V[-1] / s.V[0] == pytest.approx(math.exp(-10.0), rel=1e-8)
    assert seq.all_feasible
