"""Atomic file writes: a complete new file, or the old one untouched.

:func:`atomic_write` is the one writer behind every file tenseg produces
(structure files, MATLAB files, figures, simulation results).  It writes to a
short temporary name in the target's folder (``.tsg-<8 hex>.tmp``, so a name
near the file system's length limit still works), flushes it to disk and
renames it over the target.  Every failure is an
:class:`~tenseg.errors.OutputError` naming the user's path and what to do;
the temporary file is removed on any failure and on interruption.
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
import stat
from collections.abc import Callable
from typing import IO

from ..errors import OutputError
from .problems import printable

__all__ = ["atomic_write"]

#: what to do about each operating-system error, by errno
_ADVICE: dict[int, str] = {
    errno.ENOSPC: "no space left on the device; free some space or write elsewhere",
    errno.EFBIG: "the file would exceed the file-size limit (see ulimit -f); raise the limit "
                 "or write a smaller file",
    errno.ELOOP: "the path is a loop of symbolic links; remove the link or choose another path",
    errno.ENAMETOOLONG: "the name is too long for this file system; choose a shorter name",
    errno.EROFS: "the file system is read-only; write elsewhere",
    errno.EACCES: "permission denied; choose a folder you may write to",
    errno.EPERM: "operation not permitted; choose a folder you may write to",
    errno.ENOTDIR: "a part of the path is not a folder; check the path",
    errno.EISDIR: "it is a directory; give a file name",
}
if hasattr(errno, "EDQUOT"):
    _ADVICE[errno.EDQUOT] = "the disk quota is exhausted; free some space or write elsewhere"


def _error(user: str, exc: OSError, folder: str | None = None) -> OutputError:
    """An OutputError naming the user's path (never the temporary one) for ``exc``."""
    code = exc.errno
    shown, where = printable(user), printable(folder)
    if code == errno.ENOENT and folder is not None:
        if os.path.isdir(folder):
            # the folder is there but creating a file in it fails as if it were not: a
            # virtual file system (/proc) answers so
            why = exc.strerror or "No such file or directory"
            return OutputError(f"cannot write {shown}: the folder {where} does not take new "
                               f"files (creating one fails with {why!r}, as in a virtual file "
                               "system such as /proc); choose another folder",
                               path=user, errno=code)
        return OutputError(f"cannot write {shown}: the folder {where} does not exist; create it "
                           "first or choose another path", path=user, errno=code)
    if code in (errno.EACCES, errno.EPERM) and folder is not None:
        return OutputError(f"cannot write {shown}: the folder {where} is not writable "
                           "(permission denied); choose a folder you may write to",
                           path=user, errno=code)
    advice = _ADVICE.get(code) if code is not None else None
    if advice is None:
        advice = exc.strerror or str(exc) or type(exc).__name__
    return OutputError(f"cannot write {shown}: {advice}", path=user, errno=code)


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def atomic_write(path: str | os.PathLike[str],
                 content: bytes | Callable[[IO[bytes]], None], *,
                 replace_special: bool = False) -> None:
    """Write ``content`` (bytes, or a function writing to a binary file) atomically.

    The content goes to a new temporary file ``.tsg-<8 hex>.tmp`` in the
    target's folder, which is flushed to disk and then renamed over the
    target (:func:`os.replace`), so that a reader sees the old file or the
    complete new one, never a part.

    Parameters
    ----------
    path : path
        The file to write.  A symbolic link is followed: the file it points
        to is replaced and the link stays.
    content : bytes or callable
        The bytes, or a function that writes them to the open binary file.
    replace_special : bool
        Replace a target that is not a regular file (FIFO, device node,
        socket) or a read-only file.  Without it such targets are refused.
        A directory is never replaced.

    Raises
    ------
    tenseg.errors.OutputError
        (an ``OSError``) for a target that is refused, a missing or
        unwritable folder, a full disk, a file-size limit, a name too long, a
        loop of symbolic links, or any other operating-system failure; the
        message names ``path`` and says what to do.  The target is left as it
        was and no temporary file remains.  An exception raised by a
        ``content`` function (other than ``OSError``) passes through
        unchanged, after the same clean-up.

    Notes
    -----
    A new file gets the mode the umask allows (``0o666 & ~umask``); an
    existing regular file keeps its permission bits.
    """
    user = os.fspath(path)
    target = os.path.realpath(user) if os.path.islink(user) else os.path.abspath(user)
    folder = os.path.dirname(target)
    mode = _kept_mode(user, target, replace_special)
    _check_folder(user, folder)
    fd, tmp = _open_temporary(user, folder)
    _write_and_rename(fd, tmp, target, content, mode, user, folder)
    _sync_folder(folder)


