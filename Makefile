# Two commands for a fresh machine: `make run` and `make test` (README.md).
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
PIP    := $(VENV)/bin/pip --disable-pip-version-check -q
STAMP  := $(VENV)/.installed
DURATION ?= 5
SCENARIO ?= config/default.yaml

.PHONY: venv run test lint bench clean clean-cache

venv: $(STAMP)

$(STAMP): requirements.txt setup.py
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install -r requirements.txt 2>&1 | { grep -v "^WARNING: Location" || true; }
	$(PY) -c "import numpy, scipy, numba, yaml, mcap, pytest, rclpy" && test -x $(VENV)/bin/ruff
	$(PIP) install --no-deps -e . 2>&1 | { grep -v "^WARNING: Location" || true; }
	cd / && $(abspath $(PY)) -c "import bearing_sim_ros" && test -x $(abspath $(VENV))/bin/bearing-sim
	$(VENV)/bin/bearing-sim warmup
	touch $(STAMP)

run: $(STAMP)
	mkdir -p bags
	$(VENV)/bin/bearing-sim run --params $(SCENARIO) --duration $(DURATION)

test: $(STAMP) lint
	ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST $(PY) -m pytest -q tests

lint: $(STAMP)
	$(VENV)/bin/ruff check .

bench: $(STAMP)
	$(PY) benchmarks/bench_physics.py
	ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST $(PY) benchmarks/bench_node.py
	ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST $(PY) benchmarks/bench_recorder.py

clean:
	rm -rf $(VENV) build *.egg-info

# the numba cache lives under a hash of the compiled sources (bearing_sim_ros/_numba_cache.py),
# so an edit recompiles by itself; this empties it anyway
clean-cache: $(STAMP)
	rm -rf bearing_sim_ros/__pycache__/numba-* $${XDG_CACHE_HOME:-$$HOME/.cache}/bearing_sim_ros
	$(VENV)/bin/bearing-sim warmup
