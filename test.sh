#!/usr/bin/env bash
# The project's one test command: the Rust tests, then the Python package's tests.
#   ./test.sh            everything
#   ./test.sh --python   the Python tests only (builds the package into target/python-env)
set -euo pipefail
cd "$(dirname "$0")"
if [ "${1:-}" != "--python" ]; then
  echo "== cargo test --workspace"
  cargo test --workspace
fi
echo "== Python: build and install lstar into target/python-env"
# The CLI binary is what the Python results are compared with; cargo test built it already.
cargo build -q -p lstar-cli
PY="$(scripts/python-env.sh | tail -n 1)"
echo "== pytest crates/lstar-py/tests"
cd crates/lstar-py
"$PY" -m pytest tests -q -p no:cacheprovider
