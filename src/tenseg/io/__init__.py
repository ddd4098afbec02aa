r"""Reading and writing structure files: the ``tenseg/1`` format in JSON and YAML.

A structure file is one JSON object (or the same mapping in YAML).  The
smallest file is::

    {"format": "tenseg/1", "dim": 2,
     "nodes": [[1, 0], [0, 1], [-1, 0], [0, -1]],
     "bars": [[0, 2], [1, 3]],
     "strings": [[0, 1], [1, 2], [2, 3], [3, 0]]}

``nodes`` holds one list of coordinates per node (the transpose of the book's
node matrix :math:`\mathbf N`, eq. 2.2); ``bars`` and ``strings`` are 0-based
node index pairs ``[i, j]``, the member vector being :math:`\mathbf n_j-\mathbf n_i`
(row k of :math:`\mathbf C` has -1 at i and +1 at j, eq. 2.3).  Optional keys:

====================  =====================================================
``supports``          ``[[node, "xz"], ...]``: fixed coordinates of a node; and
                      rollers ``{"node": i, "normal" | "line" | "fixed": ...}``
``loads``             ``[[node, [fx, fy, fz]], ...]``: external forces W, N
``force_density``     sigma of every member, N/m, tension positive
``bar_stiffness``     kappa of the bars, N/m: one number, or one per bar
``string_stiffness``  kappa of the strings, N/m: one number, or one per string
``rest_length``       l0 of every member, m
``mass``              mass of every member, kg
``materials``         ``{"steel": {"density": ..., "youngs_modulus": ...,
                      "yield_strength": ...}}`` (SI)
``member_materials``  the material name of every member, or ``null``
``sections``          ``{"bars": {"radius": r, "inner_radius": ri}, "strings":
                      {...}}``: one number per group or one per member, m
``node_names``        one name per node; ``bar_names``, ``string_names`` alike
``name``              free text; so is ``description``
``x-...``             anything: user extensions
====================  =====================================================

Per-member lists run over all members, bars first, then strings.  ``name``,
``description`` and ``x-`` keys are not part of a :class:`~tenseg.Structure`;
they come back from ``load(..., with_metadata=True)`` and are written by
``save(..., metadata=...)``.  Any other key is an error (a misspelt key is
never ignored).

Every reader bounds its work (:mod:`tenseg.io.limits`): files of at most
1 GiB, nesting of at most 64 levels, integer literals of at most 400 digits,
YAML aliases expanding to at most 10 times the values written; each is checked
before the work it bounds, and work is linear in the size of the file.

Validation runs in three steps and reports every problem of a step at once,
each with its path in the document (``bars/3/1: -1 is less than the minimum
of 0``) and the file name: non-finite numbers (Python's ``json`` and YAML
accept ``NaN``; tenseg does not), integers beyond the float range, text with
lone surrogates, and the rules of the JSON Schema shipped as
``tenseg/schemas/tenseg-1.schema.json`` (draft 2020-12), checked with numpy
(:mod:`tenseg.io.validate`); then the checks between keys (per-member list
lengths, ``dim``, support letters and nodes, roller directions, section
radii, loads, materials); then the
:class:`~tenseg.Structure` itself, whose member checks (node indices in range,
duplicate, self-joining and zero-length members) are reported at the
member's path (:mod:`tenseg.io.document`).  Errors are
:class:`~tenseg.FileFormatError`; its ``problems`` attribute lists the
``(path, message)`` pairs.  :func:`validate_with_schema` checks a document
with the ``jsonschema`` library against the published schema itself.

YAML is read with PyYAML's safe loader (extended only to reject duplicate
keys) and written with every float in ``repr`` precision, so that
``load(save(s))`` reproduces every number exactly.  Files are written
atomically: to a temporary file in the same directory, then renamed over the
target.  MATLAB data (TsgFEM/MOTES ``N``, ``C_b``, ``C_s``, ...) is handled
by :mod:`tenseg.io.matlab` (:func:`load_matlab`, :func:`save_matlab`,
:func:`from_matlab_dict`, :func:`to_matlab_dict`); :func:`load` and
:func:`save` dispatch to it for ``.mat`` files and the ``"matlab-json"``
format.

The package's modules, each importing only those before it:
:mod:`~tenseg.io.problems` (the problem collector and the error),
:mod:`~tenseg.io.limits` (the bounds of a file: size, nesting, integers, YAML
aliases), :mod:`~tenseg.io.atomic` (atomic writes), :mod:`~tenseg.io.text` (JSON and
YAML text), :mod:`~tenseg.io.validate` (the schema's rules, vectorised),
:mod:`~tenseg.io.json_schema` (the schema document, ``jsonschema``),
:mod:`~tenseg.io.document` (document <-> Structure), :mod:`~tenseg.io.matlab`
(the MATLAB convention), :mod:`~tenseg.io.files` (load, save, loads, dumps).
"""

from .document import from_dict as from_dict
from .document import to_dict as to_dict
from .files import dumps as dumps
from .files import load as load
from .files import loads as loads
from .files import save as save
from .json_schema import schema as schema
from .json_schema import validate_with_schema as validate_with_schema
from .matlab import MATLAB_NAMES as MATLAB_NAMES
from .matlab import from_matlab_dict as from_matlab_dict
from .matlab import load_matlab as load_matlab
from .matlab import save_matlab as save_matlab
from .matlab import to_matlab_dict as to_matlab_dict
from .validate import FORMAT as FORMAT

__all__ = [
    "FORMAT",
    "MATLAB_NAMES",
    "dumps",
    "from_dict",
    "from_matlab_dict",
    "load",
    "load_matlab",
    "loads",
    "save",
    "save_matlab",
    "schema",
    "to_dict",
    "to_matlab_dict",
    "validate_with_schema",
]
