r"""Structures in the MATLAB convention of TsgFEM and MOTES: ``.mat`` files and their JSON form.

The Skelton group's MATLAB tools keep a structure as a few workspace
variables.  :func:`load_matlab` reads these names (case-sensitive, as in
MATLAB); any other variable of a ``.mat`` file (a saved workspace holds many)
is ignored, while the JSON form (``format="matlab-json"``) rejects unknown
keys other than ``x-...`` ones, so that a misspelt name is not lost.

=================  ==========  ======================================================
variable           shape       meaning
=================  ==========  ======================================================
``N``              (d, n)      node matrix, one node per column, d = 2 or 3 (required)
``C_b``            (m_b, n)    bar connectivity matrix, dense or sparse: row k has -1
                               at the start node, +1 at the end node, 0 elsewhere
                               (``tenseg_ind2C``), so that ``B = N*C_b'``
``C_s``            (m_s, n)    string connectivity matrix, the same rule
``C_b_in``         (m_b, 2)    bar index list, **1-based** rows ``[i j]``: bar from
``Cb_in``                      node i to node j (``C_b_in``: TsgFEM and MOTES statics
                               scripts; ``Cb_in``: MOTES dynamics examples)
``C_s_in``         (m_s, 2)    string index list, 1-based
``Cs_in``
``W``              (d, n)      external nodal loads, N (MOTES ``tenseg_equilibrium``)
``Pinned_nodes``   (k, 1 + d)  supports, rows ``[node fx fy fz]``: **1-based** node,
                               1 = that coordinate is fixed (MOTES)
``gamma``          (m_s,)      string force densities, tension positive (book 2.6)
``lambda``         (m_b,)      bar force densities, compression positive (book 2.6)
``q``              (m,)        force densities of C = [C_b; C_s], bars first, tension
                               positive (TsgFEM)
``Force_den``      (m,)        MOTES ``tenseg_equilibrium`` output: [gamma; lambda],
                               strings first
=================  ==========  ======================================================

Index base: a connectivity matrix has none (its columns are the nodes); the
index lists ``C_b_in``/``Cb_in``/``C_s_in``/``Cs_in`` and the node column of
``Pinned_nodes`` are 1-based and are converted to tenseg's 0-based indices
(``bars = C_b_in - 1``).  Messages give both (``C_s row 4 (1-based 5)``).
When both a matrix and an index list are given they must agree; so must two
force-density variables.  The sign convention is the book's and tenseg's:
``N*C'*diag(sigma)*C = W`` with sigma = [-lambda; gamma].

:func:`save_matlab` writes ``N``, ``C_b`` and ``C_s`` (sparse) or, with
``connectivity="index"``, ``C_b_in`` and ``C_s_in``; ``W`` when the structure
has loads, ``Pinned_nodes`` when it has supports, ``gamma`` and ``lambda``
when it has force densities.  Stiffness, rest lengths, masses, materials and
names have no agreed MATLAB names and are not written: use the tenseg format
for them.  Two things the convention cannot express are refused with a
:class:`~tenseg.FileFormatError` rather than dropped, as they change the
structure's statics: oblique supports (:class:`~tenseg.supports.Roller`;
``Pinned_nodes`` fixes coordinates along the axes only) and cross-sections
(no variable holds radii; with materials they define the stiffness and mass).
The JSON form holds the same variables, matrices as lists of rows
(``{"N": [[x...], [y...], [z...]], "C_b": [[-1, 0, 1, 0], ...], ...}``).
"""

from __future__ import annotations

import io
import os
from collections.abc import Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

from ..errors import FileFormatError, StructureError
from ..structure import Structure
from .atomic import atomic_write
from .limits import check_file_size, read_limited
from .problems import Problems, counted, error, suggest
from .text import decode, parse_text

__all__ = ["MATLAB_NAMES", "from_matlab_dict", "load_matlab", "save_matlab", "to_matlab_dict"]

#: The variable names read and written in the MATLAB convention.
MATLAB_NAMES = ("N", "C_b", "C_s", "C_b_in", "Cb_in", "C_s_in", "Cs_in", "W", "Pinned_nodes",
                "gamma", "lambda", "q", "Force_den")
_MAX_ROWS = 25  # row-level problems reported per variable
_OVERFLOW = ("holds a number beyond the float range (at most 1.798e+308 in magnitude); every "
             "entry must be finite")
