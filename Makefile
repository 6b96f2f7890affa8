# pose_tools: `make demo` runs the main job, `make test` runs everything.
# Every target that starts rclpy goes through scripts/ros_env.sh, which (like the exports below)
# confines DDS discovery to this machine.
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export ROS_DOMAIN_ID ?= 61

RUN := scripts/ros_env.sh
PY := $(RUN) .venv/bin/python

.PHONY: setup build test test-core lint demo bench fuzz clean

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
# BENCH_BASELINE is the "before" of bench/results/before_after.md: the core as it was before
# issue #10 reshaped it. Before and after run alternately, three times each, so both meet the
# same machine states; the comparison takes each side's median run of every row.
BENCH_BASELINE ?= 7043305
bench: setup
	for run in 1 2 3; do \
	  ROS_DOMAIN_ID=62 scripts/bench_baseline.sh $(BENCH_BASELINE) build/bench-baseline/$$run \
	    > build/bench-baseline-$$run.log || exit 1; \
	  if [ $$run = 3 ]; then out=; else out="--out build/bench-after/$$run"; fi; \
	  ROS_DOMAIN_ID=62 $(PY) bench/bench_core.py $$out || exit 1; \
	done
	$(PY) bench/compare.py --label $(BENCH_BASELINE) \
		--before build/bench-baseline/1/core.md build/bench-baseline/2/core.md \
		build/bench-baseline/3/core.md \
		--after build/bench-after/1/core.md build/bench-after/2/core.md bench/results/core.md \
		> bench/results/before_after.md
	ROS_DOMAIN_ID=62 $(PY) bench/bench_nodes.py
	$(PY) bench/bench_ik.py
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
