r"""Memory and work estimates, checked before the memory is spent.

Every builder and command whose parameters can ask for an arbitrarily large
computation (a generator's order or number of stages, a design's complexity, a
Michell order, a linear program over every member) estimates what its
parameters imply *before* it allocates, and refuses beyond a limit with a
:class:`~tenseg.ResourceLimitError`: one line giving the estimate, the limit,
the parameter that drives it and the environment variable that raises it.

=========================  =========  ================================================
environment variable       default    bounds
=========================  =========  ================================================
``TENSEG_MAX_MEMORY``      1 GiB      the estimated peak memory of one build, design,
                                      analysis, export or view (``4G``, ``512M``,
                                      ``2.5GiB``, ``3e9`` bytes, or ``unlimited``)
``TENSEG_MAX_LP_MEMBERS``  10,000 or  the members of the linear program a generator
                           200,000    solves for its prestress (the Snelson tower,
                                      :func:`~tenseg.topologies.snelson_tower`): HiGHS
                                      takes about quadratic time in them on that
                                      structure (some 5-10 s at 10^4 members here);
                                      Clarabel's interior point method, when installed
                                      (:mod:`tenseg.statics.lp_solvers`), about linear
                                      time (some 2.5 s at 10^5), hence the larger default
=========================  =========  ================================================

The memory model is linear in the counts: a structure of ``m`` members costs
about ``c m`` bytes to build, with ``c`` measured for each generator and each
stage of a command (build, write, solve and size, analyse) and kept within a
factor of two of the measured peak (``tests/test_resources.py`` measures it at
three sizes for every capped parameter).  The default of 1 GiB keeps every
command below about 2 GiB; raise it on a larger machine::

    TENSEG_MAX_MEMORY=16G tenseg generate tower --n 1000000 -o tower.json

A ``MemoryError`` that escapes an estimate anyway (another process took the
memory) is one line with exit status 2 on the command line, like any other
:class:`~tenseg.TensegError`.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, NamedTuple

from .errors import ResourceLimitError, StructureError

__all__ = [
    "DEFAULT_IPM_LP_MEMBERS",
    "DEFAULT_LP_MEMBERS",
    "DEFAULT_MEMORY_LIMIT",
    "DENSE_FACTOR",
    "DENSE_ROW",
    "LP_MEMBERS_ENV",
    "MEMORY_ENV",
    "NORMAL_FILL",
    "Estimate",
    "check_lp_members",
    "check_memory",
    "format_bytes",
    "lp_member_limit",
    "memory_limit",
    "normal_matrix_bytes",
    "parse_size",
    "pipeline_cost",
    "recorded_estimates",
    "spending",
]

#: The environment variable holding the memory limit.
MEMORY_ENV = "TENSEG_MAX_MEMORY"
#: The memory limit when :data:`MEMORY_ENV` is not set (bytes): 1 GiB.
DEFAULT_MEMORY_LIMIT = float(1 << 30)
#: The environment variable holding the largest linear program (members).
LP_MEMBERS_ENV = "TENSEG_MAX_LP_MEMBERS"
#: The members of the largest linear program when :data:`LP_MEMBERS_ENV` is not set and
#: only HiGHS's simplex is there (about quadratic time).
DEFAULT_LP_MEMBERS = 10_000
#: The same with Clarabel's interior point method installed (about linear time).
DEFAULT_IPM_LP_MEMBERS = 200_000

_UNITS = {"": 1, "b": 1, "k": 1 << 10, "m": 1 << 20, "g": 1 << 30, "t": 1 << 40}
_SIZE = re.compile(r"^\s*([0-9]*\.?[0-9]+(?:e[+-]?[0-9]+)?)\s*([kmgt]?)(?:i?b)?\s*$", re.I)


def parse_size(text: str, name: str = MEMORY_ENV) -> float:
    """A memory size from text: ``"4G"``, ``"512M"``, ``"2.5GiB"``, ``"3e9"`` or ``"unlimited"``.

    The units are binary (``1K`` = 1024 bytes); a bare number is bytes.

    Raises
    ------
    StructureError
        For text that is not such a size, naming ``name``.
    """
    value = text.strip().lower()
    if value in ("unlimited", "none", "inf"):
        return math.inf
    match = _SIZE.match(value)
    number = float(match.group(1)) * _UNITS[match.group(2).lower()] if match else math.nan
    if not (math.isfinite(number) and number >= 1):
        raise StructureError(f"{name}={text[:40]!r} is not a memory size; write it like 4G, "
                             "512M, 2.5GiB, 3e9 (bytes) or unlimited")
    return number


def memory_limit() -> float:
    """The memory limit in force (bytes): :data:`MEMORY_ENV`, else 1 GiB."""
    text = os.environ.get(MEMORY_ENV)
    return DEFAULT_MEMORY_LIMIT if text is None or not text.strip() else parse_size(text)


def format_bytes(n: float) -> str:
    """``1.5 GiB``, ``300 MiB``, ``12 KiB``: binary units, three significant digits."""
    if not math.isfinite(n):
        return "unlimited"
    for unit, size in (("TiB", 1 << 40), ("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} bytes"


def _suggest(estimate: float) -> str:
    """A value of the memory limit that would admit ``estimate``: the next power of two GiB."""
    if not estimate < 1 << 60:
        return "unlimited"
    gib = max(1, 2 ** math.ceil(math.log2(max(estimate / (1 << 30), 1e-9))))
    return f"{gib}G" if gib < 1 << 10 else f"{gib >> 10}T"


def check_memory(estimate: float, what: str, fix: str) -> None:
    """Refuse a computation whose estimated peak memory exceeds :func:`memory_limit`.

    Parameters
    ----------
    estimate : float
        Estimated peak memory (bytes); may be huge (``1e30``) or infinite.
    what : str
        What would be built and why it is large, e.g.
        ``"prism_tower(n=100000000): 300,000,003 nodes and 900,000,003 members"``.
    fix : str
        The parameter to change, e.g. ``"give a smaller n"``.

    Raises
    ------
    ResourceLimitError
        ``{what} would take about {estimate} of memory, more than the limit of
        {limit}; {fix}, or raise the limit with TENSEG_MAX_MEMORY=...``.
    """
    seen = _RECORDED.get()
    if seen is not None:
        seen.append(Estimate(float(estimate), what))
    limit = memory_limit()
    if estimate > limit:
        shown = ("about " + format_bytes(estimate) if estimate < 1 << 60 else
                 f"about {estimate:.3g} bytes" if math.isfinite(estimate) else
                 "more than 1e308 bytes")
        raise ResourceLimitError(
            f"{what} would take {shown} of memory (estimated), more than the limit of "
            f"{format_bytes(limit)}; {fix}, or raise the limit with "
            f"{MEMORY_ENV}={_suggest(estimate)}", estimate=estimate, limit=limit)


class Estimate(NamedTuple):
    """One memory estimate checked by :func:`check_memory`: its bytes and what it is of."""

    bytes: float
    what: str


_RECORDED: ContextVar[list[Estimate] | None] = ContextVar("tenseg_estimates", default=None)


@contextmanager
def recorded_estimates() -> Iterator[list[Estimate]]:
    """Collect every memory estimate checked within the block, admitted or refused.

    What a call would cost, without running it: with ``TENSEG_MAX_MEMORY=1``
    the first estimate refuses it; under a large limit the call runs and the
    list gives every estimate made on the way (the largest bounds its peak)::

        with recorded_estimates() as seen:
            prism_tower(10_000)
        max(e.bytes for e in seen)   # 200 bytes for each of its 90,003 members

    ``tests/test_resources.py`` compares these with the peak memory measured.
    """
    seen: list[Estimate] = []
    token = _RECORDED.set(seen)
    try:
        yield seen
    finally:
        _RECORDED.reset(token)


def lp_member_limit() -> int:
    """The members of the largest linear program: :data:`LP_MEMBERS_ENV`, else the default
    (:data:`DEFAULT_IPM_LP_MEMBERS` with Clarabel installed, :data:`DEFAULT_LP_MEMBERS`)."""
    text = os.environ.get(LP_MEMBERS_ENV, "").strip()
    if not text:
        return DEFAULT_IPM_LP_MEMBERS if _interior_point() else DEFAULT_LP_MEMBERS
    if not text.isdigit() or int(text) < 1 or len(text) > 12:
        raise StructureError(f"{LP_MEMBERS_ENV}={text[:40]!r} is not a number of members; "
                             "give a positive integer such as 20000")
    return int(text)


def _interior_point() -> bool:
    """Whether the large LPs get Clarabel's interior point method (it is installed)."""
    from ._optional import available

    return available("clarabel")


