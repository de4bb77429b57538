#!/usr/bin/env bash
# Per-step cost of the FMUs against the monolithic Rust loop: prints one Markdown table.
#
#     scripts/bench.sh                  # this tree
#     scripts/bench.sh --against REV    # REV (e.g. a commit before a change) and this tree, side by side
#
# Builds the two cdylibs and (for the FMPy row) packs them with `fmu-build --native` into a
# temporary folder, times the FMPy-driven closed loop (python/wingrock_fmu's loop through FMPy's
# FMU2Slave methods, `ClosedLoop.run(reference=True)`, the large case, 20 s at 1 ms, CPU and wall
# time of the process, medians of 5), then runs the cargo bench
# (fmus/models/benches/per_step.rs), which measures every other row side by side in one run and
# adds the FMPy row. Without .venv (scripts/setup.sh) the FMPy row is left out.
#
# --against REV: REV's sources are exported to $CARGO_TARGET_DIR/against-REV/src and measured
# with this tree's bench (same rows, same method; built in $CARGO_TARGET_DIR/against-REV/target);
# the two trees then run in turn, 3 times each, and the table gives the median of each figure
# for both.
#
# Then (with .venv) scripts/bench_loops.py adds three tables, each pair measured side by side in
# rounds that run every row of every tree in turn (medians; about 3 minutes for one tree): the
# Python package's loop (`ClosedLoop.run`, and its reference=True path) against a plain FMPy loop,
# FMI 2.0 and 3.0; the Rust sweep (`wingrock sweep`) over the README's grid on 1 and 2 threads,
# its CPU time per case against the monolithic loop's per 20-s case (the bench's figure); the
# Dask sweep on 1 and 2 workers. With --against REV, REV's package, FMUs and `wingrock` are
# measured the same way, in the same rounds.
# With valgrind, a table of instructions per step of the three closed loops (callgrind), for
# both trees with --against: counts, not times, so they compare trees on a loaded machine.
# Uses $CARGO_TARGET_DIR if set (else target/).
set -euo pipefail
cd "$(dirname "$0")/.."
here=$PWD
target=$(realpath -m "${CARGO_TARGET_DIR:-target}")
against=
if [ "${1:-}" = "--against" ]; then
  against=${2:?usage: scripts/bench.sh [--against REV]}
fi
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# build TREE TARGET: the cdylibs, the bench, and (with FMPy) the native FMUs in $scratch/<name>.
build() {
  (cd "$1" && CARGO_TARGET_DIR=$2 cargo build --quiet --release -p wingrock-plant-fmu -p wingrock-controller-fmu \
      -p wingrock-cli &&
    CARGO_TARGET_DIR=$2 cargo bench --quiet --no-run -p wingrock-fmus --bench per_step)
  if [ -n "$fmpy" ]; then
    mkdir -p "$scratch/$3"
    (cd "$1" && CARGO_TARGET_DIR=$2 cargo run --quiet --release -p fmu-build -- --native --dist "$scratch/$3" \
      >"$scratch/$3.log" 2>&1) || { cat "$scratch/$3.log"; exit 1; }
  fi
}

# fmpy_ns DIST: ns per step of the FMPy-driven closed loop on the FMUs in DIST: "CPU WALL".
fmpy_ns() {
  "$here/.venv/bin/python" - "$1" <<'EOF'
import statistics, sys, time
sys.path.insert(0, "python")  # the package from this tree, installed or not
from wingrock_fmu import ClosedLoop, step_sizes

dist = sys.argv[1]
steps = step_sizes(1e-3, 20.0)
cpu, wall = [], []
for _ in range(5):
    with ClosedLoop(f"{dist}/WingRockPlant.fmu", f"{dist}/WingRockController.fmu",
                    plant={"alpha": 25, "phi0": 1.8, "p0": 1.0}, controller={"algorithm": "mfsmc"}) as loop:
        start, start_wall = time.process_time(), time.perf_counter()
        loop.run(steps, reference=True)  # FMPy's FMU2Slave methods, as the row says
        cpu.append((time.process_time() - start) / len(steps) * 1e9)
        wall.append((time.perf_counter() - start_wall) / len(steps) * 1e9)
print(f"{statistics.median(cpu):.0f} {statistics.median(wall):.0f}")
EOF
}

