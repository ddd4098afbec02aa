"""Shared argument checks: conversions and the messages they give."""

import math

import numpy as np
import pytest

from tenseg.errors import StructureError
from tenseg.validation import check_choice, check_int, check_positive, check_real


def test_check_int_accepts_integral_values():
    assert check_int("n", 3, 1) == 3
    assert check_int("n", 3.0, 1) == 3
    assert check_int("n", np.int64(4), 1, maximum=4) == 4


@pytest.mark.parametrize("value", ["3", None, 2.5, math.nan, math.inf, True, 0, 9])
def test_check_int_rejects(value):
    with pytest.raises(StructureError, match=r"n must be an integer from 1 to 8 \(stages\); got"):
        check_int("n", value, 1, "stages", maximum=8)


def test_check_real_intervals():
    assert check_real("a", 0.5, low=0, high=1, low_open=True, high_open=True) == 0.5
    assert check_real("a", 0, low=0) == 0.0
    with pytest.raises(StructureError, match="0 < a < 1; got 1"):
        check_real("a", 1, low=0, high=1, low_open=True, high_open=True)
    for bad in ("x", None, math.nan, -math.inf, True, [1.0]):
        with pytest.raises(StructureError, match="a must be a finite number"):
            check_real("a", bad)


def test_check_positive_and_choice():
    assert check_positive("r", 2) == 2.0
    with pytest.raises(StructureError, match="r must be positive and finite; got 0"):
        check_positive("r", 0)
    assert check_choice("topology", "A", ("A", "B")) == "A"
    with pytest.raises(StructureError, match="topology must be one of 'A', 'B'; got 'C'"):
        check_choice("topology", "C", ("A", "B"))
