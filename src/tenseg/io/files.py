"""Reading and writing structure files and texts: load, save, loads, dumps.

The format comes from the ``format`` argument or the file's extension
(``.json``, ``.yaml``/``.yml``, ``.mat``); a text without either is JSON if
it starts with ``{``, else YAML.  A JSON or YAML document without ``format``
but with ``N`` is read in the MATLAB convention (:mod:`.matlab`).  Files are
written atomically (:mod:`.atomic`).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import IO, Any, Literal, overload

import yaml

from ..errors import FileFormatError
from ..structure import Structure
from .atomic import atomic_write
from .document import from_dict, to_dict
from .limits import check_file_size, read_limited
from .matlab import from_matlab_dict, load_matlab, save_matlab, to_matlab_dict
from .problems import printable
from .text import decode, json_text, parse_text, yaml_text

__all__ = ["FORMATS", "SUFFIXES", "dumps", "load", "loads", "save"]

#: The values of the ``format`` argument.
FORMATS = ("json", "yaml", "matlab-json", "matlab")
_EXTENSIONS = {".json": "json", ".yaml": "yaml", ".yml": "yaml", ".mat": "matlab"}
#: The endings of structure files (what ``tenseg generate -o`` writes and a target may be).
SUFFIXES = tuple(_EXTENSIONS)


def _check_format(fmt: str | None) -> str | None:
    if fmt is not None and fmt not in FORMATS:
        raise FileFormatError(f"unknown format {fmt!r}; use one of {', '.join(FORMATS)}")
    return fmt


def _format_of(name: str | None) -> str | None:
    return _EXTENSIONS.get(Path(name).suffix.lower()) if name else None


def _is_matlab_doc(doc: Any) -> bool:
    return isinstance(doc, dict) and "format" not in doc and "N" in doc


def _from_text(text: str, fmt: str | None, source: str | None, with_metadata: bool) -> Any:
    if fmt is None:  # sniff: a JSON document starts with '{'; anything else is YAML
        fmt = "json" if text.lstrip().startswith("{") else "yaml"
    doc = parse_text(text, fmt, source)
    if fmt == "matlab-json" or _is_matlab_doc(doc):
        s = from_matlab_dict(doc, source=source, strict=True)
        return (s, {}) if with_metadata else s
    return from_dict(doc, with_metadata=with_metadata, source=source)


@overload
def loads(text: str | bytes, format: str = ..., *, with_metadata: Literal[False] = ...,
          source: str | None = ...) -> Structure: ...
@overload
def loads(text: str | bytes, format: str = ..., *, with_metadata: Literal[True],
          source: str | None = ...) -> tuple[Structure, dict[str, Any]]: ...
@overload
def loads(text: str | bytes, format: str = ..., *, with_metadata: bool,
          source: str | None = ...) -> Structure | tuple[Structure, dict[str, Any]]: ...
def loads(text: str | bytes, format: str = "json", *, with_metadata: bool = False,
          source: str | None = None) -> Structure | tuple[Structure, dict[str, Any]]:
    """Read a structure from a string in ``"json"``, ``"yaml"`` or ``"matlab-json"``.

    See :func:`load` for the parameters and errors.
    """
    fmt = _check_format(format)
    if fmt == "matlab":
        raise FileFormatError("a MATLAB .mat file is binary: read it with load() or "
                              "load_matlab()")
    if isinstance(text, bytes):
        text = decode(text, source)
    result: Structure | tuple[Structure, dict[str, Any]] = _from_text(text, fmt, source,
                                                                      with_metadata)
    return result


def dumps(structure: Structure, format: str = "json", *,
          metadata: Mapping[str, Any] | None = None) -> str:
    """The text of a structure file in ``"json"`` or ``"yaml"`` (``"matlab-json"`` too).

    See :func:`save` for the parameters.
    """
    fmt = _check_format(format)
    if fmt == "matlab":
        raise FileFormatError("a MATLAB .mat file is binary: write it with save() or "
                              "save_matlab()")
    if fmt == "matlab-json":
        if metadata:
            raise FileFormatError("the MATLAB convention has no place for metadata")
        doc = to_matlab_dict(structure, dense=True)
    else:
        doc = to_dict(structure, metadata=metadata)
    try:
        return json_text(doc) if fmt in ("json", "matlab-json") else yaml_text(doc)
    except (TypeError, ValueError, yaml.YAMLError) as exc:
        raise FileFormatError(f"cannot write the structure as {fmt}: {exc} (metadata values "
                              "must be plain JSON: text, numbers, lists, mappings)") from exc


@overload
def load(path_or_file: str | os.PathLike[str] | IO[Any], *, format: str | None = ...,
         with_metadata: Literal[False] = ...) -> Structure: ...
@overload
def load(path_or_file: str | os.PathLike[str] | IO[Any], *, format: str | None = ...,
         with_metadata: Literal[True]) -> tuple[Structure, dict[str, Any]]: ...
@overload
def load(path_or_file: str | os.PathLike[str] | IO[Any], *, format: str | None = ...,
         with_metadata: bool) -> Structure | tuple[Structure, dict[str, Any]]: ...
def load(path_or_file: str | os.PathLike[str] | IO[Any], *, format: str | None = None,
         with_metadata: bool = False) -> Structure | tuple[Structure, dict[str, Any]]:
    """Read a structure file.

    Parameters
    ----------
    path_or_file : path or file object
        A path, or an open text or binary file.
    format : {"json", "yaml", "matlab-json", "matlab"}, optional
        Default: from the extension (``.json``, ``.yaml``/``.yml``, ``.mat``);
        without one, JSON if the text starts with ``{``, else YAML.  A JSON or
        YAML document without ``format`` but with ``N`` is read in the MATLAB
        convention (:mod:`tenseg.io.matlab`).
    with_metadata : bool
        Also return a dict of the metadata (``name``, ``description``, ``x-`` keys).

    Returns
    -------
    Structure, or (Structure, dict) when ``with_metadata``.

    Raises
    ------
    FileFormatError
        The file does not follow the format; the message names the file, and
        every problem with its path in the document.

    Examples
    --------
    >>> import tenseg.io
    >>> s = tenseg.io.loads('{"format": "tenseg/1", "dim": 2, "nodes": [[0, 0], [1, 0]],'
    ...                     ' "bars": [], "strings": [[0, 1]]}')
    >>> s.n_strings
    1
    """
    fmt = _check_format(format)
    if isinstance(path_or_file, str | os.PathLike):
        name = os.fspath(path_or_file)
        source: str | None = name
        if not os.path.isfile(name):
            why = "is a directory" if os.path.isdir(name) else "does not exist"
            raise FileFormatError(f"{printable(name)}: the file {why}")
    elif hasattr(path_or_file, "read"):
        file_name = getattr(path_or_file, "name", None)
        source = str(file_name) if isinstance(file_name, str | os.PathLike) else None
    else:
        raise FileFormatError(
            f"load() takes a path or an open file; got {type(path_or_file).__name__}"
        )
    fmt = fmt or _format_of(source)
    if fmt == "matlab":
        s = load_matlab(path_or_file)
        return (s, {}) if with_metadata else s
    try:
        if isinstance(path_or_file, str | os.PathLike):
            check_file_size(path_or_file, source)
            data = Path(path_or_file).read_bytes()
        else:
            data = read_limited(path_or_file, source)
    except OSError as exc:  # permissions, a device error, a file removed meanwhile
        raise FileFormatError(f"{printable(source or 'the file')}: cannot read it: "
                              f"{printable(exc.strerror or exc)}") from None
    text = decode(data, source) if isinstance(data, bytes) else data
    result: Structure | tuple[Structure, dict[str, Any]] = _from_text(text, fmt, source,
                                                                      with_metadata)
    return result


def save(structure: Structure, path: str | os.PathLike[str], *, format: str | None = None,
         metadata: Mapping[str, Any] | None = None, connectivity: str | None = None) -> Path:
    """Write a structure file atomically; return its path.

    Parameters
    ----------
    structure : Structure
    path : path
        Target file.  It is replaced only once the new file is complete: the
        text goes to a temporary file in the same directory, which is then
        renamed over it.
    format : {"json", "yaml", "matlab-json", "matlab"}, optional
        Default: from the extension (``.json``, ``.yaml``/``.yml``, ``.mat``).
    metadata : mapping, optional
        ``name``, ``description`` and ``x-`` keys to write (tenseg formats only).
    connectivity : {"matrix", "index"}, optional
        MATLAB formats only: write ``C_b``/``C_s`` (default) or the 1-based
        index lists ``C_b_in``/``C_s_in``.

    Returns
    -------
    pathlib.Path
    """
    path = Path(os.fspath(path))
    fmt = _check_format(format) or _format_of(path.name)
    if fmt is None:
        raise FileFormatError(f"{printable(path)}: cannot tell the format from the extension "
                              f"{path.suffix!r}; use .json, .yaml, .yml or .mat, or pass format=")
    if fmt in ("matlab", "matlab-json"):
        if metadata:
            raise FileFormatError(f"{printable(path)}: the MATLAB convention has no place for "
                                  "metadata")
        if fmt == "matlab":
            return save_matlab(structure, path, connectivity=connectivity or "matrix")
        doc = to_matlab_dict(structure, connectivity=connectivity or "matrix", dense=True)
        atomic_write(path, json_text(doc).encode("utf-8"))
        return path
    if connectivity is not None:
        raise FileFormatError("connectivity= applies to the MATLAB formats only")
    atomic_write(path, dumps(structure, fmt, metadata=metadata).encode("utf-8"))
    return path
