#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# mkmip against OpenImageIO's maketx on the same inputs, filter, output type
# (uint8), tile size (64x64) and compression (zip), alternating the two tools,
# RUNS times each (default 5). Prints the median wall time and peak memory (RSS)
# of each and the mkmip/maketx ratio; writes the table as JSON to
# out/bench-mkmip.json. Installs what it needs (openimageio-tools, GNU time,
# plasma-workspace-wallpapers for a real 5120x2880 photo) and builds mkmip.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-5}
. bench/lib.sh
bench_setup openimageio-tools

printf '%-26s %10s %10s %8s %12s %12s\n' job mkmip_s maketx_s ratio mkmip_MB maketx_MB
json='{"runs": '$runs', "jobs": ['
first=1
for input in $( [ "$runs" -gt 0 ] && echo photo5k.png photo4k.tif); do
  for filter in box lanczos3; do
    : >"$work/m.txt"; : >"$work/x.txt"
    for ((i = 0; i < runs; i++)); do
      run_timed "$work/m.tx" "$mkmip" "$work/$input" -o "$work/m.tx" --filter "$filter" -d uint8 --tile 64 64 --compression zip >>"$work/m.txt"
      run_timed "$work/x.tx" maketx "$work/$input" -o "$work/x.tx" --filter "$filter" -d uint8 --tile 64 64 --compression zip >>"$work/x.txt"
    done
    mt=$(cut -d' ' -f1 "$work/m.txt" | median); xt=$(cut -d' ' -f1 "$work/x.txt" | median)
    mm=$(cut -d' ' -f2 "$work/m.txt" | median); xm=$(cut -d' ' -f2 "$work/x.txt" | median)
    r=$(ratio "$mt" "$xt")
    printf '%-26s %10.2f %10.2f %8s %12.0f %12.0f\n' "$input $filter" "$mt" "$xt" "$r" "$(awk -v k="$mm" 'BEGIN{print k/1024}')" "$(awk -v k="$xm" 'BEGIN{print k/1024}')"
    [ $first = 1 ] || json+=', '
    first=0
    json+='{"input": "'$input'", "filter": "'$filter'", "mkmip_s": '$mt', "maketx_s": '$xt', "ratio": '$r', "mkmip_peak_kb": '$mm', "maketx_peak_kb": '$xm'}'
  done
done
# A game build's many small textures: 200 crops of 256x256 converted as one mkmip
# batch (one process, jobs over the cores) against maketx run once per file.
# BATCH_RUNS (default 3; 0 skips).
batch_runs=${BATCH_RUNS:-3}
if [ "$batch_runs" -gt 0 ]; then
  small=$work/small
  : >"$work/sm.txt"; : >"$work/sx.txt"
  for ((i = 0; i < batch_runs; i++)); do
    rm -rf "$work/small_m" "$work/small_x"; mkdir -p "$work/small_m" "$work/small_x"
    run_timed "$work/small_m/none" "$mkmip" "$small"/t*.png -o "$work/small_m/" --filter box -d uint8 --tile 64 64 --compression zip >>"$work/sm.txt"
    run_timed "$work/small_x/none" bash -c 'for f in "$1"/t*.png; do maketx "$f" -o "$2/$(basename "$f" .png).tx" --filter box -d uint8 --tile 64 64 --compression zip >/dev/null || exit 1; done' _ "$small" "$work/small_x" >>"$work/sx.txt"
  done
  mt=$(cut -d' ' -f1 "$work/sm.txt" | median); xt=$(cut -d' ' -f1 "$work/sx.txt" | median)
  mm=$(cut -d' ' -f2 "$work/sm.txt" | median); xm=$(cut -d' ' -f2 "$work/sx.txt" | median)
  printf '%-26s %10.2f %10.2f %8s %12.0f %12.0f\n' "200 x 256^2 batch" "$mt" "$xt" "$(ratio "$mt" "$xt")" "$(awk -v k="$mm" 'BEGIN{print k/1024}')" "$(awk -v k="$xm" 'BEGIN{print k/1024}')"
  json+=', {"input": "200 small textures", "filter": "box", "mkmip_s": '$mt', "maketx_s": '$xt', "ratio": '$(ratio "$mt" "$xt")', "mkmip_peak_kb": '$mm', "maketx_peak_kb": '$xm'}'
fi

# Large input: a generated 16384x16384 RGBA half OpenEXR to a MIP-mapped EXR, box,
# peak memory of both (mkmip streams level 0; its float copy alone would be 4 GiB).
# BIG_RUNS (default 1; 0 skips) runs each, about a minute apiece.
big_runs=${BIG_RUNS:-1}
if [ "$big_runs" -gt 0 ]; then
  [ -f "$work/big16k.exr" ] || oiiotool --pattern fill:topleft=0,0,0,1:topright=1,0,0,1:bottomleft=0,1,0,0.5:bottomright=2,2,4,0 \
    16384x16384 4 -d half --compression zip -o "$work/big16k.exr"
  : >"$work/bm.txt"; : >"$work/bx.txt"
  for ((i = 0; i < big_runs; i++)); do
    run_timed "$work/bm.exr" "$mkmip" "$work/big16k.exr" -o "$work/bm.exr" --filter box -d half --tile 64 64 --compression zip >>"$work/bm.txt"
    run_timed "$work/bx.exr" maketx "$work/big16k.exr" -o "$work/bx.exr" --filter box -d half --tile 64 64 --compression zip >>"$work/bx.txt"
  done
  mt=$(cut -d' ' -f1 "$work/bm.txt" | median); xt=$(cut -d' ' -f1 "$work/bx.txt" | median)
  mm=$(cut -d' ' -f2 "$work/bm.txt" | median); xm=$(cut -d' ' -f2 "$work/bx.txt" | median)
  printf '%-26s %10.2f %10.2f %8s %12.0f %12.0f\n' "big16k.exr box" "$mt" "$xt" "$(ratio "$mt" "$xt")" "$(awk -v k="$mm" 'BEGIN{print k/1024}')" "$(awk -v k="$xm" 'BEGIN{print k/1024}')"
  json+=', {"input": "big16k.exr", "filter": "box", "mkmip_s": '$mt', "maketx_s": '$xt', "ratio": '$(ratio "$mt" "$xt")', "mkmip_peak_kb": '$mm', "maketx_peak_kb": '$xm'}'
fi
json+=']}'
echo "$json" >out/bench-mkmip.json
echo "bench: medians of $runs alternating runs; ratio < 1 means mkmip is faster; JSON in out/bench-mkmip.json"
