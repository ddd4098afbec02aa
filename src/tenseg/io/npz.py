r"""A bounded, checked reader of ``.npz`` files (the saved runs of ``tenseg simulate``).

``numpy.load`` trusts its file: a damaged or hostile ``.npz`` escapes as
``zipfile.BadZipFile``, ``EOFError``, ``tokenize.TokenError`` or
``MemoryError``, or loads arrays of any dtype.  :func:`read_npz` reads the zip
directory with :mod:`zipfile`, checks every member's size against the limits
below before anything is inflated, parses each ``.npy`` header with
:func:`numpy.lib.format.read_magic` and ``read_array_header_1_0/2_0``, checks
the dtype, the shape and the byte size the header implies against what the
caller expects of that entry before reading the data, and then the values
(finite floats, valid text).  Every failure is one
:class:`~tenseg.errors.FileFormatError` naming the file and the entry, in
printable text (no raw surrogates or control characters).

=====================  ==============  ==============================================
limit                  value           checked
=====================  ==============  ==============================================
inflated size          1 GiB           the sum of the members' ``file_size`` in the
                                       zip directory, before any member is read
                                       (``TENSEG_MAX_MEMORY``, or
                                       :data:`MAX_NPZ_BYTES` when set); each member
                                       is read up to its declared size and no further
entries                64              the zip directory (:data:`MAX_NPZ_ENTRIES`)
file size              1 GiB           from the file system, before the zip directory
                                       is read
``.npy`` header        10,000 bytes    numpy's own bound on the header text
=====================  ==============  ==============================================

A saved simulation holds 19 entries and, for T saved states of a structure
with n nodes, about 8 T (13 n + ...) bytes: 1 GiB is some 10^5 saved states of
a 100-node structure.  Reading a larger run needs a larger limit:
``TENSEG_MAX_MEMORY=4G`` (:mod:`tenseg.resources`), ``read_npz(...,
max_bytes=...)``, or :data:`MAX_NPZ_BYTES` set before
:func:`tenseg.dynamics.load_simulation` is called.

Every entry's header is read before any entry's data, and the caller's
``check_shapes`` sees all the shapes first: a file whose entries disagree
(a ``times`` of 10^8 states beside ``states`` of 3) is refused without
inflating anything.  Data are read straight into their array (no copy), so
the peak memory of a read is the inflated size and little more.
"""

from __future__ import annotations

import math
import os
import stat
import zipfile
import zlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO

import numpy as np
from numpy.lib import format as npy_format

from ..errors import FileFormatError, MissingFileError
from .problems import printable

__all__ = ["MAX_NPZ_BYTES", "MAX_NPZ_ENTRIES", "Entry", "printable", "read_npz"]

#: The most bytes the members of an ``.npz`` file may inflate to, together; ``None`` (the
#: default): the memory limit of :func:`tenseg.resources.memory_limit` (1 GiB unless
#: ``TENSEG_MAX_MEMORY`` says otherwise).
MAX_NPZ_BYTES: int | None = None
#: The most members an ``.npz`` file may hold.
MAX_NPZ_ENTRIES = 64

#: What a zip file, or a member being inflated, may raise when it is damaged.
_ZIP_ERRORS = (zipfile.BadZipFile, zipfile.LargeZipFile, zlib.error, EOFError, OSError,
               ValueError, NotImplementedError, RuntimeError, UnicodeDecodeError,
               OverflowError, KeyError)

_KIND_NAMES = {"f": "float64", "b": "bool", "i": "int64", "U": "text"}


@dataclass(frozen=True)
class Entry:
    """What one entry of an ``.npz`` file must be.

    Attributes
    ----------
    kind : str
        ``"f"`` (float64), ``"b"`` (bool), ``"i"`` (a signed integer, read as
        int64) or ``"U"`` (text).
    ndim : int
        The number of dimensions (0 for a scalar).
    finite : bool
        For ``"f"``: every value must be finite.
    """

    kind: str
    ndim: int
    finite: bool = True


def _fail(path: Path, entry: str | None, message: str) -> FileFormatError:
    where = f"{printable(path)}" + (f", entry {printable(entry)!r}" if entry is not None else "")
    return FileFormatError(f"{where}: {printable(message)}")


def _size(n: int) -> str:
    return f"{n / (1 << 30):.1f} GiB" if n >= 1 << 30 else f"{n / (1 << 20):.1f} MiB"


