#!/usr/bin/env bash
# State maps (issue 20): a 60 x 20 map measured on this machine's 2 cores, the efficiency of 2 MPI
# ranks against 1 process on the same map, and from both the projected time of a 600 x 50 map on 64
# ranks. Writes bench/results/<date>-<commit>-maps.txt. Not a test: it measures.
#
#   map A: examples/paper-speed-sweep.yaml (the fine model, 156 DOF reduced, RK4 2.5e-6 s), speed
#          2000..7900 rpm by 100 (60) x drive torque 10..200 N*m by 10 (20), --jobs 2, method auto;
#   map B: the same map's first 20 speeds x 2 torques, once as 1 process with 1 thread and once as
#          2 MPI ranks with 1 thread each: E2 = T1 / (2 T2).
#
# The projection: a map runs its rows one after the other, each row's chunks shared by every worker.
# A row of S speeds in chunks of C points is ceil(S / C) chunks, so R workers need
# ceil(ceil(S / C) / R) rounds of C points: T = rows x rounds x C x c / E2, with c the measured CPU
# seconds per point of map A and E2 the measured 2-rank efficiency (communication, imbalance).
# Usage: bench/bench_maps.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=${GR_BENCH_BUILD:-build-bench}
[ "$build" = build-bench ] && cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target gearrotor-cli >/dev/null || [ -x "$build/gearrotor" ]
cli=./$build/gearrotor
study=examples/paper-speed-sweep.yaml
commit=$(git rev-parse --short HEAD)
dirty=$(git status --porcelain --untracked-files=no | grep -q . && echo "-dirty" || true)
mkdir -p bench/results
result=bench/results/$(date -u +%Y%m%d-%H%M%S)-${commit}${dirty}-maps.txt
work=$(mktemp -d /tmp/gr-maps.XXXXXX)
trap 'rm -rf "$work"' EXIT
export OPENBLAS_NUM_THREADS=1

# timed LABEL CMD...: runs CMD under GNU time; sets wall and cpu (seconds) and rss (MB)
timed() {
  local label=$1
  shift
  /usr/bin/time -v -o "$work/$label.time" "$@" >"$work/$label.out" 2>"$work/$label.err" || {
    cat "$work/$label.err" >&2
    exit 1
  }
  local t=$work/$label.time
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$t" |
    awk -F: '{ s = 0; for (i = 1; i <= NF; i++) s = s * 60 + $i; print s }')
  cpu=$(awk -F': ' '/User time/ { u = $2 } /System time/ { s = $2 } END { print u + s }' "$t")
  rss=$(awk -F': ' '/Maximum resident/ { printf "%.0f", $2 / 1024 }' "$t")
}

map_args=(--param drive.torque --from "10 N*m" --to "200 N*m" --step "10 N*m" --speed-from 2000
  --speed-to 7900 --speed-step 100 --quiet)
small_args=(--param drive.torque --from "10 N*m" --to "20 N*m" --step "10 N*m" --speed-from 2000
  --speed-to 3900 --speed-step 100 --quiet)
{
  echo "State maps (issue 20): gearrotor map $study, driver speed x drive.torque"
  echo "commit:  $(git rev-parse HEAD)${dirty}"
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(uname -sr)"
  echo "date:    $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "load:    $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at the start"
  echo
} | tee "$result"

timed a "$cli" map "$study" "${map_args[@]}" --jobs 2 --out "$work/a"
points=$(($(wc -l <"$work/a/map.csv") - 1))
orbits=$(awk -F, 'NR > 1 && $(NF - 1) == 1' "$work/a/map.csv" | wc -l)
states=$(awk -F, 'NR > 1 { n[$3]++ } END { for (s in n) printf "%s %d, ", s, n[s] }' "$work/a/map.csv")
a_wall=$wall a_cpu=$cpu
c=$(awk -v c="$cpu" -v n="$points" 'BEGIN { printf "%.4f", c / n }')
{
  echo "map A: 60 speeds x 20 torques, --jobs 2"
  echo "  points $points ($orbits from shot orbits); states: ${states%, }"
  printf '  wall %.1f s, CPU %.1f s, peak RSS %s MB; CPU per point c = %s s\n' "$a_wall" "$a_cpu" "$rss" "$c"
  echo
} | tee -a "$result"

timed b1 "$cli" map "$study" "${small_args[@]}" --jobs 1 --out "$work/b1"
b1=$wall
timed b2 mpirun --allow-run-as-root --oversubscribe -np 2 "$cli" map "$study" "${small_args[@]}" --jobs 1 \
  --out "$work/b2"
b2=$wall
cmp -s "$work/b1/map.csv" "$work/b2/map.csv" && same=identical || same=DIFFERENT
e2=$(awk -v a="$b1" -v b="$b2" 'BEGIN { printf "%.3f", a / (2 * b) }')
{
  echo "map B: 20 speeds x 2 torques (40 points, chunks of 8: 3 per row)"
  printf '  1 process, 1 thread: wall %.1f s;  2 MPI ranks, 1 thread each: wall %.1f s\n' "$b1" "$b2"
  echo "  E2 = T1 / (2 T2) = $e2; map.csv of the two runs: $same"
  echo
} | tee -a "$result"

{
  echo "projection: 600 speeds x 50 rows on 64 ranks (1 thread each), c = $c s, E2 = $e2"
  for chunk in 8 10; do
    awk -v c="$c" -v e="$e2" -v C="$chunk" 'BEGIN {
      S = 600; rows = 50; R = 64
      chunks = int((S + C - 1) / C); rounds = int((chunks + R - 1) / R)
      t = rows * rounds * C * c / e
      printf "  chunk %2d: %d chunks a row, %d round(s) of %d points: %.0f s = %.1f min (ideal, no rounds: %.1f min)\n",
        C, chunks, rounds, C, t, t / 60, S * rows * c / (R * e) / 60 }'
  done
  echo "  aim: at most 10 min"
} | tee -a "$result"
echo "written: $result"
