"""Argument checks of the formulas (private): moved to tenseg.validation.

Moved to :mod:`tenseg.validation` (the material checks to
:mod:`tenseg.materials`); the lead removes this after merging.  It re-exports
the moved names so that the modules other branches edit meanwhile keep
importing.
"""

from __future__ import annotations

from ..materials import check_material, check_materials
from ..validation import (
    CASES,
    DEG,
    check_angle,
    check_angles,
    check_case,
    check_counts,
    check_epsilon,
    check_positive,
    check_positive_values,
    check_radial_count,
    check_real_values,
    show_deg,
)

__all__ = ["CASES", "DEG", "check_angle", "check_angles", "check_case", "check_counts",
           "check_epsilon", "check_material", "check_materials", "check_positive",
           "check_positive_values", "check_radial_count", "check_real_values", "show_deg"]
