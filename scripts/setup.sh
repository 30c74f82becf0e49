#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine: libclang (bindgen, through
# fmi-sys) from Debian, a Python venv in .venv with the importers of tests/python/requirements.txt
# (FMPy, libcosimpy, fmu-manipulation-toolbox), and the fmi-sim importer from crates.io into
# target/tools (cached: installed once per version).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! ls /usr/lib/llvm-*/lib/libclang*.so* >/dev/null 2>&1 && ! ldconfig -p 2>/dev/null | grep -q libclang; then
    echo "setup: installing libclang-dev (needed by bindgen)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libclang-dev >/dev/null
fi

stamp=.venv/.requirements
if [ ! -f "$stamp" ] || ! cmp -s tests/python/requirements.txt "$stamp"; then
    echo "setup: creating the Python venv in .venv"
    python3 -m venv .venv
    .venv/bin/pip install -q --upgrade pip
    .venv/bin/pip install -q -r tests/python/requirements.txt
    cp tests/python/requirements.txt "$stamp"
fi

# fmi-sim: the Rust `fmi` crate's simulator, an independent importer for the Python tests.
FMI_SIM_VERSION=0.7.0
if [ "$(cat target/tools/.fmi-sim-version 2>/dev/null)" != "$FMI_SIM_VERSION" ]; then
    echo "setup: installing fmi-sim $FMI_SIM_VERSION into target/tools"
    cargo install -q fmi-sim --version "$FMI_SIM_VERSION" --locked --root target/tools
    echo "$FMI_SIM_VERSION" > target/tools/.fmi-sim-version
fi
