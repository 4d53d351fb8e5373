#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# bench/same_bytes.sh OLD_BUILD NEW_BUILD [BIG_DIR]
#
# Whether two builds of mipkit write the same bytes: mkmip and resample run
# over a matrix of inputs (data/, and synthetic 1x1, 1xN, Nx1, odd sizes,
# 16-bit, half and float, straight alpha) and options (every filter, every
# wrap, every data type, TIFF and OpenEXR, three tile shapes) at 1, 2 and 3
# threads, every output compared with cmp. BIG_DIR (bench/lib.sh's inputs)
# adds the 4096^2 TIFF and the 5120x2880 PNG. Prints the number of outputs
# compared and each one that differs; exits 1 if any does. With
# ALLOW_RECOMPRESSED=1, files whose bytes differ but whose pixels idiff finds
# identical at every level (-a -fail 0: no difference at all; a change of
# compressor) are counted apart instead.
set -euo pipefail
old=$(cd "$1" && pwd); new=$(cd "$2" && pwd); big=${3:-}
cd "$(dirname "$0")/.."
work=$(mktemp -d /tmp/mipkit-same.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/in" "$work/a" "$work/b"

# Synthetic inputs, made with oiiotool.
o() { oiiotool "$@" >/dev/null; }
o --pattern checker:width=1:height=1 1x1 3 -d uint8 -o "$work/in/one.png"
o --pattern fill:topleft=0,0.2,1:topright=1,0.5,0:bottomleft=0.3,1,0:bottomright=1,1,1 1x37 3 -d uint8 -o "$work/in/col.png"
o --pattern fill:topleft=0,0.2,1:topright=1,0.5,0:bottomleft=0.3,1,0:bottomright=1,1,1 53x1 3 -d uint16 -o "$work/in/row16.tif"
o data/photo_500.png --resize 123x77 -d uint16 -o "$work/in/odd16.tif"
o data/photo_500.png --resize 97x131 -d half -o "$work/in/odd_half.exr"
o data/photo_500.png --resize 64x40 --mulc 40 -d float -o "$work/in/hdr.exr"
cp data/photo_500.png data/cutout_301x203.png "$work/in/"
o --pattern constant:color=0.2,0.4,0.6 40x24 3 -d uint8 -o "$work/in/flat.png"
o data/photo_500.png --resize 90x70 --ch R,R,R -d uint8 -o "$work/in/grey.tif"
o data/photo_500.png --resize 33x65 --ch R,G,B,A=1.0 -d half -o "$work/in/opaque.exr"

n=0; bad=0; failed=0; recompressed=0
# run NAME ARGS...: the same mkmip or resample command with both builds.
run() {
  local name=$1 tool=$2; shift 2
  local rc_a=0 rc_b=0
  "$old/tools/$tool/$tool" "${@//@OUT@/$work/a/$name}" >/dev/null 2>&1 || rc_a=$?
  "$new/tools/$tool/$tool" "${@//@OUT@/$work/b/$name}" >/dev/null 2>&1 || rc_b=$?
  n=$((n + 1))
  if [ $rc_a != $rc_b ]; then
    echo "differs: $name: exit $rc_a vs $rc_b"; bad=$((bad + 1))
  elif [ $rc_a != 0 ]; then
    failed=$((failed + 1))
  elif cmp -s "$work/a/$name" "$work/b/$name"; then
    :
  elif [ "${ALLOW_RECOMPRESSED:-}" ] && idiff -a -fail 0 -warn 0 "$work/a/$name" "$work/b/$name" >/dev/null 2>&1; then
    recompressed=$((recompressed + 1))
  else
    echo "differs: $name: $tool $*"; bad=$((bad + 1))
  fi
  rm -f "$work/a/$name" "$work/b/$name"
}

filters="box triangle gaussian bspline mitchell catmull-rom lanczos2 lanczos3 kaiser"
for input in "$work"/in/*; do
  base=$(basename "$input")
  for t in 1 2 3; do
    for f in $filters; do
      run "$base.$f.$t.tx" mkmip "$input" -o @OUT@ --filter $f --threads $t
    done
    for w in black clamp periodic mirror; do
      run "$base.$w.$t.tx" mkmip "$input" -o @OUT@ --filter lanczos3 --wrap $w --threads $t
      run "$base.$w.$t.exr" mkmip "$input" -o @OUT@ --filter mitchell --swrap $w --twrap periodic --threads $t
    done
    for d in uint8 uint16 half float; do
      run "$base.$d.$t.tx" mkmip "$input" -o @OUT@ -d $d --tile 32 16 --threads $t
    done
    for d in half float; do
      run "$base.$d.$t.exr" mkmip "$input" -o @OUT@ -d $d --filter lanczos3 --tile 16 64 --threads $t
    done
    run "$base.raw.$t.tx" mkmip "$input" -o @OUT@ --colorspace raw --filter catmull-rom --threads $t
    # The jobs that need the whole image first.
    run "$base.normal.$t.tx" mkmip "$input" -o @OUT@ --normal-map --filter lanczos3 --threads $t
    run "$base.normal.$t.exr" mkmip "$input" -o @OUT@ --normal-map --threads $t
    run "$base.detect.$t.tx" mkmip "$input" -o @OUT@ --constant-detect --opaque-detect --monochrome-detect --threads $t
    run "$base.coverage.$t.tx" mkmip "$input" -o @OUT@ --alpha-coverage 0.5 --filter mitchell --threads $t
    run "$base.fill.$t.exr" mkmip "$input" -o @OUT@ --nan fill -d float --wrap periodic --threads $t
    run "$base.none.$t.tx" mkmip "$input" -o @OUT@ --compression none --nomipmap --threads $t
    run "$base.rs1.$t.tif" resample "$input" -o @OUT@ --scale 0.37 --threads $t
    run "$base.rs2.$t.exr" resample "$input" -o @OUT@ --scale 1.7 --filter mitchell -d half --threads $t
    run "$base.rs3.$t.png" resample "$input" -o @OUT@ --scale 0.5 --supersample 3 --wrap periodic --threads $t
  done
done

if [ -n "$big" ]; then
  for input in "$big/photo4k.tif" "$big/photo5k.png"; do
    base=$(basename "$input")
    for t in 1 2 3; do
      for f in box lanczos3; do
        run "$base.$f.$t.tx" mkmip "$input" -o @OUT@ --filter $f --threads $t
      done
      run "$base.periodic.$t.tx" mkmip "$input" -o @OUT@ --filter lanczos3 --wrap periodic --threads $t
      run "$base.half.$t.exr" mkmip "$input" -o @OUT@ -d half --threads $t
      run "$base.rs.$t.tif" resample "$input" -o @OUT@ --scale 0.25 --threads $t
    done
  done
fi

echo "same_bytes: $n jobs, $bad differ ($failed failed alike with both builds${ALLOW_RECOMPRESSED:+, $recompressed with the same pixels in other bytes})"
[ $bad = 0 ]
