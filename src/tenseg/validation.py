"""The argument checks of tenseg, in one module.

Each check returns the value converted to the type the code needs, or raises
:class:`~tenseg.errors.StructureError` naming the argument, the admissible
range and what was given: ``p must be an integer >= 2; got 'x'``.  Python's
own ``TypeError``/``ValueError`` from a failed conversion never reaches the
caller.

The checks, by what they take:

* numbers: :func:`check_int`, :func:`check_real`, :func:`check_positive`,
  :func:`check_choice`, :func:`check_rtol`;
* numbers or arrays of them, the vectorised formulas' arguments:
  :func:`check_real_values`, :func:`check_positive_values`,
  :func:`check_counts`;
* angles: :func:`check_angle`, :func:`check_angles`,
  :func:`check_level_angles`;
* the data of a structure: :func:`check_member_values`,
  :func:`check_member_signs`, :func:`check_loads`,
  :func:`check_magnitudes`, :func:`check_extent`,
  :func:`check_prestress_level`;
* the book's design parameters: :func:`check_case`, :func:`check_epsilon`
  (3.11), :func:`check_radial_count`, and the size cap of the self-similar
  generators :func:`check_order`.

It imports nothing of tenseg but :mod:`tenseg.errors`, so that every layer
(the model, the formulas, the generators, the designs) takes its checks from
here.  The checks of materials are :func:`tenseg.materials.check_material`
and :func:`tenseg.materials.check_materials`, next to the materials.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .errors import StructureError

__all__ = ["CASES", "DEG", "MAX_BARS", "MAX_MAGNITUDE", "MIN_MAGNITUDE", "check_angle",
           "check_angles", "check_case", "check_choice", "check_counts", "check_epsilon",
           "check_extent", "check_int", "check_level_angles", "check_loads",
           "check_magnitudes", "check_member_signs", "check_member_values", "check_order",
           "check_positive", "check_positive_values", "check_prestress_level",
           "check_radial_count", "check_real", "check_real_values", "check_rtol", "show_deg"]

#: The largest magnitude of a coordinate, load, force density, stiffness, rest length,
#: mass or material constant of a Structure (:func:`check_magnitudes`).
MAX_MAGNITUDE = 1e50
#: The smallest extent of a structure's nodes, and the smallest nonzero stiffness, rest
#: length, mass or material constant (:func:`check_magnitudes`).
MIN_MAGNITUDE = 1e-50
_RANGE = ("beyond 1e50, the largest magnitude tenseg analyses (so that every product an "
          "analysis forms stays a finite float); express the structure in other units")
_TINY = ("below 1e-50, the smallest nonzero magnitude tenseg analyses (so that no product an "
         "analysis forms underflows to 0); express the structure in other units")


def check_int(name: str, value: Any, minimum: int | None = None, hint: str = "", *,
              maximum: int | None = None) -> int:
    """``value`` as an int in [minimum, maximum], else a StructureError naming it.

    Floats with an integral value (``3.0``) are accepted; booleans are not.
    """
    if isinstance(value, int | np.integer) and not isinstance(value, bool):
        ok = True  # any size: a Python int may be beyond the range of floats
    else:
        ok = (isinstance(value, float) and math.isfinite(value)
              and float(value).is_integer())
    if ok:
        ok = (minimum is None or value >= minimum) and (maximum is None or value <= maximum)
    if not ok:
        if minimum is not None and maximum is not None:
            rng = f" from {minimum} to {maximum}"
        elif minimum is not None:
            rng = f" >= {minimum}"
        elif maximum is not None:
            rng = f" <= {maximum}"
        else:
            rng = ""
        extra = f" ({hint})" if hint else ""
        raise StructureError(f"{name} must be an integer{rng}{extra}; got {_shown(value)}")
    return int(value)


def _shown(value: Any) -> str:
    """``value`` for a message; an integer of many digits by its size (repr is refused
    beyond 4,300 digits, and would not be read anyway)."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 100:
        digits = int(value.bit_length() * math.log10(2)) + 1
        return f"{'a negative' if value < 0 else 'an'} integer of about {digits:,} digits"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def check_real(name: str, value: Any, *, low: float | None = None, high: float | None = None,
               low_open: bool = False, high_open: bool = False, hint: str = "") -> float:
    """``value`` as a finite float in the interval given, else a StructureError naming it.

    ``low``/``high`` bound the interval (``None``: unbounded); ``low_open`` and
    ``high_open`` exclude the end points.
    """
    try:
        if isinstance(value, bool) or isinstance(value, str | bytes):
            raise TypeError
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    ok = math.isfinite(v)
    if ok and low is not None:
        ok = v > low if low_open else v >= low
    if ok and high is not None:
        ok = v < high if high_open else v <= high
    if not ok:
        lo = "" if low is None else f"{low:g} {'<' if low_open else '<='} "
        hi = "" if high is None else f" {'<' if high_open else '<='} {high:g}"
        extra = f" ({hint})" if hint else ""
        if low == 0 and low_open and high is None:
            raise StructureError(f"{name} must be positive and finite{extra}; got {value!r}")
        rng = f" with {lo}{name}{hi}" if (lo or hi) else ""
        raise StructureError(f"{name} must be a finite number{rng}{extra}; got {value!r}")
    return v


