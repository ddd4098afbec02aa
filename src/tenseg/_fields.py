"""How each field of a structure is indexed: per member, per node, or global (private).

The classification the transforms and the editing tools move data by
(:func:`tenseg.transforms.field_layout` documents it), taking the structure's
class as an argument, so that :class:`~tenseg.Structure` itself (its
:meth:`~tenseg.Structure.dual`) and :mod:`tenseg.transforms` both use it
without importing each other.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Literal, cast

import numpy as np

from .errors import StructureError

__all__ = ["KNOWN", "TOPOLOGY", "Layout", "data_fields", "field_layout", "take"]

Layout = Literal["member", "node", "node_ref", "structure"]

#: Fields with a fixed meaning: the topology and the member names, handled by name.
TOPOLOGY = frozenset({"nodes", "bars", "strings", "bar_names", "string_names"})
#: The layout of today's fields (they need no sizes to be recognised).
KNOWN: dict[str, Layout] = {
    "supports": "node",
    "loads": "node",
    "node_names": "node",
    "force_density": "member",
    "stiffness": "member",
    "rest_length": "member",
    "mass": "member",
    "materials": "member",
    "sections": "member",
    "rollers": "node_ref",
}


def data_fields(cls: type) -> list[dataclasses.Field[Any]]:
    """The fields of the structure class ``cls`` its constructor takes, apart from the topology."""
    return [f for f in dataclasses.fields(cls) if f.init and f.name not in TOPOLOGY]


def _shape(value: Any) -> tuple[int, ...] | None:
    if isinstance(value, np.ndarray):
        return value.shape
    if isinstance(value, tuple | list) or (hasattr(value, "take") and hasattr(value, "__len__")):
        return (len(value),)
    return None


def _refers_to_nodes(value: Any) -> bool:
    """A tuple of entries that each name a node by index (``entry.node``), like rollers."""
    return (isinstance(value, tuple | list) and len(value) > 0
            and all(isinstance(getattr(x, "node", None), int | np.integer) for x in value))


def _candidates(s: Any, value: Any) -> set[Layout]:
    """Layouts that the sizes of ``value`` allow in structure ``s``."""
    if _refers_to_nodes(value):
        return {"node_ref"}
    shape = _shape(value)
    if not shape:
        return {"structure"}
    if (isinstance(value, np.ndarray) and value.ndim >= 2
            and value.shape[0] == s.dim and value.shape[-1] == s.n_nodes):
        return {"node"}  # the (d, n) layout of N: one column per node
    found: set[Layout] = set()
    if shape[0] == s.n_members:
        found.add("member")
    if s.n_nodes in shape:
        found.add("node")
    return found or {"structure"}


def field_layout(name: str, cls: type, *structures: Any) -> Layout:
    """How field ``name`` of the structure class ``cls`` is indexed (see
    :func:`tenseg.transforms.field_layout`)."""
    field = {f.name: f for f in dataclasses.fields(cls)}.get(name)
    if field is None:
        raise StructureError(f"Structure has no field {name!r}")
    per = field.metadata.get("per")
    if per is not None:
        if per not in ("member", "node", "node_ref", "structure"):
            raise StructureError(f"field {name!r} has metadata per={per!r}; expected "
                                 "'member', 'node', 'node_ref' or 'structure'")
        return cast(Layout, per)
    if name in KNOWN:
        return KNOWN[name]
    common: set[Layout] = {"member", "node", "node_ref", "structure"}
    for s in structures:
        value = getattr(s, name)
        if value is not None:
            common &= _candidates(s, value)
    if not common:
        raise StructureError(f"cannot tell how field {name!r} is indexed: its sizes fit neither "
                             "one value per member nor one per node in every structure")
    if len(common) == 1:
        return next(iter(common))
    if "node" in common and (name.startswith("node") or "support" in name):
        return "node"
    return "member" if "member" in common else "node"


def take(value: Any, index: np.ndarray) -> Any:
    """Entries ``index`` along the first axis of an array, tuple or ``take``-able object."""
    if isinstance(value, np.ndarray):
        return value[index]
    if hasattr(value, "take"):
        return value.take(index)
    return tuple(value[i] for i in index)
