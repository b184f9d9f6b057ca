#!/usr/bin/env bash
# libOSMesa (with libLLVM) and libav are opened at first use, not linked (docs/architecture.md): the binary
# must not need them, directly or through another library, and `check` must run without loading them.
# Usage: lazy_libraries.sh GEARROTOR STUDY
set -euo pipefail
bin=$1 study=$2
lazy='libOSMesa|libLLVM|libavcodec|libavformat|libavutil|libswscale'

fail=0
if needed=$(ldd "$bin" | grep -E "$lazy"); then
  echo "FAIL: $bin needs libraries that are meant to be opened at first use:" >&2
  echo "$needed" >&2
  fail=1
fi
# LD_DEBUG=files names every object the loader maps, those dlopen'ed included.
if loaded=$(LD_DEBUG=files "$bin" check "$study" 2>&1 >/dev/null | grep -E "file=[^ ]*($lazy)"); then
  echo "FAIL: '$bin check' loaded:" >&2
  echo "$loaded" >&2
  fail=1
fi
[ "$fail" -eq 0 ] && echo "ok: neither linked nor loaded by check"
exit "$fail"