def _read_header(f: IO[bytes], path: Path, name: str) -> tuple[tuple[int, ...], bool, np.dtype]:
    try:
        version = npy_format.read_magic(f)
        if version == (1, 0):
            shape, fortran, dtype = npy_format.read_array_header_1_0(f)
        elif version == (2, 0):
            shape, fortran, dtype = npy_format.read_array_header_2_0(f)
        else:
            raise ValueError(f".npy format version {version[0]}.{version[1]} is not read")
    except (zipfile.BadZipFile, zlib.error, EOFError, OSError) as exc:
        raise _fail(path, name, f"damaged member: {exc}") from None
    except Exception as exc:  # the header text is parsed by ast: any error is a bad header
        text = " ".join(str(exc).split())
        text = text if len(text) <= 120 else text[:117] + "..."
        raise _fail(path, name, f"not a valid .npy header ({type(exc).__name__}: {text})") \
            from None
    return tuple(int(k) for k in shape), bool(fortran), np.dtype(dtype)


def _check_dtype(dtype: np.dtype, want: Entry, path: Path, name: str) -> np.dtype:
    ok = (dtype.fields is None and dtype.subdtype is None and dtype.kind == want.kind
          and (want.kind != "f" or dtype.itemsize == 8)
          and (want.kind != "i" or dtype.itemsize <= 8))
    if not ok:
        raise _fail(path, name, f"holds {dtype.str} data; expected {_KIND_NAMES[want.kind]}")
    return dtype


def _check_values(a: np.ndarray, want: Entry, path: Path, name: str) -> np.ndarray:
    if want.kind == "f":
        a = a.astype(np.float64, copy=False)
        if want.finite and not np.all(np.isfinite(a)):
            bad = np.argwhere(~np.isfinite(a))[0]
            at = f"[{', '.join(str(int(k)) for k in bad)}]" if a.ndim else ""
            value = float(a[tuple(bad)])
            raise _fail(path, name, f"value{at} is {value!r}; every value must be finite")
    elif want.kind == "i":
        a = a.astype(np.int64, copy=False)
    elif want.kind == "b":
        a = np.ascontiguousarray(a).view(np.uint8) != 0
    elif want.kind == "U":
        codes = np.ascontiguousarray(a).view(np.uint32)
        if np.any((codes >= 0x110000) | ((codes >= 0xD800) & (codes <= 0xDFFF))):
            raise _fail(path, name, "text holds a lone surrogate or a code beyond U+10FFFF")
        a = a.astype(f"<U{max(1, a.dtype.itemsize // 4)}")
    return a


def _default_limit() -> tuple[int, str]:
    if MAX_NPZ_BYTES is not None:
        return int(MAX_NPZ_BYTES), "tenseg.io.npz.MAX_NPZ_BYTES"
    from ..resources import MEMORY_ENV, memory_limit

    return int(min(memory_limit(), 1 << 62)), MEMORY_ENV


