# wavefoil-routes: two commands on a fresh machine, `make run` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TESTSTAMP := $(VENV)/.installed-test

.PHONY: run test bench lint report clean cli shell

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(TESTSTAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $@ $(STAMP)

# The default route study on the bundled sample: both routes and directions, 2150 kW, 200 voyages.
run: $(STAMP)
	$(BIN)/wavefoil-routes run configs/study_default.yaml --out results/default

# Any command without activating the venv: make cli ARGS='ship power configs/ship/general_cargo.yaml --speed-kn 12'
ARGS ?= --help
cli: $(STAMP)
	@$(BIN)/wavefoil-routes $(ARGS)

# An interactive shell with the venv active (wavefoil-routes on PATH); `exit` leaves it.
shell: $(STAMP)
	@echo "wavefoil-routes is on PATH in this shell; type exit to leave it"
	@VIRTUAL_ENV="$(CURDIR)/$(VENV)" PATH="$(CURDIR)/$(BIN):$$PATH" $${SHELL:-/bin/sh} -i

test: $(TESTSTAMP)
	$(BIN)/python -m pytest -q

bench: $(TESTSTAMP)
	$(BIN)/python bench/run.py --out bench/latest.json

lint: $(TESTSTAMP)
	$(BIN)/ruff check wavefoil_routes tests bench
	$(BIN)/ruff format --check wavefoil_routes tests bench

# docs/validation.md: the paper study and, on the same voyages, the default ensemble (Table 4
# with the band); the first run builds three members' tables into ~/.cache/wavefoil-routes.
report: $(STAMP)
	$(BIN)/python docs/make_report.py --ensemble configs/ensemble_default.yaml

clean:
	rm -rf $(VENV) results build *.egg-info
