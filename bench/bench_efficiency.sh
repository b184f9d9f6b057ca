#!/usr/bin/env bash
# Parallel efficiency (issue 7) 1 -> 2 workers on a 24-point sweep in chunks of 2 (12 chunks), threads and MPI.
# Usage: bench/bench_efficiency.sh   (builds nothing: run bench/bench_study.sh or cmake --build build-bench first)
cd "$(dirname "$0")/.."
B=./build-bench/gearrotor
args="sweep examples/paper-speed-sweep.yaml --param speed --from 2000 --to 8000 --step 260.87 --transient-revs 100 --revs 50 --chunk 2"
for mode in j1 j2 mpi2; do
  case $mode in
    j1) cmd="$B $args --jobs 1 --out {out}";;
    j2) cmd="$B $args --jobs 2 --out {out}";;
    mpi2) cmd="mpirun --allow-run-as-root --oversubscribe -np 2 $B $args --jobs 1 --out {out}";;
  esac
  bench/harness.sh eff-$mode -- $cmd > /tmp/eff-$mode.log 2>&1
  grep -E "wall_s|cpu_s|checksum|load" /tmp/eff-$mode.log | sed "s/^/$mode /"
done
