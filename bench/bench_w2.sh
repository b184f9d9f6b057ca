#!/usr/bin/env bash
# W2 (issue 7): the paper's baseline bifurcation diagram, 2000-8000 rpm every 10 rpm (601 points),
# 200 transient + 100 recorded driver revolutions per point with continuation, the study's own solver
# and model (examples/paper-speed-sweep.yaml on its coarse mesh, 100 mm elements and 60 DOF, as W2 was
# defined: rk4 at 5e-6 s, reduction auto by default), 2 jobs.
# Long (tens of minutes on 2 cores). Extra arguments go to gearrotor sweep (e.g. --set ...).
# Usage: bench/bench_w2.sh [--jobs N] [ARGS...]
set -euo pipefail
cd "$(dirname "$0")/.."
# GR_BENCH_BUILD names another (already configured) build tree to measure instead of build-bench.
build=${GR_BENCH_BUILD:-build-bench}
[ "$build" = build-bench ] && cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target gearrotor-cli >/dev/null || [ -x "$build/gearrotor" ]
# The coarse mesh W2 has always measured (the example itself runs the fine model since W6).
coarse=(--set shafts.driver.element_length=100mm --set shafts.driven.element_length=100mm --set solver.step=5e-6)
exec bench/harness.sh w2 -- "./$build/gearrotor" sweep examples/paper-speed-sweep.yaml "${coarse[@]}" --param speed \
  --from 2000 --to 8000 --step 10 --transient-revs 200 --revs 100 --jobs 2 "$@" --out '{out}'
