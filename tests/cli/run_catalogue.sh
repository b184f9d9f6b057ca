#!/usr/bin/env bash
# Bad input end to end through `gearrotor run` (and `check`), as issue 8 asks: each case must give the
# right exit status, one clear message (FILE:LINE:COL where there is one) and leave no report folder.
#   1. every tests/config/bad/*.yaml through `run -o`;
#   2. tests/cli/bad-run/*.yaml (study sections, variants, user meshes) through `check` and `run -o`;
#   3. templates missing or malformed, output not writable, disk full (a file-size limit), missing
#      study file, and an older report kept intact when a new run fails.
# Usage: run_catalogue.sh GEARROTOR SOURCE_DIR WORK_DIR
. "$(dirname "$0")/catalogue_lib.sh" "$@"

# expect_failure NAME WANT_RC WANT_POS WANT_TEXT OUT_DIR -- COMMAND...
# WANT_POS is "FILE:LINE:COL" (or "" when the error has no position).
expect_failure() {
  local name=$1 want_rc=$2 want_pos=$3 want_text=$4 out=$5
  shift 6
  "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  local err
  err=$(cat "$work/stderr")
  if [ "$rc" -ne "$want_rc" ]; then
    failed "$name: exit status $rc, expected $want_rc -> $err"
    return
  fi
  if [ -s "$work/stdout" ]; then
    failed "$name: unexpected output on stdout: $(head -c 300 "$work/stdout")"
    return
  fi
  if [ -n "$want_pos" ] && ! grep -qF -- "$want_pos:" <<<"$err"; then
    failed "$name: message does not name $want_pos -> $err"
    return
  fi
  if ! grep -qF -- "$want_text" <<<"$err"; then
    failed "$name: message lacks '$want_text' -> $err"
    return
  fi
  if [ -n "$out" ] && [ -e "$out" ] && [ -n "$(ls -A "$out")" ]; then
    failed "$name: left files behind in $out: $(ls -A "$out" | head -5 | tr '\n' ' ')"
    return
  fi
  pass=$((pass + 1))
}

