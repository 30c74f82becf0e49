#!/usr/bin/env bash
# Installs what is missing on a fresh machine. Two levels:
#   setup.sh build   libclang (bindgen, through fmi-sys, needs it to read the FMI headers),
#                    from Debian's libclang-dev; cargo fetches the crates itself.
#   setup.sh test    the above, a Python venv in .venv with the importers of
#                    tests/python/requirements.txt (FMPy, libcosimpy, fmu-manipulation-toolbox,
#                    pytest, maturin, pandas, Dask), the package flexarm built from python/,
#                    and the fmi-sim importer from the Rust package registry into $FLEXARM_TOOLS
#                    (default ~/.cache/flexarm-tools, outside the clone, so a fresh clone on the
#                    same machine reuses it; installed once per version).
set -euo pipefail
cd "$(dirname "$0")/.."
level="${1:-build}"
source scripts/lib/libclang.sh

if ! has_libclang; then
    echo "setup: installing libclang-dev (bindgen needs libclang and clang's headers)"
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq libclang-dev >/dev/null
    has_libclang || { echo "setup: libclang still not found after installing libclang-dev" >&2; exit 1; }
fi
[ "$level" = test ] || exit 0

stamp=.venv/.requirements
if [ ! -f "$stamp" ] || ! cmp -s tests/python/requirements.txt "$stamp"; then
    echo "setup: creating the Python venv in .venv"
    python3 -m venv .venv
    .venv/bin/pip install -q --upgrade pip
    .venv/bin/pip install -q -r tests/python/requirements.txt
    cp tests/python/requirements.txt "$stamp"
fi
# The Python package flexarm (python/), rebuilt every time: cargo's incremental build makes an
# unchanged one cheap, and a changed Rust source is never left stale in the venv.
echo "setup: installing the Python package flexarm (python/) into .venv"
# maturin, the build backend, is called by name: the venv's bin/ goes first on PATH.
PATH="$PWD/.venv/bin:$PATH" .venv/bin/pip install -q --no-build-isolation ./python

# fmi-sim: the Rust `fmi` crate's simulator, an independent importer for the Python tests.
FMI_SIM_VERSION=0.7.0
tools="${FLEXARM_TOOLS:-$HOME/.cache/flexarm-tools}"
if [ "$(cat "$tools/.fmi-sim-version" 2>/dev/null)" != "$FMI_SIM_VERSION" ]; then
    echo "setup: installing fmi-sim $FMI_SIM_VERSION into $tools"
    cargo install -q fmi-sim --version "$FMI_SIM_VERSION" --locked --root "$tools"
    echo "$FMI_SIM_VERSION" > "$tools/.fmi-sim-version"
fi
