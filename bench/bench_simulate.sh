#!/usr/bin/env bash
# Time-response benchmarks (not tests): one simulated second of the seed system at 3000 rpm
# (50 driver revolutions from the static start) with each solver, and RK4 steps per second.
# Wall time, CPU, peak memory (GNU time -v) and the solver's statistics go to
# bench/results/<date>-<commit>-simulate.txt. Usage: bench/bench_simulate.sh [solver ...]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DGR_BUILD_TESTS=OFF >/dev/null
cmake --build build-bench -j"$(nproc)" --target gearrotor-cli >/dev/null
solvers=("$@")
[ ${#solvers[@]} -gt 0 ] || solvers=(newmark rk4 cvode-bdf arkode-imex arkode-erk)
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo "-dirty" || true)
mkdir -p bench/results
out=bench/results/$(date -u +%Y%m%d-%H%M%S)-${commit}${dirty}-simulate.txt
study=examples/seed-baseline.yaml
{
  echo "# gearrotor time-response benchmark"
  echo "date:    $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit:  ${commit}${dirty}"
  echo "machine: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  echo "study:   $study at 3000 rpm, 50 revolutions = 1 simulated second, 64 samples per revolution"
  echo
  for s in "${solvers[@]}"; do
    step=()
    # The fine mesh's RK4 stability limit is 1.7e-7 s (Rayleigh beta on its highest modes).
    [ "$s" = rk4 ] && step=(--step 1.5e-7)
    echo "## $s ${step[*]}"
    /usr/bin/time -v ./build-bench/gearrotor simulate "$study" --speed 3000 --revs 50 --transient-revs 0 \
      --solver "$s" "${step[@]}" --json >/tmp/gr-bench-sim.$$ 2>/tmp/gr-bench-time.$$ || echo "  (failed)"
    python3 - /tmp/gr-bench-sim.$$ <<'PY' || true
import json, sys
d = json.load(open(sys.argv[1]))
s = d["solver_stats"]
print("  steps %d, rejected %d, rhs %d, linear setups %d, wall %.2f s, %.0f steps/s" %
      (s["steps"], s["rejected"], s["rhs_evals"], s["linear_setups"], d["wall_seconds"], s["steps"] / d["wall_seconds"]))
for p in d["probes"]:
    if p["name"] in ("pinion.x", "mesh.dte", "mesh.force"):
        print("  %-12s rms %.6e" % (p["name"], p["rms"]))
PY
    grep -E 'Maximum resident|Elapsed \(wall|User time' /tmp/gr-bench-time.$$ | sed 's/^\s*/  /'
    echo
  done
} | tee "$out"
rm -f /tmp/gr-bench-sim.$$ /tmp/gr-bench-time.$$
echo "stored in $out"
