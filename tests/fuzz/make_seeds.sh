#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# tests/fuzz/make_seeds.sh BUILD_DIR OUT_DIR
#
# Seed inputs for every fuzz target, made from data/ and synthetic images:
# every compression, pixel type and channel count the readers take, strip and
# tiled, odd sizes, MIP-mapped textures from mkmip, texstrip reports, and
# random bytes for the targets that read their choices from the bytes. Needs
# oiiotool (openimageio-tools) and ImageMagick. The fuzzer then minimises them
# into tests/fuzz/corpus/ (tests/fuzz/run.sh merge).
set -euo pipefail
build=$(cd "$1" && pwd); out=$2
here=$(cd "$(dirname "$0")" && pwd); data=$here/../../data
mkdir -p "$out"/{png,tiff,exr,jpeg,raster,dds,ktx2,truncation,oiio,texture,json,job,resample}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
src=$data/cutout_301x203.png   # RGBA, straight alpha
photo=$data/photo_500.png       # RGB

# PNG: grey, grey+alpha, RGB, RGBA in 8 and 16 bits, odd sizes, interlaced.
n=0
for size in 1x1 7x3 33x17; do
  for ch in 1 2 3 4; do
    for d in uint8 uint16; do
      oiiotool "$src" --resize "$size" --ch $(case $ch in 1) echo R;; 2) echo R,A;; 3) echo R,G,B;; 4) echo R,G,B,A;; esac) \
        -d $d -o "$out/png/p$((n++)).png"
    done
  done
done
convert "$photo" -resize 24x16 -interlace PNG "$out/png/interlaced.png"
convert "$photo" -resize 19x11 -colors 16 "$out/png/palette.png"

# TIFF: strips and tiles, every compression, 8/16-bit, half and float, 1-4 channels.
n=0
for comp in none lzw zip packbits; do
  for d in uint8 uint16 half float; do
    for ch in 1 3 4; do
      chans=$(case $ch in 1) echo R;; 3) echo R,G,B;; 4) echo R,G,B,A;; esac)
      oiiotool "$src" --resize 21x13 --ch $chans -d $d --compression $comp -o "$out/tiff/s$((n)).tif"
      oiiotool "$src" --resize 37x19 --ch $chans -d $d --compression $comp --tile 16 16 -o "$out/tiff/t$((n++)).tif"
    done
  done
done
"$build/tools/resample/resample" "$photo" -o "$out/tiff/resampled.tif" --size 40x30

# OpenEXR: scanline and tiled, every compression, half and float, 1-4 channels.
n=0
for comp in none rle zips zip piz pxr24 b44 b44a dwaa dwab; do
  for d in half float; do
    oiiotool "$src" --resize 19x11 --ch R,G,B,A -d $d --compression $comp -o "$out/exr/s$n.exr"
    oiiotool "$src" --resize 35x18 --ch R -d $d --compression $comp --tile 16 16 -o "$out/exr/t$((n++)).exr"
  done
done
oiiotool "$src" --resize 21x9 --ch R,G -d half -o "$out/exr/two.exr"

# Other formats, for the OpenImageIO module: the first byte picks the extension
# (fuzz_oiio.cpp's table: jpg bmp hdr tga pnm gif dds psd).
i=0
for ext in jpg bmp hdr tga pnm gif; do
  convert "$photo" -resize 12x9 "$tmp/x.$ext"
  { printf "\\x$(printf %02x $i)"; cat "$tmp/x.$ext"; } >"$out/oiio/$ext"
  i=$((i + 1))
done

# The direct JPEG reader: baseline, grey, another quality; and the raster readers,
# whose first byte picks the format (fuzz_raster.cpp: tga bmp hdr psd).
oiiotool "$photo" --resize 16x12 -o "$out/jpeg/a.jpg"
oiiotool "$photo" --resize 9x7 --ch R -o "$out/jpeg/grey.jpg"
oiiotool "$photo" --resize 17x9 --attrib Compression jpeg:50 -o "$out/jpeg/q50.jpg"
oiiotool "$src" --resize 13x7 -o "$tmp/a.tga"
oiiotool "$src" --resize 13x7 --compression rle -o "$tmp/rle.tga"
oiiotool "$src" --resize 11x5 --ch R -o "$tmp/grey.tga"
oiiotool "$photo" --resize 12x9 -o "$tmp/a.bmp"
oiiotool "$photo" --resize 12x9 -d float -o "$tmp/a.hdr"
convert "$photo" -resize 12x9 "$tmp/a.psd"
for f in a.tga:0 rle.tga:0 grey.tga:0 a.bmp:1 a.hdr:2 a.psd:3; do
  { printf "\\x0${f##*:}"; cat "$tmp/${f%%:*}"; } >"$out/raster/${f%%:*}"
done

# Textures: mkmip's tiled MIP-mapped TIFF and OpenEXR files.
mkmip=$build/tools/mkmip/mkmip
oiiotool "$src" --resize 37x21 -o "$tmp/small.png"
"$mkmip" "$tmp/small.png" -o "$out/texture/a.tx" --tile 16 16 -d uint8
"$mkmip" "$tmp/small.png" -o "$out/texture/b.tx" --tile 16 32 -d uint16 --wrap periodic
"$mkmip" "$tmp/small.png" -o "$out/texture/c.exr" --tile 16 16 -d half
"$mkmip" "$tmp/small.png" -o "$out/texture/d.tx" --tile 32 32 -d float --compression none

# Block textures: every format in DDS, KTX2 with and without zstd (and ASTC).
oiiotool "$src" --resize 13x9 -o "$tmp/blocks.png"
oiiotool "$src" --resize 13x9 --ch R,G,B -d half -o "$tmp/blocks_hdr.exr"
for f in bc1:3 bc3:4 bc4:1 bc5:2 bc7:4; do
  "$mkmip" "$tmp/blocks.png" -o "$out/dds/${f%:*}.dds" --block-format ${f%:*} --nchannels ${f#*:}
  "$mkmip" "$tmp/blocks.png" -o "$out/ktx2/${f%:*}.ktx2" --block-format ${f%:*} --nchannels ${f#*:}
done
"$mkmip" "$tmp/blocks_hdr.exr" -o "$out/dds/bc6h.dds"
"$mkmip" "$tmp/blocks_hdr.exr" -o "$out/ktx2/bc6h_zstd.ktx2" --compression zstd
"$mkmip" "$tmp/blocks.png" -o "$out/ktx2/bc7_zstd.ktx2" --block-format bc7 --compression zstd
"$mkmip" "$tmp/blocks.png" -o "$out/ktx2/astc.ktx2" --block-format astc4x4 --compression zstd

# The truncation target: one small file of every format, its first byte the
# format's place in fuzz_truncation.cpp's list, its second where to cut.
oiiotool "$src" --resize 11x7 -o "$tmp/t.png"
oiiotool "$tmp/t.png" --compression none -o "$tmp/t.tga"
oiiotool "$tmp/t.png" -o "$tmp/trle.tga"
oiiotool "$tmp/t.png" --ch R,G,B -o "$tmp/t.bmp"
convert "$tmp/t.png" -alpha off "$tmp/t.psd"
oiiotool "$tmp/t.png" --resize 19x5 --ch R,G,B -d float -o "$tmp/t.hdr"
oiiotool "$tmp/t.png" --compression zip -o "$tmp/t.tif"
oiiotool "$tmp/t.png" -d half -o "$tmp/t.exr"
oiiotool "$tmp/t.png" --ch R,G,B -o "$tmp/t.jpg"
oiiotool "$tmp/t.png" -o "$tmp/t.gif"
oiiotool "$tmp/t.png" --ch R,G,B -o "$tmp/t.ppm"
"$mkmip" "$tmp/t.png" -o "$tmp/t.dds" --block-format bc7
"$mkmip" "$tmp/t.png" -o "$tmp/t.ktx2" --block-format bc1 --nchannels 3 --compression zstd
i=0
for f in t.tga:0 trle.tga:0 t.bmp:1 t.psd:2 t.hdr:3 t.png:4 t.tif:5 t.exr:6 t.jpg:7 t.gif:8 t.ppm:9 t.dds:10 t.ktx2:11; do
  { printf "\\x$(printf %02x "${f##*:}")\\x$(printf %02x $((i * 37 % 256)))"; cat "$tmp/${f%%:*}"; } >"$out/truncation/${f%%:*}"
  i=$((i + 1))
done

# Reports for mipmem --touched.
cp "$here/../data/strip_report.json" "$out/json/report.json"
"$build/tools/texstrip/texstrip" --size 32x16 --methods point,trilinear -o "$tmp/s.png" --json "$out/json/texstrip.json" >/dev/null
printf '{"tile_cache": {"file": "x.tx", "tiles_read": 1, "tiles_in_file": 2, "bytes_read": 3}}' >"$out/json/min.json"

# Choices for the job and the resampler: random bytes, the same every time.
python3 - "$out" <<'PY'
import random, sys
r = random.Random(17)
for target in ("job", "resample"):
    for i, n in enumerate((16, 64, 256, 1024, 4096)):
        open(f"{sys.argv[1]}/{target}/r{i}", "wb").write(bytes(r.randrange(256) for _ in range(n)))
PY
echo "make_seeds: $(find "$out" -type f | wc -l) seeds in $out"
