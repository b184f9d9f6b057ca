#!/usr/bin/env bash
# Installs what is needed, builds with warnings as errors, checks formatting and runs every test.
# This is the test command of README.md; .ci/run calls exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGR_WERROR=ON
cmake --build build -j"$(nproc)"
bash scripts/check-format.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
