"""The base of every result object: strict JSON export, immutability, plotting.

Every result of tenseg (``SelfStressResult``, ``PrestressResult``,
``StabilityResult``, ``AnalysisReport``, ...) is declared as

.. code-block:: python

    @dataclass(frozen=True, eq=False)
    class SomethingResult(Result):
        ...

and so

* is immutable: a frozen dataclass whose array fields are read-only views
  (the arrays the caller passed in stay writeable for the caller);
* is hashable by identity (``eq=False``): results of floating-point work are
  compared by their numbers, with a tolerance, never by ``==``;
* has :meth:`Result.to_dict`, giving *strict* JSON data: numpy arrays become
  lists, numpy scalars Python numbers, nested results dictionaries, and every
  NaN or infinity becomes ``None`` with the reason recorded under the
  top-level key ``"null_reasons"`` (``{"prestress_margin": "infeasible: ..."}``);
  a class states its own reasons where it knows them (an infeasible LP, a
  singular-value gap with an empty side) by wrapping the value in
  :class:`Null`, other values get the generic ``"not finite (nan)"``,
  ``"not finite (+inf)"`` or ``"not finite (-inf)"``;
* has :meth:`Result.to_json`, which cannot print ``NaN`` or ``Infinity``
  (``json.dumps(..., allow_nan=False)``);
* has :meth:`Result.plot`, which hands the result to
  :func:`tenseg.plot.plot_result` (matplotlib imported only then).

Key paths in ``"null_reasons"`` join dictionary keys with ``.`` and list
indices with ``[i]``: ``"lowest_elastic_eigenvalues[2]"``, ``"partition.permutation"``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["NULL_REASONS_KEY", "Null", "Result", "finite_or_null", "format_number", "strict_data"]

#: Top-level key of :meth:`Result.to_dict` that maps key paths to why their value is null.
NULL_REASONS_KEY = "null_reasons"


@dataclasses.dataclass(frozen=True)
class Null:
    """A value exported as JSON ``null`` for a stated reason (see :func:`strict_data`)."""

    reason: str


def finite_or_null(value: Any, reason: str) -> Any:
    """``value`` when it is a finite number (or an array of them), else ``Null(reason)``.

    An array is replaced whole as soon as one entry is not finite: the class
    knows why (e.g. an LP without a solution), so one reason covers it.
    """
    if value is None:
        return None
    arr = np.asarray(value)
    if arr.dtype.kind in "fc" and not np.all(np.isfinite(arr)):
        return Null(reason)
    return value


def format_number(value: float, digits: int = 4) -> str:
    """A number as text to ``digits`` significant digits; never ``-0``.

    ``-0.0``, and anything that rounds to zero, prints as ``0``: the text
    report, the HTML page and the view's hover texts all print numbers so.
    """
    text = f"{value:.{digits}g}"
    return "0" if float(text) == 0.0 else text


def _generic_reason(x: float) -> str:
    if math.isnan(x):
        return "not finite (nan)"
    return "not finite (+inf)" if x > 0 else "not finite (-inf)"


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _float(x: float, path: str, reasons: dict[str, str]) -> float | None:
    if math.isfinite(x):
        return x
    reasons[path or "<value>"] = _generic_reason(x)
    return None


def _array(a: np.ndarray, path: str, reasons: dict[str, str]) -> Any:
    if a.dtype.kind == "c":
        raise TypeError(f"{path or 'value'}: complex arrays have no JSON form")
    if a.dtype.kind not in "biuf":
        return _convert(a.tolist(), path, reasons)
    if a.dtype.kind != "f" or np.all(np.isfinite(a)):
        return a.tolist()
    bad = ~np.isfinite(a)
    if bad.all() and a.size > 1:
        kinds = sorted({_generic_reason(float(v)) for v in a.ravel()})
        reasons[path or "<value>"] = "every entry " + " or ".join(kinds)
        return None
    out = a.astype(object)
    for idx in zip(*np.nonzero(bad), strict=True):
        value = float(a[idx])
        reasons[path + "".join(f"[{int(i)}]" for i in idx)] = _generic_reason(value)
        out[idx] = None
    return out.tolist()


def _is_sparse(value: Any) -> bool:
    """A SciPy sparse matrix or array (there is none before scipy.sparse is imported)."""
    sparse = sys.modules.get("scipy.sparse")
    return sparse is not None and bool(sparse.issparse(value))


def _sparse(a: Any, path: str, reasons: dict[str, str]) -> dict[str, Any]:
    import scipy.sparse as sp

    coo = sp.coo_matrix(a)
    return {"shape": [int(s) for s in coo.shape], "row": coo.row.tolist(),
            "col": coo.col.tolist(), "data": _array(coo.data, _join(path, "data"), reasons)}


def _plain(x: Any) -> bool:
    """A Python int or a finite Python float (not a bool, not numpy's)."""
    t = type(x)
    return t is int or (t is float and x - x == 0)


def _convert(value: Any, path: str, reasons: dict[str, str]) -> Any:
    if value is None or isinstance(value, str | bool):
        return value
    if isinstance(value, Null):
        reasons[path or "<value>"] = value.reason
        return None
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return _float(float(value), path, reasons)
    if isinstance(value, np.ndarray):
        return _array(value, path, reasons)
    if _is_sparse(value):
        return _sparse(value, path, reasons)
    if isinstance(value, Result):
        return _convert(value._export(), path, reasons)
    if isinstance(value, Mapping):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise TypeError(f"{path or 'value'}: JSON keys must be strings; got {k!r}")
            out[k] = _convert(v, _join(path, k), reasons)
        return out
    if isinstance(value, list | tuple):
        # plain finite numbers, or rows of them (a curve's table): kept as they are, in one
        # pass (x - x == 0 is false for inf and nan), without a path for every entry
        if all(_plain(v) for v in value) or all(isinstance(r, list | tuple)
                                                and all(_plain(v) for v in r) for r in value):
            return [list(v) if isinstance(v, tuple | list) else v for v in value]
        return [_convert(v, f"{path}[{i}]", reasons) for i, v in enumerate(value)]
    raise TypeError(f"{path or 'value'}: {type(value).__name__} has no JSON form; "
                    "export a summary of it instead")


def strict_data(data: Mapping[str, Any]) -> dict[str, Any]:
    """Strict JSON data from a mapping of numbers, arrays, results and :class:`Null` values.

    Returns a new dictionary of plain Python values with the extra key
    ``"null_reasons"`` (:data:`NULL_REASONS_KEY`): key path -> why the value
    there is ``None`` (empty when nothing was replaced).

    Raises
    ------
    TypeError
        For a value without a JSON form (complex numbers, arbitrary objects),
        naming its key path.

    Examples
    --------
    >>> strict_data({"margin": float("-inf"), "x": np.array([1.0, np.nan])})
    {'margin': None, 'x': [1.0, None], 'null_reasons': {'margin': 'not finite (-inf)', \
'x[1]': 'not finite (nan)'}}
    """
    if NULL_REASONS_KEY in data:
        raise ValueError(f"{NULL_REASONS_KEY!r} is reserved for the reasons of null values")
    reasons: dict[str, str] = {}
    out = _convert(dict(data), "", reasons)
    out[NULL_REASONS_KEY] = reasons
    return out


class Result:
    """Mixin of every tenseg result (a frozen dataclass declared with ``eq=False``).

    A subclass says what it exports by overriding :meth:`_export` (default:
    every dataclass field) and, when its ``to_dict`` takes options, by
    overriding :meth:`to_dict` as ``return strict_data(self._export(...))``.
    """

    def __post_init__(self) -> None:
        # Read-only views: the result cannot be changed through its attributes, and the
        # caller's own arrays (loads, force densities passed in) stay writeable.
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray) and value.flags.writeable:
                view = value.view()
                view.flags.writeable = False
                object.__setattr__(self, f.name, view)

    def _export(self) -> dict[str, Any]:
        """The data of :meth:`to_dict` before conversion (may hold arrays, NaN, :class:`Null`)."""
        return {f.name: getattr(self, f.name)
                for f in dataclasses.fields(self)}  # type: ignore[arg-type]

    def to_dict(self) -> dict[str, Any]:
        """Strict JSON data: lists, Python numbers, ``None`` for values that are not finite.

        ``"null_reasons"`` maps the key path of every ``None`` that replaced a
        NaN or infinity to the reason.
        """
        return strict_data(self._export())

    def to_json(self, **kwargs: Any) -> str:
        """:meth:`to_dict` as JSON text; keywords go to :func:`json.dumps` (``indent=2``, ...).

        ``allow_nan`` is always False: the text is strict JSON.
        """
        if "allow_nan" in kwargs:
            raise TypeError("to_json() always writes strict JSON; allow_nan cannot be set")
        return json.dumps(self.to_dict(), allow_nan=False, **kwargs)

    def plot(self, *args: Any, **kwargs: Any) -> Any:
        """Draw the result with :func:`tenseg.plot.plot_result`; returns the matplotlib axes.

        Arguments are those of the plotting function for this class (see
        :mod:`tenseg.plot`); matplotlib is imported only now.

        Raises
        ------
        MissingDependencyError
            matplotlib is not installed (the ``plot`` extra).
        """
        from ._optional import require
        from .plot import plot_result

        require("matplotlib", "plot", f"{type(self).__name__}.plot()")

        return plot_result(self, *args, **kwargs)

    def _repr_html_(self) -> str:
        """The notebook view: the summary and the plot (:mod:`tenseg.plot.notebook`)."""
        from .plot.notebook import result_html

        return result_html(self)
