"""The book's closed forms, pure functions of numbers (private layer).

Twists, unit forces and lengths, angles, geometry, mass ratios and complexity
curves of the families of Chapters 1, 3 and 4, below both
:mod:`tenseg.topologies` (which builds the structures from them) and
:mod:`tenseg.design` (which designs and sizes them): the formulas import
neither, and the generators never import the design package.  One module per
family (``tbar``, ``dbar``, ``selfsimilar``, ``prism``, ``column``, ``plate``,
``clothesline``, ``michell``), the longer ones in two (``tbar_complexity``,
``michell_volume``), and :mod:`~tenseg.formulas.complexity`, the integer
search every complexity curve is.  Every name is exported, and documented,
by its design family module (``tenseg.design.prism.prism_twist``), and by
:mod:`tenseg.topologies` where the generators re-export it.  See
docs/architecture.md.
"""

__all__: list[str] = []
