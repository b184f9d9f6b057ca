#!/usr/bin/env bash
# W7: cost against model size. The seed system (examples/seed-baseline.yaml, its solver and the default
# reduction: auto) meshed from 25 mm to 1.2 mm elements, 156 to 3012 DOF; at each size `check`,
# `modes --count 20`, one simulated driver revolution at 3000 rpm (no transient) and a 100-speed
# Campbell diagram (0-8000 rpm, every mode the excitations reach), each timed with GNU time.
# The fitted exponent is the least-squares slope of log(wall) against log(DOF) over the sizes.
# Not a test: it measures. Usage: bench/bench_w7.sh [GEARROTOR]   (default build-bench/gearrotor)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build-bench/gearrotor}
if [ "$bin" = build-bench/gearrotor ]; then
  cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build-bench -j"$(nproc)" --target gearrotor-cli >/dev/null
fi
work=$(mktemp -d /tmp/gr-w7.XXXXXX)
trap 'rm -rf "$work"' EXIT
commit=$(git rev-parse --short HEAD)
mkdir -p bench/results
result=bench/results/$(date -u +%Y%m%d-%H%M%S)-${commit}-w7.txt
export OPENBLAS_NUM_THREADS=1
{
  echo "W7: cost against model size (examples/seed-baseline.yaml at several element lengths)"
  echo "commit:  $(git rev-parse HEAD)"
  echo "machine: $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "date:    $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo
  printf '%-8s %6s  %-18s %10s %10s %10s\n' element DOF work wall_s cpu_s peak_MB
} | tee "$result"
rows="$work/rows"
: >"$rows"
for el in 25mm 12mm 6mm 3mm 1.5mm 1.34mm 1.2mm; do
  study=examples/seed-baseline.yaml
  mesh=(--set "shafts.driver.element_length=$el" --set "shafts.driven.element_length=$el")
  dof=$("$bin" check "$study" "${mesh[@]}" 2>&1 | sed -n 's/.* nodes, \([0-9]*\) DOF.*/\1/p' | head -1)
  for work_name in check modes revolution campbell100; do
    case $work_name in
      check) cmd=("$bin" check "$study" "${mesh[@]}") ;;
      modes) cmd=("$bin" modes "$study" "${mesh[@]}" --count 20) ;;
      revolution) cmd=("$bin" simulate "$study" "${mesh[@]}" --speed 3000 --revs 1 --transient-revs 0) ;;
      campbell100) cmd=("$bin" campbell "$study" "${mesh[@]}" --from 0 --to 8000) ;;
    esac
    /usr/bin/time -f '%e %U %S %M' -o "$work/t" "${cmd[@]}" >/dev/null 2>"$work/err" ||
      { echo "failed: ${cmd[*]}" >&2; cat "$work/err" >&2; exit 1; }
    read -r wall user sys peak <"$work/t"
    cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
    printf '%-8s %6s  %-18s %10s %10s %10.0f\n' "$el" "$dof" "$work_name" "$wall" "$cpu" "$((peak / 1024))" |
      tee -a "$result"
    echo "$work_name $dof $wall" >>"$rows"
  done
done
{
  echo
  echo "fitted exponent p of wall ~ DOF^p (least squares on logs, all sizes):"
  for work_name in check modes revolution campbell100; do
    awk -v w="$work_name" '$1 == w { x = log($2); y = log($3); n++; sx += x; sy += y; sxx += x * x; sxy += x * y }
      END { p = (n * sxy - sx * sy) / (n * sxx - sx * sx); printf "  %-12s %.2f\n", w, p }' "$rows"
  done
} | tee -a "$result"
echo "stored in $result"
