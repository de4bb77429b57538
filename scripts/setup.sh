#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine: libclang (for fmi-sys's bindgen)
# and a Python venv (.venv) with the pinned packages of tests/python/requirements.txt.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! compgen -G "/usr/lib/llvm-*/lib/libclang.so*" >/dev/null && ! compgen -G "/usr/lib/*/libclang*.so*" >/dev/null; then
  echo "setup: installing libclang-dev (needed by fmi-sys)"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq libclang-dev >/dev/null
fi

req=tests/python/requirements.txt
stamp=.venv/.requirements.sha256
want=$(sha256sum "$req" | cut -d' ' -f1)
if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: creating .venv with $req"
  python3 -m venv .venv
  .venv/bin/python -m pip install -q --disable-pip-version-check -r "$req"
  echo "$want" > "$stamp"
fi
