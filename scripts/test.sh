#!/usr/bin/env bash
# Runs every test: the quality gates (format, lints, docs), the Rust unit and integration tests,
# the packaging of dist/ (the FMUs and the system files, FMI 2.0 and under dist/fmi3/ FMI 3.0), the
# interface contract check of the contract's two FMUs in both versions (against docs/contract.json; the signal source ValveSchedule and the swap-in
# in dist/extra/ are no contract models, tests/python/test_swap.py checks the swap-in's shared
# variables), and the Python tests that drive them with real importers. Installs what it needs first (scripts/setup.sh test).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test

cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked
cargo test --workspace --locked --no-fail-fast
cargo run --release --locked -p packaging
cargo run --release --locked -p packaging --bin check-contract -- dist/*.fmu dist/fmi3/*.fmu
.venv/bin/python -m pytest tests/python
