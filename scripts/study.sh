#!/usr/bin/env bash
# The main job: build both FMUs, co-simulate the paper's cases through them and write results/.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
cargo run --release -q -p fmu-build
cargo run --release -q --bin wingrock -- cases --out-dir results/rust
