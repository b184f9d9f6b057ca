#!/usr/bin/env bash
# Compares two result files of bench/harness.sh: each measure side by side with B / A, and whether
# the result checksums agree. Usage: bench/compare.sh A.txt B.txt
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: bench/compare.sh A.txt B.txt" >&2; exit 2; }
get() { sed -n "s/^$2: *//p" "$1" | head -1; }
printf '%-12s %-44s %-44s\n' "" "A: $(basename "$1")" "B: $(basename "$2")"
for key in commit machine load command; do
  printf '%-12s %-44.44s %-44.44s\n' "$key" "$(get "$1" $key)" "$(get "$2" $key)"
done
for key in wall_s cpu_s peak_rss_kb; do
  a=$(get "$1" $key); b=$(get "$2" $key)
  printf '%-12s %-44s %-44s B/A = %s\n' "$key" "$a" "$b" "$(awk -v a="$a" -v b="$b" 'BEGIN { if (a > 0) printf "%.3f", b / a; else print "n/a" }')"
done
ca=$(get "$1" checksum); cb=$(get "$2" checksum)
printf '%-12s %s\n' checksum "$([ "$ca" = "$cb" ] && echo "same ($ca)" || echo "differ: A $ca, B $cb")"
