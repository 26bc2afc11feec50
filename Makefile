# dhlab: two commands do everything on a fresh machine.
#   make lab   - create/reuse .venv with the runtime + JupyterLab only, open the course
#   make test  - the same .venv plus the `dev` extra (pytest, nbval, hypothesis, playwright),
#                then the whole test suite (tests, notebooks, exercises)
# Each layer is installed once and redone when pyproject.toml changes (one stamp file each).

SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
LAB_STAMP := $(VENV)/.installed-lab
# (the name that `make .venv/.installed` has always used: the full dev environment)
DEV_STAMP := $(VENV)/.installed
# pip's notes about find-links folders of this machine's pip.conf that do not exist
PIP_QUIET := { grep -v 'is ignored: it is neither' || true; }
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root,)

.PHONY: lab test bench accuracy notebooks mutation mutation-sample browser-deps sandbox-deps clean-venv

# The runtime and JupyterLab: what a student following the course needs.
$(LAB_STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null || { echo "dhlab needs $(PYTHON) (PyBullet has wheels up to CPython 3.11). Install Python 3.11, or use conda: conda env create -f environment.yml"; exit 1; }
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip 2>&1 | $(PIP_QUIET)
	$(BIN)/python -m pip install --quiet -e . 2>&1 | $(PIP_QUIET)
	@touch $(LAB_STAMP)

# The test tools on top (the `dev` extra), in the same venv.
$(DEV_STAMP): $(LAB_STAMP) pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[dev]' 2>&1 | $(PIP_QUIET)
	@touch $(DEV_STAMP)

lab: $(LAB_STAMP)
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

# --hypothesis-profile=ci: derandomized property tests (registered in tests/conftest.py).
# ruff: lint and the format check; then every test, doctest and notebook on every core
# (--dist loadfile keeps a notebook's cells on one worker) with line coverage of dhlab/.
LINTED := dhlab tests benchmarks tools
test: $(DEV_STAMP) browser-deps sandbox-deps
	$(BIN)/ruff check $(LINTED)
	$(BIN)/ruff format --check $(LINTED)
	MPLBACKEND=Agg $(BIN)/python -m pytest -q -n auto --dist loadfile --hypothesis-profile=ci \
	  --cov=dhlab --cov-report=term-missing:skip-covered --cov-fail-under=95 \
	  --doctest-modules dhlab tests $(wildcard notebooks/*.ipynb) --nbval-lax --nbval-cell-timeout=600

bench: $(LAB_STAMP)
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

# The worst IK residual per class at, near and away from every threshold (issue 13's accuracy table)
accuracy: $(LAB_STAMP)
	$(BIN)/python benchmarks/accuracy.py

# Re-execute every notebook and save its outputs in place (without the widget state: the live
# view's widget would store meshcat's 0.9 MB viewer bundle in every notebook).
notebooks: $(LAB_STAMP)
	MPLBACKEND=Agg $(BIN)/jupyter nbconvert --to notebook --execute --inplace --ExecutePreprocessor.timeout=300 notebooks/*.ipynb
	$(BIN)/python tools/strip_widget_state.py notebooks/*.ipynb

# Mutation testing (mutmut, configured in pyproject.toml [tool.mutmut]); slow, so not part of `make test`.
# `.venv/bin/mutmut results` lists the survivors afterwards.
mutation: $(DEV_STAMP)
	$(BIN)/mutmut run --max-children 2

# A seeded random sample of the mutants of each module of dhlab/ik/ and dhlab/grading/, on a
# copy of the tree under artifacts/mutation-sample/ (tools/mutation_sample.py): focused tests,
# fail-fast, a CPU limit per mutant; prints the worst-case time first, then a table per module
# with the score and its 95 % Wilson interval, and the package's stratified score.
MUTATION_PER_MODULE ?= 30
mutation-sample: $(DEV_STAMP)
	nice -n 19 $(BIN)/python tools/mutation_sample.py ik --per-module $(MUTATION_PER_MODULE)
	nice -n 19 $(BIN)/python tools/mutation_sample.py grading --per-module $(MUTATION_PER_MODULE)

clean-venv:
	rm -rf $(VENV)
