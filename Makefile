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
# The report's inputs by content (the package, generated/, pyproject.toml): this file is rewritten only
# when one of their hashes changes, so a second `make` with nothing changed skips the report
# (`make generate` swaps in generated/ with the same bytes and new times: times prove nothing).
REPORT_INPUTS := build/report-inputs.sha256
# The verification `make` runs: the tests marked `verification` (every kernel, NumPy and C, against
# exact rational evaluation of the symbolic matrices and against independent quadrature, and the
# cylinder / Euler-Bernoulli limits), without those marked `ross` (ROSS is a test dependency: they
# run in `make test`). They live in tests/element/, the folder collected (the environment of
# `make` has no ROSS, which other folders' tests import).
VERIFY_TESTS = tests/element
# The derivation's build-time requirements, from pyproject.toml's "derive" extra.
DERIVE_REQUIREMENTS = $(shell $(PYTHON) -c "import tomllib; print(' '.join(repr(r) for r in tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['derive']))")

.PHONY: all generate check-generated audit verify report test bench clean

all: generate verify report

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

# The audit alone: its summary on the terminal, exit status 1 on a mismatch. `make` runs the audit
# once, inside the report, which writes audit.json and audit.md with the rest.
audit: $(MAIN)
	$(VENV)/bin/conegen audit

verify: $(MAIN)
	$(PY) -m derive check
	$(PY) -m pytest -q -p no:cacheprovider -m "verification and not ross" $(VERIFY_TESTS)

$(REPORT_INPUTS): FORCE
	@mkdir -p $(@D)
	@find src/conegen generated pyproject.toml -type f ! -name '*.pyc' | LC_ALL=C sort | xargs sha256sum > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi

# The audit and the paper's three examples, one run of each: build/report/ (report.md, report.html,
# results.json, audit.json, audit.md, figures; report.html last, so it stands for the folder), redone
# only when an input changed or after a failure. The elasticity solves are cached in $(CACHE) by
# their inputs; `make report RECOMPUTE=1` redoes them.
report: $(REPORT)/report.html

$(REPORT)/report.html: $(REPORT_INPUTS) $(MAIN) $(if $(RECOMPUTE),FORCE)
	$(VENV)/bin/conegen report --out $(REPORT) --cache $(CACHE) $(if $(RECOMPUTE),--recompute) || { rm -f $@; exit 1; }

FORCE:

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
