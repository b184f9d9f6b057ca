#!/usr/bin/env bash
# W6 (issue 18): each of the paper's five studies end to end, as a user runs it:
#   gearrotor run examples/paper-STUDY.yaml -o OUT --jobs 2
# on the model the study files give (the fine mesh, 25 mm elements and 156 DOF, integrated on its
# reduced model by RK4 at 2.5e-6 s). Each run goes through bench/harness.sh (wall and CPU time, peak
# RSS, the machine's load, its own result file); this script then writes one table of the five into
# bench/results/<date>-<commit>-w6.txt with, per study, a checksum of the report's data files
# (data/**/*.csv: every number behind a figure; summary.json is left out of it because it holds the
# run's timings and date) and the sweeps' points and how many came from shot orbits.
# GR_W6_KEEP=DIR keeps the five report folders in DIR (for bench/labels_w6.sh against --method simulate).
# Not a test: it measures. Usage: bench/bench_w6.sh [STUDY ...]   (default: all five)
set -euo pipefail
cd "$(dirname "$0")/.."
# GR_BENCH_BUILD names another (already configured) build tree to measure instead of build-bench.
build=${GR_BENCH_BUILD:-build-bench}
[ "$build" = build-bench ] && cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target gearrotor-cli >/dev/null || [ -x "$build/gearrotor" ]
studies=("$@")
[ ${#studies[@]} -gt 0 ] || studies=(speed-sweep shaft-length mesh-damping helix-angle unbalance)
commit=$(git rev-parse --short HEAD)
dirty=$(git status --porcelain --untracked-files=no | grep -q . && echo "-dirty" || true)
mkdir -p bench/results
result=bench/results/$(date -u +%Y%m%d-%H%M%S)-${commit}${dirty}-w6.txt
work=$(mktemp -d /tmp/gr-w6.XXXXXX)
trap 'rm -rf "$work"' EXIT
{
  echo "W6: the paper's studies end to end (gearrotor run examples/paper-STUDY.yaml -o OUT --jobs 2)"
  echo "commit:  $(git rev-parse HEAD)${dirty}"
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(uname -sr)"
  echo "date:    $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo
  printf '%-13s %4s %7s %7s %6s  %-31s %-7s %-7s %s\n' study exit wall_s cpu_s rss_MB "load 1/5/15 min (start; end)" \
    points "orbits" "data checksum"
} | tee "$result"
for s in "${studies[@]}"; do
  keep=$work/$s
  GR_BENCH_KEEP=$keep bench/harness.sh "w6-$s" -- "./$build/gearrotor" run "examples/paper-$s.yaml" \
    -o '{out}' --jobs 2 --quiet >"$work/$s.log"
  field() { sed -n "s/^$1: *//p" "$work/$s.log" | head -1; }
  load=$(field load | sed 's/ (1, 5, 15 min) at the start; /; /; s/ at the end//')
  dir=$keep/paper-$s
  sum=none points=- orbit=-
  if [ -d "$dir" ]; then
    sum=$(cd "$dir" && find data -type f -name '*.csv' -print0 | sort -z | xargs -0 -r sha256sum | sha256sum |
      cut -c1-16)
    read -r points orbit < <(python3 - "$dir/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
sw = d["sweeps"] + [s for v in d.get("variants", []) for s in v.get("sweeps", [])]
print("+".join(str(s["points"]) for s in sw), "+".join(str(s["points_from_orbit"]) for s in sw))
PY
    )
  fi
  if [ -n "${GR_W6_KEEP:-}" ] && [ -d "$dir" ]; then
    mkdir -p "$GR_W6_KEEP" && rm -rf "${GR_W6_KEEP:?}/paper-$s" && cp -r "$dir" "$GR_W6_KEEP/"
  fi
  printf '%-13s %4s %7s %7s %6.0f  %-31s %-7s %-7s %s\n' "$s" "$(field exit)" "$(field wall_s)" \
    "$(field cpu_s)" "$(($(field peak_rss_kb) / 1024))" "$load" "$points" "$orbit" "$sum" | tee -a "$result"
done
echo "stored in $result"
