# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# Shared by the bench scripts: install what they need, build mipkit, time
# commands with GNU time, take medians.

bench_install() {  # bench_install PACKAGE...
  local need=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || need+=("$p")
  done
  [ ${#need[@]} = 0 ] && return
  local sudo=(); [ "$(id -u)" = 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
}

# run_timed OUT-FILE COMMAND...: prints "seconds peak_kb"; fails loudly.
run_timed() {
  local out=$1; shift
  rm -f "$out"
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" >/dev/null 2>"$work/err.txt" || { echo "bench: failed: $*" >&2; cat "$work/err.txt" >&2; exit 1; }
  cat "$work/time.txt"
}

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", a / b}'; }
