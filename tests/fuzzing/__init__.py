"""The fuzz harness of tenseg: malformed structure files against the loaders, the analysis
and the command line.

Modules:

* :mod:`.seeds` - valid documents to start from (the built-in generators with small
  parameters, the files under ``tests/data`` and ``examples/data``, a document with every
  optional key, MATLAB workspaces);
* :mod:`.mutations` - mutation-based generators (bytes, truncations, splices, tree
  mutations, extreme numbers, deep nesting, YAML specifics, text encodings, ``.mat`` bytes);
* :mod:`.strategies` - hypothesis strategies (documents following the schema, random JSON);
* :mod:`.oracle` - one case run against its target, with the properties checked;
* :mod:`.runner` - the worker processes, the per-case time bound, the summary table;
* ``run.py`` - the command line (``make fuzz``).
"""
