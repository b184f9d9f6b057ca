#!/usr/bin/env bash
# Accuracy of the fast path against the reference on W3's speeds (issue 7): the same state label at
# every speed, and for periodic points every Poincare sample within 1 % of the reference's spread
# (the probe's peak-to-peak over the recorded revolutions: a periodic state's strobe samples have
# almost no spread of their own). Prints the table; exit 1 when a speed fails.
# Usage: bench/accuracy.sh [REF_DIR FAST_DIR]   (default: bench/results/w3-data/{reference,fast},
#        written by bench/bench_w3.sh)
#        bench/accuracy.sh w8   every pair bench/results/w8-data/CASE-{reference,fast} of
#        bench/bench_w8.sh (the unbalanced point, the TE-variant sweep), with the same rule.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = w8 ]; then
  status=0
  for r in bench/results/w8-data/*-reference; do
    c=$(basename "$r" -reference)
    echo "== W8 $c"
    "$0" "$r" "bench/results/w8-data/$c-fast" || status=1
  done
  exit $status
fi
ref=${1:-bench/results/w3-data/reference}
fast=${2:-bench/results/w3-data/fast}
python3 - "$ref" "$fast" <<'PY'
import csv, sys
def points(d):
    with open(d + "/points.csv") as f:
        return {r["speed_rpm"]: r for r in csv.DictReader(f)}
def strobe(d):
    out = {}
    with open(d + "/strobe.csv") as f:
        rd = csv.reader(f)
        next(rd)
        for r in rd:
            out.setdefault(r[2], []).append(float(r[5]))
    return out
ref, fast = points(sys.argv[1]), points(sys.argv[2])
sr, sf = strobe(sys.argv[1]), strobe(sys.argv[2])
p2p = [k for k in next(iter(ref.values())) if k.startswith("peak_to_peak")][0]
bad = 0
print("%-8s %-15s %-15s %-6s %-12s %-12s %s" % ("rpm", "ref label", "fast label", "same", "spread [m]", "max |d| [m]", "max |d| / spread"))
for s in sorted(ref, key=float):
    a, b = ref[s], fast.get(s)
    if b is None:
        print("%-8s missing in the fast run" % s); bad += 1; continue
    same = a["label"] == b["label"] and a["period"] == b["period"]
    # points.csv gives the peak-to-peak in the probe's display unit ("peak_to_peak [um]"), strobe.csv
    # the samples in SI: compare like with like.
    spread = float(a[p2p]) * {"[um]": 1e-6, "[mm]": 1e-3, "[m]": 1.0}.get(p2p.split()[-1], 1.0)
    rel = ""
    if a["label"] == "periodic" and same:
        xa, xb = sr.get(s, []), sf.get(s, [])
        n = min(len(xa), len(xb))
        d = max(abs(xa[i] - xb[i]) for i in range(n)) if n else float("nan")
        rel = "%.4f" % (d / spread)
        ok = n == len(xa) == len(xb) and d <= 0.01 * spread
        print("%-8.0f %-15s %-15s %-6s %-12.4e %-12.4e %s%s" % (float(s), a["label"] + "/" + a["period"], b["label"] + "/" + b["period"], "yes", spread, d, rel, "" if ok else "  FAIL"))
        bad += not ok
    else:
        print("%-8.0f %-15s %-15s %-6s %-12.4e %-12s %s" % (float(s), a["label"] + "/" + a["period"], b["label"] + "/" + b["period"], "yes" if same else "NO", spread, "-", "-"))
        bad += not same
print("result: %s" % ("pass" if bad == 0 else "%d speed(s) fail" % bad))
sys.exit(1 if bad else 0)
PY