def check_lp_members(members: float, what: str, fix: str) -> None:
    """Refuse a generator's linear program over more members than :func:`lp_member_limit`.

    HiGHS's time grows about quadratically with the members of the Snelson
    tower's prestress program (10,500 members: 5-8 s; 31,000: 36-44 s, on this
    project's two-core machine); Clarabel's about linearly (0.2 s and 0.6 s), so
    the limit, which bounds the work, not the memory, depends on which is installed.

    Raises
    ------
    ResourceLimitError
    """
    limit = lp_member_limit()
    if members > limit:
        cost = ("about linear time: some 2.5 s at 100,000" if _interior_point() else
                "about quadratic time: some 10 s at 10,000; pip install \"tenseg[lp]\" for "
                "the interior point method, about linear")
        raise ResourceLimitError(
            f"{what} is found by a linear program over {members:,.0f} members, more than the "
            f"limit of {limit:,} ({cost}); {fix}, or raise "
            f"the limit with {LP_MEMBERS_ENV}={int(min(members, 1e12)):d}",
            estimate=members, limit=limit)


#: What the work under way spends on each member of a structure it builds (bytes), and
#: what that work is: set by :func:`spending`.
_PIPELINE: ContextVar[tuple[float | Callable[[Mapping[str, Any]], float], str] | None] = \
    ContextVar("tenseg_pipeline", default=None)