# bench TREE TARGET FMPY_NS: the bench's table.
bench() {
  (cd "$1" && WINGROCK_FMPY_NS=$3 CARGO_TARGET_DIR=$2 cargo bench --quiet -p wingrock-fmus --bench per_step)
}

# instructions TREE TARGET: instructions per 1 ms step of each closed loop, "core layer abi" (the
# monolithic loop, the layer's Rust API, the C ABI), counted by callgrind: a run of two loops of
# 20,000 steps minus a run of one, so the setup cancels. Unlike the times, the counts do not
# depend on the machine's load.
instructions() {
  local bin loop n counts=()
  bin=$(cd "$1" && CARGO_TARGET_DIR=$2 cargo bench --quiet --no-run -p wingrock-fmus --bench per_step \
    --message-format=json | python3 "$here/scripts/cargo_executable.py" per_step)
  for loop in core layer abi; do
    for n in 1 2; do
      (cd "$1/fmus/models" && CARGO_TARGET_DIR=$2 WINGROCK_PROFILE=$loop:$n valgrind --tool=callgrind \
        --callgrind-out-file="$scratch/callgrind.$loop.$n" "$bin" >/dev/null 2>&1)
    done
    counts+=("$(python3 - "$scratch/callgrind.$loop" <<'EOF'
import sys
def total(path):
    return next(int(line.split()[1]) for line in open(path) if line.startswith("summary:"))
print(round((total(sys.argv[1] + ".2") - total(sys.argv[1] + ".1")) / 20000))
EOF
)")
  done
  echo "${counts[*]}"
}

# instructions_table LABEL COUNTS [LABEL COUNTS]: the table of what `instructions` counted.
instructions_table() {
  python3 - "$@" <<'EOF'
import sys
sides = [(sys.argv[k], [int(x) for x in sys.argv[k + 1].split()]) for k in range(1, len(sys.argv), 2)]
print("Instructions per 1 ms step of the closed loop (callgrind: two loops of 20,000 steps minus one).")
print()
print("| closed loop | " + " | ".join(f"{label} | ratio" for label, _ in sides) + " |")
print("|---|" + "---:|---:|" * len(sides))
rows = ["monolithic Rust (`wingrock::sim`)", "layer's Rust `Instance` API", "C ABI of both cdylibs (Gauss–Seidel)"]
for k, row in enumerate(rows):
    print(f"| {row} | " + " | ".join(f"{c[k]} | {c[k] / c[0]:.2f}x" for _, c in sides) + " |")
EOF
}

fmpy=
if .venv/bin/python -c "import fmpy" 2>/dev/null; then fmpy=1; fi
callgrind=
if command -v valgrind >/dev/null; then callgrind=1; fi
build "$here" "$target" after

model=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
echo "Machine: ${model:-unknown CPU}, $(nproc) cores; $(rustc --version | cut -d' ' -f1-2)."
echo

if [ -z "$against" ]; then
  bench "$here" "$target" "$([ -n "$fmpy" ] && fmpy_ns "$scratch/after")" | tee "$scratch/after.1"
  loop_sides=(--side now "$here" "$scratch/after" "$target/release/wingrock" "$scratch/after.1")
  if [ -n "$callgrind" ]; then
    echo
    instructions_table now "$(instructions "$here" "$target")"
  fi
else
  # One folder per revision, kept for the next run: the build (which records its source path)
  # is then reused, and a checkout's old file times can never pass for a fresh build.
  rev=$(git rev-parse --short "$against^{commit}")
  base="$target/against-$rev/src"
  rm -rf "$base"
  mkdir -p "$base"
  git archive "$rev" | tar -x -C "$base"
  # This tree's bench measures REV's code; its dev-dependency and the lock file come along.
  cp fmus/models/benches/per_step.rs "$base/fmus/models/benches/per_step.rs"
  cp Cargo.lock "$base/Cargo.lock"
  grep -q '^libloading' "$base/fmus/models/Cargo.toml" ||
    sed -i 's/^\[\[bench\]\]/[dev-dependencies]\nlibloading = "0.8"\n\n[[bench]]/' "$base/fmus/models/Cargo.toml"
  # So does the shared test support (its counting allocator), if REV predates it.
  if [ ! -d "$base/fmi-layer-testing" ]; then
    cp -r fmi-layer-testing "$base/fmi-layer-testing"
    sed -i 's|^\[dev-dependencies\]|[dev-dependencies]\nfmi-layer-testing = { path = "../../fmi-layer-testing" }|' "$base/fmus/models/Cargo.toml"
  fi
  build "$base" "$target/against-$rev/target" before
  for k in 1 2 3; do
    bench "$base" "$target/against-$rev/target" "$([ -n "$fmpy" ] && fmpy_ns "$scratch/before")" >"$scratch/before.$k"
    bench "$here" "$target" "$([ -n "$fmpy" ] && fmpy_ns "$scratch/after")" >"$scratch/after.$k"
  done
  python3 - "$scratch" "$against" <<'EOF'
