"""Rest lengths l0 = ||s|| (1 - u/kappa) that realise force densities (6.6), book line 3951."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.control import ControlError, rest_lengths


def test_rest_length_formula_and_report():
    u = np.array([[0.5, 1.0, 0.0], [2.0, 0.2, 0.1]])
    s = np.array([[1.0, 2.0, 1.5], [1.0, 2.0, 1.4]])
    r = rest_lengths(u, s, [1.0, 10.0, 1.0], times=[0.0, 0.5], labels=["s1", "s2", "s3"])
    np.testing.assert_allclose(r.rest_length, s * (1 - u / np.array([1.0, 10.0, 1.0])))
    # u_1 = 2 >= kappa_1 = 1 at t = 0.5: a negative rest length
    assert r.nonpositive.tolist() == [0] and r.first_bad == 0.5 and not r.ok
    assert "1 strings would need a rest length <= 0 (s1: u >= kappa" in r.message()
    assert "first at t = 0.5 s" in r.message()
    # an actuator range
    r = rest_lengths(u, s, 10.0, l0_range=(1.0, 1.9), labels=["s1", "s2", "s3"])
    assert r.nonpositive.size == 0
    assert r.out_of_range.tolist() == [0, 1]
    assert "2 leave the actuator range [1, 1.9] m (s1, s2)" in r.message()
    ok = rest_lengths(u, s, 100.0)
    assert ok.ok and ok.message().startswith("every rest length is realisable")
    assert ok.to_json()  # strict JSON (no infinite range printed)


def test_rest_length_bad_input():
    with pytest.raises(ControlError, match="one shape"):
        rest_lengths([1.0], [1.0, 2.0], 1.0)
    with pytest.raises(ControlError, match="> 0"):
        rest_lengths([1.0], [1.0], 0.0)
    with pytest.raises(ControlError, match="empty"):
        rest_lengths([1.0], [1.0], 1.0, l0_range=(2.0, 1.0))
