#!/usr/bin/env bash
# Run the core benchmark of another revision (the "before" of bench/results/before_after.md).
# Usage: scripts/bench_baseline.sh REV OUTDIR. The revision's pose_tools and bench/ are
# extracted with git archive into OUTDIR/src (with test/data, its URDFs), so its bench_core.py
# imports its own core.
set -euo pipefail
rev=$1
out=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
rm -rf "$out/src"
mkdir -p "$out/src"
git -C "$here" archive "$rev" pose_tools bench test/data | tar -x -C "$out/src"
exec "$here/scripts/ros_env.sh" "$here/.venv/bin/python" "$out/src/bench/bench_core.py" \
  --out "$out"
