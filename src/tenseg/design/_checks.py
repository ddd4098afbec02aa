"""Argument checks of the design functions (private): moved to tenseg.validation.

Moved to :mod:`tenseg.validation` (the material checks to
:mod:`tenseg.materials`); the lead removes this after merging.  It re-exports
the names of :mod:`tenseg.formulas._checks` (the same shim) so that the design
modules other branches edit meanwhile keep importing.
"""

from __future__ import annotations

from ..formulas import _checks as _moved
from ..formulas._checks import *  # noqa: F403

__all__ = list(_moved.__all__)
