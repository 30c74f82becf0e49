#!/usr/bin/env bash
# Builds both FMUs into dist/ (installing libclang first on a fresh machine), then runs the
# paper's experiment (scenarios/paper.toml) through the packaged FMUs with the co-simulation
# master: dist/flexarm.csv and the four figures dist/flexarm_fig{6,7,8,9}_*.png. Each system
# file's diagram, drawn from its own geometry, beside it (dist/<System>.svg).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh build
cargo run --release --locked -p packaging
cargo run --release --locked -p packaging --bin diagram -- dist dist/*.ssp dist/extra/*.ssp
cargo run --release --locked -p cosim --bin flexarm-cosim -- run scenarios/paper.toml \
    --actuator dist/PneumaticActuator.fmu --arm dist/FlexibleArm.fmu --out dist