# The most entries of a matrix made dense (a sparse matrix's declared shape can be anything).
_MAX_DENSE = 1 << 27


def _array(d: Mapping[str, Any], name: str, problems: Problems) -> np.ndarray | None:
    """A variable as a finite float array (None when absent or unusable)."""
    import scipy.sparse as sp  # here: writing a structure file needs no SciPy

    value = d.get(name)
    if value is None:
        return None
    if _complex(value):
        problems.add(name, "has complex values; every entry must be a real number")
        return None
    if sp.issparse(value):
        if value.shape[0] * value.shape[1] > _MAX_DENSE:
            problems.add(name, f"is a sparse matrix of shape {value.shape}; tenseg reads "
                               f"{name} as a dense matrix of at most {_MAX_DENSE} entries")
            return None
        value = value.toarray()
    try:
        arr = np.asarray(value, dtype=float)
    except OverflowError:
        problems.add(name, _OVERFLOW)
        return None
    except (TypeError, ValueError):
        problems.add(name, "must be a numeric matrix (rows of equal length)")
        return None
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        problems.add(name, f"entry {tuple(int(i) + 1 for i in bad[0])} (1-based) is "
                           f"{arr[tuple(bad[0])]}; every entry must be finite")
        return None
    return arr


def _vector(d: Mapping[str, Any], name: str, count: int, what: str,
            problems: Problems) -> np.ndarray | None:
    arr = _array(d, name, problems)
    if arr is None:
        return None
    if arr.ndim > 2 or (arr.ndim == 2 and min(arr.shape) > 1):
        problems.add(name, f"has shape {arr.shape}; expected a vector")
        return None
    arr = arr.reshape(-1)
    if arr.size != count:
        problems.add(name, f"{counted(arr.size, 'values')} for {counted(count, what)}")
        return None
    return arr


def _nodes(d: Mapping[str, Any], problems: Problems) -> np.ndarray | None:
    if d.get("N") is None:
        problems.add("N", "missing: the node matrix N (d x n, one node per column) is required")
        return None
    N = _array(d, "N", problems)
    if N is None:
        return None
    if N.ndim != 2 or N.shape[0] not in (2, 3) or N.shape[1] < 1:
        hint = " (transpose it: nodes are columns)" if N.ndim == 2 and N.shape[1] in (2, 3) else ""
        problems.add("N", f"has shape {N.shape}; expected (d, n) with d = 2 or 3{hint}")
        return None
    return N


def _pairs_from_matrix(C: Any, name: str, n: int, problems: Problems) -> np.ndarray | None:
    """Index pairs (0-based) from a connectivity matrix, checking every row."""
    import scipy.sparse as sp

    if _complex(C):
        problems.add(name, "has complex values; a connectivity matrix holds -1, 0 and 1")
        return None
    try:
        M = sp.csr_matrix(C if sp.issparse(C) else np.asarray(C, dtype=float), dtype=float)
    except OverflowError:
        problems.add(name, _OVERFLOW)
        return None
    except (TypeError, ValueError):
        problems.add(name, "must be a numeric matrix (rows of equal length)")
        return None
    if M.shape[0] == 0 or M.shape == (1, 0):  # MATLAB's [] (0 x 0), or [] in JSON: no members
        return np.zeros((0, 2), dtype=np.intp)
    if M.shape[1] != n:
        problems.add(name, f"has {M.shape[1]} columns, but N has {n} nodes; a connectivity "
                           "matrix has one row per member and one column per node")
        return None
    M.sum_duplicates()
    M.eliminate_zeros()
    if not np.all(np.isfinite(M.data)):
        problems.add(name, "has non-finite entries")
        return None
    A = M.tocoo()
    rows, cols, vals = A.row, A.col, A.data
    m = M.shape[0]
    neg = np.bincount(rows[vals == -1], minlength=m)
    pos = np.bincount(rows[vals == 1], minlength=m)
    other = np.bincount(rows[(vals != -1) & (vals != 1)], minlength=m)
    bad = np.flatnonzero((neg != 1) | (pos != 1) | (other > 0))
    for r in bad[:_MAX_ROWS]:
        sel = rows == r
        entries = ", ".join(f"{v:g} at node {c} (1-based {c + 1})"
                            for c, v in zip(cols[sel], vals[sel], strict=True)) or "no nonzeros"
        problems.add("", f"{name} row {r} (1-based {r + 1}) has entries {entries}; a row "
                         "needs exactly one -1 (start node) and one +1 (end node)")
    if bad.size > _MAX_ROWS:
        problems.add("", f"{name}: ... and {bad.size - _MAX_ROWS} more bad rows")
    if bad.size:
        return None
    pairs = np.empty((m, 2), dtype=np.intp)
    pairs[rows[vals == -1], 0] = cols[vals == -1]
    pairs[rows[vals == 1], 1] = cols[vals == 1]
    return pairs


