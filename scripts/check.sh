#!/usr/bin/env bash
# Every check of arcbiped, in one place: the README's test command and what .ci/run calls.
# Run it inside an activated virtualenv (see README.md); it installs the package from source.
set -euo pipefail
cd "$(dirname "$0")/.."

if python -c 'import sys; sys.exit(sys.prefix != sys.base_prefix)'; then
    echo "scripts/check.sh: activate a virtualenv first (python -m venv .venv && . .venv/bin/activate)" >&2
    exit 2
fi

step() { printf '\n==> %s\n' "$*"; }

step "install arcbiped with its test extra (builds the Rust extension)"
python -m pip install ".[test]"

# pyo3's build script must find the same interpreter under cargo clippy as maturin used.
PYO3_PYTHON="$(python -c 'import sys; print(sys.executable)')"
export PYO3_PYTHON

step "cargo test (workspace default members)"
cargo test
step "cargo fmt --check"
cargo fmt --all --check
step "cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
step "ruff"
ruff check .
ruff format --check .
step "mypy (strict)"
mypy python/arcbiped
step "stubtest"
python -m mypy.stubtest arcbiped._native --allowlist .mypy-stubtest-allowlist
step "pytest"
python -m pytest
