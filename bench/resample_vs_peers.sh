#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# resample against libvips (vips resize), oiiotool --resize and ImageMagick
# (convert -resize) on the same real photo, lanczos3, same output size, all
# writing uncompressed 8-bit TIFF, alternating the tools, RUNS times (default 5).
# Prints median wall times, peak memory and each resample/peer ratio; JSON in
# out/bench-resample.json. The peers resize encoded sRGB values; resample works
# in linear light (decode, filter, encode) and still has to be faster.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-5}
. bench/lib.sh
bench_install openimageio-tools libvips-tools imagemagick time plasma-workspace-wallpapers
./dev.sh build >/dev/null
resample=$PWD/build/tools/resample/resample
work=${BENCH_DIR:-/tmp/mipkit-bench}
mkdir -p "$work" out
photo=/usr/share/wallpapers/Altai/contents/images/5120x2880.png
[ -f "$photo" ] || { echo "bench: $photo: missing (plasma-workspace-wallpapers)" >&2; exit 1; }
[ -f "$work/photo4k.tif" ] || oiiotool "$photo" --resize 7282x4096 --cut 4096x4096+1593+0 --ch R,G,B -d uint8 -o "$work/photo4k.tif"
cp -f "$photo" "$work/photo5k.png"
cat "$work/photo5k.png" "$work/photo4k.tif" >/dev/null

printf '%-30s %10s %10s %10s %10s %9s %9s %9s\n' job resample vips oiiotool convert r/vips r/oiio r/convert
json='{"runs": '$runs', "jobs": ['
first=1
# input, output size, vips scale, label
for job in "photo4k.tif 1024x1024 0.25 4096->1024" "photo5k.png 2560x1440 0.5 5120x2880->50%"; do
  set -- $job
  input=$work/$1 size=$2 scale=$3 label="$1 $4"
  for t in r v o c; do : >"$work/$t.txt"; done
  for ((i = 0; i < runs; i++)); do
    run_timed "$work/r.tif" "$resample" "$input" -o "$work/r.tif" --size "$size" --filter lanczos3 --compression none -d uint8 >>"$work/r.txt"
    run_timed "$work/v.tif" vips resize "$input" "$work/v.tif" "$scale" --kernel lanczos3 >>"$work/v.txt"
    run_timed "$work/o.tif" oiiotool "$input" --resize:filter=lanczos3 "$size" --compression none -d uint8 -o "$work/o.tif" >>"$work/o.txt"
    run_timed "$work/c.tif" convert "$input" -filter Lanczos -resize "${size}!" -compress none "$work/c.tif" >>"$work/c.txt"
  done
  for t in r v o c; do
    eval "${t}t=\$(cut -d' ' -f1 \"\$work/$t.txt\" | median)"
    eval "${t}m=\$(cut -d' ' -f2 \"\$work/$t.txt\" | median)"
  done
  printf '%-30s %10.2f %10.2f %10.2f %10.2f %9s %9s %9s\n' "$label" "$rt" "$vt" "$ot" "$ct" "$(ratio "$rt" "$vt")" "$(ratio "$rt" "$ot")" "$(ratio "$rt" "$ct")"
  printf '%-30s %10.0f %10.0f %10.0f %10.0f   (peak MB)\n' "" "$(awk -v k="$rm" 'BEGIN{print k/1024}')" "$(awk -v k="$vm" 'BEGIN{print k/1024}')" "$(awk -v k="$om" 'BEGIN{print k/1024}')" "$(awk -v k="$cm" 'BEGIN{print k/1024}')"
  [ $first = 1 ] || json+=', '
  first=0
  json+='{"job": "'$label'", "resample_s": '$rt', "vips_s": '$vt', "oiiotool_s": '$ot', "convert_s": '$ct', "resample_peak_kb": '$rm', "vips_peak_kb": '$vm', "oiiotool_peak_kb": '$om', "convert_peak_kb": '$cm'}'
done
json+=']}'
echo "$json" >out/bench-resample.json
echo "bench: medians of $runs alternating runs; ratios < 1 mean resample is faster; JSON in out/bench-resample.json"
