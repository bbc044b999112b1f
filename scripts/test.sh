#!/usr/bin/env bash
# Install tirefe (release build of the Rust extension) into .venv and run every test:
# the Rust unit tests (cargo test) and the Python suite (pytest) against the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet '.[test]'
cargo test --quiet
# pytest exits non-zero (5) when it collects nothing, so an empty run fails here too.
.venv/bin/python -m pytest -q
