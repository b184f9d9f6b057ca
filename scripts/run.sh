#!/usr/bin/env bash
# Installs what is needed, builds, and runs the default job (the paper's system).
# Extra arguments go to `gearrotor` (e.g. scripts/run.sh modes examples/friswell-5.9.1.yaml).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
exec ./build/gearrotor "$@"
