"""Benchmark of loading structure files: jsonschema validation against tenseg.load.

For towers of 50, 500 and 2000 stacked 3-bar prisms (``tenseg generate tower
--n N``, written with :func:`tenseg.save`), in the same run on the same file:

- *jsonschema*: the old loader's schema pass, done here: the parsed document
  checked with ``jsonschema.Draft202012Validator`` over the shipped schema
  ``tenseg/schemas/tenseg-1.schema.json`` (validator built once, outside the
  timing, as the old loader cached it);
- *old load*: what the old :func:`tenseg.load` did: parse, jsonschema, then the
  document to a Structure (timed here as ``json.loads`` + jsonschema +
  :func:`tenseg.io.from_dict`, which adds the new validation's few milliseconds);
- *numpy rules*: the new schema pass, :func:`tenseg.io.validate.schema_problems`;
- *tenseg.load*: the new loader, from the file name to the validated Structure.

Usage: ``.venv/bin/python benchmarks/bench_io.py [--stages 50 500 2000] [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import jsonschema
from _timing import timed

import tenseg
import tenseg.io
from tenseg.io.validate import schema_problems
from tenseg.topologies import build


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--stages", type=int, nargs="+", default=[50, 500, 2000])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    validator = jsonschema.Draft202012Validator(tenseg.io.schema())
    print("| stages | nodes | members | file (kB) | jsonschema (s) | old load (s) "
          "| numpy rules (s) | tenseg.load (s) | old/new load |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.stages:
            s = build("tower", n=n)
            path = tenseg.save(s, Path(tmp) / f"tower{n}.json")
            text = path.read_text("utf-8")
            doc = json.loads(text)
            t_schema, errors = timed(lambda doc=doc: list(validator.iter_errors(doc)),
                                     args.repeat)
            assert errors == []

            def old_load(text: str = text) -> tenseg.Structure:
                d = json.loads(text)
                assert not list(validator.iter_errors(d))
                out = tenseg.io.from_dict(d)
                assert isinstance(out, tenseg.Structure)
                return out

            t_old, _ = timed(old_load, args.repeat)
            t_rules, problems = timed(lambda doc=doc: schema_problems(doc), args.repeat)
            assert problems == []
            t_new, loaded = timed(lambda path=path: tenseg.load(path), args.repeat)
            assert loaded.n_members == s.n_members
            print(f"| {n} | {s.n_nodes} | {s.n_members} | {len(text) / 1e3:.0f} "
                  f"| {t_schema:.4g} | {t_old:.4g} | {t_rules:.4g} | {t_new:.4g} "
                  f"| {t_old / t_new:.0f}x |", flush=True)


if __name__ == "__main__":
    main()
