# railhunt: `make run` sets everything up and runs the main job; `make test` runs the tests.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test test-long test-fast lint format generate check-generated errata bench clean setup docs

setup: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[dev]"
	$(ONE_BLAS) $(PY) -c "$$WARM"
	touch $(STAMP)

# The nonlinear wheel-rail kernel compiled once by Numba and cached (about 25 s), so that the first nonlinear run,
# and every test process, loads it instead of compiling it (the install guide's "first nonlinear run").
define WARM
import numpy as np, railhunt
from railhunt.contact.geometry import contact_table
from railhunt.nonlinear.vehicle import vehicle
m = railhunt.load_model("coach17")
t = contact_table("S1002", "60E1", inclination=1 / 40)
for kw in ({}, {"creep": "she", "flange": "spring"}, {"contact": t, "creep": "she"}, {"contact": t, "creep": "polach"}):
    veh = vehicle(m, m.parameters(), **kw)
    x = np.zeros(veh.n_states)
    veh.rhs(x, None, 30.0), veh.linearise(x, None, 30.0, later=(1e-6, None, 30.0))
print("railhunt: the nonlinear kernel compiled and cached")
endef
export WARM

run: $(STAMP)
	$(VENV)/bin/railhunt critical-speed --model coach17 --preset table1
	$(VENV)/bin/railhunt report --out out/report
	$(VENV)/bin/railhunt contact --wheel S1002 --rail 60E1 --inclination 1/40 --gauge 1.435m --flange-back 1.360m --out out/report/contact
	$(VENV)/bin/railhunt conicity --wheel S1002 --rail 60E1 --inclination 1/40 --gauge 1.435m --flange-back 1.360m --amplitudes 1mm:6mm:0.5mm --out out/report/contact/conicity
	$(VENV)/bin/railhunt quasi-linear --wheel S1002 --rail 60E1 --inclination 1/40 --gauge 1.435m --flange-back 1.360m --amplitudes 1mm:8mm:0.5mm --out out/report/contact/quasilinear
	$(VENV)/bin/railhunt study rho_cy --range "5kN*s/m" "40kN*s/m" 8 --output wz --speed 70km/h --track erri-low --out out/report/comfort_study

# One BLAS thread per test process: many small products run faster so, and the results do not depend on how a
# machine splits a reduction (the S1002 hunting branch of the long tests stalls at the contact jump with two).
ONE_BLAS := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
# Two test processes (pytest-xdist), one per core of the 2-core machine the suite's 5 minutes are set for.
WORKERS := -n 2

test: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(ONE_BLAS) $(PY) -m pytest -m "not long" $(WORKERS)

test-long: $(STAMP)
	$(ONE_BLAS) $(PY) -m pytest -m long $(WORKERS)

test-fast: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(ONE_BLAS) $(PY) -m pytest -m "not slow" $(WORKERS)

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

format: $(STAMP)
	$(VENV)/bin/ruff format .
	$(VENV)/bin/ruff check --fix .

generate: $(STAMP)
	$(PY) -m derivation

check-generated: $(STAMP)
	$(PY) -m derivation --check

errata: $(STAMP)
	$(PY) -m derivation.errata --write docs/errata.md
	cp docs/errata.md src/railhunt/reproduction/data/errata.md  # the copy the installed report reads

docs: $(STAMP)
	$(PY) -m sphinx -W --keep-going -q -b html docs docs/_build/html
	@echo "docs: docs/_build/html/index.html"

bench: $(STAMP)
	$(PY) bench/bench.py

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache src/*.egg-info docs/_build docs/api docs/gallery docs/notebooks
