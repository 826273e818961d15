# Set-up, tests, the paper's reproduction and the benchmarks. Needs only python3 and make.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export NUMBA_CACHE_DIR ?= $(CURDIR)/.numba_cache
export MPLBACKEND := Agg

.PHONY: all venv demo test test-slow test-all lint bench docs clean

all: demo

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

## The main job: reproduce the paper's simulations (figures, metrics, report) into results/paper.
demo: venv
	$(BIN)/bilateral reproduce --out results/paper --force

## The default test suite (a few minutes on 2 cores).
test: venv
	$(BIN)/python -m pytest -q -n 2

## The slow checks, kept out of `make test`; CI runs them too.
test-slow: venv
	$(BIN)/python -m pytest -q -m slow -n 2 || [ $$? -eq 5 ]

test-all: test test-slow

## The package's layering (import-linter contracts in pyproject.toml).
lint: venv
	$(BIN)/lint-imports

## Benchmarks; results go to docs/performance.md.
bench: venv
	$(BIN)/python bench/run_all.py --out docs/performance.md

clean:
	rm -rf $(VENV) .numba_cache .pytest_cache results
