#!/usr/bin/env bash
# Runs one benchmark command and stores what it cost (not a test): wall and CPU time and peak memory
# (GNU time -v), and a checksum of the data files it wrote, in bench/results/<date>-<commit>-NAME.txt
# with the machine (CPU model, cores, load) and the commit.
# Usage: bench/harness.sh NAME -- COMMAND [ARGS...]
#   Every {out} in the arguments becomes a fresh empty folder; the checksum is the sha256 over the
#   sorted list of "sha256  relative/path" of every .csv and .json file under it (timings and
#   machine fields are not in those files' CSV, so equal results give equal checksums).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 3 ] && [ "$2" = "--" ] || { echo "usage: bench/harness.sh NAME -- COMMAND [ARGS...]" >&2; exit 2; }
name=$1
shift 2
work=$(mktemp -d /tmp/gr-harness.XXXXXX)
out="$work/out"
args=()
for a in "$@"; do args+=("${a//\{out\}/$out}"); done
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo "-dirty" || true)
mkdir -p bench/results
result=bench/results/$(date -u +%Y%m%d-%H%M%S)-${commit}${dirty}-${name}.txt
load0=$(cut -d' ' -f1-3 /proc/loadavg)
status=0
OPENBLAS_NUM_THREADS=1 /usr/bin/time -v -o "$work/time" "${args[@]}" >"$work/stdout" 2>"$work/stderr" || status=$?
field() { grep -E "$1" "$work/time" | head -1 | sed 's/.*: //'; }
user=$(field 'User time'); sys=$(field 'System time')
wall=$(field 'Elapsed \(wall')
wall_s=$(echo "$wall" | awk -F: '{ s = 0; for (i = 1; i <= NF; ++i) s = s * 60 + $i; print s }')
checksum=none
if [ -d "$out" ]; then
  checksum=$(cd "$out" && find . -type f \( -name '*.csv' -o -name '*.json' \) -print0 | sort -z |
    xargs -0 -r sha256sum | sha256sum | cut -c1-64)
fi
{
  echo "# gearrotor benchmark $name"
  echo "date:        $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit:      ${commit}${dirty}"
  echo "machine:     $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(uname -sr)"
  echo "load:        $load0 (1, 5, 15 min) at the start; $(cut -d' ' -f1-3 /proc/loadavg) at the end"
  echo "command:     ${args[*]}"
  echo "exit:        $status"
  echo "wall_s:      $wall_s"
  echo "cpu_s:       $(echo "$user $sys" | awk '{ print $1 + $2 }')"
  echo "peak_rss_kb: $(field 'Maximum resident')"
  echo "checksum:    $checksum"
  echo "stdout (last 15 lines):"
  tail -15 "$work/stdout" | sed 's/^/  /'
  if [ "$status" -ne 0 ]; then
    echo "stderr (last 5 lines):"
    tail -5 "$work/stderr" | sed 's/^/  /'
  fi
} | tee "$result"
if [ -n "${GR_BENCH_KEEP:-}" ] && [ -d "$out" ]; then
  mkdir -p "$GR_BENCH_KEEP" && cp -r "$out"/. "$GR_BENCH_KEEP"/
fi
rm -rf "$work"
echo "stored in $result"
