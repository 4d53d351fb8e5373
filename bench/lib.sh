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

# bench_setup PACKAGE...: what every script does first: install the packages
# (plus GNU time and the wallpapers), build mipkit, make $work and out/, and
# prepare the inputs. Sets work and the tool paths mkmip, resample, limits.
bench_setup() {
  bench_install time plasma-workspace-wallpapers "$@"
  ./dev.sh build >/dev/null
  mkmip=$PWD/build/tools/mkmip/mkmip
  resample=$PWD/build/tools/resample/resample
  limits=$PWD/build/bench/limits/mip_limits
  work=${BENCH_DIR:-/tmp/mipkit-bench}
  mkdir -p "$work" out
  bench_inputs
}

# bench_inputs: the real inputs every script shares, made once in $work from a
# plasma-workspace-wallpapers render (5120x2880): photo5k.png (the render),
# photo4k.tif (a 4096x4096 8-bit crop), photo8k.tif (8192x8192 8-bit, the render
# enlarged and cropped), photo8k.exr (the same as float), photo1k.tif and
# photo2k.tif (photo4k reduced), and small/ (200 crops of 256x256).
bench_inputs() {
  local photo=/usr/share/wallpapers/Altai/contents/images/5120x2880.png
  [ -f "$photo" ] || { echo "bench: $photo: missing (plasma-workspace-wallpapers)" >&2; exit 1; }
  mkdir -p "$work"
  [ -f "$work/photo5k.png" ] || cp -f "$photo" "$work/photo5k.png"
  [ -f "$work/photo4k.tif" ] || oiiotool "$photo" --resize 7282x4096 --cut 4096x4096+1593+0 --ch R,G,B -d uint8 -o "$work/photo4k.tif"
  [ -f "$work/photo8k.tif" ] || oiiotool "$photo" --resize 14564x8192 --cut 8192x8192+3186+0 --ch R,G,B -d uint8 -o "$work/photo8k.tif"
  [ -f "$work/photo8k.exr" ] || oiiotool "$work/photo8k.tif" -d float --compression zip -o "$work/photo8k.exr"
  [ -f "$work/photo2k.tif" ] || oiiotool "$work/photo4k.tif" --resize 2048x2048 -d uint8 -o "$work/photo2k.tif"
  [ -f "$work/photo1k.tif" ] || oiiotool "$work/photo4k.tif" --resize 1024x1024 -d uint8 -o "$work/photo1k.tif"
  if [ ! -f "$work/small/t199.png" ]; then
    mkdir -p "$work/small"
    local i
    for i in $(seq 0 199); do
      oiiotool "$work/photo5k.png" --cut 256x256+$(( (i % 20) * 250 ))+$(( (i / 20) * 260 )) -o "$work/small/t$i.png"
    done
  fi
  # Inputs in the page cache, as the figures assume.
  cat "$work"/photo* >/dev/null
}

# timed_median N COMMAND...: runs COMMAND N times, prints the median wall seconds.
timed_median() {
  local n=$1 i; shift
  : >"$work/tm.txt"
  for ((i = 0; i < n; i++)); do run_timed "$work/none" "$@" | cut -d' ' -f1 >>"$work/tm.txt"; done
  median <"$work/tm.txt"
}
