#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine: libclang (bindgen, through
# fmi-sys) from Debian, and a Python venv in .venv with the importers of tests/python/requirements.txt.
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
