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

.PHONY: venv run test bench clean

venv: $(STAMP)

$(STAMP): requirements.txt setup.py
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install -r requirements.txt 2>&1 | { grep -v "^WARNING: Location" || true; }
	$(PY) -c "import numpy, scipy, numba, yaml, mcap, pytest, rclpy"
	$(PIP) install --no-deps -e . 2>&1 | { grep -v "^WARNING: Location" || true; }
	cd / && $(abspath $(PY)) -c "import bearing_sim_ros" && test -x $(abspath $(VENV))/bin/bearing-sim
	$(VENV)/bin/bearing-sim warmup
	touch $(STAMP)

run: $(STAMP)
	mkdir -p bags
	$(VENV)/bin/bearing-sim run --params $(SCENARIO) --duration $(DURATION)

test: $(STAMP)
	ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST $(PY) -m pytest -q tests

bench: $(STAMP)
	$(PY) benchmarks/bench_physics.py
	ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST $(PY) benchmarks/bench_node.py
	ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST $(PY) benchmarks/bench_recorder.py

clean:
	rm -rf $(VENV) build *.egg-info
