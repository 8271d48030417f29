# Two commands do all set-up: `make run` (the default scenario) and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: run test bench clean

# The test tools are pinned by constraints/test.txt, so that a new release cannot change (or hang) the tests.
$(BIN)/.installed: pyproject.toml constraints/test.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints/test.txt -e '.[test,bench]'
	touch $@

run: $(BIN)/.installed
	$(BIN)/firedevs run

test: $(BIN)/.installed
	$(BIN)/python -m pytest -m 'not slow' -q

# The benchmarks run with the peers (pyretechnics pins an older numpy) in a venv of their own.
BENCH_VENV := .venv-bench
$(BENCH_VENV)/bin/.installed: pyproject.toml
	$(PYTHON) -m venv $(BENCH_VENV)
	$(BENCH_VENV)/bin/pip install --quiet --upgrade pip
	$(BENCH_VENV)/bin/pip install --quiet -e '.[bench,peers]'
	touch $@

bench: $(BENCH_VENV)/bin/.installed
	$(BENCH_VENV)/bin/python benchmarks/run_all.py

clean:
	rm -rf $(VENV) $(BENCH_VENV) build src/*.egg-info
