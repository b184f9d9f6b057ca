#!/usr/bin/env bash
# Runs the benchmarks on a Release build and stores the output, with machine and commit, in
# bench/results/<date>-<commit>.txt. Usage: bench/run.sh [repeats]
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-20}
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
cmake --build build-bench -j"$(nproc)" --target bench_modal >/dev/null
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo "-dirty" || true)
mkdir -p bench/results
out=bench/results/$(date -u +%Y%m%d-%H%M%S)-${commit}${dirty}.txt
{
  echo "# gearrotor benchmark"
  echo "date:    $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit:  ${commit}${dirty}"
  echo "machine: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  echo "memory:  $(free -g | awk '/Mem:/ {print $2}') GiB"
  echo "blas:    OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-unset}"
  echo
  for study in examples/seed-baseline.yaml examples/friswell-5.9.1.yaml; do
    echo "## bench_modal $study"
    /usr/bin/time -v ./build-bench/bench/bench_modal "$study" "$repeats" 2>/tmp/gr-bench-time.$$
    grep -E 'Maximum resident|Elapsed \(wall|User time|System time' /tmp/gr-bench-time.$$ | sed 's/^\s*/  /'
    echo
  done
} | tee "$out"
rm -f /tmp/gr-bench-time.$$
echo "stored in $out"
