# `make demo` and `make test` each create .venv when it is missing, install
# tenseg with what it needs, and run.  Only python3 is assumed.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test lint bench fuzz docs screenshots clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/tenseg analyze prism

test: lint
	$(PY) -m pytest -q

lint: $(STAMP)
	$(PY) -m ruff check src tests benchmarks examples docs
	$(PY) -m mypy

bench: $(STAMP)
	$(PY) benchmarks/bench_tower.py
	$(PY) benchmarks/bench_stiffness.py
	$(PY) benchmarks/bench_generators.py
	$(PY) benchmarks/bench_design.py

# The long fuzzing run (issue: reliability): at least 10^5 malformed inputs, a summary table.
fuzz: $(STAMP)
	$(PY) tests/fuzzing/run.py --cases 100000

# The documentation site (Sphinx + MyST), warnings are errors.
docs: $(STAMP)
	$(PY) -m sphinx -W --keep-going -q -b html docs build/docs

# Screenshots of the interactive view and the report in headless Chromium.
screenshots: $(STAMP)
	$(PY) docs/gallery/make_screenshots.py

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info
