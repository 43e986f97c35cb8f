# conegen: `make` regenerates, audits, verifies and writes the report; `make test` runs the tests.
# Both create their own virtual environment (.venv) with what they need.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# The venv has no pip of its own: the system pip installs into it (fast to create).
PIP    := $(PYTHON) -m pip --python $(PY)
DERIVE := $(VENV)/.derive-stamp
STAMP  := $(VENV)/.installed-stamp
REPORT := build/report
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

# The package and everything the tests and benchmarks use.
$(STAMP): pyproject.toml $(DERIVE)
	$(PIP) install --quiet -e '.[test]'
	touch $@

generate: $(DERIVE)
	$(PY) -m derive generate

check-generated: $(DERIVE)
	$(PY) -m derive check

audit: $(STAMP)
	mkdir -p $(REPORT)
	$(VENV)/bin/conegen audit --markdown $(REPORT)/audit.md --json-out $(REPORT)/audit.json

verify: $(STAMP)
	$(PY) -m pytest -q -p no:cacheprovider

report: $(STAMP)
	mkdir -p $(REPORT)
	$(VENV)/bin/conegen report --out $(REPORT)/report.md
	@echo "report written to $(REPORT)/report.md"

test: $(STAMP)
	$(PY) -m derive check
	$(PY) -m pytest -q -p no:cacheprovider

bench: $(STAMP)
	$(PY) -m bench.run
	$(PY) -m bench.rotor  # bench-rotor: the rotor layer vs ROSS (bench/rotor.py)

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis
