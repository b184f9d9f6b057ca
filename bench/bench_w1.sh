#!/usr/bin/env bash
# W1 (issue 7): steps per second of the inner integration loop per solver, on the seed system
# (examples/seed-baseline.yaml, 25 mm elements, 156 DOF) and on the paper study's coarse mesh
# (examples/paper-speed-sweep.yaml, 60 DOF), each on the full model and on the reduced one
# (solver.reduction none / auto), at 3000 rpm from the static start. Steps/s = accepted steps over the
# integration's own wall time (gr_simulation_t.wall_seconds: no model build, no output writing).
# The fixed steps are the same for full and reduced so that the cost per step is compared; rk4 on the
# fine model needs 1.5e-7 s (its full model's stability limit is 1.7e-7 s).
# Results go to bench/results/<date>-<commit>-w1.txt. Usage: bench/bench_w1.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# GR_BENCH_BUILD names another (already configured) build tree to measure instead of build-bench.
build=${GR_BENCH_BUILD:-build-bench}
[ "$build" = build-bench ] && cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target gearrotor-cli >/dev/null || [ -x "$build/gearrotor" ]
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo "-dirty" || true)
mkdir -p bench/results
out=bench/results/$(date -u +%Y%m%d-%H%M%S)-${commit}${dirty}-w1.txt
tmp=$(mktemp /tmp/gr-w1.XXXXXX)
run() { # study solver step revs [--set ...]
  local study=$1 solver=$2 step=$3 revs=$4
  shift 4
  for red in none auto; do
    local stepopt=()
    [ "$step" != - ] && stepopt=(--step "$step")
    if OPENBLAS_NUM_THREADS=1 "./$build/gearrotor" simulate "$study" --speed 3000 --transient-revs 0 \
      --revs "$revs" --solver "$solver" "${stepopt[@]}" --set solver.reduction=$red "$@" --json >"$tmp" 2>/dev/null; then
      python3 - "$tmp" "$(basename "$study")" "$solver" "$step" "$red" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
s = d["solver_stats"]
dte = [p for p in d["probes"] if p["name"] == "mesh.dte"][0]
print("%-22s %-12s %-8s %-5s %9d steps %8.3f s %12.0f steps/s   rhs %9d   dte rms %.6e" % (
    sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], s["steps"], d["wall_seconds"],
    s["steps"] / d["wall_seconds"], s["rhs_evals"], dte["rms"]))
PY
    else
      printf '%-22s %-12s %-8s %-5s failed\n' "$(basename "$study")" "$solver" "$step" "$red"
    fi
  done
}
{
  echo "# gearrotor W1: inner-loop steps per second"
  echo "date:    $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit:  ${commit}${dirty}"
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(uname -sr)"
  echo "load:    $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at the start"
  echo
  fine=examples/seed-baseline.yaml
  coarse=examples/paper-speed-sweep.yaml
  run $fine rk4 1.5e-7 0.25
  run $fine newmark 1e-5 2
  run $fine arkode-imex - 1
  run $fine cvode-bdf - 1
  run $fine arkode-erk - 0.25
  # The coarse mesh W1 has always measured (the example itself runs the fine model since W6).
  mesh=(--set shafts.driver.element_length=100mm --set shafts.driven.element_length=100mm)
  run $coarse rk4 5e-6 2 "${mesh[@]}"
  run $coarse newmark 1e-5 2 "${mesh[@]}"
  run $coarse arkode-imex - 2 "${mesh[@]}"
} | tee "$out"
rm -f "$tmp"
echo "stored in $out"
