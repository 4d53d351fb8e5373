#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# bench/ab.sh OLD_BUILD NEW_BUILD RUNS TOOL ARGS...
#
# The same job with two builds of mipkit, in turn (old, new, old, new, ...),
# so a slow spell of a shared machine falls on both; prints each build's
# median wall seconds and peak RSS (MB) and the ratio new/old. ARGS take @OUT@
# for an output path of the run's own.
set -euo pipefail
old=$(cd "$1" && pwd); new=$(cd "$2" && pwd); runs=$3; tool=$4; shift 4
work=$(mktemp -d /tmp/mipkit-ab.XXXXXX)
trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
for ((i = 0; i < runs; i++)); do
  for side in old new; do
    build=$old; [ $side = new ] && build=$new
    rm -f "$work/out"*
    /usr/bin/time -f "%e %M" -o "$work/t" "$build/tools/$tool/$tool" "${@//@OUT@/$work/out}" >/dev/null
    cat "$work/t" >>"$work/$side"
  done
done
t_old=$(cut -d' ' -f1 "$work/old" | median); t_new=$(cut -d' ' -f1 "$work/new" | median)
m_old=$(cut -d' ' -f2 "$work/old" | median); m_new=$(cut -d' ' -f2 "$work/new" | median)
awk -v a="$t_old" -v b="$t_new" -v ma="$m_old" -v mb="$m_new" -v n="$runs" 'BEGIN {
  printf "old %.3f s %.0f MB   new %.3f s %.0f MB   new/old %.3f (medians of %d)\n", a, ma / 1024, b, mb / 1024, b / a, n }'
