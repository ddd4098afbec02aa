"""What the interactive view shows of a structure: its numbers and hover texts.

:func:`member_numbers` gathers the force density, force, stiffness and rest
length of every member (nan where unknown); :func:`member_texts`,
:func:`node_texts` and :func:`simulation_texts` write the hover texts of the
members, the nodes and the members at a frame of a simulation.  plotly reads
them as (a subset of) HTML: names are escaped.
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..results import format_number
from ..structure import Structure
from ..validation import check_member_values

__all__ = ["MemberNumbers", "member_numbers", "member_texts", "node_names", "node_texts",
           "simulation_texts", "support_texts"]


@dataclass(frozen=True)
class MemberNumbers:
    """Per-member numbers shown by the view (nan where unknown)."""

    sigma: np.ndarray
    force: np.ndarray
    stiffness: np.ndarray
    rest_length: np.ndarray
    source: str


def member_numbers(structure: Structure, force_density: Any) -> MemberNumbers:
    """Force densities shown (given, else the structure's), forces, stiffnesses, rest lengths."""
    props = structure.member_properties
    m = structure.n_members
    if force_density is not None:
        sigma = check_member_values(force_density, m, "force_density", structure.member_label)
        source = "as given to the view"
    else:
        sigma = np.array(props.force_density, dtype=float)
        source = "" if np.isnan(sigma).all() else "of the structure"
    lengths = structure.lengths
    return MemberNumbers(sigma=sigma, force=sigma * lengths, stiffness=np.asarray(props.stiffness),
                    rest_length=np.asarray(props.rest_length), source=source)


def node_names(structure: Structure) -> list[str]:
    """Node names as plotly shows them (HTML-escaped), ``n0``, ``n1``, ... without any."""
    names = structure.node_names
    if names is not None:
        # plotly reads hover and title text as (a subset of) HTML: names are shown as typed
        return [html.escape(str(v), quote=False) for v in names]
    return [f"n{i}" for i in range(structure.n_nodes)]


def _value(value: float, unit: str) -> str:
    if not math.isfinite(value):
        return "not known"
    return f"{format_number(value)} {unit}"


def member_texts(structure: Structure, data: MemberNumbers) -> list[str]:
    """Hover text of every member: label, nodes, force, sigma, length, rest length, kappa."""
    names = node_names(structure)
    pairs = structure.members
    lengths = structure.lengths
    texts = []
    for k in range(structure.n_members):  # text formatting, not arithmetic
        f = float(data.force[k])
        kind = "" if not math.isfinite(f) or f == 0 else (" tension" if f > 0 else " compression")
        texts.append(
            f"<b>{html.escape(structure.member_label(k), quote=False)}</b> "
            f"({names[pairs[k, 0]]}–{names[pairs[k, 1]]}): "
            f"force {_value(f, 'N')}{kind}<br>"
            f"force density σ {_value(float(data.sigma[k]), 'N/m')}<br>"
            f"length {lengths[k]:.4g} m, rest length {_value(float(data.rest_length[k]), 'm')}<br>"
            f"stiffness κ {_value(float(data.stiffness[k]), 'N/m')}")
    return texts


def support_texts(structure: Structure) -> list[str]:
    """How each node is held: free, fixed in some axes, or on a roller."""
    axes = "xyz"
    out = ["free"] * structure.n_nodes
    sup = structure.topology.supports
    for i in np.flatnonzero(sup.any(axis=0)):
        fixed = ", ".join(axes[c] for c in np.flatnonzero(sup[:, i]))
        out[int(i)] = f"fixed in {fixed}"
    for r in structure.rollers:
        k = r.fixed.shape[0]
        what = "slides on a plane" if k == structure.dim - 1 else "slides along a line" \
            if k == 1 else f"held along {k} directions"
        out[r.node] = f"roller: {what}"
    return out


def node_texts(structure: Structure, N: np.ndarray) -> list[str]:
    """Hover text of every node: index, name, position and supports."""
    names = node_names(structure)
    support = support_texts(structure)
    return [f"<b>node {i}</b> '{names[i]}'<br>"
            f"({', '.join(f'{v:.4g}' for v in N[:, i])}) m<br>supports: {support[i]}"
            for i in range(structure.n_nodes)]


def simulation_texts(structure: Structure, frame: tuple[str, float, np.ndarray, np.ndarray],
               base: np.ndarray, magnify: float) -> list[str]:
    """Hover texts of the members at one simulation frame: lengths as simulated, tensions."""
    _, t, shown, tension = frame
    N = base + (shown - base) / magnify  # the true nodes: lengths as simulated
    names = node_names(structure)
    pairs = structure.members
    lengths = np.linalg.norm(N[:, pairs[:, 1]] - N[:, pairs[:, 0]], axis=0)
    nb = structure.n_bars
    texts = []
    for k in range(structure.n_members):
        head = (f"<b>{html.escape(structure.member_label(k), quote=False)}</b> "
                f"({names[pairs[k, 0]]}–{names[pairs[k, 1]]})"
                f" at t = {t:.4g} s<br>length {lengths[k]:.4g} m")
        if k >= nb:
            v = float(tension[k - nb])
            head += f"<br>tension {v:.4g} N" + (" (slack)" if v == 0 else "")
        else:
            head += "<br>rigid rod"
        texts.append(head)
    return texts
