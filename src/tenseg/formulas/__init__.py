"""The book's closed forms, pure functions of numbers (private layer).

Twists, unit forces and lengths, angles and geometry of the families of
Chapters 1, 3 and 4, below both :mod:`tenseg.topologies` (which builds the
structures from them) and :mod:`tenseg.design` (which sizes them): the
generators never import the design package.  Every name is documented, and
exported, where it was before: :mod:`tenseg.design` and its family modules
(``tenseg.design.prism.prism_twist``), and :mod:`tenseg.topologies` where the
generators re-export it.  See docs/architecture.md.
"""

__all__: list[str] = []
