#!/usr/bin/env bash
# Per-step cost of the FMUs against the monolithic Rust loop: prints one Markdown table.
#
#     scripts/bench.sh
#
# Builds the two cdylibs and (for the FMPy row) packs them with `fmu-build --native` into a
# temporary folder, times the FMPy-driven closed loop (python/wingrock_cosim.py, the large case,
# 20 s at 1 ms, CPU time of the process, median of 5), then runs the cargo bench
# (fmus/models/benches/per_step.rs), which measures every other row side by side in one run and
# adds the FMPy row. Without .venv (scripts/setup.sh) the FMPy row is left out.
# Uses $CARGO_TARGET_DIR if set (else target/).
set -euo pipefail
cd "$(dirname "$0")/.."

target=${CARGO_TARGET_DIR:-target}
cargo build --quiet --release -p wingrock-plant-fmu -p wingrock-controller-fmu

fmpy_ns=
if .venv/bin/python -c "import fmpy" 2>/dev/null; then
  dist=$(mktemp -d)
  trap 'rm -rf "$dist"' EXIT
  cargo run --quiet --release -p fmu-build -- --native --dist "$dist" >"$dist/build.log" 2>&1 || { cat "$dist/build.log"; exit 1; }
  fmpy_ns=$(.venv/bin/python - "$dist" <<'EOF'
import statistics, sys, time
sys.path.insert(0, "python")
from wingrock_cosim import ClosedLoop, step_sizes

dist = sys.argv[1]
steps = step_sizes(1e-3, 20.0)
runs = []
for _ in range(5):
    with ClosedLoop(f"{dist}/WingRockPlant.fmu", f"{dist}/WingRockController.fmu",
                    plant={"alpha": 25, "phi0": 1.8, "p0": 1.0}, controller={"algorithm": "mfsmc"}) as loop:
        start = time.process_time()
        loop.run(steps)
        runs.append((time.process_time() - start) / len(steps) * 1e9)
print(f"{statistics.median(runs):.0f}")
EOF
)
fi

model=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
echo "Machine: ${model:-unknown CPU}, $(nproc) cores; $(rustc --version | cut -d' ' -f1-2)."
echo
WINGROCK_FMPY_NS=$fmpy_ns CARGO_TARGET_DIR=$target cargo bench --quiet -p wingrock-fmus --bench per_step
if [ -z "$fmpy_ns" ]; then
  echo
  echo "(FMPy row left out: no .venv with FMPy; run scripts/setup.sh)"
fi
