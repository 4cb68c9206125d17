# The single entry point: every target installs what it needs into .venv first.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
export PIP_DISABLE_PIP_VERSION_CHECK := 1

.PHONY: demo test lint type check bench clean

$(BIN)/python:
	$(PY) -m venv $(VENV)

$(STAMP): pyproject.toml hatch_build.py wsort/motion/_distances.cpp | $(BIN)/python
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[dev,tuner,cluster,viz]"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/wsort sort --scenario ABC --out results.yaml --log joints.csv

test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto -p no:cacheprovider

bench: $(STAMP)
	mkdir -p bench
	$(BIN)/wsort bench --scenarios ABC,BCD,E,random --seeds 0-19 --jobs 2 --out bench/bench.yaml --report bench/bench.md --plots bench/

lint: $(STAMP)
	$(BIN)/ruff check wsort tests

type: $(STAMP)
	$(BIN)/mypy wsort

check: lint type test

clean:
	rm -rf $(VENV) wsort/motion/_distances*.so .pytest_cache capture.png capture.yaml results.yaml joints.csv bench
