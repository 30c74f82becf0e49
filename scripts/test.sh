#!/usr/bin/env bash
# Runs every test: the Rust unit and integration tests, the packaging of dist/ (the FMUs and the
# system files), the interface contract check on the contract's two FMUs (dist/*.fmu; the swap-in
# in dist/extra/ is no contract model, tests/python/test_swap.py checks its shared variables), and
# the Python tests that drive them with real importers. shared/ (contract, checker) lies beside the
# repository; FLEXARM_SHARED points elsewhere.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test

cargo test --workspace --locked
cargo run --release --locked -p packaging
export FLEXARM_SHARED="${FLEXARM_SHARED:-../shared}"
python3 "$FLEXARM_SHARED/tools/check_contract.py" dist/*.fmu
.venv/bin/python -m pytest tests/python
