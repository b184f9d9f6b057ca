#!/usr/bin/env bash
# Parallel efficiency (issue 7) 1 -> 2 workers on W2 itself (601 points, 200 + 100 revolutions, chunks of 8:
# 76 chunks), threads and MPI. Efficiency = wall(1 worker) / (2 x wall(2 workers)).
# Usage: bench/bench_efficiency.sh   (builds nothing: run bench/bench_w2.sh or cmake --build build-bench first)
cd "$(dirname "$0")/.."
B=./build-bench/gearrotor
# W2's coarse mesh (100 mm elements, 60 DOF; the example itself runs the fine model since W6).
args="sweep examples/paper-speed-sweep.yaml --set shafts.driver.element_length=100mm --set shafts.driven.element_length=100mm --set solver.step=5e-6 --param speed --from 2000 --to 8000 --step 10 --transient-revs 200 --revs 100"
for mode in j1 j2 mpi2; do
  case $mode in
    j1) cmd="$B $args --jobs 1 --out {out}";;
    j2) cmd="$B $args --jobs 2 --out {out}";;
    mpi2) cmd="mpirun --allow-run-as-root --oversubscribe -np 2 $B $args --jobs 1 --out {out}";;
  esac
  bench/harness.sh w2-eff-$mode -- $cmd > /tmp/eff-$mode.log 2>&1
  grep -E "wall_s|cpu_s|peak_rss|checksum|load" /tmp/eff-$mode.log | sed "s/^/$mode /"
done