@contextmanager
def spending(bytes_per_member: float | Callable[[Mapping[str, Any]], float], doing: str
             ) -> Iterator[None]:
    """Within this block, a structure that is built is estimated at what the work on it costs.

    A generator estimates the memory of building its structure (a few hundred
    bytes per member); a design that then solves and sizes it spends far more
    (a sparse factorisation: thousands of bytes per member).  The design
    commands wrap their work in this context, so that the generator's check,
    made before anything is allocated, uses the larger figure.

    Parameters
    ----------
    bytes_per_member : float or callable
        The peak memory per member of the work, measured; or a function of the
        generator's arguments giving it (a D-Bar with N bars per node fills its
        factorisation in proportion to N).
    doing : str
        What the work is, for the message (``"to build, solve and size"``).
    """
    token = _PIPELINE.set((bytes_per_member, doing))
    try:
        yield
    finally:
        _PIPELINE.reset(token)


def pipeline_cost(arguments: Mapping[str, Any]) -> tuple[float, str]:
    """``(bytes per member, what)`` of the work under way (:func:`spending`), else ``(0, "")``."""
    current = _PIPELINE.get()
    if current is None:
        return 0.0, ""
    cost, doing = current
    if callable(cost):
        try:
            cost = float(cost(arguments))
        except (TypeError, ValueError, ArithmeticError):
            return 0.0, ""
    return float(cost), doing


#: The sparse LU of a normal matrix B^T B, with the product and its workspace, takes about
#: this many times the bytes of B^T B itself (12 bytes a nonzero): the fill of the
#: symmetric minimum-degree ordering on tenseg's structures (towers, prisms, plates, D-Bars;
#: kept within a factor of two of the measured peak by tests/test_resources.py).
NORMAL_FILL = 12.0
#: Rows of more entries than this (a node of many members) make dense blocks of ``B^T B``,
#: whose factor takes about :data:`DENSE_FACTOR` times their entries instead.
DENSE_ROW = 32
DENSE_FACTOR = 4.0


def normal_matrix_bytes(op: Any) -> float:
    r"""An upper estimate of the memory of forming and factorising ``op^T op`` (op sparse).

    Each row of ``op`` with :math:`k` entries makes at most :math:`k^2` entries of
    :math:`B^T B` (the products of its entries); rows with the same columns (the
    coordinates of one node, which meet the same members) make the same ones,
    so they are counted once: the nonzeros of :math:`B^T B` are at most
    :math:`\sum k^2` over the distinct column sets, which the sparse pattern
    gives without forming anything.  A node joined to 10^4 bars makes a dense
    10^4 block, refused before the product is formed.  The factor counts
    12 bytes a nonzero and the fill of :data:`NORMAL_FILL`.
    """
    import numpy as np

    csr = op.tocsr()
    counts = np.diff(csr.indptr)
    rows = np.flatnonzero(counts)
    if rows.size == 0:
        return 0.0
    # a fingerprint of each row's column set: two wrapping sums of mixed column numbers
    cols = csr.indices.astype(np.uint64) + np.uint64(1)
    with np.errstate(over="ignore"):
        mix1 = cols * np.uint64(0x9E3779B97F4A7C15)
        mix2 = (cols * cols) * np.uint64(0xC2B2AE3D27D4EB4F) ^ (cols >> np.uint64(3))
    starts = csr.indptr[rows]
    keys = np.stack([counts[rows].astype(np.uint64), np.add.reduceat(mix1, starts),
                     np.add.reduceat(mix2, starts)], axis=1)
    _, first = np.unique(keys, axis=0, return_index=True)
    k = counts[rows][first].astype(float)
    # a node of many members makes a dense block, which the factorisation does not fill
    # (SuperLU keeps it, L and U, as a supernode: about 4 times its entries, measured)
    dense = k > DENSE_ROW
    return 12.0 * (float(np.dot(k[~dense], k[~dense])) * (1.0 + NORMAL_FILL)
                   + float(np.dot(k[dense], k[dense])) * DENSE_FACTOR)
