#!/usr/bin/env bash
# The whole test suite, what CI runs (.ci/run): the README's main command first (scripts/study.sh,
# which builds the FMUs for every platform and the wheel into $WINGROCK_DIST and writes results/;
# its exit status and the freshness of what it wrote are checked), then the script lint, the Rust
# workspace (format, lints, tests), valgrind, and the Python suite (FMPy, validators, other
# masters, the wheel in a fresh venv) against those FMUs. Installs what it needs first
# (scripts/setup.sh --tests).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS

# Each stage's name, with the seconds since the start.
stage() { echo "== [$((SECONDS - start)) s] $*"; }

scripts/setup.sh --tests
export WINGROCK_DIST="${WINGROCK_DIST:-$PWD/dist}"

stage "shellcheck (scripts/, .ci/)"
shellcheck -x scripts/*.sh .ci/run

stage "the main command: scripts/study.sh"
stamp=$(mktemp)
page=$(mktemp)
repro='' memcheck='' repro_log='' memcheck_log=''
# On any exit, a stage still running in the background stops with its children: each runs in a
# session of its own (setsid), whose process group is killed.
# shellcheck disable=SC2317 # (called by the trap)
cleanup() {
  local pid
  for pid in $repro $memcheck; do
    kill -- "-$pid" 2>/dev/null || true
  done
  rm -f "$stamp" "$page" "$repro_log" "$memcheck_log"
}
trap cleanup EXIT
cp docs/results.md "$page"
sleep 1 # file times have a resolution of a second or less: what study.sh writes is newer
scripts/study.sh
# The figures docs/results.md quotes are the block study.py writes: the committed block must be
# what this run wrote.
block() { sed -n '/BEGIN generated: python\/study.py/,/END generated/p' "$1"; }
if ! diff <(block "$page") <(block docs/results.md); then
  echo "docs/results.md: the generated block differs from this run's: commit the page study.sh wrote" >&2
  exit 1
fi
# Every result the study writes must come from this run. documentation_page.png is the
# documentation test's (tests/python/test_documentation.py), not the study's.
stale=$(find results -maxdepth 1 -type f ! -name documentation_page.png ! -newer "$stamp")
if [ -n "$stale" ]; then
  echo "scripts/study.sh exited 0 but did not rewrite:" >&2
  echo "$stale" >&2
  exit 1
fi
ls "$WINGROCK_DIST"/wingrock_fmu-*.whl >/dev/null

stage "Rust format"
cargo fmt --all --check
stage "the reproducible-archive test, in the background"
# The reproducible-archive test builds a copy of the checkout from scratch with an empty
# CARGO_HOME, mostly downloads and single-threaded steps: its binary runs beside the lints, the
# other tests and the Python stages (run directly, so that no cargo lock is held meanwhile), its
# output printed at the end. Its binary is built with --workspace, the features unified over the
# workspace as in the test build below, which so reuses every crate compiled here (built with
# `-p fmu-build` alone, fmu-build, fmi-layer, the models and a dozen dependencies were compiled a
# second time with other features).
repro_test=another_folder_and_cargo_home_give_the_same_archives
repro_bin=$(cargo test --workspace --release -q --test reproducible --no-run --message-format=json |
  python3 scripts/cargo_executable.py reproducible)
repro_log=$(mktemp)
setsid "$repro_bin" --exact "$repro_test" --nocapture > "$repro_log" 2>&1 &
repro=$!
stage "Rust lints"
cargo clippy --workspace --all-targets --release -q -- -D warnings
stage "Rust tests"
cargo test --workspace --release --no-fail-fast -- --skip "$repro_test"
# valgrind is single-threaded: it runs beside the Python stages, its output printed after them.
stage "valgrind memcheck (C master, FMU-state functions, logger re-entrancy), in the background"
memcheck_log=$(mktemp)
setsid scripts/memcheck.sh > "$memcheck_log" 2>&1 &
memcheck=$!
stage "Python types (mypy --strict over the package)"
.venv/bin/python -m mypy --strict python/wingrock_fmu
stage "Python tests"
set +e
# --dist worksteal: each worker starts on its half of the collection (the tests marked `long`
# first, tests/python/conftest.py) and takes the pending tests of the other when it runs out, so
# that neither is left alone with a long test at the end.
.venv/bin/python -m pytest tests/python -q -rs --durations=10 -n auto --dist worksteal
status=$?
wait "$memcheck"
memcheck_status=$?
wait "$repro"
repro_status=$?
set -e
stage "valgrind memcheck's output"
cat "$memcheck_log"
stage "the reproducible-archive test's output"
cat "$repro_log"
echo "test.sh: $((SECONDS - start)) s"
if [ "$memcheck_status" -ne 0 ]; then
  echo "valgrind memcheck failed ($memcheck_status)" >&2
  exit 1
fi
if [ "$repro_status" -ne 0 ]; then
  echo "the reproducible-archive test failed ($repro_status)" >&2
  exit 1
fi
if [ "$status" -eq 5 ]; then
  echo "pytest collected no tests: failing" >&2
  exit 1
fi
exit "$status"
