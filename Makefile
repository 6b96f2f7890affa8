# pose_tools: `make demo` runs the main job, `make test` runs everything.
# Every target that starts rclpy goes through scripts/ros_env.sh, which (like the exports below)
# confines DDS discovery to this machine.
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export ROS_DOMAIN_ID ?= 61

RUN := scripts/ros_env.sh
PY := $(RUN) .venv/bin/python

.PHONY: setup build test test-core test-core-ubuntu lint demo bench fuzz clean

setup:
	@scripts/setup.sh

build: setup

test: setup
	POSE_TOOLS_FORBID_SKIPS=1 $(PY) -m pytest -q -ra $(PYTEST_ARGS)

test-core: setup
	$(PY) -m pytest -q -ra test/core

# test/core again with Ubuntu 24.04's Python 3.12, numpy 1.26.4, scipy 1.11.4 and OpenCV 4.6.0
# (requirements/ubuntu-24.04.txt) in a second virtualenv, build/venv-ubuntu-24.04; no ROS.
test-core-ubuntu:
	scripts/test_core_ubuntu.sh test/core $(PYTEST_ARGS)

lint: setup
	$(PY) -m pytest -q test/lint

demo: setup
	$(PY) scripts/demo.py

# A report, never a pass/fail test: writes bench/RESULTS.md (and PNG plots in bench/).
# BENCH_BASELINE is the "before" of bench/results/before_after.md: the tree before issue #23
# simplified the core (f273829). One run of its core benchmark, then one of this tree's; the
# comparison is row by row, each ratio against its peer of the same run.
BENCH_BASELINE ?= f273829
bench: setup
	ROS_DOMAIN_ID=62 scripts/bench_baseline.sh $(BENCH_BASELINE) build/bench-baseline \
	  > build/bench-baseline.log
	ROS_DOMAIN_ID=62 $(PY) bench/bench_core.py
	$(PY) bench/compare.py --label $(BENCH_BASELINE) --before build/bench-baseline/core.md \
		--after bench/results/core.md > bench/results/before_after.md
	ROS_DOMAIN_ID=62 $(PY) bench/bench_nodes.py
	$(PY) bench/bench_ik.py
	ROS_DOMAIN_ID=62 $(PY) bench/bench_ik_protocol.py
	ROS_DOMAIN_ID=62 $(PY) bench/bench_hand_eye.py
	$(PY) bench/report.py

# A report, never a pass/fail test (issue #11): fuzzes every service, subscribed topic and
# parameter of the four executables with FUZZ_COUNT inputs each (default 10,000; seed
# FUZZ_SEED, random and printed when unset) and writes bench/results/fuzz.md, then
# bench/RESULTS.md. Exits 0 with failures too; its last line names the failure total.
fuzz: setup
	ROS_DOMAIN_ID=64 $(PY) bench/fuzz.py
	$(PY) bench/report.py

clean:
	rm -rf build install log
