#!/usr/bin/env bash
# End-to-end bad-input catalogue: every tests/config/bad/*.yaml through `gearrotor check`.
# Each file's first line is `# expect: LINE:COL SUBSTRING`; the command must exit 2, print nothing
# on stdout, and print one error naming FILE:LINE:COL and containing SUBSTRING on stderr.
set -u
bin=$1
dir=$2
pass=0
fail=0
for f in "$dir"/*.yaml; do
  header=$(head -n 1 "$f")
  spec=${header#\# expect: }
  pos=${spec%% *}
  want=${spec#* }
  out=$("$bin" check "$f" 2>/tmp/gr-check-err.$$)
  rc=$?
  err=$(cat /tmp/gr-check-err.$$)
  name=$(basename "$f")
  if [ "$rc" -ne 2 ]; then
    echo "FAIL $name: exit status $rc, expected 2"; fail=$((fail + 1)); continue
  fi
  if [ -n "$out" ]; then
    echo "FAIL $name: unexpected output on stdout: $out"; fail=$((fail + 1)); continue
  fi
  if ! grep -qF -- "$name:$pos:" <<<"$err"; then
    echo "FAIL $name: message does not name $name:$pos: -> $err"; fail=$((fail + 1)); continue
  fi
  if ! grep -qF -- "$want" <<<"$err"; then
    echo "FAIL $name: message lacks '$want' -> $err"; fail=$((fail + 1)); continue
  fi
  pass=$((pass + 1))
done
rm -f /tmp/gr-check-err.$$
if [ $((pass + fail)) -lt 20 ]; then
  echo "FAIL: only $((pass + fail)) catalogue cases (at least 20 required)"; fail=$((fail + 1))
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