def _complex(value: Any) -> bool:
    """A complex array or sparse matrix (as scipy reads MATLAB's complex variables)."""
    import scipy.sparse as sp

    data = value.data if sp.issparse(value) else value
    return isinstance(data, np.ndarray) and np.iscomplexobj(data)


def _whole(row: np.ndarray) -> list[Any]:
    """A row of node numbers for a message: whole numbers as ints, anything else as it is."""
    return [int(v) if abs(v) < 2**53 and v == int(v) else v for v in row.tolist()]


def _pairs_from_index(d: Mapping[str, Any], name: str, n: int,
                      problems: Problems) -> np.ndarray | None:
    """Index pairs (0-based) from a 1-based MATLAB index list."""
    a = _array(d, name, problems)
    if a is None:
        return None
    if a.size == 0:
        return np.zeros((0, 2), dtype=np.intp)
    if a.ndim != 2 or a.shape[1] != 2:
        problems.add(name, f"has shape {a.shape}; expected (m, 2): one row [i j] per member, "
                           "1-based")
        return None
    nonint = np.flatnonzero(np.any(a != np.round(a), axis=1))
    zero = np.flatnonzero(np.any(a == 0, axis=1))
    out = np.flatnonzero(np.any((a < 0) | (a > n), axis=1))
    for r in nonint[:_MAX_ROWS]:
        problems.add("", f"{name} row {r} (1-based {r + 1}) is {a[r].tolist()}; node numbers "
                         "must be whole numbers")
    for r in zero[:_MAX_ROWS]:
        problems.add("", f"{name} row {r} (1-based {r + 1}) is {_whole(a[r])}: "
                         f"node 0 does not exist, {name} is 1-based (MATLAB): nodes are 1..{n}")
    for r in out[:_MAX_ROWS]:
        problems.add("", f"{name} row {r} (1-based {r + 1}) is {_whole(a[r])}: "
                         f"nodes are 1..{n} (1-based)")
    loop = np.flatnonzero(a[:, 0] == a[:, 1])
    for r in loop[:_MAX_ROWS]:
        problems.add("", f"{name} row {r} (1-based {r + 1}) joins node {int(a[r, 0])} to itself")
    if nonint.size or zero.size or out.size or loop.size:
        return None
    return a.astype(np.intp) - 1


def _members(d: Mapping[str, Any], kind: str, n: int, problems: Problems) -> np.ndarray | None:
    """The bars (kind "b") or strings ("s") from C_x, C_x_in and/or Cx_in, which must agree."""
    found = []
    matrix = f"C_{kind}"
    if d.get(matrix) is not None:
        found.append((matrix, _pairs_from_matrix(d[matrix], matrix, n, problems)))
    for name in (f"C_{kind}_in", f"C{kind}_in"):
        if d.get(name) is not None:
            found.append((name, _pairs_from_index(d, name, n, problems)))
    if not found:
        return np.zeros((0, 2), dtype=np.intp)
    first_name, first = found[0]
    for name, pairs in found[1:]:
        if first is not None and pairs is not None and not np.array_equal(first, pairs):
            problems.add(name, f"disagrees with {first_name}; give one of them, or make them "
                               f"describe the same members in the same order")
    return first


