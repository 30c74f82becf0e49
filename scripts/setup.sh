#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine: libclang (bindgen, through
# fmi-sys) from Debian, a Python venv in .venv with the importers of tests/python/requirements.txt
# (FMPy, libcosimpy, fmu-manipulation-toolbox), and the fmi-sim importer from crates.io into
# $FLEXARM_TOOLS (default ~/.cache/flexarm-tools, outside the clone so that a fresh clone on the
# same machine reuses it; installed once per version: the first build takes about 12 minutes).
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
tools="${FLEXARM_TOOLS:-$HOME/.cache/flexarm-tools}"
if [ "$(cat "$tools/.fmi-sim-version" 2>/dev/null)" != "$FMI_SIM_VERSION" ]; then
    echo "setup: installing fmi-sim $FMI_SIM_VERSION into $tools"
    cargo install -q fmi-sim --version "$FMI_SIM_VERSION" --locked --root "$tools"
    echo "$FMI_SIM_VERSION" > "$tools/.fmi-sim-version"
fi
