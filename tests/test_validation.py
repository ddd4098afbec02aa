"""Shared argument checks: conversions and the messages they give."""

import math

import numpy as np
import pytest

from tenseg.errors import StructureError
from tenseg.validation import (
    MAX_BARS,
    check_case,
    check_choice,
    check_epsilon,
    check_int,
    check_level_angles,
    check_member_signs,
    check_order,
    check_positive,
    check_real,
)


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


def test_one_check_of_the_design_case():
    """The one check_case of the formulas, designs and generators, and its one message."""
    assert check_case("unloaded") is True
    assert check_case("loaded") is False
    for bad in ("both", None, ["loaded"], 1):
        with pytest.raises(StructureError,
                           match=r"case must be 'loaded' or 'unloaded'; got "):
            check_case(bad)


def test_one_check_of_epsilon():
    """(3.11): eps >= 0, or > 0 for a design; a number, or with arrays= one per design."""
    assert check_epsilon(0) == 0.0
    with pytest.raises(StructureError, match=r"eps must be a finite number with 0 <= eps "
                                             r"\(epsilon of \(3.11\).*0 drops strings\)"):
        check_epsilon(-1.0)
    with pytest.raises(StructureError, match="eps must be positive and finite"):
        check_epsilon(0.0, positive=True)
    with pytest.raises(StructureError, match="eps must be a finite number"):
        check_epsilon([0.1, 0.2])  # a number unless arrays are asked for
    np.testing.assert_array_equal(check_epsilon([0.0, 0.2], arrays=True), [0.0, 0.2])
    with pytest.raises(StructureError, match=r"eps\[1\] = -0.2 is outside 0 <= eps"):
        check_epsilon([0.0, -0.2], arrays=True)


def test_member_sign_rule_names_the_member_and_the_field():
    label = "member {}".format
    check_member_signs(np.array([1.0, 2.0]), "stiffness", label)
    check_member_signs(np.array([0.0, 2.0]), "mass", label, allow_zero=True)
    with pytest.raises(StructureError, match=r"^rest length of member 1 is 0.0; it must be "
                                             r"positive$") as info:
        check_member_signs(np.array([1.0, 0.0]), "rest length", label, path="rest_length")
    assert info.value.path == ("rest_length", 1)
    with pytest.raises(StructureError, match=r"^mass of member 0 is -1.0; it cannot be "
                                             r"negative$"):
        check_member_signs(np.array([-1.0]), "mass", label, allow_zero=True)


def test_level_angles_and_the_order_cap():
    np.testing.assert_array_equal(check_level_angles("alpha", 0.3, 3), [0.3, 0.3, 0.3])
    with pytest.raises(StructureError, match=r"one angle or 2 angles \(one per level\)"):
        check_level_angles("alpha", [0.1, 0.2, 0.3], 2)
    with pytest.raises(StructureError, match=r"alpha\[1\] \(level 2\) is 2 rad"):
        check_level_angles("alpha", [0.1, 2.0], 2)
    with pytest.raises(StructureError, match="must be an angle in radians"):
        check_level_angles("alpha", "x", 2)
    check_order(19, lambda k: 3 * 2**k - 2, "a planar T-Bar")
    with pytest.raises(StructureError, match=f"n must be at most 19 .*more than {MAX_BARS:,}"):
        check_order(20, lambda k: 3 * 2**k - 2, "a planar T-Bar")
    with pytest.raises(StructureError, match="bars already at order 1"):
        check_order(1, lambda k: MAX_BARS + 1, "a huge D-Bar")
