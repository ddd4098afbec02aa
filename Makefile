# `make demo` and `make test` each create .venv when it is missing, install
# tenseg with what it needs (the tools at the versions of constraints.txt), and run.
# Only python3 is assumed.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# The newest versions of everything, for `make test-latest` (no constraints).
LATEST := .venv-latest
# Two workers of one BLAS thread each: the suite is CPU-bound, the machines have two cores,
# and two workers with a threaded BLAS each oversubscribe them (dense SVDs ran 10x slower).
PYTEST := -m pytest -q -p no:cacheprovider -n 2
ONE_THREAD := OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

.PHONY: demo test test-long test-all test-latest lint chromium constraints bench fuzz docs \
	screenshots clean

$(STAMP): pyproject.toml constraints.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -c constraints.txt pip
	$(PY) -m pip install --quiet -c constraints.txt -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/tenseg analyze prism

# The quick suite: lint, then every test but the long ones (about 2 minutes on 2 cores).
test: lint
	$(ONE_THREAD) $(PY) $(PYTEST) -m "not slow and not browser"

# The long checks (1e5-step runs, the docs build, the fuzz run, the big structures, the
# pages in headless Chromium, a venv without the extras); .ci/run runs them after make test.
test-long: $(STAMP) chromium
	$(ONE_THREAD) $(PY) $(PYTEST) -m "slow or browser"

# Everything: the quick suite, then the long checks.
test-all: test test-long

# The same checks against the newest release of every dependency and tool, in its own
# venv: drift shows here before it breaks a fresh clone (then update constraints.txt).
test-latest:
	test -x $(LATEST)/bin/python || $(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install --quiet --upgrade pip
	$(LATEST)/bin/python -m pip install --quiet --upgrade -e ".[test]"
	$(LATEST)/bin/python -m ruff check src tests benchmarks examples docs
	$(LATEST)/bin/python -m mypy
	$(ONE_THREAD) $(LATEST)/bin/python $(PYTEST) -m "not browser"

# Pin what test-latest installed (run it first; review the diff).
constraints:
	{ grep '^#' constraints.txt; \
	  $(LATEST)/bin/python -m pip --version | awk '{print "pip==" $$2}'; \
	  $(LATEST)/bin/python -m pip freeze --exclude-editable | grep -v '^-e'; } > constraints.new
	mv constraints.new constraints.txt

lint: $(STAMP)
	$(PY) -m ruff check src tests benchmarks examples docs
	$(PY) -m mypy

# Headless Chromium for the browser tests, from the system's packages where missing.
chromium:
	bash tools/install_chromium.sh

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
	rm -rf $(VENV) $(LATEST) build *.egg-info src/*.egg-info
