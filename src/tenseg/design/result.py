r"""The result of a closed-form design: what ``tenseg design FAMILY`` prints.

A :class:`DesignResult` gathers, for one family of Chapter 3 (T-Bar, D-Bar,
Box, prism, prism column, plate, clothesline): the parameters used, the mass
ratio :math:`\mu_n` at the chosen complexity and over a range of complexities
(:class:`~tenseg.formulas.complexity.ComplexityCurve`), the member groups of the
design (length, force, radius and mass of each kind of member, from the closed
forms), and, when it is small enough to build, the designed structure itself
with materials and sections (sized by :func:`~tenseg.design.sizing.size_members`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..formulas.complexity import ComplexityCurve
from ..materials import Material
from ..results import Result
from ..structure import Structure

__all__ = ["DesignResult", "MemberGroup"]


@dataclass(frozen=True)
class MemberGroup:
    """One kind of member of a design ("axial bars, level 3", "strings s_2"): a table row.

    Attributes
    ----------
    name : str
    kind : str
        ``"bar"`` or ``"string"``.
    count : int
        Members of this kind.
    length : float
        Length of each (m).
    force : float
        Design force of each, magnitude (N): the largest over the load cases.
    radius : float
        Radius of each (m).
    mass : float
        Mass of each (kg).
    """

    name: str
    kind: str
    count: int
    length: float
    force: float
    radius: float
    mass: float

    @property
    def total_mass(self) -> float:
        """``count * mass`` (kg)."""
        return self.count * self.mass

    def as_dict(self) -> dict[str, Any]:
        """The row as plain data (with ``total_mass``)."""
        return {"name": self.name, "kind": self.kind, "count": int(self.count),
                "length": float(self.length), "force": float(self.force),
                "radius": float(self.radius), "mass": float(self.mass),
                "total_mass": float(self.total_mass)}


@dataclass(frozen=True, eq=False)
class DesignResult(Result):
    """A closed-form design of one family of Chapter 3.

    Attributes
    ----------
    family : str
        ``"tbar"``, ``"dbar"``, ``"box"``, ``"prism"``, ``"prism-column"``,
        ``"plate"`` or ``"clothesline"``.
    parameters : dict
        The inputs used (eps, alpha_deg, N, n, p, aspect, rings, area_ratio,
        material, length, load, ...), defaults filled in.
    n : int or None
        The complexity of the design: the one asked for, else the optimum.
    mass_ratio : float
        Closed-form mass over the mass of the reference design at ``n``.
    curve : ComplexityCurve or None
        The mass ratio over a range of complexities, with the optimum.
    groups : tuple of MemberGroup
        The members of the design at ``n``, by kind.
    structure : Structure or None
        The designed structure (materials, sections), or None when it was
        not built (too many members, or ``build=False``).
    notes : tuple of str
        Assumptions, validity limits and errata followed.
    quantity : str
        What ``mass_ratio`` and the curve measure, as printed: ``"mass ratio"``
        (mass over the reference design's mass) unless the family says
        otherwise (the Michell design's normalised volume J'_q).
    values : dict
        Results particular to the family (numbers or short strings), printed
        after the parameters and exported at the top level of
        :meth:`to_dict` (the Michell design's ``phi``, ``beta``, ``J_prime``,
        ...); their keys must not clash with the common ones.
    """

    family: str
    parameters: dict[str, Any]
    n: int | None
    mass_ratio: float
    curve: ComplexityCurve | None
    groups: tuple[MemberGroup, ...]
    structure: Structure | None
    notes: tuple[str, ...] = ()
    values: dict[str, Any] = field(default_factory=dict)
    quantity: str = "mass ratio"

    @property
    def optimal_n(self) -> int | None:
        """The optimal complexity of the curve (None without a curve)."""
        return None if self.curve is None else self.curve.optimal_n

    @property
    def total_mass(self) -> float:
        """Sum of the member groups' masses (kg)."""
        return float(sum(g.total_mass for g in self.groups))

    def to_text(self, *, rows: int = 40) -> str:
        """The report ``tenseg design`` prints: parameters, mu_n table, optimum, members.

        Parameters
        ----------
        rows : int
            Most rows of the mu_n table shown (the first ones, the optimum and
            the chosen n are always shown).
        """
        out = [f"design {self.family}: " + ", ".join(
            f"{k} = {_fmt(v)}" for k, v in self.parameters.items())]
        if self.values:
            out.append("")
            out.extend(f"  {k:<24} {_fmt(v)}" for k, v in self.values.items())
        c = self.curve
        if c is not None:
            out.append("")
            if self.quantity == "mass ratio":
                out.append(f"mass ratio mu_n {c.formula} (mass / mass of the reference "
                           "design):")
            else:
                out.append(f"{self.quantity} {c.formula} over the complexity:")
            out.append(f"  {'n':>5}  {'value':>12}")
            keep = set(range(min(rows, c.n.size)))
            for k in (c.optimal_n, self.n):
                if k is not None and c.n[0] <= k <= c.n[-1]:
                    keep.add(int(k - c.n[0]))
            last = -1
            for i in sorted(keep):
                if i != last + 1:
                    out.append(f"  {'...':>5}")
                mark = []
                if int(c.n[i]) == c.optimal_n:
                    mark.append("optimum")
                if self.n is not None and int(c.n[i]) == self.n:
                    mark.append("chosen")
                if c.limit_n is not None and int(c.n[i]) > c.limit_n:
                    mark.append("beyond limit")
                out.append(f"  {int(c.n[i]):>5}  {float(c.mass_ratio[i]):>12.6g}"
                           + (f"   <- {', '.join(mark)}" if mark else ""))
                last = i
            if last != c.n.size - 1:
                out.append(f"  {'...':>5}  (n up to {int(c.n[-1])})")
            out.append("")
            sym = "mu" if self.quantity == "mass ratio" else "value"
            out.append(f"optimal complexity n* = {c.optimal_n}, {sym} = "
                       f"{c.optimal_mass_ratio:.6g}")
            inner = [int(k) for k in c.local_minima if int(k) != c.optimal_n]
            if inner:
                out.append(f"  local minima that are not the optimum: n = {inner}")
            if c.limit_n is not None:
                out.append(f"  limited to n <= {c.limit_n}: {c.limit_reason}")
        out.append("")
        at = "" if self.n is None else f" at n = {self.n}"
        out.append(f"design{at}: {self.quantity}: {self.mass_ratio:.6g}")
        if self.groups:
            out.append(f"  {'members':<32} {'count':>7} {'length m':>11} {'force N':>11} "
                       f"{'radius mm':>10} {'mass kg':>11}")
            for g in self.groups:
                out.append(f"  {g.name:<32} {g.count:>7} {g.length:>11.5g} {g.force:>11.5g} "
                           f"{1e3 * g.radius:>10.4g} {g.mass:>11.4g}")
            out.append(f"  {'total':<32} {sum(g.count for g in self.groups):>7} "
                       f"{'':>11} {'':>11} {'':>10} {self.total_mass:>11.4g}")
        s = self.structure
        if s is not None:
            out.append(f"structure: {s.n_nodes} nodes, {s.n_bars} bars, {s.n_strings} strings"
                       + (f", {s.total_mass:.6g} kg" if s.sections is not None else ""))
        if self.notes:
            out.append("")
            out.append("notes:")
            out.extend(f"  - {note}" for note in self.notes)
        return "\n".join(out)

    def _export(self) -> dict[str, Any]:
        curve = self.curve
        s = self.structure
        common = self._common(curve, s)
        clash = sorted(set(common) & set(self.values))
        if clash:
            raise ValueError(f"DesignResult.values may not use the keys {clash}")
        return common | dict(self.values)

    def _common(self, curve: ComplexityCurve | None, s: Structure | None) -> dict[str, Any]:
        return {
            "family": self.family,
            "parameters": {k: (v.name if isinstance(v, Material) else v)
                           for k, v in self.parameters.items()},
            "n": self.n,
            "mass_ratio": self.mass_ratio,
            "optimal_n": None if curve is None else curve.optimal_n,
            "optimal_mass_ratio": None if curve is None else curve.optimal_mass_ratio,
            "curve": [] if curve is None else [list(row) for row in curve.table()],
            "local_minima": [] if curve is None else [int(k) for k in curve.local_minima],
            "limit_n": None if curve is None else curve.limit_n,
            "limit_reason": "" if curve is None else curve.limit_reason,
            "formula": "" if curve is None else curve.formula,
            "quantity": self.quantity,
            "groups": [g.as_dict() for g in self.groups],
            "total_mass": self.total_mass,
            "structure": None if s is None else {
                "nodes": s.n_nodes, "bars": s.n_bars, "strings": s.n_strings,
                "total_mass": s.total_mass if s.sections is not None else None},
            "notes": list(self.notes),
        }


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, Material):
        return value.name
    return str(value)
