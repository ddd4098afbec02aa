"""Dynamics of class-1 tensegrity systems (Chapter 5).

Rods in non-minimal coordinates q = (r, b), ||b|| = 1: the matrix form of
Theorem 5.1 for free rods, the constrained form (5.49)-(5.51), strings with
slack, and the integrators that simulate them.  The public names are
re-exported here once the modules exist.
"""
