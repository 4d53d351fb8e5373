#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# resample against libvips (vips resize), Pillow (Image.resize, LANCZOS),
# ImageMagick (convert -resize) and oiiotool --resize on the same real photos,
# lanczos3, to a quarter and to 50 % of the 4096x4096 and 8192x8192 TIFFs and to
# 50 % of the 5120x2880 PNG, all writing uncompressed 8-bit TIFF, alternating the
# tools, RUNS times (default 5).
# Prints median wall times, peak memory and each resample/peer ratio; JSON in
# out/bench-resample.json. The peers resize encoded sRGB values; resample works
# in linear light (decode, filter, encode) and still has to be faster.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-5}
. bench/lib.sh
bench_setup openimageio-tools libvips-tools imagemagick python3-pil

# Debian's python3-pil is for /usr/bin/python3 (not whatever python3 is first on PATH).
pil='import sys; from PIL import Image; w, h = map(int, sys.argv[3].split("x")); Image.open(sys.argv[1]).resize((w, h), Image.LANCZOS).save(sys.argv[2])'
printf '%-28s %9s %9s %9s %9s %9s %8s %8s %8s %8s\n' job resample vips pillow convert oiiotool r/vips r/pil r/conv r/oiio
json='{"runs": '$runs', "jobs": ['
first=1
# input, output size, vips scale, label
for job in "photo4k.tif 1024x1024 0.25 4096->1024" "photo4k.tif 2048x2048 0.5 4096->2048" \
           "photo8k.tif 2048x2048 0.25 8192->2048" "photo8k.tif 4096x4096 0.5 8192->4096" \
           "photo5k.png 2560x1440 0.5 5120x2880->50%"; do
  set -- $job
  input=$work/$1 size=$2 scale=$3 label="$1 $4"
  for t in r v p o c; do : >"$work/$t.txt"; done
  for ((i = 0; i < runs; i++)); do
    run_timed "$work/r.tif" "$resample" "$input" -o "$work/r.tif" --size "$size" --filter lanczos3 --compression none -d uint8 >>"$work/r.txt"
    run_timed "$work/v.tif" vips resize "$input" "$work/v.tif" "$scale" --kernel lanczos3 >>"$work/v.txt"
    run_timed "$work/p.tif" /usr/bin/python3 -c "$pil" "$input" "$work/p.tif" "$size" >>"$work/p.txt"
    run_timed "$work/o.tif" oiiotool "$input" --resize:filter=lanczos3 "$size" --compression none -d uint8 -o "$work/o.tif" >>"$work/o.txt"
    run_timed "$work/c.tif" convert "$input" -filter Lanczos -resize "${size}!" -compress none "$work/c.tif" >>"$work/c.txt"
  done
  for t in r v p o c; do
    eval "${t}t=\$(cut -d' ' -f1 \"\$work/$t.txt\" | median)"
    eval "${t}m=\$(cut -d' ' -f2 \"\$work/$t.txt\" | median)"
  done
  printf '%-28s %9.2f %9.2f %9.2f %9.2f %9.2f %8s %8s %8s %8s\n' "$label" "$rt" "$vt" "$pt" "$ct" "$ot" \
    "$(ratio "$rt" "$vt")" "$(ratio "$rt" "$pt")" "$(ratio "$rt" "$ct")" "$(ratio "$rt" "$ot")"
  mb() { awk -v k="$1" 'BEGIN{printf "%.0f", k/1024}'; }
  printf '%-28s %9s %9s %9s %9s %9s   (peak MB)\n' "" "$(mb "$rm")" "$(mb "$vm")" "$(mb "$pm")" "$(mb "$cm")" "$(mb "$om")"
  [ $first = 1 ] || json+=', '
  first=0
  json+='{"job": "'$label'", "resample_s": '$rt', "vips_s": '$vt', "pillow_s": '$pt', "oiiotool_s": '$ot', "convert_s": '$ct', "resample_peak_kb": '$rm', "vips_peak_kb": '$vm', "pillow_peak_kb": '$pm', "oiiotool_peak_kb": '$om', "convert_peak_kb": '$cm'}'
done
json+=']}'
echo "$json" >out/bench-resample.json
echo "bench: medians of $runs alternating runs; ratios < 1 mean resample is faster; JSON in out/bench-resample.json"
