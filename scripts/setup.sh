#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine: the machine prerequisites
# (scripts/prereqs.py: C compiler, libclang, MinGW-w64, Rust cross targets, cargo-about; with --tests also
# Wine, qemu-user with the aarch64 C runtime, valgrind and Chromium), then a Python venv (.venv) with the pinned packages of
# tests/python/requirements.txt (FMPy, validators, zig and cargo-zigbuild for cross-linking, mypy)
# and this repository's package wingrock_fmu (pyproject.toml).
#   scripts/setup.sh [--tests]
set -euo pipefail
cd "$(dirname "$0")/.."

command -v python3 >/dev/null || { echo "setup: python3 (>= 3.11) is required" >&2; exit 1; }
python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
  || { echo "setup: Python >= 3.11 is required, found $(python3 --version)" >&2; exit 1; }
command -v cargo >/dev/null || { echo "setup: a Rust stable toolchain (cargo, rustup) is required" >&2; exit 1; }
python3 scripts/prereqs.py install "$@"

req=tests/python/requirements.txt
stamp=.venv/.requirements.sha256
want=$(sha256sum "$req" | cut -d' ' -f1)
if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: creating .venv with $req"
  python3 -m venv .venv
  .venv/bin/python -m pip install -q --disable-pip-version-check -r "$req"
  echo "$want" > "$stamp"
fi
# The Python package (python/wingrock_fmu), editable, as a user installs it; again if .venv has
# another checkout's.
.venv/bin/python -c 'import sys, wingrock_fmu; sys.exit(not wingrock_fmu.__file__.startswith(sys.argv[1]))' \
    "$PWD/python/" 2>/dev/null \
  || .venv/bin/python -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e .
.venv/bin/cargo-zigbuild --version >/dev/null || { echo "setup: .venv has no working cargo-zigbuild" >&2; exit 1; }
.venv/bin/python -m ziglang version >/dev/null || { echo "setup: .venv has no working zig (ziglang)" >&2; exit 1; }
