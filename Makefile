# dhlab: two commands do everything on a fresh machine.
#   make lab   - create/reuse .venv, open the course in JupyterLab
#   make test  - create/reuse .venv, run the whole test suite (tests, notebooks, exercises)
# The environment is rebuilt only when pyproject.toml changes (a stamp file).

SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root,)

.PHONY: lab test bench notebooks browser-deps sandbox-deps clean-venv

$(STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null || { echo "dhlab needs $(PYTHON) (PyBullet has wheels up to CPython 3.11). Install Python 3.11, or use conda: conda env create -f environment.yml"; exit 1; }
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip 2>&1 | { grep -v 'is ignored: it is neither' || true; }
	$(BIN)/python -m pip install --quiet -e '.[dev]' 2>&1 | { grep -v 'is ignored: it is neither' || true; }
	@touch $(STAMP)

lab: $(STAMP)
	$(BIN)/jupyter lab $(ROOT_FLAG) --LabApp.default_url=/lab/tree/notebooks/00_start_here.ipynb

# Chromium (Debian's package) drives the browser tests; install it when it is missing.
browser-deps:
	@command -v chromium >/dev/null 2>&1 || { \
	  echo "chromium not found: installing Debian's chromium package for the browser tests"; \
	  ( (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) \
	    || (sudo -n apt-get update -qq && sudo -n DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) ) \
	  || echo "!!!!! WARNING: could not install chromium; the browser tests in tests/browser will be SKIPPED !!!!!"; }

# bubblewrap (Debian's package) isolates each graded notebook (dhlab grade); install it when it is missing.
sandbox-deps:
	@command -v bwrap >/dev/null 2>&1 || { \
	  echo "bwrap not found: installing Debian's bubblewrap package for the grading sandbox"; \
	  ( (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq bubblewrap >/dev/null) \
	    || (sudo -n apt-get update -qq && sudo -n DEBIAN_FRONTEND=noninteractive apt-get install -y -qq bubblewrap >/dev/null) ) \
	  || echo "!!!!! WARNING: could not install bubblewrap; the grading isolation tests will FAIL !!!!!"; }

test: $(STAMP) browser-deps sandbox-deps
	MPLBACKEND=Agg $(BIN)/python -m pytest -q --doctest-modules dhlab tests $(wildcard notebooks/*.ipynb) --nbval-lax

bench: $(STAMP)
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

# Re-execute every notebook and save its outputs in place.
notebooks: $(STAMP)
	MPLBACKEND=Agg $(BIN)/jupyter nbconvert --to notebook --execute --inplace --ExecutePreprocessor.timeout=300 notebooks/*.ipynb

clean-venv:
	rm -rf $(VENV)
