#!/usr/bin/env bash
# Continuation benchmark (not a test): time per pseudo-arclength step of the period-1 (mesh-period)
# orbit of the seed system on the coarse mesh (60 DOF, RK4 5e-6 s, monodromy by the variational
# equations), 3000 -> 4000 rpm. Each step is one Newton correction (a few monodromy flows) plus the
# Floquet multipliers. Results go to bench/results/<date>-<commit>-continue.txt with the machine and
# the load. Usage: bench/bench_continue.sh   (BUILD=dir to use an existing build tree)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build-bench}
if [ -z "${BUILD:-}" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
  cmake --build "$build" -j"$(nproc)" --target gearrotor-cli >/dev/null
fi
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo "-dirty" || true)
mkdir -p bench/results
out=bench/results/$(date -u +%Y%m%d-%H%M%S)-${commit}${dirty}-continue.txt
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{
  echo "# gearrotor continuation benchmark"
  echo "date:    $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit:  ${commit}${dirty}"
  echo "machine: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  echo "load:    $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at the start"
  echo
  echo "## examples/quick-review.yaml, speed 3000 -> 4000 rpm, period 1 (one mesh period), step 25 rpm, at most 40 points"
  start=$(date +%s.%N)
  OPENBLAS_NUM_THREADS=1 "./$build/gearrotor" continue examples/quick-review.yaml --param speed \
    --from 3000 --to 4000 --step 25 --max-points 40 --transient-revs 20 --no-switch \
    >"$tmp/out.txt" 2>"$tmp/err.txt"
  end=$(date +%s.%N)
  grep -E "corrector steps" "$tmp/err.txt"
  echo "wall (with the 20-revolution start and the first shooting): $(echo "$end - $start" | bc) s"
} | tee "$out"
echo "written: $out"
