#!/usr/bin/env bash
# A quick study end to end under valgrind memcheck (about 4 minutes on 2 cores, so not part of the CI
# test command: ASan and UBSan run the whole suite there). Any invalid access, use of uninitialised
# memory or definite leak fails; tests/sanitizers/valgrind.supp holds third-party leaks only.
# Usage: scripts/valgrind.sh   (after a build in build/)
set -euo pipefail
cd "$(dirname "$0")/.."
vg_out=$(mktemp -d)
trap 'rm -rf "$vg_out"' EXIT
OPENBLAS_NUM_THREADS=1 valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
  --suppressions=tests/sanitizers/valgrind.supp build/gearrotor run tests/sanitizers/valgrind-smoke.yaml \
  -o "$vg_out" --jobs 1 >/dev/null
echo "valgrind: tests/sanitizers/valgrind-smoke.yaml ran clean under memcheck"
