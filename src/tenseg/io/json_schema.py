"""The JSON Schema of ``tenseg/1`` as a document, and validation with the ``jsonschema`` library.

The schema file ``tenseg/schemas/tenseg-1.schema.json`` (draft 2020-12) is
the format's published contract, for tools in any language.  tenseg itself
checks its rules with :func:`.validate.schema_problems`, which is much faster;
:func:`validate_with_schema` runs ``jsonschema`` (imported only here, when
called) and rewords its messages in the same way, so that the two can be
compared and a document checked against the published schema itself.
"""

from __future__ import annotations

import functools
import json
import re
from importlib import resources
from typing import Any

from .problems import Problems, short, suggest
from .validate import (
    FLOAT_AS_TEXT_HINT,
    ROLLER_MESSAGE,
    finite_problems,
    looks_like_float,
    shape_of,
)

__all__ = ["schema", "validate_with_schema"]

_SCHEMA_FILE = "schemas/tenseg-1.schema.json"


def schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the ``tenseg/1`` format, as a new dict."""
    doc: dict[str, Any] = json.loads(
        resources.files("tenseg").joinpath(_SCHEMA_FILE).read_text("utf-8"))
    return doc


@functools.cache
def _validator() -> Any:
    import jsonschema  # slow to import, and tenseg.load does not need it

    return jsonschema.Draft202012Validator(schema())


def _reword(err: Any, out: list[tuple[str, str]], done: set[tuple[str, str]]) -> None:
    """Turn one jsonschema error into problems with friendlier wording."""
    parts = list(err.absolute_path)
    path = "/".join(map(str, parts))

    def join(key: str) -> str:
        return f"{path}/{key}" if path else key

    inst = err.instance
    v = err.validator
    if v == "additionalProperties":
        props = list(err.schema.get("properties", {}))
        patterns = list(err.schema.get("patternProperties", {}))
        for key in inst:
            if key in props or any(re.search(p, key) for p in patterns):
                continue
            ext = " (keys of your own must start with 'x-')" if "^x-" in patterns else ""
            out.append((join(key), f"unknown key{suggest(key, props)}{ext}"))
    elif v == "required":
        for key in err.validator_value:
            if key not in inst and (path, key) not in done:
                done.add((path, key))
                out.append((join(key), "missing (a required key)"))
    elif v in ("minItems", "maxItems", "items") and shape_of(parts) is not None:
        out.append((path, f"expected {shape_of(parts)}; got {short(inst)}"))
    elif v in ("minProperties", "maxProperties") and parts and parts[0] == "supports":
        out.append((path, ROLLER_MESSAGE + short(inst)))
    elif v == "pattern" and parts and parts[0] == "supports":
        out.append((path, f"{inst!r} must be made of the letters 'x', 'y', 'z' that name "
                          "the fixed coordinates"))
    elif v == "type" and isinstance(inst, str) and looks_like_float(inst):
        out.append((path, err.message + FLOAT_AS_TEXT_HINT))
    else:
        out.append((path, err.message))


def validate_with_schema(doc: Any) -> list[tuple[str, str]]:
    """Check a document against the published JSON Schema with ``jsonschema``.

    Returns the ``(path, message)`` problems, sorted by path (``[]`` when the
    document follows the schema); the same as
    :func:`tenseg.io.validate.schema_problems` gives, much more slowly.  A
    key that is not text (YAML allows them) is reported instead, as the
    schema's key patterns cannot be applied to it.  Needs the ``jsonschema``
    package.
    """
    keys = Problems()
    nonfinite: set[str] = set()
    if finite_problems(doc, (), keys, nonfinite):
        return [(p, m) for p, m in keys.items if p not in nonfinite]
    out: list[tuple[str, str]] = []
    done: set[tuple[str, str]] = set()
    errors = _validator().iter_errors(doc)
    for err in sorted(errors, key=lambda e: [(isinstance(p, str), p) for p in e.absolute_path]):
        _reword(err, out, done)
    return out


