# pose_tools: `make demo` runs the main job, `make test` runs everything.
# Every target that starts rclpy goes through scripts/ros_env.sh, which (like the exports below)
# confines DDS discovery to this machine.
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export ROS_DOMAIN_ID ?= 61

RUN := scripts/ros_env.sh
PY := $(RUN) .venv/bin/python

.PHONY: setup build test test-core lint demo bench clean

setup:
	@scripts/setup.sh

build: setup

test: setup
	POSE_TOOLS_FORBID_SKIPS=1 $(PY) -m pytest -q -ra $(PYTEST_ARGS)

test-core: setup
	$(PY) -m pytest -q -ra test/core

lint: setup
	$(PY) -m pytest -q test/lint

demo: setup
	$(PY) scripts/demo.py

# A report, never a pass/fail test: writes bench/RESULTS.md (and PNG plots in bench/).
bench: setup
	ROS_DOMAIN_ID=62 $(PY) bench/bench_core.py
	ROS_DOMAIN_ID=62 $(PY) bench/bench_nodes.py
	$(PY) bench/report.py

clean:
	rm -rf build install log
