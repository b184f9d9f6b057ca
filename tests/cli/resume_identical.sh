#!/bin/bash
# Checkpoint and resume (issue 8): a run killed with SIGKILL in the middle of its sweeps, resumed,
# interrupted with SIGINT (exit 130, no report, journal kept), and resumed again to the end gives
# data files byte-identical to an uninterrupted run and summary.json equal apart from its provenance.
# The journal is gone once the report is in place.
# Usage: resume_identical.sh GEARROTOR STUDY WORKDIR
set -u
cli=$1 study=$2 work=$3
command -v python3 >/dev/null || { echo "python3 not found: skipped"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

"$cli" run "$study" -o "$work/ref" --jobs 1 --quiet >/dev/null || fail "uninterrupted run failed"
name=$(ls "$work/ref")
journal="$work/out/.$name.journal"
chunks() { ls "$journal" 2>/dev/null | grep -c '\.chunk$'; }
# Starts a run in the background and waits until the journal holds at least $1 chunks.
start_until() {
  "$cli" run "$study" -o "$work/out" --jobs 1 $2 >/dev/null 2>>"$work/run.log" &
  pid=$!
  for _ in $(seq 1 1200); do
    [ "$(chunks)" -ge "$1" ] && return 0
    kill -0 $pid 2>/dev/null || fail "the run ended before $1 chunks were journalled"
    sleep 0.1
  done
  fail "no $1 journalled chunks after 120 s"
}

start_until 2 ""
kill -9 $pid
wait $pid 2>/dev/null
[ -e "$work/out/$name" ] && fail "a killed run left a report at $work/out/$name"
after_kill=$(chunks)

start_until $((after_kill + 1)) --resume
kill -INT $pid
wait $pid
rc=$?
[ $rc = 130 ] || { cat "$work/run.log"; fail "SIGINT: exit $rc, expected 130"; }
[ -e "$work/out/$name" ] && fail "an interrupted run left a report"
[ -e "$work/out/$name.tmp-$pid" ] && fail "an interrupted run left its temporary folder"
[ "$(chunks)" -gt "$after_kill" ] || fail "the journal lost chunks on SIGINT"

"$cli" run "$study" -o "$work/out" --jobs 1 --resume >/dev/null 2>"$work/resume.log" || {
  cat "$work/resume.log"
  fail "resumed run failed"
}
grep -q "chunks from the journal" "$work/resume.log" || fail "the resumed run reused no chunk"
[ -e "$journal" ] && fail "the journal is still there after a complete report"
files=$(cd "$work/ref/$name" && ls data/*.csv)
for f in $files; do
  cmp "$work/ref/$name/$f" "$work/out/$name/$f" || fail "$f differs after resume"
done
python3 - "$work/ref/$name/summary.json" "$work/out/$name/summary.json" <<'PY' || fail "summary.json differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for s in (a, b):
    del s["provenance"]
if a != b:
    sys.exit("summary.json differs outside provenance")
PY
echo "resumed after SIGKILL at $after_kill chunks and after SIGINT: $files identical"