def _supports(d: Mapping[str, Any], dim: int, n: int, problems: Problems) -> np.ndarray | None:
    P = _array(d, "Pinned_nodes", problems)
    if P is None or P.size == 0:
        return None
    if P.ndim != 2 or P.shape[1] != 1 + dim:
        problems.add("Pinned_nodes", f"has shape {P.shape}; expected (k, {1 + dim}): rows "
                                     f"[node {' '.join('f' + a for a in 'xyz'[:dim])}], "
                                     "node 1-based, 1 = fixed")
        return None
    node, flags = P[:, 0], P[:, 1:]
    fixed = np.zeros((dim, n), dtype=bool)
    bad_node = np.flatnonzero((node != np.round(node)) | (node < 1) | (node > n))
    bad_flag = np.flatnonzero(np.any((flags != 0) & (flags != 1), axis=1))
    for r in bad_node[:_MAX_ROWS]:
        zero = " (Pinned_nodes is 1-based)" if node[r] == 0 else ""
        problems.add("", f"Pinned_nodes row {r} (1-based {r + 1}): node {node[r]:g} does not "
                                     f"exist{zero}; nodes are 1..{n}")
    for r in bad_flag[:_MAX_ROWS]:
        problems.add("", f"Pinned_nodes row {r} (1-based {r + 1}): flags {flags[r].tolist()} "
                                     "must be 0 (free) or 1 (fixed)")
    if bad_node.size or bad_flag.size:
        return None
    rows, coords = np.nonzero(flags == 1)
    fixed[coords, node[rows].astype(np.intp) - 1] = True
    return fixed


def _force_density(d: Mapping[str, Any], mb: int, ms: int,
                   problems: Problems) -> np.ndarray | None:
    m = mb + ms
    given: list[tuple[str, np.ndarray | None]] = []
    if "gamma" in d or "lambda" in d:
        gamma = (_vector(d, "gamma", ms, "strings", problems) if "gamma" in d else
                 np.zeros(0) if ms == 0 else None)
        lam = (_vector(d, "lambda", mb, "bars", problems) if "lambda" in d else
               np.zeros(0) if mb == 0 else None)
        for name, count in (("gamma", ms), ("lambda", mb)):
            if name not in d and count:
                problems.add(name, "missing: gamma (strings) and lambda (bars) come together")
        given.append(("gamma/lambda", None if gamma is None or lam is None
                      else np.concatenate([-lam, gamma])))
    if "q" in d:
        given.append(("q", _vector(d, "q", m, "members (bars first, then strings)", problems)))
    if "Force_den" in d:
        fd = _vector(d, "Force_den", m, "members (strings first, then bars)", problems)
        given.append(("Force_den", None if fd is None else np.concatenate([-fd[ms:], fd[:ms]])))
    if not given:
        return None
    first_name, first = given[0]
    for name, value in given[1:]:
        # Both were computed in MATLAB from the same numbers; allow for rounding only.
        if first is not None and value is not None and not np.allclose(value, first,
                                                                       rtol=1e-9, atol=0):
            k = int(np.flatnonzero(~np.isclose(value, first, rtol=1e-9, atol=0))[0])
            problems.add(name, f"disagrees with {first_name} at member {k} (bars first, "
                               f"0-based): {value[k]} vs {first[k]} as force density sigma")
    return first


def from_matlab_dict(d: Mapping[str, Any], *, source: str | None = None,
                     strict: bool = False) -> Structure:
    """Build a Structure from MATLAB-convention variables (see the module docstring).

    Parameters
    ----------
    d : mapping
        Variable name to value (nested lists, numpy arrays or scipy.sparse matrices).
    source : str, optional
        File name for the messages.
    strict : bool
        Reject names other than :data:`MATLAB_NAMES` (``x-`` keys allowed);
        ``False`` ignores them, as for a saved MATLAB workspace.

    Raises
    ------
    FileFormatError
        Listing every problem, each naming its variable and row.
    """
    if not isinstance(d, Mapping):
        raise error([("", f"expected a mapping of MATLAB variables; got {type(d).__name__}")],
                     source)
    problems = Problems()
    if strict:
        for key in d:
            if key not in MATLAB_NAMES and not str(key).startswith("x-"):
                problems.add(str(key), f"unknown variable{suggest(str(key), list(MATLAB_NAMES))}"
                                       f"; the MATLAB convention reads {', '.join(MATLAB_NAMES)}")
    N = _nodes(d, problems)
    if N is None:
        problems.raise_if_any(source)
        raise AssertionError("unreachable: _nodes reported no problem")  # pragma: no cover
    dim, n = N.shape
    bars = _members(d, "b", n, problems)
    strings = _members(d, "s", n, problems)
    W = _array(d, "W", problems)
    if W is not None and W.shape != (dim, n):
        problems.add("W", f"has shape {W.shape}; expected {(dim, n)}, the shape of N")
    supports = _supports(d, dim, n, problems)
    sigma = None
    if bars is not None and strings is not None:
        sigma = _force_density(d, len(bars), len(strings), problems)
    problems.raise_if_any(source)
    assert bars is not None and strings is not None  # else a problem was reported
    try:
        return Structure(N, bars=bars, strings=strings, supports=supports, loads=W,
                         force_density=sigma)
    except StructureError as exc:
        raise error([("", f"{exc} (tenseg counts nodes and members from 0: add 1 for the "
                           "MATLAB row or node number)")], source) from exc


