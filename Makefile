# Two commands for a fresh machine: `make run` and `make test` (README.md).
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
PIP    := $(VENV)/bin/pip --disable-pip-version-check -q
# uv installs the pinned requirements (about 17 s here, pip 57 s; with their bytecode, as
# pip writes it); pip installs uv itself, at its version in requirements.txt
UV     := $(VENV)/bin/uv pip install -q --python $(PY) --compile-bytecode
STAMP  := $(VENV)/.installed
DURATION ?= 5
SCENARIO ?= config/default.yaml

.PHONY: venv run test lint colcon bench clean clean-cache

venv: $(STAMP)

$(STAMP): requirements.txt setup.py tests/live/client/package-lock.json
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install $$(grep -o "^uv==[^ ]*" requirements.txt) 2>&1 | { grep -v "^WARNING: Location" || true; }
	$(UV) -r requirements.txt
	$(PY) -c "import numpy, scipy, numba, yaml, mcap, pytest, rclpy" && test -x $(VENV)/bin/ruff
	$(UV) --no-deps -e .
	# the Foxglove protocol client of the live server's tests (tests/live/client), where
	# Node.js is (the tests say why they skip otherwise)
	if command -v npm > /dev/null; then npm ci --prefix tests/live/client --no-audit \
		--no-fund --loglevel=error; fi
	cd / && $(abspath $(PY)) -c "import bearing_sim_ros" && test -x $(abspath $(VENV))/bin/bearing-sim
	$(VENV)/bin/bearing-sim warmup
	touch $(STAMP)

run: $(STAMP)
	mkdir -p bags
	$(VENV)/bin/bearing-sim run --params $(SCENARIO) --duration $(DURATION)

test: $(STAMP) lint colcon
	ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST $(PY) -m pytest -q --durations=15 tests

# the package as a ROS user builds it: colcon build + colcon test in a temporary workspace
# (a smoke subset of the tests there; the whole suite runs right after), and the installed
# bearing-sim runs
COLCON_WS ?= /tmp/bearing_sim_colcon_$(shell id -u)
colcon: $(STAMP)
	rm -rf $(COLCON_WS) && mkdir -p $(COLCON_WS)/src/bearing_sim_ros
	git ls-files -z | xargs -0 cp --parents -t $(COLCON_WS)/src/bearing_sim_ros
	cd $(COLCON_WS) && PATH=$(abspath $(VENV))/bin:$$PATH colcon build 2>&1 | tail -1
	cd $(COLCON_WS) && PATH=$(abspath $(VENV))/bin:$$PATH colcon test \
		--pytest-args tests/config tests/test_launch.py 2>&1 | tail -1
	cd $(COLCON_WS) && PATH=$(abspath $(VENV))/bin:$$PATH colcon test-result --all
	cd / && PYTHONPATH=$$(echo $(COLCON_WS)/install/bearing_sim_ros/lib/python3*/site-packages) \
		$(COLCON_WS)/install/bearing_sim_ros/lib/bearing_sim_ros/bearing-sim params > /dev/null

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
