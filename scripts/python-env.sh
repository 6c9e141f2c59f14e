#!/usr/bin/env bash
# Creates (or reuses) the Python test environment under target/python-env and installs the
# lstar package into it from crates/lstar-py. Prints the venv's python on the last line.
#
#   scripts/python-env.sh            # create/update the venv, build and install lstar
#   scripts/python-env.sh --deps     # only the venv and the test dependencies
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
VENV="${LSTAR_VENV:-$ROOT/target/python-env}"
PYTHON="${PYTHON:-python3}"

if [ ! -x "$VENV/bin/python" ]; then
  "$PYTHON" -m venv "$VENV"
fi
PY="$VENV/bin/python"
STAMP="$VENV/.deps-installed"
REQS="$ROOT/crates/lstar-py/requirements-test.txt"
if [ ! -f "$STAMP" ] || [ "$REQS" -nt "$STAMP" ]; then
  "$PY" -m pip install -q --upgrade pip >&2
  "$PY" -m pip install -q -r "$REQS" >&2
  touch "$STAMP"
fi
if [ "${1:-}" != "--deps" ]; then
  # maturin from the venv (no build isolation: nothing is downloaded again), and a target
  # directory that persists under target/, so a rebuild only compiles what changed.
  PATH="$VENV/bin:$PATH" CARGO_TARGET_DIR="$ROOT/target/python" "$PY" -m pip install -q --no-build-isolation \
    --force-reinstall --no-deps "$ROOT/crates/lstar-py" >&2
fi
echo "$PY"
