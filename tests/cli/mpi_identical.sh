#!/bin/bash
# The same study with 1 worker, 2 threads and 2 MPI ranks gives byte-identical data files and the same
# summary.json apart from its provenance (timings, machine, ranks, threads): the design document
# (docs/architecture.md), deterministic output; issue 7, Scale. Also checks that the ranks really
# shared the sweep: rank 0 computes chunks 0 and 2 of the 4-chunk speed sweep and receives 1 and 3
# afterwards, so its second progress line is the third speed (3000 rpm), where one process reports
# 2500 rpm second. The state map's rows are shared alike, and its data and summary compared with the
# rest (issue 20: an MPI run of a small map is identical to the threaded run).
# Usage: mpi_identical.sh GEARROTOR STUDY WORKDIR   (exit 77: no mpirun, skipped)
set -u
cli=$1 study=$2 work=$3
command -v mpirun >/dev/null || { echo "mpirun not found: skipped"; exit 77; }
command -v python3 >/dev/null || { echo "python3 not found: skipped"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

"$cli" run "$study" -o "$work/one" --jobs 1 2>"$work/one.log" >/dev/null; rc_one=$?
"$cli" run "$study" -o "$work/threads" --jobs 2 2>"$work/threads.log" >/dev/null; rc_threads=$?
mpirun --allow-run-as-root --oversubscribe -np 2 "$cli" run "$study" -o "$work/mpi" --jobs 1 \
  2>"$work/mpi.log" >/dev/null; rc_mpi=$?
[ "$rc_one" = 0 ] || { cat "$work/one.log"; fail "1 worker: exit $rc_one"; }
[ "$rc_threads" = "$rc_one" ] || fail "2 threads: exit $rc_threads, 1 worker: $rc_one"
[ "$rc_mpi" = "$rc_one" ] || { cat "$work/mpi.log"; fail "2 ranks: exit $rc_mpi, 1 worker: $rc_one"; }

name=$(ls "$work/one")
[ -n "$name" ] && [ -f "$work/one/$name/summary.json" ] || fail "no report in $work/one"
grep -q "sweep speed 2/4 at 2500 rpm" "$work/one.log" || fail "1 worker: unexpected progress order"
grep -q "sweep speed 2/4 at 3000 rpm" "$work/mpi.log" || { cat "$work/mpi.log"; fail "2 ranks: rank 0 computed every chunk"; }
# The state map's rows are shared the same way (each row a speed sweep of one-point chunks).
grep -q "map torque 2/8 at 2500 rpm" "$work/one.log" || fail "1 worker: unexpected map progress order"
grep -q "map torque 2/8 at 3000 rpm" "$work/mpi.log" || { cat "$work/mpi.log"; fail "2 ranks: rank 0 computed every map chunk"; }
grep -q "map torque 6/8 at 3000 rpm" "$work/mpi.log" || { cat "$work/mpi.log"; fail "2 ranks: the map's second row was not shared"; }

files=$(cd "$work/one/$name" && ls data/*.csv)
[ -n "$files" ] || fail "no data files"
for other in threads mpi; do
  [ "$(cd "$work/$other/$name" && ls data/*.csv)" = "$files" ] || fail "$other: other data files"
  for f in $files; do
    cmp "$work/one/$name/$f" "$work/$other/$name/$f" || fail "$other: $f differs"
  done
  python3 - "$work/one/$name/summary.json" "$work/$other/$name/summary.json" "$other" <<'PY' || fail "$other: summary.json differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
ranks = b["provenance"]["mpi_ranks"]
assert ranks == (2 if sys.argv[3] == "mpi" else 1), ranks
for s in (a, b):
    del s["provenance"]
if a != b:
    sys.exit("summary.json differs outside provenance")
PY
done
[ -f "$work/mpi/$name/data/map-torque.csv" ] || fail "no state map data"
grep -q '"torque ripple drive1"' "$work/one/$name/summary.json" || fail "the drive's ripple is not in the model's parameters"
grep -q '2 N\*m at order 40 of its shaft' "$work/one/$name/index.html" || fail "the report does not list the drive's ripple"
echo "identical: $files summary.json (1 worker, 2 threads, 2 MPI ranks)"