def _check_expressible(s: Structure) -> None:
    """Refuse what the MATLAB variables cannot hold and would change the statics if dropped."""
    if s.rollers:
        nodes = ", ".join(str(r.node) for r in s.rollers)
        raise FileFormatError(
            f"the MATLAB convention cannot express oblique supports: node(s) {nodes} (0-based) "
            "have rollers, and Pinned_nodes fixes coordinates along the axes only; save in the "
            "tenseg format (.json, .yaml), or drop them with structure.replace(rollers=())")
    if s.sections is not None:
        raise FileFormatError(
            "the MATLAB convention has no variable for cross-sections (which, with materials, "
            "give the members' stiffness and mass); save in the tenseg format (.json, .yaml), "
            "or drop them with structure.replace(sections=None)")


def to_matlab_dict(structure: Structure, *, connectivity: str = "matrix",
                   dense: bool = False) -> dict[str, Any]:
    """The MATLAB variables of a structure (see the module docstring for the names).

    Parameters
    ----------
    structure : Structure
    connectivity : {"matrix", "index"}
        ``C_b``/``C_s`` connectivity matrices, or 1-based ``C_b_in``/``C_s_in``.
    dense : bool
        Nested lists (for JSON) instead of numpy arrays and sparse matrices.

    Raises
    ------
    FileFormatError
        The structure has rollers or cross-sections, which the convention
        cannot express (see the module notes).
    """
    if not isinstance(structure, Structure):
        raise StructureError(f"expected a Structure; got {type(structure).__name__}")
    if connectivity not in ("matrix", "index"):
        raise FileFormatError(f"connectivity must be 'matrix' or 'index'; got {connectivity!r}")
    s = structure
    _check_expressible(s)

    def out(a: Any, integral: bool = False) -> Any:
        if not dense:
            return a
        import scipy.sparse as sp

        a = a.toarray() if sp.issparse(a) else np.asarray(a)
        # Integral entries (connectivity, indices, flags) are written as integers.
        return a.astype(int).tolist() if integral else a.tolist()

    d: dict[str, Any] = {"N": out(s.nodes.copy())}
    if connectivity == "matrix":
        d["C_b"] = out(s.C_b.tocsc(), True)
        d["C_s"] = out(s.C_s.tocsc(), True)
    else:
        # 1-based rows [i j]; MATLAB stores numbers as doubles.
        d["C_b_in"] = out(s.bars.astype(float) + 1, True)
        d["C_s_in"] = out(s.strings.astype(float) + 1, True)
    if s.loads is not None:
        d["W"] = out(s.loads.copy())
    if s.supports.any():
        nodes = np.flatnonzero(s.supports.any(axis=0))
        d["Pinned_nodes"] = out(np.column_stack([nodes + 1, s.supports[:, nodes].T]).astype(float),
                                  True)
    gamma, lambda_ = s.gamma, s.lambda_
    if gamma is not None and lambda_ is not None:  # both are set with the force densities
        d["gamma"] = out(gamma.copy())
        d["lambda"] = out(lambda_.copy())
    return d


