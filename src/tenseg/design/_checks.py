"""Argument checks of the design functions (private): those of :mod:`tenseg.formulas._checks`."""

from __future__ import annotations

from ..formulas._checks import (
    CASES,
    DEG,
    check_angle,
    check_angles,
    check_case,
    check_counts,
    check_epsilon,
    check_material,
    check_materials,
    check_positive,
    check_positive_values,
    check_radial_count,
    check_real_values,
    show_deg,
)

__all__ = ["CASES", "DEG", "check_angle", "check_angles", "check_case", "check_counts",
           "check_epsilon", "check_material", "check_materials", "check_positive",
           "check_positive_values", "check_radial_count", "check_real_values", "show_deg"]