header_case() { # FILE COMMAND...: the case's expectation is its first line, `# expect: LINE:COL TEXT`
  local f=$1
  shift
  local spec
  spec=$(head -n 1 "$f")
  spec=${spec#\# expect: }
  local name
  name=$(basename "$f")
  rm -rf "$work/out"
  expect_failure "$* $name" 2 "$name:${spec%% *}" "${spec#* }" "$work/out" -- "$@" "$f"
}

# 1. The study-file catalogue through `run`.
for f in "$src"/tests/config/bad/*.yaml; do
  header_case "$f" "$bin" run --quiet -o "$work/out"
done

# 2. Study sections, variants and user meshes, through both commands.
for f in "$src"/tests/cli/bad-run/*.yaml; do
  header_case "$f" "$bin" check
  header_case "$f" "$bin" run --quiet -o "$work/out"
done

# 3. What lies outside the study file. A valid, small study: report-smoke with short simulated sweep
# points and no snapshot or video, since these cases are about files, not results.
study="$work/report-smoke.yaml"
sed '/^  snapshots:/d; s/step: 500 rpm, revs: 8, transient_revs: 20}/step: 500 rpm, revs: 2, transient_revs: 2, method: simulate}/
  s/modes: {count: 6, videos: \[1\]}/modes: {count: 6}/' "$src/tests/data/report-smoke.yaml" >"$study"
grep -q 'transient_revs: 2, method: simulate' "$study" && ! grep -q 'videos\|snapshots' "$study" ||
  failed "the light study was not derived from tests/data/report-smoke.yaml"

# Templates: missing folder, a missing partial, a partial that does not parse.
rm -rf "$work/out"
GEARROTOR_TEMPLATES="$work/no-templates" expect_failure "templates missing" 4 "" "no-templates/index.html" \
  "$work/out" -- "$bin" run --quiet -o "$work/out" "$study"
cp -r "$src/templates" "$work/tpl-partial"
rm "$work/tpl-partial/partials/sweeps.html"
line=$(grep -n '{{> *sweeps *}}' "$work/tpl-partial/index.html" | head -1 | cut -d: -f1)
GEARROTOR_TEMPLATES="$work/tpl-partial" expect_failure "template partial missing" 4 \
  "$work/tpl-partial/index.html:$line" "partial 'sweeps'" "$work/out" -- "$bin" run --quiet -o "$work/out" "$study"
cp -r "$src/templates" "$work/tpl-bad"
printf '<p>{{#modal}}never closed</p>\n' >>"$work/tpl-bad/partials/summary.html"
GEARROTOR_TEMPLATES="$work/tpl-bad" expect_failure "template malformed" 2 "$work/tpl-bad/partials/summary.html" \
  "modal" "$work/out" -- "$bin" run --quiet -o "$work/out" "$study"

# The study file itself missing (an I/O error: the file may yet appear), and a folder given as the study
# (bad input: it is the wrong kind of thing, and retrying cannot help).
expect_failure "study missing" 4 "" "no-such-study.yaml" "$work/out" -- "$bin" run --quiet -o "$work/out" \
  "$work/no-such-study.yaml"
expect_failure "study is a folder" 2 "" "not a regular file" "$work/out" -- "$bin" run --quiet -o "$work/out" "$work"

# Output not writable: the output folder's parent is a file (permissions do not stop root).
: >"$work/a-file"
expect_failure "output not writable" 4 "" "$work/a-file/out" "" -- "$bin" run --quiet -o "$work/a-file/out" "$study"

# Disk full, simulated by a file-size limit: the write fails (EFBIG) and the half-written report goes.
# The study was computed before the report is written, so the journal of its sweep chunks stays (and
# the message says how to resume): nothing else may be left.
rm -rf "$work/out"
expect_failure "disk full" 4 "" "File too large" "" -- bash -c 'ulimit -f 16; exec "$@"' _ "$bin" run \
  --quiet -o "$work/out" "$study"
if ! grep -qF -- "--resume" "$work/stderr"; then
  failed "disk full: the message does not say how to resume -> $(cat "$work/stderr")"
elif [ "$(ls -A "$work/out")" != ".report-smoke.journal" ]; then
  failed "disk full: left files behind in $work/out: $(ls -A "$work/out" | tr '\n' ' ')"
else
  pass=$((pass + 1))
fi
rm -rf "$work/out"

# Budgets: a study whose own budget is too small says so, at the budget's line, before computing.
n=$(($(wc -l <"$study") + 2))
{ cat "$study"; printf '\nbudget: {memory: 20 MB}\n'; } >"$work/budget-memory.yaml"
expect_failure "memory budget" 2 "budget-memory.yaml:$n:18" "budget.memory: 20 MB: this study needs about" \
  "$work/out" -- "$bin" run --quiet -o "$work/out" "$work/budget-memory.yaml"
{ cat "$study"; printf '\nbudget: {disk: 1 MB}\n'; } >"$work/budget-disk.yaml"
expect_failure "disk budget" 2 "budget-disk.yaml:$n:16" "budget.disk: 1 MB: this study's report needs about" \
  "$work/out" -- "$bin" run --quiet -o "$work/out" "$work/budget-disk.yaml"

# An older report at the target survives a failed run untouched; the temporary folder of a run that
# was killed (its process gone) is cleared away.
mkdir -p "$work/keep/report-smoke" "$work/keep/report-smoke.tmp-999999999"
echo "older report" >"$work/keep/report-smoke/index.html"
bash -c 'ulimit -f 16; exec "$@"' _ "$bin" run --quiet -o "$work/keep" "$study" >/dev/null 2>&1
rc=$?
if [ "$rc" -ne 4 ] || [ "$(cat "$work/keep/report-smoke/index.html")" != "older report" ] ||
  [ "$(ls -A "$work/keep" | grep -vx '.report-smoke.journal')" != "report-smoke" ]; then
  failed "older report kept: exit $rc, folder now: $(ls -A "$work/keep" | tr '\n' ' ')"
else
  pass=$((pass + 1))
fi

finish
