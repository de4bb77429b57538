#!/usr/bin/env bash
# Valgrind memcheck (issue 9) of the shipped libraries driven from C, and of the logger
# re-entrancy test: the C master's closed loop (fmu-build/tests/c/closed_loop.c), the plant as Model
# Exchange (fmu-build/tests/c/model_exchange.c), the FMU-state functions (fmu-build/tests/c/fmu_state_memcheck.c),
# foreign and freed instance pointers, ending with both libraries unloaded
# (fmu-build/tests/c/foreign_instances.c), and fmi-layer's tests/layer/hardening.rs. Fails on any memcheck
# error or definitely lost byte. Skipped (exit 0) when valgrind is not installed.
# usage: scripts/memcheck.sh   (honours CARGO_TARGET_DIR and CC)
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v valgrind >/dev/null; then
    echo "memcheck: valgrind not installed, skipped"
    exit 0
fi
target="${CARGO_TARGET_DIR:-$PWD/target}"
out="$target/memcheck"
mkdir -p "$out/resources"
vg=(valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite --show-leak-kinds=definite)

echo "== memcheck: build the libraries and the C programs"
cargo build --release -q -p wingrock-plant-fmu -p wingrock-controller-fmu
headers=$(cargo metadata --format-version 1 | python3 -c '
import json, os, sys
pkg = next(p for p in json.load(sys.stdin)["packages"] if p["name"] == "fmi-sys")
print(os.path.join(os.path.dirname(pkg["manifest_path"]), "fmi-standard2", "headers"))')
for prog in closed_loop model_exchange fmu_state_memcheck foreign_instances; do
    "${CC:-cc}" -std=c99 -pedantic -Wall -Wextra -Werror -O1 -g -I "$headers" \
        "fmu-build/tests/c/$prog.c" -o "$out/$prog" -ldl -lm -pthread
done
guid() { sed -n 's/.* guid="\([^"]*\)".*/\1/p' "modelDescription/$1.xml" | head -1; }
# The plant's NX, PHI_INDEX, P_INDEX for fmu-build/tests/c/model_exchange.c: the state vector's length and
# where phi and p are in it (the order of ModelStructure/Derivatives).
states() { python3 -c '
import sys, xml.etree.ElementTree as ET
md = ET.parse(sys.argv[1]).getroot()
v = md.find("ModelVariables").findall("ScalarVariable")
names = [v[int(v[int(u.get("index")) - 1].find("Real").get("derivative")) - 1].get("name")
         for u in md.find("ModelStructure/Derivatives")]
print(len(names), names.index("phi"), names.index("p"))' "modelDescription/$1.xml"; }
plant="$target/release/libwingrock_plant_fmu.so"
ctrl="$target/release/libwingrock_controller_fmu.so"
res="file://$out/resources"

echo "== memcheck: C master, closed loop"
"${vg[@]}" "$out/closed_loop" "$plant" "$(guid WingRockPlant)" "$res" "$ctrl" "$(guid WingRockController)" "$res" >/dev/null
echo "== memcheck: C master, plant as Model Exchange"
read -r nx i_phi i_p < <(states WingRockPlant)
"${vg[@]}" "$out/model_exchange" "$plant" "$(guid WingRockPlant)" "$res" "$nx" "$i_phi" "$i_p" >/dev/null 2>"$out/model_exchange.log" ||
    { cat "$out/model_exchange.log" >&2; exit 1; }
echo "== memcheck: FMU-state functions"
"${vg[@]}" "$out/fmu_state_memcheck" "$plant" "$(guid WingRockPlant)" "$ctrl" "$(guid WingRockController)"
echo "== memcheck: foreign and freed instances, libraries unloaded"
"${vg[@]}" "$out/foreign_instances" "$plant" "$(guid WingRockPlant)" "$res" "$ctrl" "$(guid WingRockController)" "$res" 500 \
    >/dev/null
echo "== memcheck: logger re-entrancy (fmi-layer tests/layer/hardening.rs)"
# --workspace: the features unified over the workspace, as scripts/test.sh's `cargo test --workspace`
# built the binary already (with `-p fmi-layer` alone, fmi-layer and its dependencies were compiled
# again with other features).
layer=$(cargo test --release -q --workspace --test layer --no-run --message-format=json 2>/dev/null |
  python3 scripts/cargo_executable.py layer)
"${vg[@]}" "$layer" hardening:: --test-threads=1 -q
echo "memcheck: 0 errors, 0 bytes definitely lost"