def load_matlab(path_or_file: str | os.PathLike[str] | IO[Any]) -> Structure:
    """Read a structure from a MATLAB ``.mat`` file (or its JSON/YAML form).

    Parameters
    ----------
    path_or_file : path or binary file
        A ``.mat`` file (v5/v7; read with :func:`scipy.io.loadmat`); a path
        ending in ``.json``, ``.yaml`` or ``.yml`` is read as the JSON form.

    Raises
    ------
    FileFormatError
        The file is not a MATLAB file or its variables break the convention
        of the module docstring; the message names the file and variable.
    """
    name = (path_or_file if isinstance(path_or_file, str | os.PathLike)
            else getattr(path_or_file, "name", None))
    source = str(name) if isinstance(name, str | os.PathLike) else None
    suffix = Path(source).suffix.lower() if source else ""
    if isinstance(path_or_file, str | os.PathLike):
        if not os.path.isfile(path_or_file):
            why = "is a directory" if os.path.isdir(path_or_file) else "does not exist"
            raise error([("", f"the file {why}")], source)
        check_file_size(path_or_file, source)
    if suffix in (".json", ".yaml", ".yml"):
        data = (read_limited(path_or_file, source)
                if not isinstance(path_or_file, str | os.PathLike)
                else Path(path_or_file).read_bytes())
        text = decode(data, source) if isinstance(data, bytes) else data
        doc = parse_text(text, "matlab-json" if suffix == ".json" else "yaml", source)
        return from_matlab_dict(doc, source=source, strict=True)
    if not isinstance(path_or_file, str | os.PathLike):
        path_or_file = io.BytesIO(read_limited(path_or_file, source))
    kind, value = _loadmat_isolated(path_or_file)
    if kind == "v7.3":
        raise error([("", "not a readable MATLAB .mat file: a MATLAB v7.3 (HDF5) file; save "
                          "it with save(..., '-v7') in MATLAB")], source)
    if kind == "memory":
        raise error([("", "not a readable MATLAB .mat file: its variables do not fit in "
                          "memory")], source)
    if kind != "ok":
        raise error([("", f"not a readable MATLAB .mat file (damaged, truncated, or another "
                          f"kind of file): {value}")], source)
    d = value
    return from_matlab_dict({k: v for k, v in d.items() if not k.startswith("__")},
                            source=source)


def _loadmat(file: Any) -> tuple[str, Any]:
    """``scipy.io.loadmat`` as ``(outcome, value)``: ("ok", variables) or a failure."""
    import scipy.io  # only for .mat files: importing it takes a while

    try:
        return "ok", scipy.io.loadmat(file, squeeze_me=False)
    except NotImplementedError:  # a v7.3 (HDF5) file, which scipy cannot read
        return "v7.3", None
    except MemoryError:
        return "memory", None
    except Exception as exc:
        # scipy's reader of damaged bytes fails with whatever its parsing meets first
        # (MatReadError, ValueError, IndexError, zlib.error, struct.error, EOFError, ...).
        return "error", str(exc).strip() or type(exc).__name__


def _loadmat_isolated(file: Any) -> tuple[str, Any]:
    """:func:`_loadmat` in a forked child process where the system has ``fork``.

    scipy's compiled reader crashes the process (a segmentation fault) on some
    damaged files, which no ``except`` can catch: the child reads the file and
    sends the variables back pickled; a child that dies is a damaged file.
    Forking copies the parent's memory lazily, so it costs milliseconds.
    """
    if not hasattr(os, "fork"):
        return _loadmat(file)
    import pickle

    import scipy.io  # noqa: F401  (imported once here, not in every child)

    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: never returns
        code = 0
        try:
            os.close(read_end)
            try:
                data = pickle.dumps(_loadmat(file), protocol=pickle.HIGHEST_PROTOCOL)
            except Exception as exc:  # variables that do not pickle (MATLAB objects)
                data = pickle.dumps(("error", f"cannot read its variables ({exc})"))
            with os.fdopen(write_end, "wb") as out:
                out.write(data)
        except BaseException:
            code = 1
        finally:
            os._exit(code)
    os.close(write_end)
    with os.fdopen(read_end, "rb") as pipe:
        data = pipe.read()
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status) or not data:
        why = (f"the reader crashed (signal {os.WTERMSIG(status)})" if os.WIFSIGNALED(status)
               else "the reader failed")
        return "error", why
    outcome: tuple[str, Any] = pickle.loads(data)  # from our own child only
    return outcome


def save_matlab(structure: Structure, path: str | os.PathLike[str], *,
                connectivity: str = "matrix") -> Path:
    """Write a structure to a MATLAB ``.mat`` file atomically; return the path.

    Parameters
    ----------
    structure : Structure
    path : path
        Target file (written as MATLAB v5 by :func:`scipy.io.savemat`, compressed).
    connectivity : {"matrix", "index"}
        ``C_b``/``C_s`` as sparse matrices (default), or 1-based index lists
        ``C_b_in``/``C_s_in``.
    """
    import scipy.io  # only for .mat files: importing it takes a while

    path = Path(os.fspath(path))
    d = to_matlab_dict(structure, connectivity=connectivity)

    def write(f: IO[bytes]) -> None:
        scipy.io.savemat(f, d, do_compression=True, oned_as="column")

    atomic_write(path, write)
    return path
