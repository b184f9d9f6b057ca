#!/usr/bin/env bash
# W3 (issue 7): the paper's method as the reference, beside the fast path, on a fixed subset of W2's
# speeds: 2000, 2850, ..., 7950 rpm (8 points, every 85th of W2's), 200 + 100 revolutions, 1 job
# each, one after the other in this run.
# On examples/paper-speed-sweep.yaml's coarse mesh (100 mm elements, 60 DOF), as W3 was defined.
#   reference: full FE model (solver.reduction none), dense operators, fixed-step RK4. The paper's
#              h = 1e-5 s is beyond this model's stability limit (8.5e-6 s: rk4 refuses it), so the
#              reference uses the study's 5e-6 s, the largest round step below the limit.
#              Every point integrates its transient (--method simulate): the paper's method.
#   fast:      the default path of the study (reduction auto, the study's solver, --method auto: periodic
#              orbits by shooting where they attract, simulation elsewhere).
# Both sweeps' data files are kept in bench/results/w3-data/{reference,fast} for bench/accuracy.sh.
# Usage: bench/bench_w3.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# GR_BENCH_BUILD names another (already configured) build tree to measure instead of build-bench.
build=${GR_BENCH_BUILD:-build-bench}
[ "$build" = build-bench ] && cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target gearrotor-cli >/dev/null || [ -x "$build/gearrotor" ]
# The coarse mesh W3 has always measured (the example itself runs the fine model since W6).
coarse=(--set shafts.driver.element_length=100mm --set shafts.driven.element_length=100mm --set solver.step=5e-6)
speeds=("${coarse[@]}" --param speed --from 2000 --to 7950 --step 850 --transient-revs 200 --revs 100 --jobs 1)
data=bench/results/w3-data
rm -rf "$data"
GR_BENCH_KEEP=$data/reference bench/harness.sh w3-reference -- "./$build/gearrotor" sweep \
  examples/paper-speed-sweep.yaml "${speeds[@]}" --set solver.reduction=none --solver rk4 --dt 5e-6 --method simulate --out '{out}'
GR_BENCH_KEEP=$data/fast bench/harness.sh w3-fast -- "./$build/gearrotor" sweep \
  examples/paper-speed-sweep.yaml "${speeds[@]}" "$@" --out '{out}'
ref=$(ls -t bench/results/*-w3-reference.txt | head -1)
fast=$(ls -t bench/results/*-w3-fast.txt | head -1)
bench/compare.sh "$ref" "$fast"
