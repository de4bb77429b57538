#!/usr/bin/env bash
# The main job: build both FMUs (linux64, win64, darwin64 in each archive), co-simulate the paper's study through them (FMPy) and write results/
# (figures and summary.md; per-run CSVs in results/csv/). FMUs go to $WINGROCK_DIST (default dist/).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS

scripts/setup.sh
export WINGROCK_DIST="${WINGROCK_DIST:-$PWD/dist}"
cargo run --release -q -p fmu-build -- --dist "$WINGROCK_DIST"
.venv/bin/python python/study.py
.venv/bin/python python/linearization.py
.venv/bin/python python/robustness.py --run
echo "study.sh: done in $((SECONDS - start)) s (setup, FMU build, study)"
