#!/usr/bin/env bash
# W8 (issue 18): the two slow cases of the real work, each fast path beside the paper's method
# (--method simulate: every transient integrated) in the same run, one after the other.
#   unbalance: one point of examples/paper-unbalance.yaml at 3000 rpm with 20 um on both gears (the
#              forcing repeats every 5 driver revolutions), 1 job, on the study's own model (the fine
#              mesh since W6: 25 mm elements, reduced to 74 coordinates, RK4 at 2.5e-6 s; the coarse
#              60-DOF mesh at 5e-6 s before). The fast path builds that orbit from the balanced one and
#              its unbalance response and checks it on its record (docs/sweeps.md).
#   te10:      the 10 um transmission-error variant of docs/paper-table3.md on the coarse mesh
#              (100 mm elements, 60 DOF, RK4 5e-6 s, 200 + 100 revolutions), 2000-8000 rpm step
#              500 (13 points), 2 jobs; the fast path is the default --method auto.
# The data files of every run are kept in bench/results/w8-data/<case>-{reference,fast} for
# bench/accuracy.sh (bench/accuracy.sh w8 compares all of them).
# Usage: bench/bench_w8.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# GR_BENCH_BUILD names another (already configured) build tree to measure instead of build-bench.
build=${GR_BENCH_BUILD:-build-bench}
[ "$build" = build-bench ] && cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target gearrotor-cli >/dev/null || [ -x "$build/gearrotor" ]
data=bench/results/w8-data
rm -rf "$data"
unbalance=(examples/paper-unbalance.yaml --param speed --from 3000 --to 3000 --step 100
  --set gears.pinion.eccentricity=20um --set gears.wheel.eccentricity=20um --jobs 1)
te10=(examples/seed-baseline.yaml --param speed --from 2000 --to 8000 --step 500 --revs 100 --transient-revs 200
  --solver rk4 --dt 5e-6 --set shafts.driver.element_length=100mm --set shafts.driven.element_length=100mm
  --set 'meshes.mesh.transmission_error={harmonics: [{cos: 10 um, sin: 0 um}]}' --jobs 2)
run() { # NAME METHOD ARGS...
  local name=$1 method=$2
  shift 2
  GR_BENCH_KEEP=$data/$name bench/harness.sh "w8-$name" -- "./$build/gearrotor" sweep "$@" --method "$method" \
    --out '{out}'
}
run unbalance-reference simulate "${unbalance[@]}"
run unbalance-fast auto "${unbalance[@]}"
run te10-reference simulate "${te10[@]}"
run te10-fast auto "${te10[@]}"
for c in unbalance te10; do
  ref=$(ls -t bench/results/*-w8-$c-reference.txt | head -1)
  fast=$(ls -t bench/results/*-w8-$c-fast.txt | head -1)
  bench/compare.sh "$ref" "$fast"
done
bench/accuracy.sh w8
