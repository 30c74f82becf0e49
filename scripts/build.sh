#!/usr/bin/env bash
# Builds both FMUs into dist/ (installing libclang first on a fresh machine).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo run --release --locked -p packaging
