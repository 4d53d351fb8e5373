#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# layers_check.sh LIBMIP_DIR: every #include of a libmip file names its own
# layer or one below it (libmip/README.md), and threads are made in one file.
set -u
cd "$1" || exit 1
layers=(core color resample io block texture jobs strip)
rank() { local i; for i in "${!layers[@]}"; do [ "${layers[$i]}" = "$1" ] && { echo "$i"; return; }; done; echo -1; }
fail=0 pass=0
while IFS= read -r f; do
  own=$(echo "$f" | sed -E 's#^(include/mip|src)/([a-z]+)/.*#\2#')
  r_own=$(rank "$own")
  [ "$r_own" -lt 0 ] && { echo "FAIL $f: in no layer"; fail=$((fail+1)); continue; }
  while IFS= read -r inc; do
    layer=${inc%%/*}
    r=$(rank "$layer")
    [ "$r" -lt 0 ] && continue  # mip/version.h
    if [ "$r" -gt "$r_own" ]; then echo "FAIL $f ($own) includes $inc ($layer, a higher layer)"; fail=$((fail+1)); else pass=$((pass+1)); fi
  done < <(grep -hoE '#include "(mip/)?[a-z]+/[a-z_0-9]+\.h"' "$f" | sed -E 's/#include "(mip\/)?//; s/"$//')
done < <(find include/mip src -mindepth 2 -type f \( -name '*.h' -o -name '*.cpp' -o -name '*.in' \) | sort)
# Threads are constructed in core/parallel.cpp alone.
others=$(grep -rlE 'std::(j)?thread[ ({]|std::vector<std::thread>|std::async' src include | grep -v '^src/core/parallel.cpp$')
if [ -n "$others" ]; then echo "FAIL threads made outside core/parallel.cpp: $others"; fail=$((fail+1)); else pass=$((pass+1)); fi
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
