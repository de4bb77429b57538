#!/usr/bin/env bash
# The whole test suite: Rust (every crate of the workspace) and Python (FMPy, validators) against
# freshly built FMUs (every platform: linux64, win64, darwin64, and aarch64-linux for FMI 3.0, whose
# C client runs under qemu-user). Installs what it needs first
# (scripts/setup.sh --tests).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh --tests
export WINGROCK_DIST="${WINGROCK_DIST:-$PWD/dist}"
echo "== build the FMUs for every platform ($WINGROCK_DIST)"
cargo run --release -q -p fmu-build -- --dist "$WINGROCK_DIST"
echo "== Rust format and lints"
cargo fmt --all --check
cargo clippy --workspace --all-targets --release -q -- -D warnings
echo "== Rust tests"
cargo test --workspace --release
echo "== valgrind memcheck (C master, FMU-state functions, logger re-entrancy)"
scripts/memcheck.sh
echo "== Python types (mypy --strict over the package)"
.venv/bin/python -m mypy --strict python/wingrock_fmu
echo "== Python tests"
set +e
.venv/bin/python -m pytest tests/python -q -rs
status=$?
set -e
if [ "$status" -eq 5 ]; then
  echo "pytest collected no tests: failing" >&2
  exit 1
fi
exit "$status"
