"""Exceptions raised by tenseg.

Every error that tenseg raises is a :class:`TensegError`.  Each subclass also
derives from the built-in exception a caller would expect (``ValueError`` for
bad input, ``RuntimeError`` for a computation that failed), so code written
against the builtins keeps working.  Messages name the offending item (node,
bar, string, file path) and say how to fix it.
"""

from __future__ import annotations

import errno

__all__ = [
    "ConvergenceError",
    "FileFormatError",
    "InfeasibleError",
    "MissingDependencyError",
    "MissingFileError",
    "OutputError",
    "ResourceLimitError",
    "SolverError",
    "StaticsError",
    "StructureError",
    "TensegError",
]


class TensegError(Exception):
    """Base class of every error raised by tenseg."""


class StructureError(TensegError, ValueError):
    """A structure, or an argument describing one, is invalid.

    Examples: an index out of range, a member that joins a node to itself,
    a duplicate member, a non-finite coordinate, arrays of the wrong shape.

    Parameters
    ----------
    message : str
    path : tuple of str and int, optional
        Where the offending value sits in the structure's file document
        (``("bars", 3)``, ``("nodes", 5)``, ``("force_density", 7)``), so that
        a loader can report the problem at its document path.  ``()`` when
        the error is not about one item.
    """

    def __init__(self, message: str = "", *, path: tuple[str | int, ...] = ()) -> None:
        super().__init__(message)
        self.path = tuple(path)


class FileFormatError(TensegError, ValueError):
    """A structure file does not follow the tenseg file format.

    The message starts with the path inside the document (``bars/3/1``) that
    holds the offending value.

    Attributes
    ----------
    problems : tuple of (str, str)
        Every problem found, as (document path, message) pairs.
    """

    problems: tuple[tuple[str, str], ...] = ()


class ResourceLimitError(TensegError, MemoryError):
    """A computation would need more memory than tenseg's limit allows.

    Raised before the memory is allocated, from an estimate of what the
    parameters imply (:mod:`tenseg.resources`).  The message gives the
    estimate, the limit, the parameter that drives it and how to raise the
    limit (the environment variable ``TENSEG_MAX_MEMORY``).  Being a
    ``MemoryError`` too, ``except MemoryError`` keeps catching it.

    Attributes
    ----------
    estimate : float
        The estimated peak memory (bytes).
    limit : float
        The limit in force (bytes).
    """

    def __init__(self, message: str = "", *, estimate: float = 0.0, limit: float = 0.0
                 ) -> None:
        super().__init__(message)
        self.estimate = float(estimate)
        self.limit = float(limit)


class MissingDependencyError(TensegError, ImportError):
    """An optional dependency (an extra of the package) is needed but cannot be imported.

    Raised by :func:`tenseg._optional.require` when, for example, a figure is
    asked for without matplotlib.  The message is one line naming what needs
    the module and the command that installs it
    (``tenseg draw needs matplotlib: pip install "tenseg[plot]"``).  Being an
    ``ImportError`` too, ``except ImportError`` keeps catching it.

    Attributes
    ----------
    name : str
        The module to import (``ImportError.name``), e.g. ``"matplotlib"``.
    extra : str
        The extra that installs it, e.g. ``"plot"``.
    """

    def __init__(self, message: str = "", *, name: str = "", extra: str = "") -> None:
        super().__init__(message)
        self.name = name
        self.extra = extra


class MissingFileError(FileFormatError, FileNotFoundError):
    """A file to read does not exist.

    A :class:`FileFormatError` (the file cannot be read as asked) that is
    also the built-in ``FileNotFoundError`` (``errno`` ENOENT), so that
    ``except FileNotFoundError`` keeps catching it.

    Attributes
    ----------
    path : str
        The path that was asked for.
    """

    def __init__(self, message: str = "", *, path: str = "") -> None:
        super().__init__(message)
        # set after construction: OSError(errno, text) or a filename would make the message
        # "[Errno 2] ..."
        self.errno = errno.ENOENT
        self.path = path


class SolverError(TensegError, RuntimeError):
    """A numerical method failed: lost rank, definiteness or convergence."""


class ConvergenceError(SolverError):
    """An iterative method stopped before meeting its tolerance."""


class InfeasibleError(SolverError):
    """A feasibility problem (for example a prestress LP) has no solution."""


class StaticsError(TensegError, ValueError):
    """A statics problem, as posed, has no unique answer.

    Examples: loads that the chosen members cannot carry in equilibrium, or
    member forces that equilibrium does not determine (the unknown members
    hold a self-stress or form a mechanism).  The message names the members.
    """


class OutputError(TensegError, OSError):
    """A file could not be written, or was not replaced because replacing it is unsafe.

    Examples: a missing or read-only folder, a full disk, a file-size limit,
    a name too long for the file system, a symbolic-link loop, a target that
    is a directory, FIFO or device node, or a read-only target file.  The
    message names the path the user gave (never a temporary file) and says
    what to do; ``errno`` holds the operating system's error number when
    there is one.

    Attributes
    ----------
    path : str
        The path the user asked to write.
    """

    def __init__(self, message: str = "", *, path: str = "", errno: int | None = None) -> None:
        super().__init__(message)
        self.path = path
        if errno is not None:
            # set after construction: OSError(errno, text) would prefix "[Errno n]"
            self.errno = errno
