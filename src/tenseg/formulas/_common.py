"""Plumbing of the formulas (private): the float-or-array convention of their results."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["as_output"]


def as_output(x: Any) -> Any:
    """A float for a 0-d result, the float array otherwise (the shape of the inputs)."""
    arr = np.asarray(x, dtype=float)
    return float(arr) if arr.ndim == 0 else arr
