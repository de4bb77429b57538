#!/usr/bin/env bash
# The main job: build both FMUs (every platform in each archive; `--native`: this machine's only,
# quicker) and the wheel that carries them (scripts/wheel.py), co-simulate the paper's study through them (FMPy), the step x ordering
# map of the Rust loop, and write results/ (figures as PNG and PDF, summary.md; per-run CSVs in
# results/csv/). FMUs go to $WINGROCK_DIST (default dist/).
#   scripts/study.sh [--native]
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS

scripts/setup.sh
export WINGROCK_DIST="${WINGROCK_DIST:-$PWD/dist}"
cargo run --release -q -p fmu-build -- "$@" --dist "$WINGROCK_DIST"
# The archives for users without Rust: the Python package with them inside.
.venv/bin/python scripts/wheel.py "$WINGROCK_DIST"
.venv/bin/python python/linearization.py
.venv/bin/python python/robustness.py --run
# The communication step x ordering map of the small and large start (Rust sweep, FMU semantics).
steps=step=1e-3,2e-3,3e-3,4e-3,5e-3,6e-3,7e-3,8e-3,9e-3,1e-2
while read -r name phi0 p0; do
    cargo run --release -q -p wingrock-cli -- sweep --set phi0="$phi0" --set p0="$p0" --grid alpha=15,21.5,25 \
        --grid "$steps" --grid ordering=gauss-seidel,jacobi --out "results/step_map_$name.csv"
done <<'CASES'
small 0.2 0.05
large 1.8 1
CASES
.venv/bin/python python/step_map.py results/step_map_small.csv results/step_map_large.csv --out results/step_map
# Last: its summary lists every figure the steps above wrote.
.venv/bin/python python/study.py
echo "study.sh: done in $((SECONDS - start)) s (setup, FMU build, wheel, study)"
