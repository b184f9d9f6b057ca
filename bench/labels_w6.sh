#!/usr/bin/env bash
# W6's accuracy rule (issue 18: "same labels as the slow path"): the state label and period of every
# sweep point of a study's report, with the default method (auto: shot orbits where they attract),
# against the same study run with every sweep's method set to simulate (the paper's method: every
# transient integrated), e.g.
#   gearrotor run examples/paper-unbalance.yaml -o SLOW --set analyses.sweeps.speed.method=simulate
# Reads the report folders' data/**/sweep-*-points.csv (and -poincare.csv: for the periodic points, the
# largest difference of their Poincare samples over the probe's peak-to-peak in the slow run). Prints one
# line per sweep and every point that differs in label; exit 1 when one does.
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
def samples(path):
    # value -> the probe's Poincare samples (column 3), in the file's unit
    out = {}
    if os.path.exists(path):
        with open(path) as f:
            rd = csv.reader(f)
            next(rd)
            for r in rd:
                out.setdefault(r[0], []).append(float(r[3]))
    return out
print("%-20s %-36s %6s %6s %6s  %-11s %s" % ("study", "sweep", "points", "same", "differ", "max |d|/pp", "labels (fast)"))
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
        # Periodic points: the largest difference of their Poincare samples over the slow run's
        # peak-to-peak of the probe (bench/accuracy.sh's rule allows 1 %).
        sa = samples(f.replace("-points.csv", "-poincare.csv"))
        sb = samples(g.replace("-points.csv", "-poincare.csv"))
        pp = [k for k in same if a[k]["label"] == "periodic"]
        pp_key = [c for c in b[next(iter(b))] if c.startswith("peak_to_peak")][0] if b else None
        worst = 0.0
        for k in pp:
            xa, xb = sa.get(k, []), sb.get(k, [])
            m = min(len(xa), len(xb))
            if m and float(b[k][pp_key]) > 0:
                worst = max(worst, max(abs(xa[i] - xb[i]) for i in range(m)) / float(b[k][pp_key]))
        print("%-20s %-36s %6d %6d %6d  %-11s %s" % (s, rel, len(a), len(same), len(diff),
              "%.1e" % worst if pp else "-", ", ".join("%s %d" % kv for kv in sorted(kinds.items()))))
        for k in sorted(diff, key=float):
            print("    %s: fast %s/%s, slow %s/%s" % (k, a[k]["label"], a[k]["period"],
                  b.get(k, {}).get("label", "-"), b.get(k, {}).get("period", "-")))
        bad += len(diff) + (len(b) != len(a))
print("result: %s" % ("same labels at every point" if bad == 0 else "%d difference(s)" % bad))
sys.exit(1 if bad else 0)
PY