import re, statistics, sys
scratch, rev = sys.argv[1], sys.argv[2]

def rows(path):
    out = {}
    for line in open(path):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and re.match(r"^\d", cells[1]):
            num = lambda s: float(s) if re.match(r"^[\d.]+$", s) else None
            out[cells[0]] = (num(cells[1]), num(cells[2]), cells[3])
    return out

runs = {w: [rows(f"{scratch}/{w}.{k}") for k in (1, 2, 3)] for w in ("before", "after")}
header = open(f"{scratch}/after.1").read().split("\n\n")[0]
print(header.replace("median of 9 rounds in which every row runs in turn.",
                     "median of 9 rounds in which every row runs in turn;\nthen the median of 3 such runs of each tree, "
                     "the trees taken in turn."))
print()
print(f"| per 1 ms step | monolithic, {rev} | through the FMUs, {rev} | ratio | monolithic, now | through the FMUs, now | ratio |")
print("|---|---:|---:|---:|---:|---:|---:|")
med = lambda xs: statistics.median(xs) if xs and None not in xs else None
fmt = lambda x: "—" if x is None else f"{x:.0f}"
def figure(w, label, k):
    found = [r[label][k] for r in runs[w] if label in r]
    return med(found) if found else None

m2 = next(l for l in runs["after"][0] if l.startswith("controller alone, m = 2"))
abi = next(l for l in runs["after"][0] if "C ABI of both" in l)
for label in runs["after"][0]:
    cols = []
    for w in ("before", "after"):
        mono, fmu = figure(w, label, 0), figure(w, label, 1)
        if label.startswith("controller alone"):
            ratio = f"{mono / figure(w, m2, 0):.2f}x m = 2" if mono else "—"
        elif "FMPy" in label:
            a = figure(w, abi, 1)
            ratio = f"{fmu / mono:.0f}x; {100 * a / fmu:.0f} % inside our FMUs" if mono and fmu and a else "—"
            walls = [float(x) for r in runs[w] if label in r for x in re.findall(r"wall (\d+) ns", r[label][2])]
            if walls:
                ratio += f"; wall {statistics.median(walls):.0f} ns per step"
        elif "allocations" in label or mono is None or fmu is None:
            ratio = "—"
        else:
            ratio = f"{fmu / mono:.2f}x"
        cols += [fmt(mono), fmt(fmu), ratio]
    print(f"| {label} | " + " | ".join(cols) + " |")
EOF
  if [ -n "$callgrind" ]; then
    echo
    instructions_table "$against" "$(instructions "$base" "$target/against-$rev/target")" \
      now "$(instructions "$here" "$target")"
  fi
  loop_sides=(--side "$against" "$base" "$scratch/before" "$target/against-$rev/target/release/wingrock"
              "$scratch/before.1,$scratch/before.2,$scratch/before.3"
              --side now "$here" "$scratch/after" "$target/release/wingrock"
              "$scratch/after.1,$scratch/after.2,$scratch/after.3")
fi
if [ -n "$fmpy" ]; then
  echo
  .venv/bin/python scripts/bench_loops.py "${loop_sides[@]}"
fi
if [ -z "$fmpy" ]; then
  echo
  echo "(FMPy row and the loop and sweep tables left out: no .venv with FMPy; run scripts/setup.sh)"
fi
if [ -z "$callgrind" ]; then
  echo
  echo "(instruction counts left out: no valgrind; scripts/setup.sh --tests installs it)"
fi