def read_npz(path: str | os.PathLike[str], entries: Mapping[str, Entry], *,
             required: tuple[str, ...] | None = None, max_bytes: int | None = None,
             max_entries: int | None = None,
             check_shapes: Callable[[dict[str, tuple[int, ...]]], None] | None = None
             ) -> dict[str, np.ndarray]:
    """Read the entries of an ``.npz`` file, each checked against ``entries`` before use.

    Parameters
    ----------
    path : str or path-like
        The ``.npz`` file (stored or deflated members, as :func:`numpy.savez`
        and :func:`numpy.savez_compressed` write them).
    entries : mapping of str to Entry
        The entries read and what each must be; other members of the file are
        checked against the limits but not read.
    required : tuple of str, optional
        Entries that must be present (default: all of ``entries``).
    max_bytes, max_entries : int, optional
        The limits (default: the memory limit, ``TENSEG_MAX_MEMORY``, or
        :data:`MAX_NPZ_BYTES` when set; :data:`MAX_NPZ_ENTRIES`; read at the call).
    check_shapes : callable, optional
        Called with the shapes of the entries present (from their headers)
        after every header is read and before any data is: it raises
        :class:`~tenseg.errors.FileFormatError` for shapes that disagree.

    Returns
    -------
    dict of str to numpy.ndarray
        The entries present, float entries as float64, integers as int64.

    Raises
    ------
    MissingFileError
        When ``path`` does not exist.
    FileFormatError
        Anything else: not a zip file, damaged, over a limit, a member that is
        not a ``.npy`` array of the expected dtype and dimensions, non-finite
        values where finite ones are needed; one line naming the file and the entry.
    """
    target = Path(path)
    limit, limit_name = _default_limit() if max_bytes is None else (int(max_bytes),
                                                                     "max_bytes")
    count_limit = MAX_NPZ_ENTRIES if max_entries is None else int(max_entries)
    needed = tuple(entries) if required is None else required
    try:
        st = target.stat()
    except FileNotFoundError:
        raise MissingFileError(f"no file {printable(target)}", path=str(target)) from None
    except OSError as exc:
        raise _fail(target, None, f"cannot be read: {exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode):
        # a directory, or a FIFO or device that would block or never end
        raise _fail(target, None, "not a regular file; expected a .npz file")
    size = st.st_size
    if size == 0:
        raise _fail(target, None, "the file is empty; expected a .npz file")
    if size > max(limit, 1 << 20):
        raise _fail(target, None, f"the file is {_size(size)}, over the {_size(limit)} limit "
                                  f"of .npz files ({limit_name})")
    out: dict[str, np.ndarray] = {}
    try:
        zf = zipfile.ZipFile(target)
    except _ZIP_ERRORS as exc:
        raise _fail(target, None, "not a .npz file (a zip archive), or one whose zip "
                                  f"directory is cut short or damaged: {exc}") from None
    with zf:
        infos = zf.infolist()
        if len(infos) > count_limit:
            raise _fail(target, None, f"{len(infos)} entries, over the limit of {count_limit}")
        members: dict[str, zipfile.ZipInfo] = {}
        total = 0
        for info in infos:
            name = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
            if name in members:
                raise _fail(target, name, "the entry appears twice in the zip directory")
            members[name] = info
            total += info.file_size
            if total > limit:
                raise _fail(target, name, f"the entries inflate to more than {_size(limit)} "
                                          f"({limit_name}), refused before reading")
        missing = [k for k in needed if k not in members]
        if missing:
            raise _fail(target, missing[0], "missing; the file lacks "
                                            + ", ".join(printable(k) for k in missing))
        # every header first: the shapes are checked together before any data is inflated
        headers = {name: _member_header(zf, members[name], want, target, name)
                   for name, want in entries.items() if name in members}
        if check_shapes is not None:
            check_shapes({name: h[0] for name, h in headers.items()})
        for name, head in headers.items():
            out[name] = _read_member(zf, members[name], entries[name], head, target, name)
    return out


_Header = tuple[tuple[int, ...], bool, np.dtype]

#: Bytes inflated at a time into an entry's array.
_CHUNK = 1 << 24


def _open_member(zf: zipfile.ZipFile, info: zipfile.ZipInfo, path: Path, name: str
                 ) -> IO[bytes]:
    if not info.filename.endswith(".npy"):
        raise _fail(path, name, "the member is not a .npy array")
    try:
        return zf.open(info)
    except _ZIP_ERRORS as exc:
        raise _fail(path, name, f"damaged member: {exc}") from None


def _member_header(zf: zipfile.ZipFile, info: zipfile.ZipInfo, want: Entry, path: Path,
                   name: str) -> _Header:
    """The shape, order and dtype of a member, checked against ``want`` and its size."""
    with _open_member(zf, info, path, name) as f:
        shape, fortran, dtype = _read_header(f, path, name)
        _check_dtype(dtype, want, path, name)
        if len(shape) != want.ndim:
            raise _fail(path, name, f"has shape {shape}; expected {want.ndim} dimension"
                                    f"{'' if want.ndim == 1 else 's'}")
        nbytes = math.prod(shape) * dtype.itemsize
        try:
            header = f.tell()
        except _ZIP_ERRORS as exc:  # pragma: no cover - ZipExtFile.tell works when read
            raise _fail(path, name, f"damaged member: {exc}") from None
        if nbytes != info.file_size - header:
            raise _fail(path, name, f"the header's shape {shape} of {dtype.str} implies "
                                    f"{nbytes} bytes of data; the member holds "
                                    f"{max(0, info.file_size - header)}")
    return shape, fortran, dtype


def _read_member(zf: zipfile.ZipFile, info: zipfile.ZipInfo, want: Entry, head: _Header,
                 path: Path, name: str) -> np.ndarray:
    shape, fortran, dtype = head
    with _open_member(zf, info, path, name) as f:
        if _read_header(f, path, name) != head:  # pragma: no cover - the same bytes again
            raise _fail(path, name, "the header changed while the file was read")
        # into the array in chunks: no bytes object of the whole member beside it
        a = np.empty(shape, dtype=dtype, order="F" if fortran else "C")
        view = a.reshape(-1, order="A").view(np.uint8)
        try:
            got = 0
            while got < view.size:
                chunk = f.read(min(view.size - got, _CHUNK))
                if not chunk:
                    break
                view[got:got + len(chunk)] = np.frombuffer(chunk, dtype=np.uint8)
                got += len(chunk)
            rest = f.read()  # the end of the member: where the CRC is checked
        except _ZIP_ERRORS as exc:
            raise _fail(path, name, f"damaged member: {exc}") from None
    if got != view.size or rest:
        raise _fail(path, name, f"holds {got + len(rest)} bytes of data; its header "
                                f"implies {view.size}")
    return _check_values(a, want, path, name)
