"""Minimal-mass design of tensegrity structures (Chapters 1, 3 and 4).

Every design family is a module of this package with its design function,
its cross-validation against the general machinery and its record
(:class:`Family`); the book's closed forms it uses are in
:mod:`tenseg.formulas`, and the family module exports them all
(``tenseg.design.tbar.tbar_mass_ratio``):

- :mod:`~tenseg.design.tbar`: T-Bar units and columns, planar and 3-D (Sec. 3.2);
- :mod:`~tenseg.design.dbar`: D-Bar units and columns (Sec. 3.3);
- :mod:`~tenseg.design.selfsimilar`: unit-self-similar Box, D-Bar and T-Bar
  columns, C4T16, the two-bar-unit column of Chapter 1 (Secs. 3.1, 3.4);
- :mod:`~tenseg.design.prism`: regular prisms under compression, (1.1)-(1.2)
  (Secs. 3.6, 3.9, 3.11.1);
- :mod:`~tenseg.design.column`: prism columns, (1.3) (Sec. 3.7);
- :mod:`~tenseg.design.plate`: tensegrity plates (Sec. 3.8);
- :mod:`~tenseg.design.clothesline`: the clothesline of Fig. 1.7;
- :mod:`~tenseg.design.michell`: Michell topologies under bending (Chapter 4).

This package exports the entry points common to them:

- :func:`design` runs a family by name (``design("tbar", n=4)``, what
  ``tenseg design FAMILY`` runs) and :func:`verify_design` its check
  (``tenseg design FAMILY --verify``); :data:`FAMILIES` holds the
  :class:`Family` records by name (:mod:`~tenseg.design.families`);
- :class:`DesignResult` and :class:`MemberGroup`, what a design returns
  (:mod:`~tenseg.design.result`); :class:`DesignCheck`, what a check returns
  (:mod:`~tenseg.design.verification`);
- :func:`size_members` and the member masses of (3.1)-(3.9)
  (:mod:`~tenseg.design.sizing`), with which every check sizes the built
  structure;
- :func:`optimal_complexity` and its :class:`ComplexityCurve`, the integer
  search every complexity curve is (:mod:`tenseg.formulas.complexity`).
"""

from ..formulas.complexity import ComplexityCurve as ComplexityCurve
from ..formulas.complexity import optimal_complexity as optimal_complexity
from . import clothesline as clothesline
from . import column as column
from . import dbar as dbar
from . import michell as michell
from . import plate as plate
from . import prism as prism
from . import selfsimilar as selfsimilar
from . import tbar as tbar
from .families import FAMILIES as FAMILIES
from .families import design as design
from .family import Family as Family
from .result import DesignResult as DesignResult
from .result import MemberGroup as MemberGroup
from .sizing import SizingResult as SizingResult
from .sizing import bar_mass_buckling as bar_mass_buckling
from .sizing import bar_mass_yield as bar_mass_yield
from .sizing import bar_radius_buckling as bar_radius_buckling
from .sizing import hollow_bar_mass as hollow_bar_mass
from .sizing import size_members as size_members
from .sizing import string_mass as string_mass
from .verification import DesignCheck as DesignCheck
from .verification import verify_design as verify_design

__all__ = [
    "FAMILIES",
    "ComplexityCurve",
    "DesignCheck",
    "DesignResult",
    "Family",
    "MemberGroup",
    "SizingResult",
    "bar_mass_buckling",
    "bar_mass_yield",
    "bar_radius_buckling",
    "design",
    "hollow_bar_mass",
    "optimal_complexity",
    "size_members",
    "string_mass",
    "verify_design",
]
