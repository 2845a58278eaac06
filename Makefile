# mrsgen: the two commands of the README are `make demo` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
DEMO_SPEC := examples/paper_sim.yaml
DEMO_OUT := results/paper_sim

.PHONY: demo test lint regen bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/mrsgen build $(DEMO_SPEC)
	$(BIN)/mrsgen simulate $(DEMO_SPEC) --out $(DEMO_OUT)
	@echo "results: $(DEMO_OUT)/results.json and $(DEMO_OUT)/*.png; C package: generated/paper_sim/"

# the tests on every core, then those that keep real time (tests/conftest.py's TIMED) alone
test: $(STAMP) lint
	$(BIN)/pytest -q -n auto --dist loadfile -m "not timed"
	$(BIN)/pytest -q -m timed

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/mypy mrsgen

regen: $(STAMP)
	$(BIN)/python -m mrsgen.codegen.regen

bench: $(STAMP)
	$(BIN)/mrsgen bench $(DEMO_SPEC)

clean:
	rm -rf $(VENV) results build *.egg-info
