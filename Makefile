# conegen: `make` regenerates, audits, verifies and writes the report; `make test` runs the tests.
# Both create their own virtual environment (.venv) with what they need.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# The venv has no pip of its own: the system pip installs into it (fast to create).
PIP    := $(PYTHON) -m pip --python $(PY)
DERIVE := $(VENV)/.derive-stamp
MAIN   := $(VENV)/.main-stamp
STAMP  := $(VENV)/.installed-stamp
# The package's bytecode, as a regular (non-editable) pip install compiles it: an editable install
# leaves that to the first import, which cannot write it where PYTHONDONTWRITEBYTECODE is set
# (then every `conegen` command recompiles ~0.3 s of source). Stale files are ignored by Python.
COMPILE = $(PY) -m compileall -q src generated
REPORT := build/report
CACHE  := build/cache
# The verification `make` runs: the tests marked `verification` (every kernel, NumPy and C, against
# exact rational evaluation of the symbolic matrices and against independent quadrature, and the
# cylinder / Euler-Bernoulli limits), without those marked `ross` (ROSS is a test dependency: they
# run in `make test`). They live in tests/element/, the folder collected (the environment of
# `make` has no ROSS, which other folders' tests import).
VERIFY_TESTS = tests/element
# The derivation's build-time requirements, from pyproject.toml's "derive" extra.
DERIVE_REQUIREMENTS = $(shell $(PYTHON) -c "import tomllib; print(' '.join(repr(r) for r in tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['derive']))")

.PHONY: all generate check-generated audit verify report test bench clean

all: generate audit verify report

$(PY):
	$(PYTHON) -m venv --without-pip $(VENV)

# Enough to run the derivation (make generate, make check-generated).
$(DERIVE): pyproject.toml | $(PY)
	$(PIP) install --quiet --no-compile $(DERIVE_REQUIREMENTS)
	touch $@

# What `make` needs: the package, the paper's examples (scikit-fem, matplotlib, markdown), pytest.
$(MAIN): pyproject.toml $(DERIVE)
	$(PIP) install --quiet -e '.[paper,check]'
	$(COMPILE)
	touch $@

# The package and everything the tests and benchmarks use.
$(STAMP): pyproject.toml $(DERIVE)
	$(PIP) install --quiet -e '.[test]'
	$(COMPILE)
	touch $@

generate: $(DERIVE)
	$(PY) -m derive generate

check-generated: $(DERIVE)
	$(PY) -m derive check

audit: $(MAIN)
	mkdir -p $(REPORT)
	$(VENV)/bin/conegen audit --json-out $(REPORT)/audit.json

verify: $(MAIN)
	$(PY) -m derive check
	$(PY) -m pytest -q -p no:cacheprovider -m "verification and not ross" $(VERIFY_TESTS)

# The paper's three examples and the audit: build/report/ (report.md, report.html, results.json,
# figures). The elasticity solves are cached in $(CACHE); `make report RECOMPUTE=1` redoes them.
report: $(MAIN)
	$(VENV)/bin/conegen report --out $(REPORT) --cache $(CACHE) $(if $(RECOMPUTE),--recompute)

test: $(STAMP)
	$(PY) -m derive check
	$(VENV)/bin/lint-imports --no-cache
	$(PY) -m pytest -q -p no:cacheprovider

bench: $(STAMP)
	$(COMPILE)
	$(PY) -m bench.run
	$(PY) -m bench.rotor  # bench-rotor: the rotor layer vs ROSS (bench/rotor.py)

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis
