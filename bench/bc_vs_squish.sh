#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# mipkit's BC1/BC4 encoders against libsquish (Debian's libsquish-dev) on
# photo_500 and a 1024² crop of the wallpaper, one thread: PSNR and seconds
# per megapixel (bench/block/bc_vs_squish.cpp). Issue #30's first figures.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
bench_setup libsquish-dev
g++ -O2 -std=c++20 -Ilibmip/include bench/block/bc_vs_squish.cpp -o "$work/bc_vs_squish" build/libmip/libmip.a \
  $(pkg-config --cflags --libs OpenImageIO) -lsquish -lastcenc -lzstd -lpthread
[ -f "$work/crop1k.png" ] || oiiotool "$work/photo5k.png" --cut 1024x1024+2000+1000 -o "$work/crop1k.png"
for image in data/photo_500.png "$work/crop1k.png"; do
  echo "$image"
  path=$(realpath "$image")
  (cd "$work" && ./bc_vs_squish "$path")
done
