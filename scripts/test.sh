#!/usr/bin/env bash
# Runs every test: the Rust unit and integration tests, the packaging of dist/*.fmu, the interface
# contract check on every packaged FMU, and the Python tests that drive them with real importers.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

cargo test --workspace --locked
cargo run --release --locked -p packaging
python3 ../shared/tools/check_contract.py dist/*.fmu
.venv/bin/python -m pytest tests/python
