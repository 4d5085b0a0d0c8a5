# shipstab — set-up, tests, lint, benchmarks, demo. A fresh machine needs only `make demo`
# and `make test`: both create .venv and install what they need.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# The test suite runs in TEST_JOBS processes (pytest-xdist, one test file per process at a
# time): 2 on the 2-core CI machine (6.3 -> 4.1 min with warm caches). TEST_JOBS=0 runs it
# in this process, and then shows the measurements the tests print beside their checks.
TEST_JOBS ?= 2

.PHONY: setup test lint bench demo clean clean-cache

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[dev]"
	touch $(STAMP)

# The package's bytecode, compiled here because environments that set PYTHONDONTWRITEBYTECODE
# (CI images, containers) would otherwise compile every module of shipstab_cli at every start
# of a command: a fifth of a second of `shipstab simulate`'s start-up (issue 17).
PYC    := $(VENV)/.compiled
$(PYC): $(STAMP) $(shell find shipstab_cli -name '*.py')
	$(BIN)/python -m compileall -q shipstab_cli
	touch $(PYC)

# Capytaine's Green-function table (once per installed Capytaine version, ~11 s on 2 cores):
# computed here with the rest of the installation, into .venv/share/shipstab, so that the
# first BEM solve does not (issue 17; shipstab_cli/hydrodynamics/green_tabulation.py).
TAB    := $(VENV)/.tabulated
$(TAB): $(STAMP) $(wildcard $(VENV)/lib/python*/site-packages/capytaine-*.dist-info/METADATA)
	$(BIN)/python -m shipstab_cli.hydrodynamics.green_tabulation
	touch $(TAB)

setup: $(STAMP) $(PYC) $(TAB)

test: $(STAMP) $(PYC) $(TAB)
	$(BIN)/pytest -q -n $(TEST_JOBS) --dist loadfile

lint: $(STAMP)
	$(BIN)/ruff check .

bench: $(STAMP) $(PYC) $(TAB)
	$(BIN)/python bench/bench_hydrostatics.py
	$(BIN)/python bench/bench_dynamics.py
	$(BIN)/python bench/bench_flooding.py
	$(BIN)/python bench/bench_shallow_water.py  # the deck solver alone, ns per cell and sub-step
	$(BIN)/python bench/bench_workloads.py
	$(BIN)/python bench/bench_bem.py             # the Ro-Ro's first Capytaine solve, empty cache
	$(BIN)/python bench/bench_bem.py --fresh-tabulation  # ... and no Green-function table
	$(BIN)/python bench/bench_res14.py --fresh   # ~15 min: the Ro-Ro's Res.14 matrix twice
	$(BIN)/python bench/bench_sweep_memory.py

demo: $(STAMP) $(PYC) $(TAB)
	$(BIN)/shipstab validate cases/roro_ntua.yaml
	$(BIN)/shipstab hydrostatics cases/roro_ntua.yaml --kg 6.914
	$(BIN)/shipstab hydrostatics cases/roro_ntua.yaml --kg 6.914 --damaged
	$(BIN)/shipstab sweep cases/roro_ntua.yaml --preset demo -j 2 -o out/roro-demo --force
	$(BIN)/shipstab plot out/roro-demo
	$(BIN)/shipstab report out/roro-demo

clean: clean-cache
	rm -rf $(VENV) .pytest_cache .ruff_cache

# numba's on-disk cache of a kernel keeps the code of the functions it calls: after editing a
# callee's file alone (flooding/, waves/table.py, ...) clear it, or a cached caller runs the
# old callee.
clean-cache:
	find shipstab_cli -name '*.nbi' -delete -o -name '*.nbc' -delete

# Validation studies against published data (issue 8; long, not part of `make test`):
# DTMB 5415 (seeds 002, 004), the Ro-Ro's two seaways (seed 001), HSVA Ship A sweeps (seed 000),
# the static cross-checks beside the time-domain boundary and the shallow-water deck against
# the quasi-static one's last figures (issue 15), then docs/validation.md.
# SWEEP is the Res.14 sweep of the Ro-Ro whose boundary.parquet the static checks compare
# (made when missing: `shipstab sweep cases/roro_ntua.yaml --preset res14`, ~12 min on 2 cores).
SWEEP ?= out/roro-res14
.PHONY: validate
validate: $(STAMP) $(PYC) $(TAB)
	test -f $(SWEEP)/boundary.parquet || \
		$(BIN)/shipstab sweep cases/roro_ntua.yaml --preset res14 -j 2 -o $(SWEEP) --quiet
	$(BIN)/python validation/dtmb5415.py
	$(BIN)/python validation/roro_seaways.py -j 2
	$(BIN)/python validation/hsva_ship_a.py --run
	$(BIN)/python validation/static_checks.py --sweep $(SWEEP)
	$(BIN)/python validation/shallow_water_deck.py --res14 $(SWEEP)
	$(BIN)/python validation/make_report.py
