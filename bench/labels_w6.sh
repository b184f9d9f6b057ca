#!/usr/bin/env bash
# W6's accuracy rule (issue 18: "same labels as the slow path"): the state label and period of every
# sweep point of a study's report, with the default method (auto: shot orbits where they attract),
# against the same study run with every sweep's method set to simulate (the paper's method: every
# transient integrated), e.g.
#   gearrotor run examples/paper-unbalance.yaml -o SLOW --set analyses.sweeps.speed.method=simulate
# Reads the report folders' data/**/sweep-*-points.csv. Prints one line per sweep and every point
# that differs; exit 1 when one does.
# Usage: bench/labels_w6.sh FAST_OUT SLOW_OUT STUDY...   (the -o folders; STUDY as paper-unbalance)
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: bench/labels_w6.sh FAST_OUT SLOW_OUT STUDY..." >&2; exit 2; }
fast=$1 slow=$2
shift 2
python3 - "$fast" "$slow" "$@" <<'PY'
import csv, glob, os, sys
fast, slow, studies = sys.argv[1], sys.argv[2], sys.argv[3:]
def points(path):
    # Keyed by the swept value (the first column: rpm, deg, ...), not the speed, which a study-key
    # sweep keeps fixed.
    with open(path) as f:
        rd = csv.DictReader(f)
        key = rd.fieldnames[0]
        return {r[key]: r for r in rd}
bad = 0
print("%-20s %-36s %6s %6s %9s  %s" % ("study", "sweep", "points", "same", "differ", "labels (fast)"))
for s in studies:
    files = sorted(glob.glob(os.path.join(fast, s, "data", "**", "sweep-*-points.csv"), recursive=True))
    if not files:
        print("%-20s no sweep in %s" % (s, os.path.join(fast, s))); bad += 1; continue
    for f in files:
        rel = os.path.relpath(f, os.path.join(fast, s, "data"))
        g = os.path.join(slow, s, "data", rel)
        if not os.path.exists(g):
            print("%-20s %-36s missing in the slow run" % (s, rel)); bad += 1; continue
        a, b = points(f), points(g)
        same = [k for k in a if k in b and (a[k]["label"], a[k]["period"]) == (b[k]["label"], b[k]["period"])]
        diff = [k for k in a if k not in same]
        kinds = {}
        for k in a:
            lab = a[k]["label"] + ("-" + a[k]["period"] if a[k]["label"] == "periodic" else "")
            kinds[lab] = kinds.get(lab, 0) + 1
        print("%-20s %-36s %6d %6d %9d  %s" % (s, rel, len(a), len(same), len(diff),
              ", ".join("%s %d" % kv for kv in sorted(kinds.items()))))
        for k in sorted(diff, key=float):
            print("    %s: fast %s/%s, slow %s/%s" % (k, a[k]["label"], a[k]["period"],
                  b.get(k, {}).get("label", "-"), b.get(k, {}).get("period", "-")))
        bad += len(diff) + (len(b) != len(a))
print("result: %s" % ("same labels at every point" if bad == 0 else "%d difference(s)" % bad))
sys.exit(1 if bad else 0)
PY