def check_positive(name: str, value: Any, hint: str = "") -> float:
    """``value`` as a finite float > 0, else a StructureError naming it."""
    return check_real(name, value, low=0.0, low_open=True, hint=hint)


def check_choice(name: str, value: Any, choices: Sequence[str]) -> str:
    """``value`` if it is one of ``choices``, else a StructureError listing them."""
    if not isinstance(value, str) or value not in choices:
        raise StructureError(
            f"{name} must be one of {', '.join(repr(c) for c in choices)}; got {value!r}"
        )
    return value


def check_rtol(value: Any, *, name: str = "rtol", allow_zero: bool = False) -> float:
    """A relative tolerance in (0, 1), or [0, 1) with ``allow_zero``, else a StructureError.

    The one check of every ``rtol=`` argument (rank decisions, stability
    verdicts, condensation).
    """
    try:
        return check_real(name, value, low=0.0, high=1.0, low_open=not allow_zero,
                          high_open=True)
    except StructureError:
        lo = "[0" if allow_zero else "(0"
        raise StructureError(f"{name} must be a number in {lo}, 1); got {value!r}") from None


# -- numbers or arrays of them: the vectorised formulas and designs ---------------------


def _one_per_item(value: Any, count: int, not_numbers: Callable[[], str],
                  wrong_shape: Callable[[tuple[int, ...]], str]) -> np.ndarray:
    """``value`` as a fresh float array of shape (count,), a scalar repeated; else a
    StructureError with the message ``not_numbers()`` or ``wrong_shape(shape)``."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(not_numbers()) from None
    if arr.ndim == 0:
        arr = np.full(count, float(arr))
    if arr.shape != (count,):
        raise StructureError(wrong_shape(arr.shape))
    return arr


def check_real_values(name: str, value: Any, *, low: float | None = None,
                      high: float | None = None, low_open: bool = False,
                      high_open: bool = False, hint: str = "") -> Any:
    """A finite number, or an array of them, in the interval given; else a StructureError.

    Scalars go through :func:`check_real`; for arrays the message names the
    first offending element, its value and the interval.
    """
    if np.ndim(value) == 0:
        return check_real(name, value, low=low, high=high, low_open=low_open,
                          high_open=high_open, hint=hint)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be numbers ({hint}); got {value!r}") from None
    ok = np.isfinite(arr)
    if low is not None:
        ok &= (arr > low) if low_open else (arr >= low)
    if high is not None:
        ok &= (arr < high) if high_open else (arr <= high)
    bad = np.flatnonzero(~ok.ravel())
    if bad.size:
        k = int(bad[0])
        lo = "" if low is None else f"{low:g} {'<' if low_open else '<='} "
        hi = "" if high is None else f" {'<' if high_open else '<='} {high:g}"
        raise StructureError(f"{name}[{k}] = {arr.ravel()[k].item()!r} is outside {lo}{name}{hi} "
                             f"({hint})")
    return arr


def check_positive_values(name: str, value: Any, what: str = "lengths, m") -> Any:
    """A positive number (float) or an array of them (one per unit), else a StructureError."""
    if np.ndim(value) == 0:
        return check_positive(name, value, what)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be positive numbers ({what}); got {value!r}") from None
    bad = np.flatnonzero(~(np.isfinite(arr) & (arr > 0)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{name}[{k}] is {float(arr.ravel()[k]):g}; {name} must be "
                             f"positive and finite ({what})")
    return arr


def check_counts(name: str, value: Any, minimum: int, what: str, *,
                 whole_floats: bool = False) -> Any:
    """A count >= ``minimum`` (an order, units, rings) as an int, or an int64 array of them.

    Scalars (also a 0-d array from a vectorised caller) go through
    :func:`check_int`.  Arrays must hold integers; with ``whole_floats`` a
    float array of whole numbers is accepted too (the prism-column and plate
    formulas are evaluated on float grids).  The message names the first
    count below ``minimum``.
    """
    if np.ndim(value) == 0:
        if isinstance(value, np.ndarray):
            value = value.item()
        return check_int(name, value, minimum, what)
    try:
        arr = np.asarray(value)
        ok = arr.dtype.kind in "iu" or (whole_floats and arr.dtype.kind == "f" and bool(
            np.all(np.isfinite(arr) & (arr == np.round(arr)))))
        # the order searches (T-Bar, D-Bar) take no empty curve; the float grids may be empty
        ok = ok and (whole_floats or arr.size > 0)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise StructureError(f"{name} must be integers >= {minimum} ({what}); got {value!r}")
    bad = np.flatnonzero(arr.ravel() < minimum)
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{name}[{k}] = {arr.ravel()[k].item()!r}: {name} must be integers "
                             f">= {minimum} ({what})")
    return arr.astype(np.int64)


# -- angles -----------------------------------------------------------------------------

#: Degrees per radian: messages give angles in degrees whatever unit they came in.
DEG = 180.0 / math.pi


def show_deg(value: Any) -> str:
    """An angle (rad) as ``"<degrees> deg"`` for a message, or its repr if it is not a number."""
    try:
        return f"{float(value) * DEG:.6g} deg"
    except (TypeError, ValueError):
        return repr(value)


def check_angle(name: str, value: Any, hint: str = "rad") -> float:
    r"""An angle strictly between 0 and :math:`\pi/2` (rad)."""
    return check_real(name, value, low=0.0, high=math.pi / 2, low_open=True, high_open=True,
                      hint=hint)


def check_angles(name: str, value: Any, high: float = math.pi / 2, why: str = "angle") -> Any:
    """Angles (rad) in (0, high): a float, or a float array checked entry by entry.

    The message gives the offending angle and the interval in degrees,
    ``"alpha = 50 deg is outside (0, 45) deg: <why> (angles in rad)"``; a
    ``name`` ending in ``_deg`` was given in degrees (converted by the
    caller), so the radian note is left out.
    """
    why += "" if name.endswith("_deg") else " (angles in rad)"
    if np.ndim(value) == 0:
        try:
            v = float(value) if not isinstance(value, bool | str | bytes) else math.nan
        except (TypeError, ValueError):
            v = math.nan
        if not (math.isfinite(v) and 0.0 < v < high):
            raise StructureError(
                f"{name} = {show_deg(value)} is outside (0, {high * DEG:.6g}) deg: {why}")
        return v
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be angles in rad; got {value!r}") from None
    bad = np.flatnonzero(~(np.isfinite(arr) & (arr > 0.0) & (arr < high)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(
            f"{name}[{k}] = {show_deg(arr.ravel()[k])} is outside (0, {high * DEG:.6g}) deg: "
            f"{why}")
    return arr


def check_level_angles(name: str, value: Any, n: int, lo: float = 0.0,
                       hi: float = math.pi / 2) -> np.ndarray:
    """One angle per level of a self-similar generator: a scalar (repeated) or a sequence of
    length ``n``, each in (lo, hi) rad; the message names the level."""
    a = _one_per_item(
        value, n, lambda: f"{name} must be an angle in radians or a sequence of them; "
                          f"got {value!r}",
        lambda shape: f"{name} must be one angle or {n} angles (one per level); got shape "
                      f"{shape}")
    bad = np.flatnonzero(~(np.isfinite(a) & (a > lo) & (a < hi)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(
            f"{name}[{k}] (level {k + 1}) is {a[k]:.6g} rad = {math.degrees(a[k]):.6g} deg; "
            f"it must lie strictly between {math.degrees(lo):g} and {math.degrees(hi):g} deg "
            f"({lo:.6g} and {hi:.6g} rad)")
    return a


# -- the data of a structure ------------------------------------------------------------


def check_member_values(value: Any, m: int, name: str, label: Any = None) -> np.ndarray:
    """One finite value per member (bars first): a scalar is repeated ``m`` times.

    ``label(k)`` names member k in messages (e.g. ``Structure.member_label``);
    without it members are named by index.
    """
    arr = _one_per_item(
        value, m, lambda: f"{name} must be numbers, one per member; got {value!r}",
        lambda shape: f"{name} has shape {shape}; expected ({m},), one value per member "
                      "(bars first)")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        k = int(bad[0])
        who = label(k) if label is not None else f"member {k}"
        raise StructureError(f"{name} of {who} is {arr[k]}; it must be finite")
    return arr


def check_member_signs(values: np.ndarray, what: str, label: Any, *, allow_zero: bool = False,
                       path: str | None = None) -> None:
    """Refuse a member value <= 0, or < 0 with ``allow_zero``, naming the first such member.

    The one sign rule of member data, for :class:`~tenseg.Structure` and the
    member laws (:mod:`tenseg.members`): a rest length or stiffness must be
    positive (a member without it is not a member, and a negative rest length
    would turn (2.6) into a tension at any length); a mass, or a stiffness
    argument of the stiffness matrix, cannot be negative (``allow_zero``).
    ``values`` are finite (:func:`check_member_values` first); ``label(k)``
    names member k; ``path`` is the field of the error's ``path``.
    """
    bad = np.flatnonzero(values < 0 if allow_zero else values <= 0)
    if bad.size:
        k = int(bad[0])
        rule = "it cannot be negative" if allow_zero else "it must be positive"
        raise StructureError(f"{what} of {label(k)} is {values[k]}; {rule}",
                             path=(path, k) if path else ())


_AXES = "xyz"


def check_loads(value: Any, dim: int, n: int, node_label: Any = None) -> np.ndarray:
    """External nodal loads W as a fresh float array of shape (dim, n), else a StructureError.

    The one check of loads, used by :class:`~tenseg.Structure` and by every
    function that takes ``loads=``.  ``node_label(i)`` names node i.
    """
    try:
        W = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise StructureError(f"loads must be a numeric array of shape ({dim}, {n}): {exc}",
                             path=("loads",)) from None
    if W.shape != (dim, n):
        hint = " (transpose it: one column per node)" if W.shape == (n, dim) else ""
        raise StructureError(
            f"loads has shape {W.shape}; expected ({dim}, {n}), one column per node{hint}",
            path=("loads",))
    if not np.isfinite(W).all():
        c, i = (int(v) for v in np.argwhere(~np.isfinite(W.T))[0][::-1])
        who = node_label(i) if node_label is not None else f"node {i}"
        raise StructureError(
            f"load on {who} is not finite: non-finite {_AXES[c]} component ({W[c, i]}); loads must "
            "be finite", path=("loads", i))
    big = np.abs(W) > MAX_MAGNITUDE
    if big.any():
        c, i = (int(v) for v in np.argwhere(big.T)[0][::-1])
        who = node_label(i) if node_label is not None else f"node {i}"
        raise StructureError(f"the {_AXES[c]} component of the load on {who} is {W[c, i]:.6g}: "
                             f"{_RANGE}", path=("loads", i))
    return W


def check_magnitudes(values: np.ndarray, what: str, label: Any, *, tiny: bool = False,
                     path: str | None = None) -> None:
    r"""Refuse magnitudes an analysis cannot carry in floating point, naming the item.

    Every value must satisfy :math:`|v| \le 10^{50}` (:data:`MAX_MAGNITUDE`);
    with ``tiny``, a nonzero value must also satisfy :math:`|v| \ge 10^{-50}`
    (:data:`MIN_MAGNITUDE`).  ``values`` are finite (checked before);
    ``label(k)`` names item k; ``path`` is the field of the
    :class:`~tenseg.StructureError`'s ``path``.

    Notes
    -----
    Why these limits keep every analysis finite.  The largest float is
    :math:`1.8\cdot10^{308}` and the smallest normal one
    :math:`2.2\cdot10^{-308}`; the analyses form products of up to four
    coordinates, or of two member quantities and two coordinates, so each
    factor must stay within about :math:`10^{\pm 75}`.  With
    :math:`10^{\pm 50}` every such product stays within
    :math:`10^{\pm 200}`, a margin of :math:`10^{100}` for sums over members
    and the constants of the algorithms:

    * lengths :math:`l_k^2 = \sum_c (n_{cj}-n_{ci})^2` (2.3): coordinates of
      at most :math:`10^{50}` give at most :math:`1.2\cdot10^{101}`; an extent
      of at least :math:`10^{-50}` (:func:`check_extent`) with members longer
      than :math:`10^{-12}` of it gives at least :math:`10^{-124}` (a
      coordinate of :math:`10^{154}` overflowed :math:`l^2`, and one of
      :math:`10^{-300}` underflowed it to 0);
    * the distance of two bars (the geometry checks) divides products of
      four coordinate differences, at most :math:`10^{202}`;
    * the equilibrium matrix :math:`\mathbf A` (2.10) holds coordinate
      differences and the stiffness blocks
      :math:`\sigma_k\mathbf I + (\kappa_k-\sigma_k)\mathbf u_k\mathbf u_k^T`
      (Sec. 2.5) force densities and stiffnesses; the rank decisions,
      eigensolvers and the prestress LP form their squares and Gram products
      (:math:`\mathbf A^T\mathbf A`, norms), at most :math:`m\cdot10^{101}`
      (a stiffness of :math:`10^{308}` overflowed);
    * stiffness over mass (the squared frequencies of the modes) stays
      within :math:`10^{\pm 100}`, and the prestress level of a report (the
      force densities scaled to a largest 0.1, loads with them) grows a load
      of at most :math:`10^{50}` by at most :math:`10^{49}`;
    * section radii are bounded like lengths, so that areas
      :math:`\pi r^2` and the products :math:`E A / l_0`, :math:`\rho A l`
      of the elastic law stay finite (those beyond :math:`10^{50}` are
      refused as derived values).

    Force densities may be as small as they come, but not all of them
    (:func:`check_prestress_level`): a report scales them to a largest
    magnitude of 0.1 and the loads with them, and force densities of
    :math:`10^{-300}` scaled loads beyond the float range.  Loads may be as
    small as they come (nothing divides by them).
    Physical structures sit far inside these limits: steel's Young's modulus
    is :math:`2\cdot10^{11}` Pa, a nanometre model's coordinates
    :math:`10^{-9}` m.
    """
    a = np.abs(values)
    bad = a > MAX_MAGNITUDE
    if tiny:
        bad |= (a < MIN_MAGNITUDE) & (a != 0)
    if not bad.any():
        return
    k = int(np.flatnonzero(bad)[0])
    why = _RANGE if a[k] > MAX_MAGNITUDE else _TINY
    raise StructureError(f"{what} of {label(k)} is {float(values[k]):.6g}: {why}",
                         path=(path, k) if path else ())


def check_extent(nodes: np.ndarray, node_label: Any = None) -> None:
    """Refuse a coordinate beyond 1e50 in magnitude, or nodes whose largest extent along an
    axis is positive but below 1e-50 (see :func:`check_magnitudes` for why)."""
    a = np.abs(nodes)
    if a.max() > MAX_MAGNITUDE:
        c, i = np.unravel_index(int(np.argmax(a > MAX_MAGNITUDE)), nodes.shape)
        who = node_label(int(i)) if node_label is not None else f"node {int(i)}"
        raise StructureError(f"coordinate {_AXES[c]} of {who} is {nodes[c, i]:.6g}: {_RANGE}",
                             path=("nodes", int(i)))
    extent = float(np.ptp(nodes, axis=1).max())
    if 0 < extent < MIN_MAGNITUDE:
        raise StructureError(
            f"the nodes span only {extent:.3g} along any axis: {_TINY} (squared member lengths "
            "would underflow)", path=("nodes",))


def check_prestress_level(sigma: np.ndarray, label: Any) -> None:
    """Refuse force densities that are all nonzero-tiny: the largest magnitude of nonzero
    force densities must be at least 1e-50 (see :func:`check_magnitudes` for why)."""
    a = np.abs(sigma)
    if a.size and 0 < a.max() < MIN_MAGNITUDE:
        k = int(np.argmax(a))
        raise StructureError(
            f"the largest force density, of {label(k)}, is {float(sigma[k]):.6g}: {_TINY} (a "
            "prestress is scaled by its largest force density)", path=("force_density", k))


# -- the book's design parameters -------------------------------------------------------

#: The design cases of Chapter 3: under the design load, or prestressed without it.
CASES = ("loaded", "unloaded")


def check_case(case: Any) -> bool:
    """True for the unloaded (prestressed) design case, False for the loaded one."""
    if not isinstance(case, str) or case not in CASES:
        raise StructureError(f"case must be {' or '.join(repr(c) for c in CASES)}; "
                             f"got {case!r}")
    return case == "unloaded"


def check_epsilon(value: Any, *, positive: bool = False, arrays: bool = False) -> Any:
    """The string-to-bar parameter epsilon of (3.11): >= 0 (0 neglects the strings).

    The one check of epsilon.  A number, returned as a float; with ``arrays``
    also an array of them, checked entry by entry (:func:`check_real_values`),
    for the vectorised mass ratios.  ``positive`` asks for eps > 0: an optimal
    complexity or a design needs the strings (with eps = 0 mass only falls
    with the order).
    """
    check = check_real_values if arrays else check_real
    return check("eps", value, low=0.0, low_open=positive,
                 hint="epsilon of (3.11), c_s sqrt(f) / (c_b l0)"
                 + ("; > 0 for a design or an optimal complexity" if positive
                    else "; 0 drops strings"))


def check_radial_count(N: Any) -> int:
    """Bars (or radial bars) per loaded node: 2 in the plane, >= 3 in space."""
    return check_int("N", N, 2, "bars per loaded node: 2 planar, >= 3 three-dimensional")


#: Largest number of bars a self-similar generator builds: (2N)^n and (N + 1) 2^n grow
#: so fast that a few more levels exhaust the memory.
MAX_BARS = 2_000_000


def check_order(n: int, bars: Callable[[int], int], what: str) -> None:
    """Refuse an order ``n`` whose structure has more than :data:`MAX_BARS` bars.

    ``bars(k)`` is the number of bars of order k (increasing in k); the message
    names the largest admissible order, without ever forming ``bars(n)`` for a
    huge ``n`` (a (2N)^n with thousands of digits).
    """
    n_max = 0
    while bars(n_max + 1) <= MAX_BARS:
        n_max += 1
    if n_max == 0:
        raise StructureError(f"{what} has {bars(1)} bars already at order 1, more than "
                             f"{MAX_BARS:,}: choose fewer bars per node")
    if n > n_max:
        raise StructureError(
            f"n must be at most {n_max} for {what}; got n = {n} (order {n_max + 1} already "
            f"has {bars(n_max + 1)} bars, more than {MAX_BARS:,}): choose a smaller order")