def _kept_mode(user: str, target: str, replace_special: bool) -> int | None:
    """The permission bits an existing regular target keeps (None for a new file), after
    refusing a directory, and without ``replace_special`` a special or read-only file."""
    shown = printable(user)
    try:
        st = os.stat(target)
    except FileNotFoundError:
        return None
    except OSError as exc:  # ELOOP, ENAMETOOLONG, ENOTDIR, EACCES on a parent
        raise _error(user, exc) from exc
    if stat.S_ISDIR(st.st_mode):
        raise OutputError(f"cannot write {shown}: it is a directory; give a file name",
                          path=user, errno=errno.EISDIR)
    if not stat.S_ISREG(st.st_mode):
        if not replace_special:
            raise OutputError(f"refusing to replace {shown}: it is {_kind(st.st_mode)}, not a "
                              "regular file; choose another path or remove it first "
                              "(from Python, replace_special=True replaces it)", path=user)
        return None
    mode = stat.S_IMODE(st.st_mode)
    # the mode bits, not os.access: as root access() says yes to every file
    if not mode & 0o222 and not replace_special:
        raise OutputError(f"refusing to replace {shown}: the file is read-only; make "
                          f"it writable (chmod u+w) or choose another path "
                          "(from Python, replace_special=True replaces it)", path=user)
    return mode


def _check_folder(user: str, folder: str) -> None:
    """Refuse a target whose folder is missing or not a folder."""
    if not os.path.isdir(folder):
        exists = os.path.lexists(folder)
        reason = "is not a folder" if exists else "does not exist"
        raise OutputError(f"cannot write {printable(user)}: the folder {printable(folder)} "
                          f"{reason}; create it first or choose another path", path=user,
                          errno=errno.ENOTDIR if exists else errno.ENOENT)


def _open_temporary(user: str, folder: str) -> tuple[int, str]:
    """(descriptor, path) of a new temporary file ``.tsg-<8 hex>.tmp`` in ``folder``."""
    flags = (os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
             | getattr(os, "O_CLOEXEC", 0))
    for _ in range(100):
        # short, so that a name at the length limit still has a legal temporary name
        tmp = os.path.join(folder, f".tsg-{secrets.token_hex(4)}.tmp")
        try:
            # O_EXCL: never reuse someone else's file; 0o666 lets the umask decide the mode
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:
            continue
        except OSError as exc:
            raise _error(user, exc, folder) from exc
    raise OutputError(  # pragma: no cover - 100 random collisions
        f"cannot write {printable(user)}: cannot create a temporary file in "
        f"{printable(folder)}", path=user)


def _write_and_rename(fd: int, tmp: str, target: str,
                      content: bytes | Callable[[IO[bytes]], None], mode: int | None,
                      user: str, folder: str) -> None:
    """Write ``content`` to the temporary file, flush it to disk, give it ``mode`` and
    rename it over ``target``; on any failure remove it."""
    try:
        with os.fdopen(fd, "wb") as f:
            if callable(content):
                content(f)
            else:
                f.write(content)
            f.flush()
            os.fsync(f.fileno())
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException as exc:  # KeyboardInterrupt included: never leave the temporary
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and not isinstance(exc, OutputError):
            raise _error(user, exc, folder) from exc
        raise


def _sync_folder(folder: str) -> None:
    """Make the rename itself durable where the platform allows it."""
    with contextlib.suppress(OSError, AttributeError):
        dfd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
