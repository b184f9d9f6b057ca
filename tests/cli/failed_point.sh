#!/bin/bash
# A sweep point that diverges (issue 8, numerical failure): the run finishes its report, exits 3, lists
# the point in summary.json with its value, the time and the solver's message, marks its band
# "failed", and no NaN reaches a table, the page or a figure.
# Usage: failed_point.sh GEARROTOR STUDY WORKDIR
set -u
cli=$1 study=$2 work=$3
command -v python3 >/dev/null || { echo "python3 not found: skipped"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

"$cli" run "$study" -o "$work" --jobs 1 >/dev/null 2>"$work/run.log"
rc=$?
[ $rc = 3 ] || { cat "$work/run.log"; fail "exit $rc, expected 3 (numerical failure)"; }
grep -q "FAILED bearings.driver-left.contact_stiffness = 1e+14 N/m: non-finite state at t = " "$work/run.log" || fail "the failure was not reported"
dir="$work/failed-point"
python3 - "$dir/summary.json" <<'PY' || fail "summary.json"
import json, sys
s = json.load(open(sys.argv[1]))
sw = s["sweeps"][0]
fp = sw["failed_points"]
assert len(fp) == 1 and fp[0]["value"] == 1e14, fp
assert "t = " in fp[0]["message"] and "rk4" in fp[0]["message"], fp[0]["message"]
states = [b["state"] for b in sw["bands"]]
assert states[-1] == "failed" and states.count("failed") == 1, states
PY
grep -q ",failed,failed," "$dir/data/sweep-stiffness-points.csv" || fail "the point is not failed in the CSV"
grep -rliw "nan" "$dir/data" "$dir/index.html" "$dir/fig" --include='*.csv' --include='*.html' --include='*.svg' &&
  fail "a NaN reached a table, the page or a figure"
echo "failed point reported, marked and kept out of tables and figures"
